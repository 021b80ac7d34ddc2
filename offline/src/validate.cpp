// validate_mesh: the checks of validate.hpp, on an edge list sorted by vertex pair.
//
// Zero-area rule: a face is degenerate when its area <= 1e-14 * bbox_diagonal^2
// (this includes an exactly zero cross product). The threshold is relative so the
// rule does not depend on the model's units, and tiny enough that only faces that
// are degenerate to rounding are caught.
//
// Faces with an out-of-range or repeated index are reported and left out of every
// topological check (they have no well-defined edges); such a mesh is not manifold.
#include "lrc/offline/validate.hpp"

#include "import_common.hpp"
#include "union_find.hpp"

#include <algorithm>
#include <cstdio>
#include <tuple>

namespace lrc::offline {
namespace {

constexpr size_t max_listed = 20;

// The messages of one problem kind: only the first 20 are kept, the rest are
// counted into a final "... and N more <kind>".
class CappedList {
 public:
  explicit CappedList(std::string kind) : kind_(std::move(kind)) {}
  void add(const std::string& message) {
    if (++count_ <= max_listed) listed_.push_back(message);
  }
  size_t count() const { return count_; }
  void append_to(std::vector<std::string>& out) const {
    out.insert(out.end(), listed_.begin(), listed_.end());
    if (count_ > max_listed)
      out.push_back("... and " + std::to_string(count_ - max_listed) + " more " + kind_);
  }

 private:
  std::string kind_;
  std::vector<std::string> listed_;
  size_t count_ = 0;
};

// One face's use of an undirected edge; `forward` when the face runs lo -> hi.
struct EdgeUse {
  uint32_t lo, hi;
  uint32_t face;
  bool forward;
};

// "4, 9, 12": the faces of uses[begin, end), ascending.
std::string face_list(const std::vector<EdgeUse>& uses, size_t begin, size_t end) {
  std::vector<uint32_t> faces;
  for (size_t i = begin; i < end; ++i) faces.push_back(uses[i].face);
  std::sort(faces.begin(), faces.end());
  std::string list;
  for (size_t i = 0; i < faces.size(); ++i) list += (i ? ", " : "") + std::to_string(faces[i]);
  return list;
}

}  // namespace

std::string coordinate_limit_message(double magnitude) {
  char text[96];
  std::snprintf(text, sizeof text, "a coordinate of magnitude %.6g, beyond the %g the runtime loads",
                magnitude, kMaxCoordinate);
  return text;
}

namespace {

// The problems validate_mesh lists, by kind, in the order the report gives them.
struct Problems {
  CappedList non_finite{"vertices with non-finite coordinates"};
  CappedList too_large{"vertices with coordinates beyond the runtime's limit"};
  CappedList out_of_range{"faces with out-of-range indices"};
  CappedList repeated{"faces with repeated vertices"};
  CappedList zero_area{"zero-area faces"};
  CappedList non_manifold_edges{"non-manifold edges"};
  CappedList inconsistent{"inconsistently oriented edges"};
  CappedList non_manifold_vertices{"non-manifold vertices"};
};

void check_coordinates(const Mesh& mesh, Problems& problems) {
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (!detail::is_finite(mesh.positions[v]))
      problems.non_finite.add("vertex " + std::to_string(v) + " has a non-finite coordinate");
    else if (mesh.positions[v].cwiseAbs().maxCoeff() > kMaxCoordinate)
      problems.too_large.add("vertex " + std::to_string(v) + " has " +
                             coordinate_limit_message(mesh.positions[v].cwiseAbs().maxCoeff()));
}

// Index checks first: only well-formed faces (indices in range, three distinct
// vertices) enter the topology.
std::vector<uint32_t> well_formed_faces(const Mesh& mesh, Problems& problems) {
  const size_t vertex_count = mesh.positions.size();
  std::vector<uint32_t> good_faces;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    bool good = true;
    for (uint32_t index : face)
      if (index >= vertex_count) {
        problems.out_of_range.add("face " + std::to_string(f) + " index " + std::to_string(index) +
                                  " out of range (mesh has " + std::to_string(vertex_count) + " vertices)");
        good = false;
      }
    if (good && (face[0] == face[1] || face[1] == face[2] || face[0] == face[2])) {
      const uint32_t twice = face[0] == face[1] || face[0] == face[2] ? face[0] : face[1];
      problems.repeated.add("face " + std::to_string(f) + " repeats vertex " + std::to_string(twice));
      good = false;
    }
    if (good) good_faces.push_back(static_cast<uint32_t>(f));
  }
  return good_faces;
}

void check_areas(const Mesh& mesh, const std::vector<uint32_t>& good_faces, Problems& problems) {
  const double diagonal = bounding_box_diagonal(mesh.positions);
  const double min_area = 1e-14 * diagonal * diagonal;
  for (uint32_t f : good_faces) {
    const Face& face = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.positions[face[0]];
    const Eigen::Vector3d& b = mesh.positions[face[1]];
    const Eigen::Vector3d& c = mesh.positions[face[2]];
    if (!detail::is_finite(a) || !detail::is_finite(b) || !detail::is_finite(c)) continue;  // reported above
    if (0.5 * (b - a).cross(c - a).norm() <= min_area)
      problems.zero_area.add("face " + std::to_string(f) + " (vertices " + std::to_string(face[0]) + " " +
                             std::to_string(face[1]) + " " + std::to_string(face[2]) + ") has zero area");
  }
}

// Every face's three edges, grouped by undirected vertex pair, forward uses first.
std::vector<EdgeUse> sorted_edge_uses(const Mesh& mesh, const std::vector<uint32_t>& good_faces) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * good_faces.size());
  for (uint32_t f : good_faces)
    for (int k = 0; k < 3; ++k) {
      const uint32_t from = mesh.faces[f][k], to = mesh.faces[f][(k + 1) % 3];
      uses.push_back({std::min(from, to), std::max(from, to), f, from < to});
    }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::make_tuple(x.lo, x.hi, !x.forward, x.face) < std::make_tuple(y.lo, y.hi, !y.forward, y.face);
  });
  return uses;
}

// What the edge scan joins: the fans (corner 3f+k is face f at its k-th vertex;
// faces sharing an edge join their corners at both of the edge's vertices) and the
// boundary loops (vertices joined by boundary edges).
struct EdgeSets {
  UnionFind fans, boundary_sets;
  std::vector<bool> on_boundary;
};

// Counts the edges and boundary edges into `report`, lists the non-manifold and
// inconsistently oriented edges, and joins the fans and boundary loops.
EdgeSets scan_edges(const Mesh& mesh, const std::vector<EdgeUse>& uses, MeshReport& report,
                    Problems& problems) {
  EdgeSets sets{UnionFind(3 * mesh.faces.size()), UnionFind(mesh.positions.size()),
                std::vector<bool>(mesh.positions.size(), false)};
  auto corner_of = [&](uint32_t f, uint32_t v) {
    const Face& face = mesh.faces[f];
    return 3 * size_t{f} + (face[0] == v ? 0 : face[1] == v ? 1 : 2);
  };
  for (size_t begin = 0; begin < uses.size();) {
    size_t end = begin;
    while (end < uses.size() && uses[end].lo == uses[begin].lo && uses[end].hi == uses[begin].hi) ++end;
    size_t forward_end = begin;
    while (forward_end < end && uses[forward_end].forward) ++forward_end;
    const uint32_t lo = uses[begin].lo, hi = uses[begin].hi;
    ++report.edges;
    if (end - begin == 1) {
      ++report.boundary_edges;
      sets.boundary_sets.unite(lo, hi);
      sets.on_boundary[lo] = sets.on_boundary[hi] = true;
    }
    if (end - begin > 2)
      problems.non_manifold_edges.add("edge " + std::to_string(lo) + "-" + std::to_string(hi) +
                                      " is shared by " + std::to_string(end - begin) +
                                      " faces: " + face_list(uses, begin, end));
    // A directed edge used by two faces: they disagree on orientation. Each
    // direction counts on its own (a 4-face edge can be used twice each way),
    // and the edge is written in the direction both faces run it.
    if (forward_end - begin > 1)
      problems.inconsistent.add(
          "faces " + std::to_string(uses[begin].face) + " and " + std::to_string(uses[begin + 1].face) +
          " have inconsistent orientation across edge " + std::to_string(lo) + "-" + std::to_string(hi));
    if (end - forward_end > 1)
      problems.inconsistent.add("faces " + std::to_string(uses[forward_end].face) + " and " +
                                std::to_string(uses[forward_end + 1].face) +
                                " have inconsistent orientation across edge " + std::to_string(hi) + "-" +
                                std::to_string(lo));
    for (size_t i = begin + 1; i < end; ++i) {
      sets.fans.unite(corner_of(uses[begin].face, lo), corner_of(uses[i].face, lo));
      sets.fans.unite(corner_of(uses[begin].face, hi), corner_of(uses[i].face, hi));
    }
    begin = end;
  }
  return sets;
}

// Counts the referenced vertices, components and boundary loops into `report` and
// lists the non-manifold vertices: a vertex whose corners end in more than one fan
// has faces that form separate fans (a bowtie). Returns the unreferenced vertices.
std::vector<size_t> scan_vertices(const Mesh& mesh, const std::vector<uint32_t>& good_faces, EdgeSets& sets,
                                  MeshReport& report, Problems& problems) {
  const size_t vertex_count = mesh.positions.size();
  // Per vertex: the distinct fans its corners fall into (none: unreferenced).
  std::vector<std::vector<size_t>> fan_roots(vertex_count);
  UnionFind components(vertex_count);
  for (uint32_t f : good_faces) {
    const Face& face = mesh.faces[f];
    components.unite(face[0], face[1]);
    components.unite(face[1], face[2]);
    for (int k = 0; k < 3; ++k) {
      std::vector<size_t>& seen = fan_roots[face[k]];
      const size_t root = sets.fans.find(3 * size_t{f} + k);
      if (std::find(seen.begin(), seen.end(), root) == seen.end()) seen.push_back(root);
    }
  }
  std::vector<size_t> unreferenced;
  std::vector<bool> component_counted(vertex_count, false), loop_counted(vertex_count, false);
  for (size_t v = 0; v < vertex_count; ++v) {
    if (fan_roots[v].empty()) {
      unreferenced.push_back(v);
      continue;
    }
    ++report.referenced_vertices;
    if (fan_roots[v].size() > 1)
      problems.non_manifold_vertices.add("vertex " + std::to_string(v) + " is non-manifold: its faces form " +
                                         std::to_string(fan_roots[v].size()) + " separate fans");
    const size_t component = components.find(v);
    if (!component_counted[component]) component_counted[component] = true, ++report.components;
    if (sets.on_boundary[v]) {
      const size_t loop = sets.boundary_sets.find(v);
      if (!loop_counted[loop]) loop_counted[loop] = true, ++report.boundary_loops;
    }
  }
  return unreferenced;
}

// The warning naming the first ten unreferenced vertices.
std::string unreferenced_warning(const std::vector<size_t>& unreferenced) {
  std::string first;
  for (size_t i = 0; i < std::min<size_t>(unreferenced.size(), 10); ++i)
    first += (i ? ", " : "") + std::to_string(unreferenced[i]);
  if (unreferenced.size() > 10) first += ", ...";
  return std::to_string(unreferenced.size()) + " vertices are not used by any face (" + first +
         "); they are kept out of the deformation";
}

}  // namespace

MeshReport validate_mesh(const Mesh& mesh) {
  MeshReport report;
  report.vertices = mesh.positions.size();
  report.faces = mesh.faces.size();
  Problems problems;
  check_coordinates(mesh, problems);
  const std::vector<uint32_t> good_faces = well_formed_faces(mesh, problems);
  check_areas(mesh, good_faces, problems);
  EdgeSets sets = scan_edges(mesh, sorted_edge_uses(mesh, good_faces), report, problems);
  const std::vector<size_t> unreferenced = scan_vertices(mesh, good_faces, sets, report, problems);

  if (mesh.faces.empty()) report.problems.push_back("mesh is empty: it has no faces");
  for (const CappedList* list : {&problems.non_finite, &problems.too_large, &problems.out_of_range,
                                 &problems.repeated, &problems.zero_area, &problems.non_manifold_edges,
                                 &problems.inconsistent, &problems.non_manifold_vertices})
    list->append_to(report.problems);
  if (!unreferenced.empty()) report.warnings.push_back(unreferenced_warning(unreferenced));
  report.manifold = !mesh.faces.empty() && good_faces.size() == mesh.faces.size() &&
                    problems.non_manifold_edges.count() == 0 && problems.inconsistent.count() == 0 &&
                    problems.non_manifold_vertices.count() == 0;
  return report;
}

}  // namespace lrc::offline
