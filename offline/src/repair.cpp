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

void drop_repeated_vertex_faces(const Mesh& mesh, Work& w, MeshRepair& plan) {
  std::vector<std::string> named;
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
      named.push_back(std::to_string(f));
      continue;
    }
    w.faces.push_back(face);
    w.source.push_back(f);
    w.flipped.push_back(0);
  }
  plan.repeated_vertex_faces = named.size();
  if (!named.empty())
    plan.actions.push_back("dropped " + plural(named.size(), "face") + " naming a vertex twice (face " +
                           listed(named) + ")");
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

// Step 3: consistent orientation per component of faces joined by 2-face edges.
// Returns each face's component.
std::vector<uint32_t> orient(const Mesh& reference, Work& w, MeshRepair& plan) {
  const size_t m = w.faces.size();
  constexpr uint32_t none = UINT32_MAX;
  // Across each of a face's edges: the other face when the edge has exactly two,
  // and whether it runs the edge the same way (then one of them must flip).
  std::vector<std::array<uint32_t, 3>> neighbour(m, {none, none, none});
  std::vector<std::array<uint8_t, 3>> same(m, {0, 0, 0});
  const std::vector<EdgeUse> uses = edge_uses(w.faces);
  for_each_edge(uses, [&](size_t begin, size_t end) {
    if (end - begin != 2) return;
    const EdgeUse& x = uses[begin];
    const EdgeUse& y = uses[begin + 1];
    neighbour[x.face][x.corner] = y.face;
    neighbour[y.face][y.corner] = x.face;
    same[x.face][x.corner] = same[y.face][y.corner] = x.forward == y.forward;
  });

  std::vector<uint32_t> component(m, none);
  std::vector<uint8_t> flip_bit(m, 0);
  std::vector<uint32_t> members, queue;
  std::vector<std::string> flipped_named;
  size_t turned_closed = 0, components = 0;
  for (uint32_t seed = 0; seed < m; ++seed) {
    if (component[seed] != none) continue;
    const uint32_t id = static_cast<uint32_t>(components++);
    members.clear();
    queue.assign(1, seed);
    component[seed] = id;
    bool closed = true, conflict = false;
    for (size_t head = 0; head < queue.size(); ++head) {
      const uint32_t f = queue[head];
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const uint32_t g = neighbour[f][k];
        if (g == none) {
          closed = false;
          continue;
        }
        const uint8_t wanted = flip_bit[f] ^ same[f][k];
        if (component[g] == none) {
          component[g] = id;
          flip_bit[g] = wanted;
          queue.push_back(g);
        } else if (flip_bit[g] != wanted) {
          conflict = true;  // non-orientable: step 4 cuts the edge
        }
      }
    }
    size_t flips = 0;
    for (uint32_t f : members) flips += flip_bit[f];
    bool invert = 2 * flips > members.size();  // open: keep most faces as they are
    if (closed && !conflict) {
      // Closed: outward means positive signed volume in the reference pose.
      double volume = 0;
      for (uint32_t f : members) {
        const Face& face = w.faces[f];
        const double v = reference.positions[face[0]].dot(
            reference.positions[face[1]].cross(reference.positions[face[2]]));
        volume += flip_bit[f] ? -v : v;
      }
      invert = volume < 0;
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
void split_fans(size_t vertex_count, const std::vector<uint32_t>& component, Work& w, MeshRepair& plan) {
  const size_t m = w.faces.size();
  UnionFind fans(3 * m);  // corner 3f + k: face f at its k-th vertex
  auto glue = [&](const EdgeUse& x, const EdgeUse& y) {
    // x runs a -> b from corner x.corner; y runs b -> a from corner y.corner.
    fans.unite(3 * size_t{x.face} + x.corner, 3 * size_t{y.face} + (y.corner + 1) % 3);
    fans.unite(3 * size_t{x.face} + (x.corner + 1) % 3, 3 * size_t{y.face} + y.corner);
  };
  std::vector<std::string> detached, cut;
  const std::vector<EdgeUse> uses = edge_uses(w.faces);
  for_each_edge(uses, [&](size_t begin, size_t end) {
    if (end - begin == 2) {
      if (uses[begin].forward != uses[begin + 1].forward)
        glue(uses[begin], uses[begin + 1]);
      else  // left inconsistent by orient(): a non-orientable component
        cut.push_back(edge_name(uses[begin].key) + " (faces " + std::to_string(w.source[uses[begin].face]) +
                      ", " + std::to_string(w.source[uses[begin + 1].face]) + ")");
      return;
    }
    if (end - begin < 3) return;
    // Pair forward with backward uses: within a component first, then by face.
    std::vector<size_t> forward, backward;
    for (size_t i = begin; i < end; ++i) (uses[i].forward ? forward : backward).push_back(i);
    std::vector<uint8_t> used(backward.size(), 0), paired(forward.size(), 0);
    for (int pass = 0; pass < 2; ++pass)
      for (size_t i = 0; i < forward.size(); ++i) {
        if (paired[i]) continue;
        for (size_t j = 0; j < backward.size(); ++j) {
          if (used[j] || (pass == 0 && component[uses[forward[i]].face] != component[uses[backward[j]].face]))
            continue;
          glue(uses[forward[i]], uses[backward[j]]);
          paired[i] = used[j] = 1;
          break;
        }
      }
    std::string faces;
    for (size_t i = begin; i < end; ++i)
      faces += (i > begin ? ", " : "") + std::to_string(w.source[uses[i].face]);
    detached.push_back(edge_name(uses[begin].key) + " (faces " + faces + ")");
  });
  plan.detached_edges = detached.size();
  plan.cut_edges = cut.size();

  // Per vertex, its fans in order of their lowest face; the first keeps the index.
  std::vector<std::vector<size_t>> roots(vertex_count);
  for (size_t c = 0; c < 3 * m; ++c) {
    std::vector<size_t>& seen = roots[w.faces[c / 3][c % 3]];
    const size_t root = fans.find(c);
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
  for (size_t c = 0; c < 3 * m; ++c) {
    uint32_t& v = w.faces[c / 3][c % 3];
    const std::vector<size_t>& seen = roots[v];
    v = ids[v][size_t(std::find(seen.begin(), seen.end(), fans.find(c)) - seen.begin())];
  }
  plan.split_vertices = splits.size();
  plan.new_vertices = plan.source_vertex.size() - vertex_count;
  if (!detached.empty())
    plan.actions.push_back("detached the extra faces of " + plural(detached.size(), "edge") +
                           " with 3+ faces (edge " + listed(detached) + ")");
  if (!cut.empty())
    plan.actions.push_back("cut " + plural(cut.size(), "edge") +
                           " of a non-orientable component, whose faces run it the same way (edge " +
                           listed(cut) + ")");
  if (!splits.empty())
    plan.actions.push_back("split " + plural(splits.size(), "non-manifold vertex") + " into separate fans, " +
                           plural(plan.new_vertices, "new vertex") + " (" + listed(splits) + ")");
}

}  // namespace

MeshRepair plan_repair(const Mesh& reference) {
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
  drop_repeated_vertex_faces(reference, w, plan);
  drop_duplicates(w, plan);
  const std::vector<uint32_t> component = orient(reference, w, plan);
  split_fans(n, component, w, plan);
  plan.faces = std::move(w.faces);
  plan.source_face = std::move(w.source);
  plan.flipped = std::move(w.flipped);

  // What is left, from the validator's point of view (in the repaired indices).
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

}  // namespace lrc::offline
