// The loader's checks (docs/format.md): every byte of a file is checked before
// anything may use it. Order: header, section table, checksum, counts, then each
// table's indices and the factor's structure. A checksum-valid but inconsistent
// file is still rejected.
#include "asset_checks.hpp"

#include "asset_impl.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace lrc {

namespace {

using format::Counts;
using format::HandleRecord;
using format::RoiRecord;

bool name_ok(const char (&name)[format::kNameCapacity]) {
  return std::memchr(name, 0, format::kNameCapacity) != nullptr && name[0] != 0;
}

// Finite and small enough that float conversion and the per-frame arithmetic stay finite.
template <class T>
bool all_finite(const void* data, uint64_t count, T limit = T(1e15)) {
  const T* p = static_cast<const T*>(data);
  for (uint64_t i = 0; i < count; ++i)
    if (!(std::fabs(p[i]) <= limit)) return false;  // false for NaN too
  return true;
}

// The factor must be the Cholesky factor of the ROI's free-vertex Laplacian
// (degree on the diagonal, -1 per free neighbour), or the solve could amplify
// without bound. Checking L L^T = L_ff exactly costs a factorization; instead
// kProbes random vectors v, drawn at load time from `seed` (so a file cannot be
// built orthogonal to them), must satisfy L (L^T v) == L_ff v, at O(nonzeros)
// each. `scratch` holds 3 * free_count doubles.
constexpr int kProbes = 3;

template <class T>
bool factor_matches_laplacian(const Asset& a, const RoiRecord& roi, uint32_t roi_index, uint64_t seed,
                              double* scratch) {
  const uint32_t n = roi.free_count;
  const uint32_t* cols = a.factor_columns + roi.free_begin + roi_index;
  const uint32_t* rows = a.factor_rows + roi.factor_begin;
  const T* vals = static_cast<const T*>(a.factor_values) + roi.factor_begin;
  const uint32_t* adj_begin = a.adjacency_begin + roi.free_begin + roi_index;
  const uint32_t* adj = a.adjacency + roi.adjacency_begin;
  const T* edge_w = a.edge_weights ? static_cast<const T*>(a.edge_weights) + roi.adjacency_begin : nullptr;
  double* v = scratch;
  double* w = scratch + n;
  double* u = scratch + 2 * size_t(n);
  uint64_t state = seed | 1;  // xorshift64: never zero
  for (int probe = 0; probe < kProbes; ++probe) {
    for (uint32_t k = 0; k < n; ++k) {
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;
      v[k] =
          double(int64_t(state >> 11) - (int64_t(1) << 52)) / double(int64_t(1) << 52);  // uniform in [-1, 1)
      u[k] = 0;
    }
    for (uint32_t c = 0; c < n; ++c) {  // w = L^T v: column c of L dotted with v
      double sum = 0;
      for (uint32_t e = cols[c]; e < cols[c + 1]; ++e) sum += double(vals[e]) * v[rows[e]];
      w[c] = sum;
    }
    for (uint32_t c = 0; c < n; ++c)  // u = L w
      for (uint32_t e = cols[c]; e < cols[c + 1]; ++e) u[rows[e]] += double(vals[e]) * w[c];
    for (uint32_t k = 0; k < n; ++k) {
      double degree = 0, lv = 0;  // the (weighted) degree, and (L_ff v)_k less its diagonal term
      for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e) {
        const double wk = edge_w ? double(edge_w[e]) : 1.0;
        degree += wk;
        if (adj[e] < n) lv -= wk * v[adj[e]];
      }
      lv += degree * v[k];
      // Rounding of a float factor perturbs each product by ~1e-7 * degree.
      const double tolerance = (sizeof(T) == 4 ? 1e-4 : 1e-10) * (2.0 * degree + 1.0);
      if (!(std::fabs(u[k] - lv) <= tolerance)) return false;
    }
  }
  return true;
}

// Bounds on every pivot d_k = L_kk^2 that the factor of a genuine L_ff obeys.
// L_ff (degree on the diagonal, -1 per free neighbour, the degree counting the
// edges to constrained vertices too) is the Laplacian of the ROI grounded at its
// constrained vertices, a symmetric M-matrix. With 1-based column k:
//  * upper: d_k is the k-th diagonal of the Schur complement after eliminating
//    columns 1..k-1, which only subtracts squares from the diagonal: d_k <= degree_k.
//  * lower: d_k = 1 / (A_k^-1)_kk for the leading k x k block A_k, itself the
//    Laplacian of vertices 1..k grounded at every other vertex. (A_k^-1)_kk is the
//    effective resistance from k to ground (unit conductances), at most the length
//    of any path from k to a vertex outside 1..k (Rayleigh monotonicity), and such
//    a path has at most k edges. A path exists in every genuine bake: a free vertex
//    with no path to a constrained one makes L_ff singular and the baker refuses
//    to factor it. So d_k >= 1/k.
// Slack for rounding: the factor is computed in double and stored as float at
// worst (relative error ~1e-7 on L_kk); a factor of 2 on d_k dwarfs that, so the
// checks are d_k >= 0.5 / k and d_k <= degree_k * (1 + 1e-4). A pivot of 1e-30
// (a factor whose solve overflows to NaN) fails the lower bound.
// With edge weights (EWGT) the same argument holds with conductances w_ij: the
// degree is the weighted degree sum_j w_ij, and a path of at most k edges has
// resistance at most k / w_min (w_min: the ROI's smallest weight), so d_k >= w_min / k.
template <class T>
bool pivots_within_bounds(const Asset& a, const RoiRecord& roi, uint32_t roi_index, double w_min) {
  const uint32_t* cols = a.factor_columns + roi.free_begin + roi_index;
  const uint32_t* adj_begin = a.adjacency_begin + roi.free_begin + roi_index;
  const T* values = static_cast<const T*>(a.factor_values) + roi.factor_begin;
  const T* edge_w = a.edge_weights ? static_cast<const T*>(a.edge_weights) + roi.adjacency_begin : nullptr;
  for (uint32_t c = 0; c < roi.free_count; ++c) {
    const double l = double(values[cols[c]]);
    const double d = l * l;
    double degree = double(adj_begin[c + 1] - adj_begin[c]);
    if (edge_w) {
      degree = 0;
      for (uint32_t e = adj_begin[c]; e < adj_begin[c + 1]; ++e) degree += double(edge_w[e]);
    }
    if (!(l > 0 && d >= 0.5 * w_min / (double(c) + 1.0) && d <= degree * (1 + 1e-4))) return false;
  }
  return true;
}

// The ROI's edge weights (EWGT): finite, in (0, kMaxEdgeWeight], spread at most
// kMaxEdgeWeightSpread. Writes the smallest to `w_min` (1 without the section).
template <class T>
bool edge_weights_ok(const Asset& a, const RoiRecord& roi, uint64_t count, double& w_min) {
  w_min = 1;
  if (!a.edge_weights) return true;
  const T* w = static_cast<const T*>(a.edge_weights) + roi.adjacency_begin;
  double lo = format::kMaxEdgeWeight, hi = 0;
  for (uint64_t e = 0; e < count; ++e) {
    const double v = double(w[e]);
    if (!(v > 0 && v <= format::kMaxEdgeWeight)) return false;  // false for NaN too
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  w_min = lo;
  return hi <= format::kMaxEdgeWeightSpread * lo;
}

template <class T>
bool weights_ok(const void* data, uint64_t count) {
  const T* p = static_cast<const T*>(data);
  for (uint64_t i = 0; i < count; ++i)  // harmonic weights lie in [0, 1] (maximum principle)
    if (!(p[i] >= T(-1e-4) && p[i] <= T(1 + 1e-4))) return false;
  return true;
}

// Where the next ROI's slices of the shared tables must begin: ROIs are laid
// out one after the other, so every *_begin continues the previous ROI.
struct RoiCursor {
  uint64_t free = 0, region = 0, constraint = 0, adjacency = 0, factor = 0, weight = 0;
  uint32_t handle = 0;
};

// The ROI's slice of the shared tables lies where the cursor says and inside the totals.
Status check_roi_slices(const Asset& a, const RoiRecord& roi, const RoiCursor& at) {
  const Counts& c = *a.counts;
  if (!name_ok(roi.name) || roi.reserved0 || roi.reserved1) return Status::bad_roi;
  if (roi.free_count == 0 || roi.free_count > roi.vertex_count) return Status::bad_roi;
  if (roi.region_begin != at.region || roi.free_begin != at.free || roi.constraint_begin != at.constraint ||
      roi.adjacency_begin != at.adjacency || roi.factor_begin != at.factor || roi.weight_begin != at.weight ||
      roi.handle_begin != at.handle)
    return Status::bad_roi;
  const uint64_t constrained = roi.vertex_count - roi.free_count;
  if (at.region + roi.vertex_count > c.region_vertex_total || at.free + roi.free_count > c.free_total ||
      at.handle + uint64_t(roi.handle_count) > c.handle_count ||
      at.constraint + constrained > c.region_vertex_total - c.free_total)
    return Status::bad_roi;
  if (roi.handle_count == 0 || constrained == 0) return Status::bad_roi;
  return Status::ok;
}

// Region map, constraint sources, handle ownership and the free-vertex adjacency (CSR).
Status check_roi_graph(const Asset& a, const RoiRecord& roi, uint32_t r, const RoiCursor& at) {
  const Counts& c = *a.counts;
  const uint64_t constrained = roi.vertex_count - roi.free_count;
  for (uint32_t k = 0; k < roi.vertex_count; ++k)
    if (a.region_map[roi.region_begin + k] >= c.vertex_count) return Status::bad_roi;
  for (uint64_t k = 0; k < constrained; ++k) {
    const uint32_t s = a.constraint_source[roi.constraint_begin + k];
    if (s != format::kNoHandle && (s < roi.handle_begin || s >= roi.handle_begin + roi.handle_count))
      return Status::bad_roi;
  }
  for (uint32_t h = roi.handle_begin; h < roi.handle_begin + roi.handle_count; ++h)
    if (a.handles[h].roi != r) return Status::bad_roi;
  const uint32_t* adj_begin = a.adjacency_begin + roi.free_begin + r;
  if (adj_begin[0] != 0) return Status::bad_roi;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    if (adj_begin[k + 1] <= adj_begin[k]) return Status::bad_roi;  // every free vertex has neighbours
  const uint64_t adjacency_count = adj_begin[roi.free_count];
  if (at.adjacency + adjacency_count > c.adjacency_total) return Status::bad_roi;
  for (uint64_t e = 0; e < adjacency_count; ++e)
    if (a.adjacency[roi.adjacency_begin + e] >= roi.vertex_count) return Status::bad_roi;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e)
      if (a.adjacency[roi.adjacency_begin + e] == k) return Status::bad_roi;  // no self loops
  return Status::ok;
}

// Cholesky factor: CSC, a leading diagonal entry per column then strictly
// increasing rows below it, in range; finite values; pivots within the bounds a
// Laplacian factor obeys; L L^T = L_ff on random probes.
Status check_roi_factor(const Asset& a, const RoiRecord& roi, uint32_t r, const RoiCursor& at, uint64_t seed,
                        double* scratch) {
  const uint32_t* cols = a.factor_columns + roi.free_begin + r;
  if (cols[0] != 0) return Status::bad_factor;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    if (cols[k + 1] <= cols[k] || cols[k + 1] - cols[k] > roi.free_count - k) return Status::bad_factor;
  const uint64_t nnz = cols[roi.free_count];
  if (at.factor + nnz > a.counts->factor_nonzeros) return Status::bad_factor;
  const uint32_t* rows = a.factor_rows + roi.factor_begin;
  for (uint32_t k = 0; k < roi.free_count; ++k) {
    if (rows[cols[k]] != k) return Status::bad_factor;
    for (uint32_t e = cols[k] + 1; e < cols[k + 1]; ++e)
      if (rows[e] <= rows[e - 1] || rows[e] >= roi.free_count) return Status::bad_factor;
  }
  const bool values_ok =
      a.is_double
          ? all_finite<double>(static_cast<const double*>(a.factor_values) + roi.factor_begin, nnz, 1e4)
          : all_finite<float>(static_cast<const float*>(a.factor_values) + roi.factor_begin, nnz, 1e4f);
  if (!values_ok) return Status::bad_factor;
  double w_min = 1;
  const uint64_t adjacency_count = a.adjacency_begin[roi.free_begin + r + roi.free_count];
  const bool weights = a.is_double ? edge_weights_ok<double>(a, roi, adjacency_count, w_min)
                                   : edge_weights_ok<float>(a, roi, adjacency_count, w_min);
  if (!weights) return Status::bad_factor;
  const bool pivots = a.is_double ? pivots_within_bounds<double>(a, roi, r, w_min)
                                  : pivots_within_bounds<float>(a, roi, r, w_min);
  if (!pivots) return Status::bad_factor;
  const bool consistent = a.is_double ? factor_matches_laplacian<double>(a, roi, r, seed, scratch)
                                      : factor_matches_laplacian<float>(a, roi, r, seed, scratch);
  return consistent ? Status::ok : Status::bad_factor;
}

// Checks one ROI's tables (the Counts-level sizes were checked already) and
// advances the cursor past it.
Status check_roi(const Asset& a, uint32_t r, uint64_t seed, double* scratch, RoiCursor& at) {
  const RoiRecord& roi = a.rois[r];
  Status st = check_roi_slices(a, roi, at);
  if (st == Status::ok) st = check_roi_graph(a, roi, r, at);
  if (st == Status::ok) st = check_roi_factor(a, roi, r, at, seed, scratch);
  if (st != Status::ok) return st;
  const uint64_t weights = uint64_t(roi.free_count) * roi.handle_count;
  if (at.weight + weights > a.counts->weight_total) return Status::bad_roi;
  at.free += roi.free_count;
  at.region += roi.vertex_count;
  at.constraint += roi.vertex_count - roi.free_count;
  at.adjacency += a.adjacency_begin[roi.free_begin + r + roi.free_count];
  at.factor += a.factor_columns[roi.free_begin + r + roi.free_count];
  at.weight += weights;
  at.handle += roi.handle_count;
  return Status::ok;
}

// Per-vertex flags: kDirty (listed in DVTX), kMovable (a free or handle vertex of some ROI).
constexpr uint8_t kDirty = 1, kMovable = 2;

// Every face with a corner that can move must be dirty, and every corner of a
// dirty face a dirty vertex: otherwise a normal would be stale or read unset.
Status check_dirty_sets(const Asset& a, uint8_t* mark, size_t mark_bytes) {
  const Counts& c = *a.counts;
  if (mark_bytes < c.vertex_count) return Status::out_of_memory;
  std::memset(mark, 0, c.vertex_count);
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k) mark[a.dirty_vertices[k]] = kDirty;
  for (uint32_t r = 0; r < c.roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    const uint32_t* map = a.region_map + roi.region_begin;
    const uint32_t* source = a.constraint_source + roi.constraint_begin;
    for (uint32_t k = 0; k < roi.vertex_count; ++k) {
      if (k >= roi.free_count && source[k - roi.free_count] == format::kNoHandle) continue;
      if (!(mark[map[k]] & kDirty)) return Status::bad_mesh;  // a movable vertex is always a dirty corner
      if (mark[map[k]] & kMovable) return Status::bad_mesh;  // movable in two ROIs: two solves would write it
      mark[map[k]] |= kMovable;
    }
  }
  uint32_t next_dirty = 0;
  for (uint32_t f = 0; f < c.face_count; ++f) {
    const bool listed = next_dirty < c.dirty_face_count && a.dirty_faces[next_dirty] == f;
    next_dirty += listed;
    bool moves = false, corners_dirty = true;
    for (int i = 0; i < 3; ++i) {
      const uint8_t m = mark[a.render_map[a.render_faces[3 * size_t(f) + i]]];
      moves |= (m & kMovable) != 0;
      corners_dirty &= (m & kDirty) != 0;
    }
    if (moves != listed || (listed && !corners_dirty)) return Status::bad_mesh;
  }
  return Status::ok;
}

// Magic, byte order, version, sizes, fingerprint, file size, checksum.
Status check_header(const uint8_t* bytes, size_t size, format::Header& h) {
  using namespace format;
  if (size < sizeof(Header)) return Status::truncated;
  std::memcpy(&h, bytes, sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return Status::bad_magic;
  if (h.byte_order != kByteOrderMark)
    return h.byte_order == 0x04030201u ? Status::bad_byte_order : Status::bad_header;
  if (h.version != kVersion) return Status::unsupported_version;
  if (h.header_size != sizeof(Header) || h.index_size != 4 || (h.scalar_size != 4 && h.scalar_size != 8) ||
      h.flags != 0)
    return Status::bad_header;
  for (uint8_t b : h.reserved)
    if (b) return Status::bad_header;
  if (h.settings_fingerprint != settings_fingerprint(h.scalar_size, h.index_size)) return Status::bad_header;
  if (h.file_size > size) return Status::truncated;
  if (h.file_size < size) return Status::bad_header;  // trailing bytes: not what the baker wrote
  if (h.section_count < kRequiredSectionCount || h.section_count > kSectionCount)
    return Status::bad_section_table;
  if (sizeof(Header) + uint64_t(h.section_count) * sizeof(SectionEntry) > size) return Status::truncated;
  if (crc32(bytes + sizeof(Header), size - sizeof(Header)) != h.checksum) return Status::checksum_mismatch;
  return Status::ok;
}

// Section table -> one pointer per format::Section (by tag, via format::kSections),
// no overlaps, and every size exactly the table's size rule applied to the counts.
struct SectionMap {
  const uint8_t* at[format::kSectionCount] = {};
  uint64_t size[format::kSectionCount] = {};
};

Status map_sections(const uint8_t* bytes, size_t size, const format::Header& h, SectionMap& m,
                    const Counts*& counts) {
  using namespace format;
  const uint64_t table_end = sizeof(Header) + uint64_t(h.section_count) * sizeof(SectionEntry);
  for (uint32_t s = 0; s < h.section_count; ++s) {
    SectionEntry e;
    std::memcpy(&e, bytes + sizeof(Header) + s * sizeof(SectionEntry), sizeof e);
    if (e.alignment != kSectionAlignment || e.offset % kSectionAlignment || e.offset < table_end ||
        e.offset > size || e.size > size - e.offset)
      return Status::bad_section_table;
    const int slot = section_index(e.tag);
    if (slot < 0 || m.at[slot]) return Status::bad_section_table;  // unknown or duplicated
    m.at[slot] = bytes + e.offset;
    m.size[slot] = e.size;
  }
  // No two sections may overlap (checked pairwise; the count is fixed and small).
  for (uint32_t s = 0; s < kSectionCount; ++s)
    for (uint32_t t = s + 1; t < kSectionCount; ++t)
      if (m.at[s] < m.at[t] + m.size[t] && m.at[t] < m.at[s] + m.size[s] && m.size[s] && m.size[t])
        return Status::bad_section_table;

  const uint32_t counts_slot = uint32_t(Section::counts);
  if (m.size[counts_slot] != sizeof(Counts)) return Status::bad_section_table;
  counts = reinterpret_cast<const Counts*>(m.at[counts_slot]);
  const Counts& c = *counts;
  if (c.vertex_count == 0 || c.face_count == 0 || c.render_vertex_count < c.vertex_count)
    return Status::bad_header;
  if (c.dirty_face_count > c.face_count || c.dirty_vertex_count > c.vertex_count) return Status::bad_header;
  if (c.free_total > c.region_vertex_total || c.handle_count < c.roi_count) return Status::bad_header;
  // Every counted element takes at least one byte: larger counts are lies, and
  // rejecting them here keeps the size products from overflowing.
  if (c.adjacency_total > size || c.factor_nonzeros > size || c.weight_total > size)
    return Status::bad_section_table;
  for (const SectionSpec& spec : kSections) {
    const uint32_t slot = uint32_t(spec.id);
    if (!m.at[slot]) {
      if (spec.presence == Presence::required) return Status::bad_section_table;  // missing
      continue;                                                                   // absent feature
    }
    if (spec.count == Count::declared) {
      const uint64_t element = element_bytes(spec.element, h.scalar_size) * spec.per_item;
      if (m.size[slot] == 0 || m.size[slot] % element) return Status::bad_section_table;
    } else if (m.size[slot] != section_size(spec, c, h.scalar_size) ||
               (spec.presence == Presence::optional && m.size[slot] == 0)) {
      return Status::bad_section_table;  // an optional section is written only with content
    }
  }
  return Status::ok;
}

// The bytes of section S as T (void for scalar sections); the element size of T
// must be the one the format table gives S, so a wrong binding does not compile.
template <format::Section S, class T>
const T* view(const SectionMap& m) {
  constexpr format::Element e = format::spec(S).element;
  if constexpr (std::is_void_v<T>) {
    static_assert(e == format::Element::scalar, "void views are for scalar sections");
  } else {
    static_assert(e != format::Element::scalar && sizeof(T) == format::element_bytes(e, 0),
                  "element type differs from the format table");
  }
  return reinterpret_cast<const T*>(m.at[uint32_t(S)]);
}

void bind_sections(const SectionMap& m, Asset& a) {
  using format::Section;
  a.rest_positions = view<Section::rest_positions, void>(m);
  a.render_map = view<Section::render_map, uint32_t>(m);
  a.render_faces = view<Section::render_faces, uint32_t>(m);
  a.rois = view<Section::rois, RoiRecord>(m);
  a.handles = view<Section::handles, HandleRecord>(m);
  a.handle_vertices = view<Section::handle_vertices, uint32_t>(m);
  a.region_map = view<Section::region_map, uint32_t>(m);
  a.constraint_source = view<Section::constraint_source, uint32_t>(m);
  a.adjacency_begin = view<Section::adjacency_begin, uint32_t>(m);
  a.adjacency = view<Section::adjacency, uint32_t>(m);
  a.factor_columns = view<Section::factor_columns, uint32_t>(m);
  a.factor_rows = view<Section::factor_rows, uint32_t>(m);
  a.factor_values = view<Section::factor_values, void>(m);
  a.weights = view<Section::weights, void>(m);
  a.rest_normals = view<Section::rest_normals, float>(m);
  a.dirty_faces = view<Section::dirty_faces, uint32_t>(m);
  a.dirty_vertices = view<Section::dirty_vertices, uint32_t>(m);
  a.dirty_static = view<Section::dirty_static, float>(m);
  a.edge_weights = view<Section::edge_weights, void>(m);          // null when absent
  a.constrained_fans = view<Section::constrained_fans, void>(m);  // null when absent
}

// Rest data finite, render map and faces in range, dirty lists increasing, handle records.
Status check_mesh(const Asset& a) {
  const Counts& c = *a.counts;
  const bool finite = a.is_double ? all_finite<double>(a.rest_positions, 3ull * c.vertex_count)
                                  : all_finite<float>(a.rest_positions, 3ull * c.vertex_count);
  if (!finite) return Status::bad_mesh;
  for (uint32_t r = 0; r < c.render_vertex_count; ++r)
    if (a.render_map[r] >= c.vertex_count) return Status::bad_mesh;
  for (uint64_t k = 0; k < 3ull * c.face_count; ++k)
    if (a.render_faces[k] >= c.render_vertex_count) return Status::bad_mesh;
  if (!all_finite<float>(a.rest_normals, 3ull * c.vertex_count, 1.5f) ||
      !all_finite<float>(a.dirty_static, 3ull * c.dirty_vertex_count, 1e30f))
    return Status::bad_mesh;
  for (uint32_t k = 0; k < c.dirty_face_count; ++k)
    if (a.dirty_faces[k] >= c.face_count || (k && a.dirty_faces[k] <= a.dirty_faces[k - 1]))
      return Status::bad_mesh;
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k)
    if (a.dirty_vertices[k] >= c.vertex_count || (k && a.dirty_vertices[k] <= a.dirty_vertices[k - 1]))
      return Status::bad_mesh;

  uint64_t handle_vertices_seen = 0;
  for (uint32_t k = 0; k < c.handle_count; ++k) {
    const HandleRecord& hr = a.handles[k];
    if (!name_ok(hr.name) || hr.roi >= c.roi_count || hr.vertex_count == 0 ||
        hr.vertex_begin != handle_vertices_seen || hr.reserved || hr.reserved1)
      return Status::bad_roi;
    for (double p : hr.pivot)
      if (!(std::fabs(p) <= 1e15)) return Status::bad_roi;
    handle_vertices_seen += hr.vertex_count;
    if (handle_vertices_seen > c.handle_vertex_total) return Status::bad_roi;
  }
  if (handle_vertices_seen != c.handle_vertex_total) return Status::bad_roi;
  for (uint32_t k = 0; k < c.handle_vertex_total; ++k)
    if (a.handle_vertices[k] >= c.vertex_count) return Status::bad_roi;
  return Status::ok;
}

// ---- Render attributes (optional sections) ----

// UV sets: a whole number of sets of 2 floats per render vertex, at most
// kMaxUvSets, every value finite and below 1e7 in magnitude.
Status check_render_uvs(Asset& a, const SectionMap& m) {
  const uint32_t slot = uint32_t(format::Section::render_uvs);
  if (!m.at[slot]) return Status::ok;
  const uint64_t per_set = 8ull * a.counts->render_vertex_count;
  if (m.size[slot] % per_set || m.size[slot] / per_set > format::kMaxUvSets) return Status::bad_section_table;
  a.uv_set_count = uint32_t(m.size[slot] / per_set);
  a.render_uvs = reinterpret_cast<const float*>(m.at[slot]);
  return all_finite<float>(a.render_uvs, 2ull * a.counts->render_vertex_count * a.uv_set_count, 1e7f)
             ? Status::ok
             : Status::bad_mesh;
}

// Rest tangents: unit xyz (within 1e-3) and w exactly +1 or -1.
Status check_rest_tangents(Asset& a, const SectionMap& m) {
  const uint32_t slot = uint32_t(format::Section::rest_tangents);
  if (!m.at[slot]) return Status::ok;
  const float* t = reinterpret_cast<const float*>(m.at[slot]);
  for (uint32_t r = 0; r < a.counts->render_vertex_count; ++r, t += 4) {
    const float len2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    if (!(std::fabs(len2 - 1.0f) <= 2e-3f) || (t[3] != 1.0f && t[3] != -1.0f)) return Status::bad_mesh;
  }
  a.rest_tangents = reinterpret_cast<const float*>(m.at[slot]);
  return Status::ok;
}

// Normal groups: the size the header implies; every render vertex's group in
// range, every group used and within one welded vertex; rest normals finite and
// at most unit; dirty groups increasing and in range, and every group with a
// corner in a dirty face among them (else its normal would be stale or left
// unnormalized); static sums finite. `alloc` gives the scratch (4 bytes per group).
Status check_normal_groups(Asset& a, const SectionMap& m, const Allocator& alloc) {
  const uint32_t slot = uint32_t(format::Section::normal_groups);
  if (!m.at[slot]) return Status::ok;
  const Counts& c = *a.counts;
  format::NormalGroupsHeader h;
  if (m.size[slot] < sizeof h) return Status::bad_section_table;
  std::memcpy(&h, m.at[slot], sizeof h);
  for (uint32_t r : h.reserved)
    if (r) return Status::bad_mesh;
  if (h.group_count == 0 || h.group_count > c.render_vertex_count || h.dirty_group_count > h.group_count)
    return Status::bad_mesh;
  const uint64_t expected =
      sizeof h + 4ull * c.render_vertex_count + 12ull * h.group_count + 16ull * h.dirty_group_count;
  if (m.size[slot] != expected) return Status::bad_section_table;
  const uint32_t* group = reinterpret_cast<const uint32_t*>(m.at[slot] + sizeof h);
  const float* rest = reinterpret_cast<const float*>(group + c.render_vertex_count);
  const uint32_t* dirty = reinterpret_cast<const uint32_t*>(rest + 3ull * h.group_count);
  const float* fixed_sum = reinterpret_cast<const float*>(dirty + h.dirty_group_count);
  if (!all_finite<float>(rest, 3ull * h.group_count, 1.5f) ||
      !all_finite<float>(fixed_sum, 3ull * h.dirty_group_count, 1e30f))
    return Status::bad_mesh;
  for (uint32_t k = 0; k < h.dirty_group_count; ++k)
    if (dirty[k] >= h.group_count || (k && dirty[k] <= dirty[k - 1])) return Status::bad_mesh;
  constexpr uint32_t kUnseen =
      0xFFFFFFFFu;  // the render map is checked to be below vertex_count <= 0xFFFFFFF0
  uint32_t* owner = static_cast<uint32_t*>(alloc.allocate(4 * size_t(h.group_count), 64, alloc.user));
  if (!owner) return Status::out_of_memory;
  Status st = Status::ok;
  for (uint32_t g = 0; g < h.group_count; ++g) owner[g] = kUnseen;
  for (uint32_t r = 0; r < c.render_vertex_count && st == Status::ok; ++r) {
    const uint32_t g = group[r];
    if (g >= h.group_count)
      st = Status::bad_mesh;
    else if (owner[g] == kUnseen)
      owner[g] = a.render_map[r];
    else if (owner[g] != a.render_map[r])
      st = Status::bad_mesh;  // a group spans two welded vertices
  }
  for (uint32_t g = 0; g < h.group_count && st == Status::ok; ++g)
    if (owner[g] == kUnseen) st = Status::bad_mesh;  // an empty group
  // The scratch again, as dirty marks: 0 clean, 1 listed.
  if (st == Status::ok) {
    for (uint32_t g = 0; g < h.group_count; ++g) owner[g] = 0;
    for (uint32_t k = 0; k < h.dirty_group_count; ++k) owner[dirty[k]] = 1;
    for (uint32_t d = 0; d < c.dirty_face_count && st == Status::ok; ++d)
      for (int i = 0; i < 3; ++i)
        if (!owner[group[a.render_faces[3 * size_t(a.dirty_faces[d]) + i]]]) st = Status::bad_mesh;
  }
  alloc.deallocate(owner, alloc.user);
  if (st != Status::ok) return st;
  a.group_count = h.group_count;
  a.dirty_group_count = h.dirty_group_count;
  a.normal_group = group;
  a.group_rest_normals = rest;
  a.dirty_groups = dirty;
  a.group_static = fixed_sum;
  return Status::ok;
}

// The bake's inputs (INPT): the size its header implies, 1..kMaxInputs records,
// reserved fields zero, known roles, names NUL-terminated and non-empty, and the
// header's digest the one its records and settings digest give.
Status check_inputs(Asset& a, const SectionMap& m) {
  using namespace format;
  const uint32_t slot = uint32_t(Section::inputs);
  if (!m.at[slot]) return Status::ok;
  if (m.size[slot] < sizeof(InputsHeader)) return Status::bad_section_table;
  const auto* h = reinterpret_cast<const InputsHeader*>(m.at[slot]);
  if (h->input_count == 0 || h->input_count > kMaxInputs ||
      m.size[slot] != sizeof(InputsHeader) + uint64_t(h->input_count) * sizeof(InputRecord))
    return Status::bad_section_table;
  if (h->reserved0) return Status::bad_header;
  for (uint64_t r : h->reserved)
    if (r) return Status::bad_header;
  const auto* records = reinterpret_cast<const InputRecord*>(m.at[slot] + sizeof(InputsHeader));
  for (uint32_t k = 0; k < h->input_count; ++k) {
    const InputRecord& r = records[k];
    if (!name_ok(r.name) || r.reserved0 || r.reserved1 || r.role < uint32_t(InputRole::mesh) ||
        r.role > uint32_t(InputRole::selection))
      return Status::bad_header;
  }
  if (inputs_digest(h->settings_digest, records, h->input_count) != h->digest) return Status::bad_header;
  a.inputs_header = h;
  a.inputs = records;
  return Status::ok;
}

Status check_render_attributes(Asset& a, const SectionMap& m, const Allocator& alloc) {
  Status st = check_render_uvs(a, m);
  if (st == Status::ok) st = check_rest_tangents(a, m);
  if (st == Status::ok) st = check_normal_groups(a, m, alloc);
  return st;
}

// A seed the asset cannot predict: a process-wide counter, the buffer's address
// and the clock, mixed (splitmix64). Not cryptographic; it only has to make the
// probe vectors unknowable when the file was written.
uint64_t probe_seed(const void* bytes) {
  static std::atomic<uint64_t> counter{0};
  uint64_t x = counter.fetch_add(1, std::memory_order_relaxed) * 0x9E3779B97F4A7C15ull;
  x ^= uint64_t(reinterpret_cast<uintptr_t>(bytes));
  x ^= uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()) * 0xD1B54A32D192ED03ull;
  x ^= x >> 30, x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27, x *= 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The constrained vertices' rest fan covariances (CFAN; parse_asset() requires EWGT beside
// it, which the refinement of weighted bakes reads too): every entry finite and at most
// 1e30, each diagonal entry >= 0 (a sum of w e e^T with w > 0).
template <class T>
Status check_constrained_fans(const Asset& a) {
  if (!a.constrained_fans) return Status::ok;  // (its EWGT companion is checked in parse_asset())
  const T* k = static_cast<const T*>(a.constrained_fans);
  const uint64_t n = uint64_t(a.counts->region_vertex_total) - a.counts->free_total;
  for (uint64_t c = 0; c < n; ++c, k += 6) {
    for (int i = 0; i < 6; ++i)
      if (!(std::fabs(k[i]) <= T(1e30))) return Status::bad_roi;
    if (!(k[0] >= 0) || !(k[3] >= 0) || !(k[5] >= 0)) return Status::bad_roi;
  }
  return Status::ok;
}

// Every ROI (checked in order with a cursor), the dirty sets, then the totals must be used up exactly.
Status check_rois(Asset& a, const Allocator& alloc, uint64_t seed) {
  const Counts& c = *a.counts;
  a.max_region_vertices = 0;
  uint32_t max_free = 0;
  for (uint32_t r = 0; r < c.roi_count; ++r) max_free = std::max(max_free, a.rois[r].free_count);
  if (max_free > c.free_total) return Status::bad_roi;
  // Scratch for the factor probes and the dirty marks, freed before returning
  // (the asset itself stays one allocation).
  const size_t scratch_bytes =
      std::max(3 * sizeof(double) * (size_t(max_free) + 1), size_t(c.vertex_count) + 64);
  double* scratch = static_cast<double*>(alloc.allocate(scratch_bytes, 64, alloc.user));
  if (!scratch) return Status::out_of_memory;
  RoiCursor at;
  Status st = Status::ok;
  for (uint32_t r = 0; r < c.roi_count && st == Status::ok; ++r) {
    st = check_roi(a, r, seed + r, scratch, at);
    a.max_region_vertices = std::max(a.max_region_vertices, a.rois[r].vertex_count);
  }
  if (st == Status::ok) st = check_dirty_sets(a, reinterpret_cast<uint8_t*>(scratch), scratch_bytes);
  alloc.deallocate(scratch, alloc.user);
  if (st != Status::ok) return st;
  if (at.free != c.free_total || at.region != c.region_vertex_total || at.adjacency != c.adjacency_total ||
      at.factor != c.factor_nonzeros || at.weight != c.weight_total || at.handle != c.handle_count)
    return Status::bad_roi;
  const bool weights_in_range = a.is_double ? weights_ok<double>(a.weights, c.weight_total)
                                            : weights_ok<float>(a.weights, c.weight_total);
  return weights_in_range ? Status::ok : Status::bad_roi;
}

}  // namespace

// Validates `bytes` (aligned copy of the file) and fills the pointers of `a`.
Status parse_asset(const uint8_t* bytes, size_t size, Asset& a, const Allocator& alloc) {
  format::Header h;
  Status st = check_header(bytes, size, h);
  if (st != Status::ok) return st;
  a.is_double = h.scalar_size == 8;
  SectionMap sections;
  st = map_sections(bytes, size, h, sections, a.counts);
  if (st != Status::ok) return st;
  bind_sections(sections, a);
  if (a.constrained_fans && !a.edge_weights) return Status::bad_section_table;  // CFAN only beside EWGT
  st = check_mesh(a);
  if (st != Status::ok) return st;
  st = check_rois(a, alloc, probe_seed(bytes));
  if (st != Status::ok) return st;
  st = a.is_double ? check_constrained_fans<double>(a) : check_constrained_fans<float>(a);
  if (st != Status::ok) return st;
  using format::Section;
  st = check_skeleton(a, sections.at[uint32_t(Section::skeleton)], sections.size[uint32_t(Section::skeleton)],
                      sections.at[uint32_t(Section::skin_weights)],
                      sections.size[uint32_t(Section::skin_weights)]);
  if (st != Status::ok) return st;
  st = check_bind_pose(a, sections.at[uint32_t(Section::bind_pose)],
                       sections.size[uint32_t(Section::bind_pose)]);
  if (st != Status::ok) return st;
  st = check_twist(a, sections.at[uint32_t(Section::twist)], sections.size[uint32_t(Section::twist)], alloc);
  if (st != Status::ok) return st;
  st = check_animations(a, sections.at[uint32_t(Section::animations)],
                        sections.size[uint32_t(Section::animations)]);
  if (st != Status::ok) return st;
  st = check_render_attributes(a, sections, alloc);
  if (st != Status::ok) return st;
  return check_inputs(a, sections);
}

// The COUNTS section that the (unchecked) file names, all zero when it names none
// readable; parse_asset() validates everything afterwards.
Counts peek_counts(const uint8_t* data, size_t size, const format::Header& h) {
  Counts c{};
  if (size < sizeof(format::Header) || (h.scalar_size != 4 && h.scalar_size != 8) ||
      h.section_count > format::kSectionCount)
    return c;
  if (sizeof(format::Header) + uint64_t(h.section_count) * sizeof(format::SectionEntry) > size) return c;
  for (uint32_t s = 0; s < h.section_count; ++s) {
    format::SectionEntry e;
    std::memcpy(&e, data + sizeof(format::Header) + s * sizeof e, sizeof e);
    if (e.tag != format::kCounts || e.size != sizeof(Counts) || e.offset > size || e.size > size - e.offset)
      continue;
    std::memcpy(&c, data + e.offset, sizeof c);
    return c;
  }
  return c;
}

}  // namespace lrc
