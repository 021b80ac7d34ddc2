#include "lrc/offline/bake.hpp"

#include "column_schedule.hpp"

#include "lrc/format.hpp"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/encoding.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#if LRC_HAVE_METIS
#include <metis.h>
#endif

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>

namespace lrc::offline {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// A clip or joint name from the input as a message quotes it: at most 64 bytes and
// the size, so that a name of megabytes is not echoed whole.
std::string shown_name(const std::string& name) {
  return name.size() <= 64 ? name : name.substr(0, 64) + "... (" + std::to_string(name.size()) + " bytes)";
}

// One ROI's baked data in ROI-local indexing: free vertices in elimination order, then constrained.
struct BakedRoi {
  RoiBakeStats stats;
  std::vector<uint32_t> region_map;
  std::vector<uint32_t> constraint_source;  // global handle index or kNoHandle
  std::vector<uint32_t> adjacency_begin, adjacency;
  std::vector<double> edge_weights;      // parallel to adjacency (cotangent bakes only)
  std::vector<double> constrained_fans;  // 6 per constrained vertex (CFAN; cotangent bakes only)
  std::vector<uint32_t> factor_columns, factor_rows;
  std::vector<double> factor_values;
  std::vector<double> weights;          // free x handles, row-major
  std::vector<Eigen::Vector3d> pivots;  // per handle, defaults resolved
};

// Reports a stage to the caller's progress callback, if any.
struct Progress {
  const BakeOptions& options;
  size_t roi_count, total_vertices, done_vertices = 0;
  void report(const char* stage, size_t roi, const std::string* name) const {
    if (!options.progress) return;
    const double fraction = total_vertices ? double(done_vertices) / double(total_vertices) : 0.0;
    options.progress(BakeProgress{stage, roi, roi_count, name, fraction});
  }
};

#if LRC_HAVE_METIS
// METIS nested dissection of the free-vertex graph: perm[new] = old. Each separator
// is numbered after the two parts it splits, so every subtree of the elimination
// tree is a contiguous, spatially compact run of indices. METIS is deterministic for
// a given graph (fixed seed).
std::vector<int> nested_dissection(const Sparse& lap, const std::string& roi_name) {
  std::vector<idx_t> xadj(1, 0), adjncy;
  for (int c = 0; c < lap.outerSize(); ++c) {
    for (Sparse::InnerIterator it(lap, c); it; ++it)
      if (it.row() != c) adjncy.push_back(idx_t(it.row()));
    xadj.push_back(idx_t(adjncy.size()));
  }
  idx_t n = idx_t(lap.rows());
  if (adjncy.empty()) {  // no free-free edge (or no free vertex): the factor is diagonal in any order
    std::vector<int> identity(static_cast<size_t>(n));
    for (idx_t k = 0; k < n; ++k) identity[size_t(k)] = int(k);
    return identity;
  }
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_NUMBERING] = 0;
  std::vector<idx_t> perm(static_cast<size_t>(n)), iperm(static_cast<size_t>(n));
  if (METIS_NodeND(&n, xadj.data(), adjncy.data(), nullptr, options, perm.data(), iperm.data()) != METIS_OK)
    throw Error("ROI \"" + roi_name + "\": METIS nested dissection failed");
  return std::vector<int>(perm.begin(), perm.end());
}
#else
std::vector<int> nested_dissection(const Sparse&, const std::string&) {
  throw Error("nested dissection ordering: this build of lrc::offline has no METIS (Debian: libmetis-dev)");
}
#endif

// The elimination order of the free vertices (perm[new] = old), as BakeOptions::ordering says.
std::vector<int> elimination_order(const Sparse& lap, Ordering ordering, const std::string& roi_name) {
  if (ordering == Ordering::nested_dissection) return nested_dissection(lap, roi_name);
  // AMD: perm.indices()[new] = old (Eigen's convention for P^-1).
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(lap, perm);
  return std::vector<int>(perm.indices().data(), perm.indices().data() + perm.size());
}

// The weight w_ij of topology ring entry `entry`: `edge_weight` is per topology edge,
// as stored in the asset (rounded to its scalar), or empty for the uniform
// Laplacian (w = 1, no EWGT section).
double ring_weight(const std::vector<double>& edge_weight, const Topology& topo, uint32_t entry) {
  return edge_weight.empty() ? 1.0 : edge_weight[topo.ring_edge[entry]];
}

// L_ff: the (weighted) Laplacian on the free vertices in their natural order; the
// diagonal counts every edge, including those to constrained vertices (lrc-math.md §2).
Sparse free_laplacian(const std::vector<uint32_t>& free_vertices, const Topology& topo,
                      const std::vector<double>& edge_weight, size_t vertex_count) {
  const int nf = int(free_vertices.size());
  std::vector<int> natural_index(vertex_count, -1);
  for (int k = 0; k < nf; ++k) natural_index[free_vertices[k]] = k;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int k = 0; k < nf; ++k) {
    const uint32_t v = free_vertices[k];
    double diagonal = 0;
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
      diagonal += ring_weight(edge_weight, topo, e);
      if (natural_index[topo.ring[e]] >= 0)
        triplets.emplace_back(k, natural_index[topo.ring[e]], -ring_weight(edge_weight, topo, e));
    }
    triplets.emplace_back(k, k, edge_weight.empty() ? double(topo.degree(v)) : diagonal);
  }
  Sparse lap(nf, nf);
  lap.setFromTriplets(triplets.begin(), triplets.end());
  return lap;
}

// The free vertices' elimination order (order[new] = natural), columns of equal
// structure grouped when the options ask for it.
std::vector<int> free_order(const Sparse& lap, const std::vector<uint32_t>& free_vertices,
                            const Topology& topo, Ordering ordering, bool group_columns,
                            const std::string& roi_name) {
  std::vector<int> order = elimination_order(lap, ordering, roi_name);
  if (!group_columns) return order;
  std::vector<int> degree(free_vertices.size());
  for (size_t k = 0; k < free_vertices.size(); ++k) degree[k] = int(topo.degree(free_vertices[k]));
  return group_equal_columns(lap, order, degree);
}

// ROI-local indexing into b.region_map and b.constraint_source: free in
// elimination order, then fixed, then handle vertices. Returns per mesh vertex its
// local index (-1: outside the ROI).
std::vector<int64_t> local_indexing(const RoiSpec& spec, const RoiRoles& roles,
                                    const std::vector<uint32_t>& free_vertices, const std::vector<int>& order,
                                    uint32_t first_handle, size_t vertex_count, BakedRoi& b) {
  const size_t nf = free_vertices.size();
  b.region_map.resize(nf);
  for (size_t k = 0; k < nf; ++k) b.region_map[k] = free_vertices[order[k]];
  std::vector<int64_t> local(vertex_count, -1);
  for (size_t k = 0; k < nf; ++k) local[b.region_map[k]] = int64_t(k);
  for (uint32_t v : spec.region)
    if (roles.role[v] == RoiRoles::fixed)
      local[v] = int64_t(b.region_map.size()), b.region_map.push_back(v),
      b.constraint_source.push_back(format::kNoHandle);
  for (size_t h = 0; h < spec.handles.size(); ++h)
    for (uint32_t v : spec.handles[h].vertices)
      local[v] = int64_t(b.region_map.size()), b.region_map.push_back(v),
      b.constraint_source.push_back(first_handle + uint32_t(h));
  return local;
}

// The Laplacian with rows and columns renumbered by new_of_old.
Sparse permuted_laplacian(const Sparse& lap, const std::vector<int>& new_of_old) {
  std::vector<Eigen::Triplet<double>> permuted;
  for (int c = 0; c < lap.outerSize(); ++c)
    for (Sparse::InnerIterator it(lap, c); it; ++it)
      permuted.emplace_back(new_of_old[it.row()], new_of_old[it.col()], it.value());
  Sparse lp(lap.rows(), lap.cols());
  lp.setFromTriplets(permuted.begin(), permuted.end());
  return lp;
}

using Factor = Eigen::SimplicialLLT<Sparse, Eigen::Lower, Eigen::NaturalOrdering<int>>;

// The Cholesky factor L as flat CSC arrays: per column the diagonal first, then
// strictly increasing rows below it (the runtime's contract).
void export_factor(const Factor& llt, int nf, const std::string& roi_name, BakedRoi& b) {
  const Sparse& l = llt.matrixL().nestedExpression();
  b.factor_columns.push_back(0);
  for (int c = 0; c < nf; ++c) {
    std::vector<std::pair<int, double>> column;
    for (Sparse::InnerIterator it(l, c); it; ++it)
      if (it.row() >= c) column.emplace_back(int(it.row()), it.value());
    std::sort(column.begin(), column.end());
    if (column.empty() || column[0].first != c || !(column[0].second > 0))
      throw Error("ROI \"" + roi_name + "\": Cholesky factor has no positive diagonal in column " +
                  std::to_string(c));
    for (const auto& [row, value] : column)
      b.factor_rows.push_back(uint32_t(row)), b.factor_values.push_back(value);
    b.factor_columns.push_back(uint32_t(b.factor_rows.size()));
  }
}

// Adjacency of the free vertices in local indices (every neighbour is in the
// region), with the edges' weights for weighted bakes.
void free_adjacency(const Topology& topo, const std::vector<double>& edge_weight,
                    const std::vector<int64_t>& local, int nf, BakedRoi& b) {
  b.adjacency_begin.push_back(0);
  for (int k = 0; k < nf; ++k) {
    const uint32_t v = b.region_map[k];
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
      b.adjacency.push_back(uint32_t(local[topo.ring[e]]));
      if (!edge_weight.empty()) b.edge_weights.push_back(ring_weight(edge_weight, topo, e));
    }
    b.adjacency_begin.push_back(uint32_t(b.adjacency.size()));
  }
}

// Weighted bakes: per constrained vertex, the rest covariance of its edges to
// non-free vertices (format.hpp CFAN), for the refinement's constrained rotations.
void constrained_fans(const Mesh& mesh, const Topology& topo, const std::vector<double>& edge_weight,
                      const std::vector<int64_t>& local, int nf, BakedRoi& b) {
  if (edge_weight.empty()) return;
  for (size_t k = size_t(nf); k < b.region_map.size(); ++k) {
    const uint32_t v = b.region_map[k];
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
      if (local[topo.ring[e]] >= 0 && local[topo.ring[e]] < nf) continue;
      const Eigen::Vector3d d = mesh.positions[topo.ring[e]] - mesh.positions[v];
      c += ring_weight(edge_weight, topo, e) * d * d.transpose();
    }
    for (double x : {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)}) b.constrained_fans.push_back(x);
  }
}

// Harmonic weight field per handle (§4b.1), free x handles row-major: s = 1 on the
// handle, 0 on the fixed set and the other handles: L_ff s = (weight of the edges
// into the handle).
std::vector<double> harmonic_weights(const Factor& llt, const Topology& topo, const RoiRoles& roles,
                                     const std::vector<double>& edge_weight,
                                     const std::vector<uint32_t>& region_map, int nf, size_t nh) {
  std::vector<double> weights(size_t(nf) * nh, 0.0);
  for (size_t h = 0; h < nh; ++h) {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
    for (int k = 0; k < nf; ++k) {
      const uint32_t v = region_map[k];
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
        if (roles.handle_of[topo.ring[e]] == int32_t(h)) rhs[k] += ring_weight(edge_weight, topo, e);
    }
    const Eigen::VectorXd s = llt.solve(rhs);
    for (int k = 0; k < nf; ++k)
      weights[size_t(k) * nh + h] =
          std::min(1.0, std::max(0.0, s[k]));  // [0,1] by the maximum principle; clamp round-off
  }
  return weights;
}

// One ROI: its free-vertex Laplacian factored in a fill-reducing order, its local
// indexing and adjacency, and its handles' harmonic weights. `edge_weight` as
// ring_weight reads it.
BakedRoi bake_roi(const RoiSpec& spec, const Mesh& mesh, const Topology& topo,
                  const std::vector<double>& edge_weight, uint32_t first_handle, Ordering ordering,
                  std::vector<std::string>& warnings, const Progress& progress, size_t roi_index) {
  const RoiRoles roles = classify_roi(spec, mesh, topo);
  warnings.insert(warnings.end(), roles.warnings.begin(), roles.warnings.end());
  BakedRoi b;
  const size_t n = mesh.positions.size();
  std::vector<uint32_t> free_vertices;  // natural order
  for (uint32_t v : spec.region)
    if (roles.role[v] == RoiRoles::free) free_vertices.push_back(v);
  const int nf = int(free_vertices.size());
  const Sparse lap = free_laplacian(free_vertices, topo, edge_weight, n);
  const std::vector<int> order =
      free_order(lap, free_vertices, topo, ordering, progress.options.group_columns, spec.name);
  std::vector<int> new_of_old(nf);
  for (int k = 0; k < nf; ++k) new_of_old[order[k]] = k;
  const std::vector<int64_t> local = local_indexing(spec, roles, free_vertices, order, first_handle, n, b);

  const Sparse lp = permuted_laplacian(lap, new_of_old);
  const Factor llt(lp);
  if (llt.info() != Eigen::Success)
    throw Error("ROI \"" + spec.name +
                "\": Cholesky factorization failed (the free-vertex Laplacian is not positive definite)");
  export_factor(llt, nf, spec.name, b);
  free_adjacency(topo, edge_weight, local, nf, b);
  constrained_fans(mesh, topo, edge_weight, local, nf, b);

  progress.report("weights", roi_index, &spec.name);
  const size_t nh = spec.handles.size();
  b.weights = harmonic_weights(llt, topo, roles, edge_weight, b.region_map, nf, nh);
  b.pivots = roles.pivots;
  b.stats.name = spec.name;
  b.stats.vertices = b.region_map.size();
  b.stats.free = size_t(nf);
  b.stats.fixed = roles.fixed_count;
  b.stats.handle_vertices = roles.handle_vertex_count;
  b.stats.handles = nh;
  b.stats.factor_nonzeros = b.factor_rows.size();
  return b;
}

// Little-endian byte sink with 64-byte aligned sections.
struct Writer {
  std::vector<uint8_t> bytes;
  std::vector<format::SectionEntry> table;
  void pad() {
    while (bytes.size() % format::kSectionAlignment) bytes.push_back(0);
  }
  void raw(const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    bytes.insert(bytes.end(), b, b + n);
  }
  void begin(uint32_t tag) {
    pad();
    table.push_back({tag, format::kSectionAlignment, bytes.size(), 0});
  }
  void end() { table.back().size = bytes.size() - table.back().offset; }
  void raw_section(uint32_t tag, const void* p, size_t n) { begin(tag), raw(p, n), end(); }
  template <class T>
  void array(uint32_t tag, const std::vector<T>& v) {
    begin(tag);
    raw(v.data(), v.size() * sizeof(T));
    end();
  }
  template <class T>
  void array_if_any(uint32_t tag, const std::vector<T>& v) {
    if (!v.empty()) array(tag, v);
  }
  void scalars_if_any(uint32_t tag, const std::vector<double>& v, bool as_double) {
    if (!v.empty()) scalars(tag, v, as_double);
  }
  void scalars(uint32_t tag, const std::vector<double>& v, bool as_double) {
    begin(tag);
    if (as_double) {
      raw(v.data(), v.size() * sizeof(double));
    } else {
      for (double d : v) {
        const float f = static_cast<float>(d);
        raw(&f, sizeof f);
      }
    }
    end();
  }
};

void copy_name(char (&dst)[format::kNameCapacity], const std::string& name) {
  std::memset(dst, 0, sizeof dst);
  std::memcpy(dst, name.data(), std::min(name.size(), sizeof dst - 1));
}

// The render topology the asset stores: the caller's, or one render vertex per welded vertex.
RenderTopology render_topology_for(const Mesh& mesh, const RenderTopology& render_in) {
  RenderTopology render = render_in;
  if (render.render_to_vertex.empty()) {
    render.render_to_vertex.resize(mesh.positions.size());
    for (uint32_t i = 0; i < render.render_to_vertex.size(); ++i) render.render_to_vertex[i] = i;
    render.faces = mesh.faces;
  }
  if (render.faces.size() != mesh.faces.size())
    throw Error("render topology has a different face count than the mesh");
  return render;
}

// Every ROI's factor and weights, in spec order; handles are numbered across ROIs.
std::vector<BakedRoi> bake_rois(const Mesh& mesh, const Topology& topo, const std::vector<RoiSpec>& specs,
                                Ordering ordering, Progress& progress, std::vector<std::string>& warnings) {
  // Edge weights as the asset stores them (rounded to its scalar), so that the
  // factor, the weights and the runtime's right-hand side use the same numbers.
  std::vector<double> edge_weight;
  if (progress.options.weights == LaplacianWeights::cotangent) {
    edge_weight = arap_edge_weights(mesh, topo, ArapWeights::cotangent);
    if (progress.options.precision == Precision::single)
      for (double& w : edge_weight) w = double(float(w));
  }
  std::vector<BakedRoi> baked;
  uint32_t handle_count = 0;
  for (size_t r = 0; r < specs.size(); ++r) {
    progress.report("factoring", r, &specs[r].name);
    baked.push_back(
        bake_roi(specs[r], mesh, topo, edge_weight, handle_count, ordering, warnings, progress, r));
    handle_count += uint32_t(specs[r].handles.size());
    progress.done_vertices += specs[r].region.size();
  }
  return baked;
}

// The per-ROI arrays concatenated into the asset's shared sections, with the records
// that index them.
struct AssetTables {
  format::Counts counts{};
  std::vector<format::RoiRecord> roi_records;
  std::vector<format::HandleRecord> handle_records;
  std::vector<uint32_t> handle_vertices, region_map, constraint_source, adjacency_begin, adjacency,
      factor_columns, factor_rows;
  std::vector<double> factor_values, weights, edge_weights, constrained_fans;
};

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Bytes one ROI adds to the asset (its records and its share of the shared arrays).
size_t roi_bytes(const BakedRoi& b, size_t handle_count, size_t scalar) {
  return 4 * (b.region_map.size() + b.constraint_source.size() + b.adjacency_begin.size() +
              b.adjacency.size() + b.factor_columns.size() + b.factor_rows.size()) +
         scalar *
             (b.factor_values.size() + b.weights.size() + b.edge_weights.size() + b.constrained_fans.size()) +
         sizeof(format::RoiRecord) + handle_count * sizeof(format::HandleRecord);
}

AssetTables assemble_tables(const Mesh& mesh, const RenderTopology& render, const std::vector<RoiSpec>& specs,
                            const std::vector<BakedRoi>& baked, size_t scalar,
                            std::vector<RoiBakeStats>& stats) {
  AssetTables t;
  t.counts.vertex_count = uint32_t(mesh.positions.size());
  t.counts.render_vertex_count = uint32_t(render.render_to_vertex.size());
  t.counts.face_count = uint32_t(mesh.faces.size());
  t.counts.roi_count = uint32_t(specs.size());
  for (size_t r = 0; r < specs.size(); ++r) {
    const BakedRoi& b = baked[r];
    format::RoiRecord rec{};
    copy_name(rec.name, specs[r].name);
    rec.vertex_count = uint32_t(b.region_map.size());
    rec.free_count = uint32_t(b.stats.free);
    rec.region_begin = uint32_t(t.region_map.size());
    rec.constraint_begin = uint32_t(t.constraint_source.size());
    rec.handle_begin = uint32_t(t.handle_records.size());
    rec.handle_count = uint32_t(specs[r].handles.size());
    rec.free_begin = t.counts.free_total;
    rec.adjacency_begin = t.adjacency.size();
    rec.factor_begin = t.factor_rows.size();
    rec.weight_begin = t.weights.size();
    t.roi_records.push_back(rec);
    for (size_t h = 0; h < specs[r].handles.size(); ++h) {
      format::HandleRecord hr{};
      copy_name(hr.name, specs[r].handles[h].name);
      hr.roi = uint32_t(r);
      hr.vertex_begin = uint32_t(t.handle_vertices.size());
      hr.vertex_count = uint32_t(specs[r].handles[h].vertices.size());
      for (int k = 0; k < 3; ++k) hr.pivot[k] = b.pivots[h][k];
      t.handle_records.push_back(hr);
      append(t.handle_vertices, specs[r].handles[h].vertices);
    }
    append(t.region_map, b.region_map);
    append(t.constraint_source, b.constraint_source);
    append(t.adjacency_begin, b.adjacency_begin);
    append(t.adjacency, b.adjacency);
    append(t.edge_weights, b.edge_weights);
    append(t.constrained_fans, b.constrained_fans);
    append(t.factor_columns, b.factor_columns);
    append(t.factor_rows, b.factor_rows);
    append(t.factor_values, b.factor_values);
    append(t.weights, b.weights);
    t.counts.free_total += rec.free_count;

    RoiBakeStats roi_stats = b.stats;
    roi_stats.bytes = roi_bytes(b, specs[r].handles.size(), scalar);
    stats.push_back(roi_stats);
  }
  t.counts.handle_count = uint32_t(t.handle_records.size());
  t.counts.handle_vertex_total = uint32_t(t.handle_vertices.size());
  t.counts.region_vertex_total = uint32_t(t.region_map.size());
  t.counts.adjacency_total = t.adjacency.size();
  t.counts.factor_nonzeros = t.factor_rows.size();
  t.counts.weight_total = t.weights.size();
  return t;
}

// What the runtime needs to recompute normals only where vertices can move: the rest
// normals, the faces with a free or handle corner, their corners, and per corner the
// baked normal sum of its faces that never move (docs/format.md). Completes the
// dirty counts of COUNTS.
struct NormalSets {
  std::vector<double> rest_normals;
  std::vector<uint32_t> dirty_faces, dirty_vertices;
  std::vector<double> dirty_static;
};

NormalSets bake_normal_sets(const Mesh& mesh, const std::vector<BakedRoi>& baked, format::Counts& counts) {
  NormalSets n;
  std::vector<uint8_t> movable(mesh.positions.size(), 0);
  for (const BakedRoi& b : baked)
    for (size_t k = 0; k < b.region_map.size(); ++k)
      movable[b.region_map[k]] =
          k < b.stats.free || b.constraint_source[k - b.stats.free] != format::kNoHandle;
  std::vector<uint8_t> dirty(mesh.positions.size(), 0);
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    if (!movable[face[0]] && !movable[face[1]] && !movable[face[2]]) continue;
    n.dirty_faces.push_back(f);
    for (uint32_t v : face) dirty[v] = 1;
  }
  std::vector<int64_t> dirty_index(mesh.positions.size(), -1);
  for (uint32_t v = 0; v < mesh.positions.size(); ++v)
    if (dirty[v]) dirty_index[v] = int64_t(n.dirty_vertices.size()), n.dirty_vertices.push_back(v);
  n.dirty_static.assign(3 * n.dirty_vertices.size(), 0.0);
  size_t next_dirty = 0;
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    if (next_dirty < n.dirty_faces.size() && n.dirty_faces[next_dirty] == f) {
      ++next_dirty;
      continue;
    }
    const Face& face = mesh.faces[f];
    const Eigen::Vector3d c = (mesh.positions[face[1]] - mesh.positions[face[0]])
                                  .cross(mesh.positions[face[2]] - mesh.positions[face[0]]);
    for (uint32_t v : face)
      if (dirty_index[v] >= 0)
        for (int k = 0; k < 3; ++k) n.dirty_static[3 * size_t(dirty_index[v]) + k] += c[k];
  }
  for (const Eigen::Vector3d& nrm : area_weighted_normals(mesh.positions, mesh.faces))
    n.rest_normals.insert(n.rest_normals.end(), {nrm.x(), nrm.y(), nrm.z()});
  counts.dirty_face_count = uint32_t(n.dirty_faces.size());
  counts.dirty_vertex_count = uint32_t(n.dirty_vertices.size());
  return n;
}

// The optional render-attribute sections (docs/format.md): UV sets, normal groups
// (only when the authored normals split a welded vertex), rest tangents
// orthonormalized against the rest normal the runtime computes for their group.
struct RenderSections {
  std::vector<float> uvs;        // set-major
  std::vector<uint32_t> groups;  // the whole kNormalGroups section, floats as bits
  std::vector<float> tangents;
  std::vector<uint32_t> inputs;         // the whole INPT section (bake_inputs_section)
  std::vector<float> authored_normals;  // ANRM: 3 per render vertex (empty: none authored)
};

// INPT: the header with its digest, then one record per input file (its last path
// component, cut to fit kNameCapacity).
std::vector<uint32_t> bake_inputs_section(const std::vector<InputFile>& files, uint64_t settings_digest) {
  if (files.size() > format::kMaxInputs)
    throw Error("the bake read " + std::to_string(files.size()) + " files, more than the asset records (" +
                std::to_string(format::kMaxInputs) + ")");
  std::vector<format::InputRecord> records(files.size());
  for (size_t k = 0; k < files.size(); ++k) {
    format::InputRecord& r = records[k];
    r = {};
    const size_t slash = files[k].path.find_last_of("/\\");
    std::string name = slash == std::string::npos ? files[k].path : files[k].path.substr(slash + 1);
    if (name.empty()) name = "<unnamed>";
    std::memcpy(r.name, name.data(), std::min(name.size(), size_t(format::kNameCapacity - 1)));
    if (files[k].role < uint32_t(format::InputRole::mesh) ||
        files[k].role > uint32_t(format::InputRole::selection))
      throw Error("internal: input " + files[k].path + " has no role");
    r.role = files[k].role;
    r.size = files[k].size;
    r.digest = files[k].digest;
  }
  format::InputsHeader h{};
  h.input_count = uint32_t(records.size());
  h.settings_digest = settings_digest;
  h.digest = format::inputs_digest(settings_digest, records.data(), h.input_count);
  std::vector<uint32_t> out((sizeof h + records.size() * sizeof(format::InputRecord)) / 4);
  std::memcpy(out.data(), &h, sizeof h);
  std::memcpy(reinterpret_cast<uint8_t*>(out.data()) + sizeof h, records.data(),
              records.size() * sizeof(format::InputRecord));
  return out;
}

// The groups renumbered densely in first-appearance order; empty when every
// welded vertex has exactly one group (the welded-vertex normals are the same thing).
std::vector<uint32_t> compact_groups(const std::vector<uint32_t>& groups, const RenderTopology& render,
                                     size_t vertex_count) {
  std::vector<uint32_t> out(groups.size());
  std::vector<int64_t> dense;
  std::vector<int64_t> group_vertex;  // the welded vertex of each dense group
  std::vector<uint8_t> vertex_seen(vertex_count, 0);
  bool split = false;
  for (size_t r = 0; r < groups.size(); ++r) {
    if (groups[r] >= dense.size()) dense.resize(size_t(groups[r]) + 1, -1);
    int64_t& d = dense[groups[r]];
    const uint32_t v = render.render_to_vertex[r];
    if (d < 0) {
      d = int64_t(group_vertex.size());
      group_vertex.push_back(v);
      split = split || vertex_seen[v];
      vertex_seen[v] = 1;
    } else if (group_vertex[size_t(d)] != v) {
      throw Error("normal group " + std::to_string(groups[r]) + " spans welded vertices " +
                  std::to_string(group_vertex[size_t(d)]) + " and " + std::to_string(v));
    }
    out[r] = uint32_t(d);
  }
  return split ? out : std::vector<uint32_t>();
}

template <class T>
void append_bits(std::vector<uint32_t>& to, const T& value) {
  static_assert(sizeof(T) == 4, "32-bit values");
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  to.push_back(bits);
}

// The UV sets, set-major, each with one entry per render vertex.
std::vector<float> uv_section(const RenderAttributes& attributes, size_t nr) {
  if (attributes.uv_sets.size() > format::kMaxUvSets)
    throw Error(std::to_string(attributes.uv_sets.size()) + " UV sets (an asset holds at most " +
                std::to_string(format::kMaxUvSets) + ")");
  std::vector<float> uvs;
  for (size_t set = 0; set < attributes.uv_sets.size(); ++set) {
    if (attributes.uv_sets[set].size() != nr)
      throw Error("UV set " + std::to_string(set) + " has " + std::to_string(attributes.uv_sets[set].size()) +
                  " entries for " + std::to_string(nr) + " render vertices");
    for (const Eigen::Vector2f& uv : attributes.uv_sets[set]) uvs.insert(uvs.end(), {uv.x(), uv.y()});
  }
  return uvs;
}

// The normal groups section for the dense `group` numbering: the header, the groups,
// every group's rest normal (area-weighted over the faces with a corner in it, in
// `rest`), the dirty groups and their sums over the faces that stay fixed.
std::vector<uint32_t> normal_groups_section(const Mesh& mesh, const RenderTopology& render,
                                            const std::vector<uint32_t>& group, const NormalSets& normals,
                                            std::vector<Eigen::Vector3d>& rest) {
  const uint32_t group_count = *std::max_element(group.begin(), group.end()) + 1;
  std::vector<Eigen::Vector3d> sum(group_count, Eigen::Vector3d::Zero()),
      fixed_sum(group_count, Eigen::Vector3d::Zero());
  std::vector<uint8_t> dirty(group_count, 0);
  size_t next_dirty = 0;
  for (uint32_t f = 0; f < render.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    const Eigen::Vector3d c = (mesh.positions[face[1]] - mesh.positions[face[0]])
                                  .cross(mesh.positions[face[2]] - mesh.positions[face[0]]);
    const bool is_dirty = next_dirty < normals.dirty_faces.size() && normals.dirty_faces[next_dirty] == f;
    next_dirty += is_dirty;
    for (uint32_t r : render.faces[f]) {
      sum[group[r]] += c;
      if (is_dirty)
        dirty[group[r]] = 1;
      else
        fixed_sum[group[r]] += c;
    }
  }
  for (const Eigen::Vector3d& g : sum)
    rest.push_back(g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d::Zero());
  format::NormalGroupsHeader h{};
  h.group_count = group_count;
  for (uint8_t d : dirty) h.dirty_group_count += d;
  std::vector<uint32_t> out(sizeof h / 4);
  std::memcpy(out.data(), &h, sizeof h);
  out.insert(out.end(), group.begin(), group.end());
  for (const Eigen::Vector3d& g : rest)
    for (int k = 0; k < 3; ++k) append_bits(out, float(g[k]));
  for (uint32_t g = 0; g < group_count; ++g)
    if (dirty[g]) out.push_back(g);
  for (uint32_t g = 0; g < group_count; ++g)
    if (dirty[g])
      for (int k = 0; k < 3; ++k) append_bits(out, float(fixed_sum[g][k]));
  return out;
}

// Tangents: Gram-Schmidt against the group's (or welded vertex's) rest normal, so
// that an undeformed pose gives them back; a degenerate one becomes any unit
// vector perpendicular to the normal. Four floats per render vertex, w +-1.
std::vector<float> tangent_section(const RenderTopology& render, const RenderAttributes& attributes,
                                   const std::vector<uint32_t>& group,
                                   const std::vector<Eigen::Vector3d>& rest, const NormalSets& normals) {
  std::vector<float> out;
  for (size_t r = 0; r < attributes.tangents.size(); ++r) {
    const Eigen::Vector4f& t4 = attributes.tangents[r];
    const size_t v = render.render_to_vertex[r];
    const Eigen::Vector3d n =
        group.empty() ? Eigen::Vector3d(normals.rest_normals[3 * v], normals.rest_normals[3 * v + 1],
                                        normals.rest_normals[3 * v + 2])
                      : rest[group[r]];
    Eigen::Vector3d t = t4.head<3>().cast<double>();
    t -= n.dot(t) * n;
    if (!(t.norm() > 1e-6)) {
      t = n.unitOrthogonal();
      if (!(n.norm() > 0)) t = Eigen::Vector3d::UnitX();
    }
    t.normalize();
    out.insert(out.end(), {float(t.x()), float(t.y()), float(t.z()), t4.w() < 0 ? -1.0f : 1.0f});
  }
  return out;
}

RenderSections bake_render_sections(const Mesh& mesh, const RenderTopology& render,
                                    const RenderAttributes& attributes, const NormalSets& normals) {
  RenderSections out;
  const size_t nr = render.render_to_vertex.size();
  out.uvs = uv_section(attributes, nr);
  if (!attributes.normal_groups.empty() && attributes.normal_groups.size() != nr)
    throw Error("normal groups do not cover the render vertices");
  if (!attributes.tangents.empty() && attributes.tangents.size() != nr)
    throw Error("tangents do not cover the render vertices");
  const std::vector<uint32_t> group =
      attributes.normal_groups.empty()
          ? std::vector<uint32_t>()
          : compact_groups(attributes.normal_groups, render, mesh.positions.size());
  std::vector<Eigen::Vector3d> rest;  // per group, its rest normal
  if (!group.empty()) out.groups = normal_groups_section(mesh, render, group, normals, rest);
  out.tangents = tangent_section(render, attributes, group, rest, normals);
  return out;
}

// The optional skeleton sections (docs/format.md "Skeleton"), empty without a rig.
struct SkeletonTables {
  std::vector<uint8_t> skeleton;    // SKEL: SkeletonHeader + JointRecord[]
  std::vector<uint32_t> skin;       // SKIN: begins, joints, weights (f32 bits)
  std::vector<uint8_t> animations;  // ANIM: header, clips, channels, times, values
  std::vector<double> bind;         // BIND: bind positions, then bind normals (3 per vertex each)
  std::vector<uint32_t> twist;      // TWST: TwistHeader and its tables (empty: no twist fields)
};

// The rig's clips in the asset's form (docs/format.md "Animations"); the keys are
// checked here as the loader will, so a bad clip names itself at bake time.
std::vector<uint8_t> bake_animations(const Rig& rig) {
  format::AnimationHeader h{};
  std::vector<format::ClipRecord> clips;
  std::vector<format::ChannelRecord> channels;
  std::vector<double> times, values;
  for (size_t c = 0; c < rig.animations.size(); ++c) {
    const Animation& a = rig.animations[c];
    const std::string where = "rig: animation " + std::to_string(c) + " \"" + shown_name(a.name) + "\"";
    if (a.name.empty() || a.name.size() >= format::kNameCapacity || a.name.find('\0') != std::string::npos)
      throw Error(where + ": a clip name must be 1 to " + std::to_string(format::kNameCapacity - 1) +
                  " bytes without NUL");
    for (size_t k = 0; k < c; ++k)
      if (rig.animations[k].name == a.name)
        throw Error(where + ": the name is also animation " + std::to_string(k) + "'s");
    if (a.channels.empty()) throw Error(where + ": no channel");
    format::ClipRecord r{};
    copy_name(r.name, a.name);
    r.channel_begin = uint32_t(channels.size());
    r.channel_count = uint32_t(a.channels.size());
    double duration = 0;
    for (const AnimationChannel& ch : a.channels)
      if (!ch.times.empty()) duration = std::max(duration, ch.times.back());
    r.duration = duration;
    clips.push_back(r);
    for (size_t k = 0; k < a.channels.size(); ++k) {
      const AnimationChannel& ch = a.channels[k];
      const std::string at = where + " channel " + std::to_string(k);
      if (ch.joint >= rig.skeleton.joints.size())
        throw Error(at + ": joint " + std::to_string(ch.joint) + " out of range");
      const size_t per_key = (ch.path == ChannelPath::rotation ? 4 : 3) *
                             (ch.interpolation == Interpolation::cubic_spline ? 3 : 1);
      if (ch.times.empty() || ch.values.size() != ch.times.size() * per_key)
        throw Error(at + ": " + std::to_string(ch.times.size()) + " keys with " +
                    std::to_string(ch.values.size()) + " values (needs " + std::to_string(per_key) +
                    " per key, at least one key)");
      for (size_t t = 0; t < ch.times.size(); ++t)
        if (!(ch.times[t] >= 0 && ch.times[t] <= 1e7) || (t && !(ch.times[t] > ch.times[t - 1])))
          throw Error(at + ": key " + std::to_string(t) + " time " + std::to_string(ch.times[t]) +
                      " is not increasing and non-negative");
      for (double v : ch.values)
        if (!(std::fabs(v) <= 1e7)) throw Error(at + ": a key value is not finite (or beyond 1e7)");
      if (ch.path == ChannelPath::scale)  // the key values (cubic: the middle third of each key), as the
                                          // loader checks them
        for (size_t t = 0; t < ch.times.size(); ++t)
          for (size_t i = 0; i < 3; ++i)
            if (const double v = ch.values[t * per_key + (per_key == 9 ? 3 : 0) + i]; !(v > 1e-6 && v <= 1e4))
              throw Error(at + ": key " + std::to_string(t) + " scale " + std::to_string(v) +
                          " is not in (1e-6, 1e4] (a zero scale collapses the joint)");
      format::ChannelRecord cr{};
      cr.joint = ch.joint;
      cr.path = uint32_t(ch.path);
      cr.interpolation = uint32_t(ch.interpolation);
      cr.key_count = uint32_t(ch.times.size());
      cr.key_begin = uint32_t(times.size());
      cr.value_begin = uint32_t(values.size());
      channels.push_back(cr);
      times.insert(times.end(), ch.times.begin(), ch.times.end());
      values.insert(values.end(), ch.values.begin(), ch.values.end());
    }
  }
  h.clip_count = uint32_t(clips.size());
  h.channel_count = uint32_t(channels.size());
  h.key_count = uint32_t(times.size());
  h.value_count = uint32_t(values.size());
  std::vector<uint8_t> out(sizeof h);
  std::memcpy(out.data(), &h, sizeof h);
  auto put = [&out](const void* p, size_t n) {
    out.insert(out.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n);
  };
  put(clips.data(), clips.size() * sizeof(format::ClipRecord));
  put(channels.data(), channels.size() * sizeof(format::ChannelRecord));
  put(times.data(), times.size() * sizeof(double));
  put(values.data(), values.size() * sizeof(double));
  return out;
}

void copy_matrix(double (&dst)[16], const Eigen::Matrix4d& m) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) dst[4 * r + c] = m(r, c);
}

// Joint j's name (1 to kNameCapacity - 1 bytes, no NUL, unique), parent (before
// it) and rest rotation (a nonzero quaternion); returns the rotation's norm.
double check_joint(const Skeleton& sk, size_t j, const std::string& where) {
  const Joint& joint = sk.joints[j];
  if (joint.name.empty() || joint.name.size() >= format::kNameCapacity ||
      joint.name.find('\0') != std::string::npos)
    throw Error(where + ": a joint name must be 1 to " + std::to_string(format::kNameCapacity - 1) +
                " bytes without NUL");
  for (size_t k = 0; k < j; ++k)
    if (sk.joints[k].name == joint.name)
      throw Error(where + ": the name is also joint " + std::to_string(k) + "'s (names must be unique)");
  if (joint.parent >= int32_t(j) || joint.parent < -1)
    throw Error(where + ": parent " + std::to_string(joint.parent) + " does not come before it");
  const double qn = joint.rest.rotation.norm();
  if (!(qn > 0) || !std::isfinite(qn)) throw Error(where + ": the rest rotation is not a quaternion");
  return qn;
}

// The first handle named like the joint record (kNoHandle: none); a warning when several are.
uint32_t joint_handle(const format::JointRecord& r, const std::vector<format::HandleRecord>& handles,
                      const std::string& where, std::vector<std::string>& warnings) {
  uint32_t handle = format::kNoHandle;
  for (uint32_t hi = 0; hi < handles.size(); ++hi) {
    if (std::strcmp(handles[hi].name, r.name) != 0) continue;
    if (handle == format::kNoHandle)
      handle = hi;
    else
      warnings.push_back(where + ": several handles have its name; it drives the first (handle " +
                         std::to_string(handle) + ")");
  }
  return handle;
}

// Joint j's record; `world` holds the rest world matrices of the joints before it
// and gets joint j's.
format::JointRecord joint_record(const Skeleton& sk, size_t j, const Eigen::Matrix4d& above,
                                 const std::vector<format::HandleRecord>& handles,
                                 std::vector<Eigen::Matrix4d>& world, std::vector<std::string>& warnings) {
  const Joint& joint = sk.joints[j];
  const std::string where = "rig: joint " + std::to_string(j) + " \"" + shown_name(joint.name) + "\"";
  const double qn = check_joint(sk, j, where);
  format::JointRecord r{};
  copy_name(r.name, joint.name);
  r.parent = joint.parent < 0 ? format::kNoJoint : uint32_t(joint.parent);
  r.handle = joint_handle(r, handles, where, warnings);
  JointTransform rest = joint.rest;
  rest.rotation.coeffs() /= qn;
  for (int k = 0; k < 3; ++k) {
    r.rest_translation[k] = rest.translation[k];
    r.rest_scale[k] = rest.scale[k];
  }
  const Eigen::Vector4d q = rest.rotation.coeffs();  // x, y, z, w
  for (int k = 0; k < 4; ++k) r.rest_rotation[k] = q[k];
  Eigen::Matrix4d ib = joint.inverse_bind;
  ib.row(3) << 0, 0, 0, 1;
  copy_matrix(r.inverse_bind, ib);
  world[j] = (joint.parent < 0 ? above : world[size_t(joint.parent)]) * rest.matrix();
  copy_matrix(r.rest_world, world[j]);
  return r;
}

// SKIN: the weights' begins and joints, then the weights as f32 bits. Each vertex
// needs at least one influence, in increasing joint order, weights in [0, 1]
// summing to 1.
std::vector<uint32_t> skin_section(const SkinWeights& sw, size_t n, size_t joint_count) {
  if (sw.begin.size() != n + 1 || sw.begin[0] != 0 || sw.begin[n] != sw.joint.size() ||
      sw.weight.size() != sw.joint.size())
    throw Error("rig: skin weights for " + std::to_string(sw.begin.size() ? sw.begin.size() - 1 : 0) +
                " vertices, the mesh has " + std::to_string(n));
  std::vector<uint32_t> skin(sw.begin.begin(), sw.begin.end());
  skin.insert(skin.end(), sw.joint.begin(), sw.joint.end());
  for (size_t v = 0; v < n; ++v) {
    double sum = 0;
    for (uint32_t e = sw.begin[v]; e < sw.begin[v + 1]; ++e) sum += sw.weight[e];
    if (sw.begin[v + 1] <= sw.begin[v] || !(std::fabs(sum - 1) <= 1e-3))
      throw Error("rig: vertex " + std::to_string(v) + " has " +
                  std::to_string(sw.begin[v + 1] - sw.begin[v]) + " influences summing to " +
                  std::to_string(sum) + " (needs at least one, summing to 1)");
    for (uint32_t e = sw.begin[v]; e < sw.begin[v + 1]; ++e)
      if (sw.joint[e] >= joint_count || (e > sw.begin[v] && sw.joint[e] <= sw.joint[e - 1]) ||
          !(sw.weight[e] >= 0 && sw.weight[e] <= 1))
        throw Error("rig: vertex " + std::to_string(v) + ": influence " + std::to_string(e - sw.begin[v]) +
                    " (joint " + std::to_string(sw.joint[e]) + ", weight " + std::to_string(sw.weight[e]) +
                    ") is out of range or out of joint order");
  }
  for (double w : sw.weight) {
    uint32_t bits;
    const float f = float(w);
    std::memcpy(&bits, &f, sizeof bits);
    skin.push_back(bits);
  }
  return skin;
}

// BIND: the bind pose the inverse binds refer to (so the runtime's LBS is exact):
// positions, then their area-weighted normals; empty without bind positions.
std::vector<double> bind_section(const std::vector<Eigen::Vector3d>& bind, const Mesh& mesh) {
  std::vector<double> out;
  if (bind.empty()) return out;
  const size_t n = mesh.positions.size();
  if (bind.size() != n)
    throw Error("rig: bind positions for " + std::to_string(bind.size()) + " vertices, the mesh has " +
                std::to_string(n));
  for (size_t v = 0; v < n; ++v)
    if (!(bind[v].cwiseAbs().maxCoeff() <= 1e7))
      throw Error("rig: vertex " + std::to_string(v) + ": bind position not finite or beyond 1e7");
  for (const Eigen::Vector3d& p : bind) out.insert(out.end(), {p.x(), p.y(), p.z()});
  for (const Eigen::Vector3d& nrm : area_weighted_normals(bind, mesh.faces))
    out.insert(out.end(), {nrm.x(), nrm.y(), nrm.z()});
  return out;
}

// The rig's skeleton in the asset's form, each joint linked to the first handle
// of the same name (handle names are unique per ROI; a name in several ROIs
// links the first and warns).
SkeletonTables bake_skeleton(const Rig& rig, const Mesh& mesh,
                             const std::vector<format::HandleRecord>& handles,
                             std::vector<std::string>& warnings) {
  SkeletonTables s;
  const Skeleton& sk = rig.skeleton;
  if (sk.joints.size() > 4096)
    throw Error("rig: " + std::to_string(sk.joints.size()) + " joints (the asset holds at most 4096)");
  format::SkeletonHeader h{};
  h.joint_count = uint32_t(sk.joints.size());
  Eigen::Matrix4d above = sk.above_roots;
  above.row(3) << 0, 0, 0, 1;
  copy_matrix(h.above_roots, above);
  std::vector<format::JointRecord> records(sk.joints.size());
  std::vector<Eigen::Matrix4d> world(sk.joints.size());
  for (size_t j = 0; j < sk.joints.size(); ++j)
    records[j] = joint_record(sk, j, above, handles, world, warnings);
  if (!rig.weights.begin.empty()) {
    s.skin = skin_section(rig.weights, mesh.positions.size(), sk.joints.size());
    h.influence_total = uint32_t(rig.weights.joint.size());
    s.bind = bind_section(rig.bind_positions, mesh);
  }
  if (!rig.animations.empty()) s.animations = bake_animations(rig);
  s.skeleton.resize(sizeof h + records.size() * sizeof(format::JointRecord));
  std::memcpy(s.skeleton.data(), &h, sizeof h);
  std::memcpy(s.skeleton.data() + sizeof h, records.data(), records.size() * sizeof(format::JointRecord));
  return s;
}

// What write_section reads: the asset's tables and the flat arrays of the mesh.
struct SectionSources {
  const RenderTopology& render;
  const std::vector<double>& rest;            // rest positions, 3 per vertex
  const std::vector<uint32_t>& render_faces;  // 3 render vertices per face
  const AssetTables& tables;
  const NormalSets& normals;
  const SkeletonTables& skeleton;
  const RenderSections& render_sections;
  bool as_double;
};

// Writes section `spec` of the asset; an optional one only when the bake has its
// feature (its table is not empty).
void write_section(Writer& w, const format::SectionSpec& spec, const SectionSources& a) {
  using format::Section;
  const AssetTables& t = a.tables;
  const NormalSets& n = a.normals;
  const SkeletonTables& skeleton = a.skeleton;
  const RenderSections& rs = a.render_sections;
  switch (spec.id) {
    case Section::counts:
      return w.raw_section(spec.tag, &t.counts, sizeof t.counts);
    case Section::rest_positions:
      return w.scalars(spec.tag, a.rest, a.as_double);
    case Section::render_map:
      return w.array(spec.tag, a.render.render_to_vertex);
    case Section::render_faces:
      return w.array(spec.tag, a.render_faces);
    case Section::rois:
      return w.array(spec.tag, t.roi_records);
    case Section::handles:
      return w.array(spec.tag, t.handle_records);
    case Section::handle_vertices:
      return w.array(spec.tag, t.handle_vertices);
    case Section::region_map:
      return w.array(spec.tag, t.region_map);
    case Section::constraint_source:
      return w.array(spec.tag, t.constraint_source);
    case Section::adjacency_begin:
      return w.array(spec.tag, t.adjacency_begin);
    case Section::adjacency:
      return w.array(spec.tag, t.adjacency);
    case Section::factor_columns:
      return w.array(spec.tag, t.factor_columns);
    case Section::factor_rows:
      return w.array(spec.tag, t.factor_rows);
    case Section::factor_values:
      return w.scalars(spec.tag, t.factor_values, a.as_double);
    case Section::weights:
      return w.scalars(spec.tag, t.weights, a.as_double);
    case Section::rest_normals:
      return w.scalars(spec.tag, n.rest_normals, false);
    case Section::dirty_faces:
      return w.array(spec.tag, n.dirty_faces);
    case Section::dirty_vertices:
      return w.array(spec.tag, n.dirty_vertices);
    case Section::dirty_static:
      return w.scalars(spec.tag, n.dirty_static, false);
    case Section::edge_weights:
      return w.scalars_if_any(spec.tag, t.edge_weights, a.as_double);
    case Section::skeleton:
      return w.array_if_any(spec.tag, skeleton.skeleton);
    case Section::skin_weights:
      return w.array_if_any(spec.tag, skeleton.skin);
    case Section::animations:
      return w.array_if_any(spec.tag, skeleton.animations);
    case Section::bind_pose:
      return w.scalars_if_any(spec.tag, skeleton.bind, false);
    case Section::render_uvs:
      return w.array_if_any(spec.tag, rs.uvs);
    case Section::normal_groups:
      return w.array_if_any(spec.tag, rs.groups);
    case Section::rest_tangents:
      return w.array_if_any(spec.tag, rs.tangents);
    case Section::constrained_fans:
      return w.scalars_if_any(spec.tag, t.constrained_fans, a.as_double);
    case Section::inputs:
      return w.array_if_any(spec.tag, rs.inputs);
    case Section::twist:
      return w.array_if_any(spec.tag, skeleton.twist);
    case Section::authored_normals:
      return w.array_if_any(spec.tag, rs.authored_normals);
  }
}

// Every section in format::kSections order, each checked against the table's size
// rule, then the header with its checksum.
std::vector<uint8_t> write_asset(const Mesh& mesh, const RenderTopology& render, const AssetTables& t,
                                 const NormalSets& n, const SkeletonTables& skeleton,
                                 const RenderSections& rs, bool as_double) {
  const uint32_t scalar = as_double ? 8 : 4;
  std::vector<double> rest(3 * mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) rest[3 * i + k] = mesh.positions[i][k];
  std::vector<uint32_t> render_faces;
  for (const Face& f : render.faces) render_faces.insert(render_faces.end(), f.begin(), f.end());
  const SectionSources sources{render, rest, render_faces, t, n, skeleton, rs, as_double};

  // Sections are written from offset 0, then moved behind the header and the
  // table once the number of sections (required + the optional ones this bake
  // has) is known: the table takes exactly the entries written.
  Writer w;
  for (const format::SectionSpec& spec : format::kSections) {
    const size_t written_before = w.table.size();
    write_section(w, spec, sources);
    // An optional section is written only when the bake has its feature.
    const bool written = w.table.size() == written_before + 1;
    if (!written && w.table.size() == written_before && spec.presence == format::Presence::optional) continue;
    const bool size_ok = spec.count == format::Count::declared
                             ? w.table.back().size > 0
                             : w.table.back().size == format::section_size(spec, t.counts, scalar);
    if (!written || w.table.back().tag != spec.tag || !size_ok ||
        (w.table.back().size == 0 && spec.presence == format::Presence::optional))
      throw Error("internal: section " + std::to_string(uint32_t(spec.id)) +
                  " does not match the format table's size rule");
  }
  w.pad();
  if (w.table.size() < format::kRequiredSectionCount) throw Error("internal: section count mismatch");
  const size_t table_bytes = w.table.size() * sizeof(format::SectionEntry);
  const size_t prefix = (sizeof(format::Header) + table_bytes + format::kSectionAlignment - 1) /
                        format::kSectionAlignment * format::kSectionAlignment;
  for (format::SectionEntry& e : w.table) e.offset += prefix;
  w.bytes.insert(w.bytes.begin(), prefix, 0);
  std::memcpy(w.bytes.data() + sizeof(format::Header), w.table.data(), table_bytes);

  format::Header h{};
  std::memcpy(h.magic, format::kMagic, sizeof h.magic);
  h.version = format::kVersion;
  h.byte_order = format::kByteOrderMark;
  h.header_size = sizeof(format::Header);
  h.section_count = uint32_t(w.table.size());
  h.file_size = w.bytes.size();
  h.scalar_size = scalar;
  h.index_size = 4;
  h.settings_fingerprint = format::settings_fingerprint(h.scalar_size, h.index_size);
  h.checksum = format::crc32(w.bytes.data() + sizeof h, w.bytes.size() - sizeof h);
  std::memcpy(w.bytes.data(), &h, sizeof h);
  return std::move(w.bytes);
}

}  // namespace

bool nested_dissection_available() { return LRC_HAVE_METIS != 0; }

BakeResult bake_asset(const Mesh& mesh, const RenderTopology& render_in, const Topology& topo,
                      const std::vector<RoiSpec>& specs, const BakeOptions& options) {
  return bake_asset(mesh, render_in, RenderAttributes{}, topo, specs, options);
}

BakeResult bake_asset(const Mesh& mesh, const RenderTopology& render_in, const RenderAttributes& attributes,
                      const Topology& topo, const std::vector<RoiSpec>& specs, const BakeOptions& options) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
                "the asset writer emits host-order (little-endian) arrays");
  if (specs.empty()) throw Error("no ROI to bake");
  if (mesh.positions.size() > 0xFFFFFFF0u) throw Error("mesh too large for 32-bit indices");
  const RenderTopology render = render_topology_for(mesh, render_in);
  const bool as_double = options.precision == Precision::double_precision;

  BakeResult result;
  Progress progress{options, specs.size(), 0};
  for (const RoiSpec& spec : specs) progress.total_vertices += spec.region.size();
  const std::vector<BakedRoi> baked =
      bake_rois(mesh, topo, specs, options.ordering, progress, result.warnings);
  AssetTables tables = assemble_tables(mesh, render, specs, baked, as_double ? 8 : 4, result.rois);
  progress.report("normals", specs.size(), nullptr);
  const NormalSets normals = bake_normal_sets(mesh, baked, tables.counts);
  progress.report("writing", specs.size(), nullptr);
  SkeletonTables skeleton = options.rig && !options.rig->empty()
                                ? bake_skeleton(*options.rig, mesh, tables.handle_records, result.warnings)
                                : SkeletonTables{};
  if (!skeleton.skin.empty() && options.twist_fields) {
    const TwistTables twist = bake_twist_tables(mesh, topo, *options.rig, specs);
    if (twist.split_joints()) skeleton.twist = twist_section(twist), result.twist = twist_summary(twist);
  }
  RenderSections render_sections = bake_render_sections(mesh, render, attributes, normals);
  if (options.inputs && !options.inputs->empty())
    render_sections.inputs = bake_inputs_section(*options.inputs, options.settings_digest);
  result.bytes = write_asset(mesh, render, tables, normals, skeleton, render_sections, as_double);
  return result;
}

}  // namespace lrc::offline
