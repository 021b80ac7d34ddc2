// plan_repair / apply_repair (repair.hpp). The plan is a pure function of the
// reference's face list (plus its positions for the sign of a closed component's
// volume), so every pose with that face list gets the same repaired connectivity.
#include "lrc/offline/repair.hpp"

#include "union_find.hpp"

#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>
#include <utility>

namespace lrc::offline {
namespace {

constexpr size_t kListed = 5;  // items named per action line

// "a, b, c, d, e and 9 more"
std::string listed(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size() && i < kListed; ++i) s += (i ? ", " : "") + items[i];
  if (items.size() > kListed) s += " and " + std::to_string(items.size() - kListed) + " more";
  return s;
}

// "1 face", "2 faces"; "1 vertex", "2 vertices"
std::string plural(size_t n, const std::string& word) {
  const bool vertex = word.size() >= 6 && word.compare(word.size() - 6, 6, "vertex") == 0;
  return std::to_string(n) + " " +
         (n == 1   ? word
          : vertex ? word.substr(0, word.size() - 2) + "ices"
                   : word + "s");
}

uint64_t edge_key(uint32_t a, uint32_t b) { return uint64_t{std::min(a, b)} << 32 | std::max(a, b); }

// One face's use of an undirected edge; `forward` when the face runs lo -> hi.
struct EdgeUse {
  uint64_t key;
  uint32_t face;   // index into the working face list
  uint8_t corner;  // the face's edge runs from corner `corner` to corner + 1
  bool forward;
};

// Every edge use of `faces`, grouped by edge (sorted by key, then face).
std::vector<EdgeUse> edge_uses(const std::vector<Face>& faces) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * faces.size());
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (uint8_t k = 0; k < 3; ++k) {
      const uint32_t from = faces[f][k], to = faces[f][(k + 1) % 3];
      uses.push_back({edge_key(from, to), f, k, from < to});
    }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.key, x.face, x.corner) < std::tie(y.key, y.face, y.corner);
  });
  return uses;
}

// Calls visit(begin, end) for each edge's run of uses.
template <class Visit>
void for_each_edge(const std::vector<EdgeUse>& uses, Visit visit) {
  for (size_t begin = 0; begin < uses.size();) {
    size_t end = begin + 1;
    while (end < uses.size() && uses[end].key == uses[begin].key) ++end;
    visit(begin, end);
    begin = end;
  }
}

std::string edge_name(uint64_t key) {
  return std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffu);
}

void flip(Face& f) { std::swap(f[1], f[2]); }

// The working state: the live faces (current orientation) and where they came from.
struct Work {
  std::vector<Face> faces;
  std::vector<uint32_t> source;  // original face index
  std::vector<uint8_t> flipped;
};

// Step 0 (RepairOptions::weld_exact_duplicates): per vertex, the vertex it is welded
// onto (itself when none): the lowest used vertex with the same position and, given a
// rig, the same influences and bind position.
std::vector<uint32_t> weld_targets(const Mesh& mesh, const RepairOptions& options, MeshRepair& plan) {
  const size_t n = mesh.positions.size();
  std::vector<uint32_t> target(n);
  std::iota(target.begin(), target.end(), 0u);
  if (!options.weld_exact_duplicates) return target;
  std::vector<uint8_t> used(n, 0);
  for (const Face& f : mesh.faces)
    for (uint32_t v : f) used[v] = 1;
  const auto position = [&](uint32_t v) {
    const Eigen::Vector3d& p = mesh.positions[v];
    return std::make_tuple(p.x(), p.y(), p.z());
  };
  std::vector<uint32_t> order;
  for (uint32_t v = 0; v < n; ++v)  // a non-finite position welds nothing (and would break the sort)
    if (used[v] && mesh.positions[v].allFinite()) order.push_back(v);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t x, uint32_t y) { return position(x) < position(y); });
  const Rig* rig = options.rig && !options.rig->empty() ? options.rig : nullptr;
  if (rig && (rig->weights.begin.size() != n + 1 ||
              !(rig->bind_positions.empty() || rig->bind_positions.size() == n)))
    throw Error("cannot plan a repair: the skin does not cover the mesh's " + std::to_string(n) +
                " vertices");
  const auto same_skin = [&](uint32_t x, uint32_t y) {
    if (!rig) return true;
    const SkinWeights& w = rig->weights;
    const auto range = [&](uint32_t v) { return std::make_pair(w.begin[v], w.begin[v + 1]); };
    const auto [xb, xe] = range(x);
    const auto [yb, ye] = range(y);
    return xe - xb == ye - yb &&
           std::equal(w.joint.begin() + xb, w.joint.begin() + xe, w.joint.begin() + yb) &&
           std::equal(w.weight.begin() + xb, w.weight.begin() + xe, w.weight.begin() + yb) &&
           (rig->bind_positions.empty() || rig->bind_positions[x] == rig->bind_positions[y]);
  };
  std::vector<std::string> named;
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin + 1;
    while (end < order.size() && position(order[end]) == position(order[begin])) ++end;
    for (size_t i = begin + 1; i < end; ++i)  // ascending vertex order within the run
      for (size_t j = begin; j < i; ++j)
        if (target[order[j]] == order[j] && same_skin(order[j], order[i])) {
          target[order[i]] = order[j];
          named.push_back(std::to_string(order[i]) + " -> " + std::to_string(order[j]));
          break;
        }
    begin = end;
  }
  plan.welded_vertices = named.size();
  if (!named.empty())
    plan.actions.push_back("welded " + plural(named.size(), "vertex") +
                           " onto a lower vertex at the same position (" + listed(named) + ")");
  return target;
}

// Zero area by validate_mesh()'s rule: area <= 1e-14 * bounding-box diagonal^2.
bool zero_area(const Mesh& mesh, const Face& face, double min_area) {
  const Eigen::Vector3d& a = mesh.positions[face[0]];
  return 0.5 * (mesh.positions[face[1]] - a).cross(mesh.positions[face[2]] - a).norm() <= min_area;
}

// Step 1: the faces, welded, without those naming a vertex twice (and, with the
// option, those of zero area).
void drop_degenerate_faces(const Mesh& mesh, const std::vector<uint32_t>& weld, const RepairOptions& options,
                           Work& w, MeshRepair& plan) {
  const double diagonal = bounding_box_diagonal(mesh.positions);
  const double min_area = 1e-14 * diagonal * diagonal;
  std::vector<std::string> repeated, flat;
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const Face face = {weld[mesh.faces[f][0]], weld[mesh.faces[f][1]], weld[mesh.faces[f][2]]};
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
      repeated.push_back(std::to_string(f));
      continue;
    }
    if (options.drop_zero_area_faces && zero_area(mesh, face, min_area)) {
      flat.push_back(std::to_string(f) + " (vertices " + face_string(face) + ")");
      continue;
    }
    w.faces.push_back(face);
    w.source.push_back(f);
    w.flipped.push_back(0);
  }
  plan.repeated_vertex_faces = repeated.size();
  plan.zero_area_faces = flat.size();
  if (!repeated.empty())
    plan.actions.push_back("dropped " + plural(repeated.size(), "face") + " naming a vertex twice (face " +
                           listed(repeated) + ")");
  if (!flat.empty())
    plan.actions.push_back("dropped " + plural(flat.size(), "zero-area face") + " (face " + listed(flat) +
                           ")");
}

// Step 2: each group of faces with the same three vertices keeps its lowest face or
// nothing. The choice looks at the faces of the group's edges outside every group.
void drop_duplicates(Work& w, MeshRepair& plan) {
  std::vector<std::array<uint32_t, 3>> sorted(w.faces.size());
  for (size_t f = 0; f < w.faces.size(); ++f) {
    sorted[f] = w.faces[f];
    std::sort(sorted[f].begin(), sorted[f].end());
  }
  std::vector<uint32_t> order(w.faces.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return sorted[x] < sorted[y]; });

  std::vector<std::pair<size_t, size_t>> groups;  // runs of `order`
  std::vector<uint8_t> grouped(w.faces.size(), 0);
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin + 1;
    while (end < order.size() && sorted[order[end]] == sorted[order[begin]]) ++end;
    if (end - begin > 1) {
      groups.push_back({begin, end});
      for (size_t i = begin; i < end; ++i) grouped[order[i]] = 1;
    }
    begin = end;
  }
  if (groups.empty()) return;

  std::vector<uint64_t> outside;  // edges of faces in no group, one entry per use
  for (size_t f = 0; f < w.faces.size(); ++f)
    if (!grouped[f])
      for (int k = 0; k < 3; ++k) outside.push_back(edge_key(w.faces[f][k], w.faces[f][(k + 1) % 3]));
  std::sort(outside.begin(), outside.end());

  std::vector<uint8_t> keep(w.faces.size(), 1);
  std::vector<std::string> removed, reduced;
  for (const auto& [begin, end] : groups) {
    const auto& v = sorted[order[begin]];
    // (edges left with 3+ faces, boundary edges) when the group keeps `kept` faces.
    auto score = [&](size_t kept) {
      size_t over = 0, open = 0;
      for (int k = 0; k < 3; ++k) {
        const uint64_t key = edge_key(v[k], v[(k + 1) % 3]);
        const auto range = std::equal_range(outside.begin(), outside.end(), key);
        const size_t count = size_t(range.second - range.first) + kept;
        over += count > 2;
        open += count == 1;
      }
      return std::make_pair(over, open);
    };
    const bool keep_one = !(score(0) < score(1));
    std::string members;
    for (size_t i = begin; i < end; ++i) {
      const uint32_t f = order[i];  // ascending within the group (stable sort)
      members += (i > begin ? "+" : "") + std::to_string(w.source[f]);
      if (i > begin || !keep_one) keep[f] = 0;
    }
    (keep_one ? reduced : removed).push_back(members);
    plan.duplicate_faces_dropped += end - begin - (keep_one ? 1 : 0);
  }
  plan.duplicate_groups = groups.size();

  Work kept;
  for (size_t f = 0; f < w.faces.size(); ++f)
    if (keep[f])
      kept.faces.push_back(w.faces[f]), kept.source.push_back(w.source[f]),
          kept.flipped.push_back(w.flipped[f]);
  w = std::move(kept);

  std::string line = "dropped " + plural(plan.duplicate_faces_dropped, "duplicated face") + " in " +
                     plural(groups.size(), "group") + " with the same 3 vertices";
  if (!removed.empty())
    line += "; removed entirely, their edges closing without them (" + std::to_string(removed.size()) +
            "): faces " + listed(removed);
  if (!reduced.empty())
    line += "; one face kept (" + std::to_string(reduced.size()) + "): faces " + listed(reduced);
  plan.actions.push_back(line);
}

// Across each of a face's edges: the other face when the edge has exactly two, and
// whether it runs the edge the same way (then one of them must flip).
struct Neighbours {
  static constexpr uint32_t none = UINT32_MAX;
  std::vector<std::array<uint32_t, 3>> face;
  std::vector<std::array<uint8_t, 3>> same;
};

Neighbours two_face_neighbours(const Work& w) {
  const size_t m = w.faces.size();
  Neighbours nb{
      std::vector<std::array<uint32_t, 3>>(m, {Neighbours::none, Neighbours::none, Neighbours::none}),
      std::vector<std::array<uint8_t, 3>>(m, {0, 0, 0})};
  const std::vector<EdgeUse> uses = edge_uses(w.faces);
  for_each_edge(uses, [&](size_t begin, size_t end) {
    if (end - begin != 2) return;
    const EdgeUse& x = uses[begin];
    const EdgeUse& y = uses[begin + 1];
    nb.face[x.face][x.corner] = y.face;
    nb.face[y.face][y.corner] = x.face;
    nb.same[x.face][x.corner] = nb.same[y.face][y.corner] = x.forward == y.forward;
  });
  return nb;
}

// Breadth-first from `seed`: the component's faces (into `members`), each face's
// flip relative to the seed, and whether the component is closed and orientable.
struct Walk {
  bool closed = true, conflict = false;
};
Walk walk_component(uint32_t seed, uint32_t id, const Neighbours& nb, std::vector<uint32_t>& component,
                    std::vector<uint8_t>& flip_bit, std::vector<uint32_t>& members) {
  Walk walk;
  members.assign(1, seed);
  component[seed] = id;
  for (size_t head = 0; head < members.size(); ++head) {
    const uint32_t f = members[head];
    for (int k = 0; k < 3; ++k) {
      const uint32_t g = nb.face[f][k];
      if (g == Neighbours::none) {
        walk.closed = false;
        continue;
      }
      const uint8_t wanted = flip_bit[f] ^ nb.same[f][k];
      if (component[g] == Neighbours::none) {
        component[g] = id;
        flip_bit[g] = wanted;
        members.push_back(g);
      } else if (flip_bit[g] != wanted) {
        walk.conflict = true;  // non-orientable: step 4 cuts the edge
      }
    }
  }
  return walk;
}

// Signed volume (x 6) of `members` in the reference pose, each face as it will be
// after its flip_bit.
double signed_volume(const Mesh& reference, const Work& w, const std::vector<uint32_t>& members,
                     const std::vector<uint8_t>& flip_bit) {
  double volume = 0;
  for (uint32_t f : members) {
    const Face& face = w.faces[f];
    const double v =
        reference.positions[face[0]].dot(reference.positions[face[1]].cross(reference.positions[face[2]]));
    volume += flip_bit[f] ? -v : v;
  }
  return volume;
}

// Step 3: consistent orientation per component of faces joined by 2-face edges.
// Returns each face's component.
std::vector<uint32_t> orient(const Mesh& reference, Work& w, MeshRepair& plan) {
  const size_t m = w.faces.size();
  const Neighbours nb = two_face_neighbours(w);
  std::vector<uint32_t> component(m, Neighbours::none);
  std::vector<uint8_t> flip_bit(m, 0);
  std::vector<uint32_t> members;
  std::vector<std::string> flipped_named;
  size_t turned_closed = 0, components = 0;
  for (uint32_t seed = 0; seed < m; ++seed) {
    if (component[seed] != Neighbours::none) continue;
    const Walk walk =
        walk_component(seed, static_cast<uint32_t>(components++), nb, component, flip_bit, members);
    size_t flips = 0;
    for (uint32_t f : members) flips += flip_bit[f];
    bool invert = 2 * flips > members.size();  // open: keep most faces as they are
    if (walk.closed && !walk.conflict) {
      // Closed: outward means positive signed volume in the reference pose.
      invert = signed_volume(reference, w, members, flip_bit) < 0;
      const size_t final_flips = invert ? members.size() - flips : flips;
      turned_closed += 2 * final_flips > members.size();  // it was inside out
    }
    for (uint32_t f : members) {
      if (!(flip_bit[f] ^ invert)) continue;
      flip(w.faces[f]);
      w.flipped[f] ^= 1;
      flipped_named.push_back(std::to_string(w.source[f]));
    }
  }
  plan.flipped_faces = flipped_named.size();
  if (!flipped_named.empty()) {
    std::string line =
        "re-oriented " + plural(flipped_named.size(), "face") + " (face " + listed(flipped_named) + ")";
    if (turned_closed)
      line += "; " + plural(turned_closed, "closed component") + " turned inside out to positive volume";
    plan.actions.push_back(line);
  }
  return component;
}

// Step 4: split each vertex into its fans of glued faces (repair.hpp).
// Corner 3f + k is face f at its k-th vertex; gluing two faces across an edge joins
// their corners at both of its vertices.
struct Fans {
  UnionFind corners;
  explicit Fans(size_t faces) : corners(3 * faces) {}
  void glue(const EdgeUse& x, const EdgeUse& y) {
    // x runs a -> b from corner x.corner; y runs b -> a from corner y.corner.
    corners.unite(3 * size_t{x.face} + x.corner, 3 * size_t{y.face} + (y.corner + 1) % 3);
    corners.unite(3 * size_t{x.face} + (x.corner + 1) % 3, 3 * size_t{y.face} + y.corner);
  }
};

// An edge of 3+ faces: forward uses glued to backward ones in pairs, within a
// component first, then by face.
void glue_sheets(const std::vector<EdgeUse>& uses, size_t begin, size_t end,
                 const std::vector<uint32_t>& component, Fans& fans) {
  std::vector<size_t> forward, backward;
  for (size_t i = begin; i < end; ++i) (uses[i].forward ? forward : backward).push_back(i);
  std::vector<uint8_t> used(backward.size(), 0), paired(forward.size(), 0);
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i = 0; i < forward.size(); ++i) {
      if (paired[i]) continue;
      for (size_t j = 0; j < backward.size(); ++j) {
        if (used[j] || (pass == 0 && component[uses[forward[i]].face] != component[uses[backward[j]].face]))
          continue;
        fans.glue(uses[forward[i]], uses[backward[j]]);
        paired[i] = used[j] = 1;
        break;
      }
    }
}

// Glues the faces across every edge; reports the detached 3+-face edges and the cut
// inconsistent ones.
void glue_edges(const Work& w, const std::vector<uint32_t>& component, Fans& fans, MeshRepair& plan) {
  std::vector<std::string> detached, cut;
  const std::vector<EdgeUse> uses = edge_uses(w.faces);
  for_each_edge(uses, [&](size_t begin, size_t end) {
    if (end - begin == 2) {
      if (uses[begin].forward != uses[begin + 1].forward)
        fans.glue(uses[begin], uses[begin + 1]);
      else  // left inconsistent by orient(): a non-orientable component
        cut.push_back(edge_name(uses[begin].key) + " (faces " + std::to_string(w.source[uses[begin].face]) +
                      ", " + std::to_string(w.source[uses[begin + 1].face]) + ")");
      return;
    }
    if (end - begin < 3) return;
    glue_sheets(uses, begin, end, component, fans);
    std::string faces;
    for (size_t i = begin; i < end; ++i)
      faces += (i > begin ? ", " : "") + std::to_string(w.source[uses[i].face]);
    detached.push_back(edge_name(uses[begin].key) + " (faces " + faces + ")");
  });
  plan.detached_edges = detached.size();
  plan.cut_edges = cut.size();
  if (!detached.empty())
    plan.actions.push_back("detached the extra faces of " + plural(detached.size(), "edge") +
                           " with 3+ faces (edge " + listed(detached) + ")");
  if (!cut.empty())
    plan.actions.push_back("cut " + plural(cut.size(), "edge") +
                           " of a non-orientable component, whose faces run it the same way (edge " +
                           listed(cut) + ")");
}

// Per vertex its fans in order of their lowest face: the first keeps the index, each
// other gets a new vertex (plan.source_vertex); the faces are renumbered.
void number_fans(size_t vertex_count, Fans& fans, Work& w, MeshRepair& plan) {
  const size_t corners = 3 * w.faces.size();
  std::vector<std::vector<size_t>> roots(vertex_count);
  for (size_t c = 0; c < corners; ++c) {
    std::vector<size_t>& seen = roots[w.faces[c / 3][c % 3]];
    const size_t root = fans.corners.find(c);
    if (std::find(seen.begin(), seen.end(), root) == seen.end()) seen.push_back(root);
  }
  plan.source_vertex.resize(vertex_count);
  std::iota(plan.source_vertex.begin(), plan.source_vertex.end(), 0u);
  std::vector<std::string> splits;
  std::vector<std::vector<uint32_t>> ids(vertex_count);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    if (roots[v].empty()) continue;
    ids[v].push_back(v);
    std::string added;
    for (size_t k = 1; k < roots[v].size(); ++k) {
      const uint32_t id = static_cast<uint32_t>(plan.source_vertex.size());
      plan.source_vertex.push_back(v);
      ids[v].push_back(id);
      added += (k > 1 ? ", " : "") + std::to_string(id);
    }
    if (roots[v].size() > 1) splits.push_back(std::to_string(v) + " -> " + added);
  }
  for (size_t c = 0; c < corners; ++c) {
    uint32_t& v = w.faces[c / 3][c % 3];
    const std::vector<size_t>& seen = roots[v];
    v = ids[v][size_t(std::find(seen.begin(), seen.end(), fans.corners.find(c)) - seen.begin())];
  }
  plan.split_vertices = splits.size();
  plan.new_vertices = plan.source_vertex.size() - vertex_count;
  if (!splits.empty())
    plan.actions.push_back("split " + plural(splits.size(), "non-manifold vertex") + " into separate fans, " +
                           plural(plan.new_vertices, "new vertex") + " (" + listed(splits) + ")");
}

void split_fans(size_t vertex_count, const std::vector<uint32_t>& component, Work& w, MeshRepair& plan) {
  Fans fans(w.faces.size());
  glue_edges(w, component, fans, plan);
  number_fans(vertex_count, fans, w, plan);
}

// What is left, from the validator's point of view (in the repaired indices).
void report_remaining(const Mesh& reference, MeshRepair& plan) {
  const size_t n = reference.positions.size();
  std::vector<uint8_t> used_before(n, 0), used_after(plan.source_vertex.size(), 0);
  for (const Face& f : reference.faces)
    for (uint32_t v : f) used_before[v] = 1;
  for (const Face& f : plan.faces)
    for (uint32_t v : f) used_after[v] = 1;
  std::vector<std::string> orphaned;
  for (uint32_t v = 0; v < n; ++v)
    if (used_before[v] && !used_after[v]) orphaned.push_back(std::to_string(v));
  plan.unreferenced_vertices = orphaned.size();
  if (!orphaned.empty())
    plan.notes.push_back(plural(orphaned.size(), "vertex") + " no longer used by any face, kept (vertex " +
                         listed(orphaned) + ")");
  const MeshReport report = validate_mesh(apply_repair(plan, reference));
  plan.boundary_edges = report.boundary_edges;
  plan.boundary_loops = report.boundary_loops;
  if (report.boundary_edges)
    plan.notes.push_back(plural(report.boundary_edges, "boundary edge") + " in " +
                         plural(report.boundary_loops, "loop") + " kept (holes are not filled)");
  plan.remaining = report.problems;
}

}  // namespace

RepairOptions bake_repair_options(const ImportedMesh& imported) {
  RepairOptions options;
  options.weld_exact_duplicates = options.drop_zero_area_faces = true;
  options.rig = &imported.rig;
  return options;
}

MeshRepair plan_repair(const Mesh& reference, const RepairOptions& options) {
  const size_t n = reference.positions.size();
  for (size_t f = 0; f < reference.faces.size(); ++f)
    for (uint32_t v : reference.faces[f])
      if (v >= n)
        throw Error("cannot plan a repair: face " + std::to_string(f) + " index " + std::to_string(v) +
                    " out of range (mesh has " + std::to_string(n) + " vertices)");
  MeshRepair plan;
  plan.original_vertex_count = n;
  plan.original_faces = reference.faces;

  Work w;
  drop_degenerate_faces(reference, weld_targets(reference, options, plan), options, w, plan);
  drop_duplicates(w, plan);
  const std::vector<uint32_t> component = orient(reference, w, plan);
  split_fans(n, component, w, plan);
  plan.faces = std::move(w.faces);
  plan.source_face = std::move(w.source);
  plan.flipped = std::move(w.flipped);
  report_remaining(reference, plan);
  return plan;
}

Mesh apply_repair(const MeshRepair& plan, const Mesh& pose) {
  const std::string why =
      connectivity_difference(plan.original_vertex_count, plan.original_faces, pose.positions.size(),
                              pose.faces, "the plan's mesh", "the pose");
  if (!why.empty()) throw Error("repair plan does not fit: " + why);
  Mesh out;
  out.positions.reserve(plan.source_vertex.size());
  for (uint32_t v : plan.source_vertex) out.positions.push_back(pose.positions[v]);
  out.faces = plan.faces;
  return out;
}

namespace {

// The runtime wants a render vertex on every vertex: a vertex whose render vertices
// all moved to another (welded onto it, or only used by dropped faces) gets a copy of
// its first original one.
void keep_every_vertex_rendered(const MeshRepair& plan, const RenderTopology& render, RenderTopology& out,
                                std::vector<uint32_t>& copy_of) {
  constexpr uint32_t none = UINT32_MAX;
  std::vector<uint32_t> first(plan.original_vertex_count, none);
  for (uint32_t r = uint32_t(render.render_to_vertex.size()); r-- > 0;)
    if (render.render_to_vertex[r] < first.size()) first[render.render_to_vertex[r]] = r;
  std::vector<uint8_t> covered(plan.source_vertex.size(), 0);
  for (uint32_t v : out.render_to_vertex)
    if (v < covered.size()) covered[v] = 1;
  for (uint32_t v = 0; v < plan.original_vertex_count; ++v)
    if (!covered[v] && first[v] != none) {
      out.render_to_vertex.push_back(v);
      copy_of.push_back(first[v]);
    }
}

// The render topology of the repaired faces: render face f is the render face of
// plan.source_face[f], flipped alike; a render vertex gets a copy (appended, with
// `copy_of` naming its original) for each further repaired vertex its corners lie on.
RenderTopology repaired_render(const MeshRepair& plan, const RenderTopology& render,
                               std::vector<uint32_t>& copy_of) {
  RenderTopology out;
  out.render_to_vertex = render.render_to_vertex;
  copy_of.resize(render.render_to_vertex.size());
  std::iota(copy_of.begin(), copy_of.end(), 0u);
  std::vector<uint8_t> claimed(render.render_to_vertex.size(), 0);
  std::vector<std::pair<uint64_t, uint32_t>> copies;  // (render vertex << 32 | vertex, copy), sorted
  out.faces.reserve(plan.faces.size());
  for (size_t f = 0; f < plan.faces.size(); ++f) {
    Face face = render.faces[plan.source_face[f]];
    if (plan.flipped[f]) flip(face);
    for (int k = 0; k < 3; ++k) {
      const uint32_t r = face[k], v = plan.faces[f][k];
      if (!claimed[r] || out.render_to_vertex[r] == v) {
        claimed[r] = 1;
        out.render_to_vertex[r] = v;
        continue;
      }
      const uint64_t key = uint64_t{r} << 32 | v;
      auto at = std::lower_bound(copies.begin(), copies.end(), std::make_pair(key, uint32_t{0}));
      if (at == copies.end() || at->first != key) {
        at = copies.insert(at, {key, uint32_t(out.render_to_vertex.size())});
        out.render_to_vertex.push_back(v);
        copy_of.push_back(r);
      }
      face[k] = at->second;
    }
    out.faces.push_back(face);
  }
  keep_every_vertex_rendered(plan, render, out, copy_of);
  return out;
}

// Groups renumbered so that none spans two repaired vertices: the first repaired
// vertex seen in a group keeps its number, others get new ones (appended).
std::vector<uint32_t> regrouped(const std::vector<uint32_t>& groups, const std::vector<uint32_t>& copy_of,
                                const std::vector<uint32_t>& render_to_vertex) {
  std::vector<uint32_t> out(copy_of.size());
  uint32_t next = groups.empty() ? 0 : *std::max_element(groups.begin(), groups.end()) + 1;
  std::vector<int64_t> owner(next, -1);              // each group's repaired vertex
  std::vector<std::pair<uint64_t, uint32_t>> moved;  // (group << 32 | vertex, new group), sorted
  for (size_t r = 0; r < copy_of.size(); ++r) {
    const uint32_t g = groups[copy_of[r]], v = render_to_vertex[r];
    if (owner[g] < 0) owner[g] = v;
    if (owner[g] == v) {
      out[r] = g;
      continue;
    }
    const uint64_t key = uint64_t{g} << 32 | v;
    auto at = std::lower_bound(moved.begin(), moved.end(), std::make_pair(key, uint32_t{0}));
    if (at == moved.end() || at->first != key) at = moved.insert(at, {key, next++});
    out[r] = at->second;
  }
  return out;
}

template <class T>
std::vector<T> copied(const std::vector<T>& items, const std::vector<uint32_t>& from) {
  std::vector<T> out;
  if (items.empty()) return out;
  out.reserve(from.size());
  for (uint32_t i : from) out.push_back(items[i]);
  return out;
}

// The rig's per-vertex data (influences, bind positions) through source_vertex.
SkinWeights copied_weights(const SkinWeights& w, const std::vector<uint32_t>& source_vertex) {
  SkinWeights out;
  out.begin.push_back(0);
  for (uint32_t v : source_vertex) {
    out.joint.insert(out.joint.end(), w.joint.begin() + w.begin[v], w.joint.begin() + w.begin[v + 1]);
    out.weight.insert(out.weight.end(), w.weight.begin() + w.begin[v], w.weight.begin() + w.begin[v + 1]);
    out.begin.push_back(uint32_t(out.joint.size()));
  }
  return out;
}

}  // namespace

ImportedMesh apply_repair(const MeshRepair& plan, const ImportedMesh& imported) {
  ImportedMesh out = imported;
  out.mesh = apply_repair(plan, imported.mesh);
  if (!imported.render.render_to_vertex.empty()) {
    if (imported.render.faces.size() != imported.mesh.faces.size())
      throw Error("repair: the render topology has a different face count than the mesh");
    const size_t nr = imported.render.render_to_vertex.size();
    RenderAttributes& a = out.attributes;
    bool fits = a.normal_groups.empty() || a.normal_groups.size() == nr;
    fits = fits && (a.tangents.empty() || a.tangents.size() == nr);
    fits = fits && (a.normals.empty() || a.normals.size() == nr);
    for (const auto& set : a.uv_sets) fits = fits && set.size() == nr;
    if (!fits) throw Error("repair: the render attributes do not cover the render vertices");
    std::vector<uint32_t> copy_of;
    out.render = repaired_render(plan, imported.render, copy_of);
    for (auto& set : a.uv_sets) set = copied(set, copy_of);
    a.tangents = copied(a.tangents, copy_of);
    a.normals = copied(a.normals, copy_of);
    if (!a.normal_groups.empty())
      a.normal_groups = regrouped(a.normal_groups, copy_of, out.render.render_to_vertex);
    out.gltf_source.vertices = copied(imported.gltf_source.vertices, copy_of);
  }
  if (!imported.rig.empty()) {
    if (imported.rig.weights.begin.size() != plan.original_vertex_count + 1 ||
        !(imported.rig.bind_positions.empty() ||
          imported.rig.bind_positions.size() == plan.original_vertex_count))
      throw Error("repair: the skin does not cover the mesh's vertices");
    out.rig.weights = copied_weights(imported.rig.weights, plan.source_vertex);
    out.rig.bind_positions = copied(imported.rig.bind_positions, plan.source_vertex);
  }
  return out;
}

}  // namespace lrc::offline
