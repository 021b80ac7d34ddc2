// load_asset(): checks every byte before anything may use it (docs/format.md).
// Order: header, section table, checksum, counts, then each table's indices and
// the factor's structure. A checksum-valid but inconsistent file is still rejected.
#include "asset_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>

namespace lrc {

namespace {

using format::Counts;
using format::HandleRecord;
using format::RoiRecord;

void* default_allocate(size_t size, size_t alignment, void*) {
  return ::operator new(size, std::align_val_t(alignment), std::nothrow);
}
void default_deallocate(void* p, void*) { ::operator delete(p, std::align_val_t(64)); }

Allocator resolve(const Allocator* a) {
  if (a && a->allocate && a->deallocate) return *a;
  Allocator d;
  d.allocate = default_allocate;
  d.deallocate = default_deallocate;
  return d;
}

constexpr size_t align_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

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
// without bound. Checking L L^T = L_ff exactly costs a factorization; a
// deterministic probe vector v with L (L^T v) == L_ff v catches an inconsistent
// factor at O(nonzeros). `scratch` holds 3 * free_count doubles.
template <class T>
bool factor_matches_laplacian(const Asset& a, const RoiRecord& roi, uint32_t roi_index, double* scratch) {
  const uint32_t n = roi.free_count;
  const uint32_t* cols = a.factor_columns + roi.free_begin + roi_index;
  const uint32_t* rows = a.factor_rows + roi.factor_begin;
  const T* vals = static_cast<const T*>(a.factor_values) + roi.factor_begin;
  const uint32_t* adj_begin = a.adjacency_begin + roi.free_begin + roi_index;
  const uint32_t* adj = a.adjacency + roi.adjacency_begin;
  double* v = scratch;
  double* w = scratch + n;
  double* u = scratch + 2 * size_t(n);
  uint32_t state = 0x9E3779B9u;
  for (uint32_t k = 0; k < n; ++k) {
    state = state * 1664525u + 1013904223u;
    v[k] = 0.5 + double(state >> 8) / double(1u << 24);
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
    const uint32_t degree = adj_begin[k + 1] - adj_begin[k];
    double lv = double(degree) * v[k];
    for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e)
      if (adj[e] < n) lv -= v[adj[e]];
    // Rounding of a float factor perturbs each product by ~1e-7 * degree.
    const double tolerance = (sizeof(T) == 4 ? 1e-4 : 1e-10) * (2.0 * degree + 1.0);
    if (!(std::fabs(u[k] - lv) <= tolerance)) return false;
  }
  return true;
}

template <class T>
bool weights_ok(const void* data, uint64_t count) {
  const T* p = static_cast<const T*>(data);
  for (uint64_t i = 0; i < count; ++i)  // harmonic weights lie in [0, 1] (maximum principle)
    if (!(p[i] >= T(-1e-4) && p[i] <= T(1 + 1e-4))) return false;
  return true;
}

template <class T>
bool factor_diagonal_positive(const Asset& a, const RoiRecord& roi, uint32_t roi_index) {
  const uint32_t* cols = a.factor_columns + roi.free_begin + roi_index;
  const T* values = static_cast<const T*>(a.factor_values) + roi.factor_begin;
  for (uint32_t c = 0; c < roi.free_count; ++c)
    if (!(values[cols[c]] > T(0))) return false;
  return true;
}

// Checks one ROI's tables; the Counts-level sizes were checked already.
Status check_roi(const Asset& a, uint32_t r, double* scratch, uint64_t& free_seen, uint64_t& region_seen, uint64_t& constraint_seen,
                 uint64_t& adjacency_seen, uint64_t& factor_seen, uint64_t& weight_seen, uint32_t& handle_seen) {
  const Counts& c = *a.counts;
  const RoiRecord& roi = a.rois[r];
  if (!name_ok(roi.name) || roi.reserved0 || roi.reserved1) return Status::bad_roi;
  if (roi.free_count == 0 || roi.free_count > roi.vertex_count) return Status::bad_roi;
  // Tables are laid out ROI after ROI: every begin must continue the previous ROI.
  if (roi.region_begin != region_seen || roi.free_begin != free_seen || roi.constraint_begin != constraint_seen ||
      roi.adjacency_begin != adjacency_seen || roi.factor_begin != factor_seen || roi.weight_begin != weight_seen ||
      roi.handle_begin != handle_seen)
    return Status::bad_roi;
  const uint64_t constrained = roi.vertex_count - roi.free_count;
  if (region_seen + roi.vertex_count > c.region_vertex_total || free_seen + roi.free_count > c.free_total ||
      handle_seen + uint64_t(roi.handle_count) > c.handle_count || constraint_seen + constrained > c.region_vertex_total - c.free_total)
    return Status::bad_roi;
  if (roi.handle_count == 0 || constrained == 0) return Status::bad_roi;

  for (uint32_t k = 0; k < roi.vertex_count; ++k)
    if (a.region_map[roi.region_begin + k] >= c.vertex_count) return Status::bad_roi;
  for (uint64_t k = 0; k < constrained; ++k) {
    const uint32_t s = a.constraint_source[roi.constraint_begin + k];
    if (s != format::kNoHandle && (s < roi.handle_begin || s >= roi.handle_begin + roi.handle_count)) return Status::bad_roi;
  }
  for (uint32_t h = roi.handle_begin; h < roi.handle_begin + roi.handle_count; ++h)
    if (a.handles[h].roi != r) return Status::bad_roi;

  // Adjacency (CSR over the free vertices, ROI-local neighbour indices).
  const uint32_t* adj_begin = a.adjacency_begin + roi.free_begin + r;
  if (adj_begin[0] != 0) return Status::bad_roi;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    if (adj_begin[k + 1] <= adj_begin[k]) return Status::bad_roi;  // every free vertex has neighbours
  const uint64_t adjacency_count = adj_begin[roi.free_count];
  if (adjacency_seen + adjacency_count > c.adjacency_total) return Status::bad_roi;
  for (uint64_t e = 0; e < adjacency_count; ++e)
    if (a.adjacency[roi.adjacency_begin + e] >= roi.vertex_count) return Status::bad_roi;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e)
      if (a.adjacency[roi.adjacency_begin + e] == k) return Status::bad_roi;  // no self loops

  // Cholesky factor: CSC, strictly lower triangular below a leading diagonal entry
  // per column, row indices strictly increasing and in range, positive diagonal.
  const uint32_t* cols = a.factor_columns + roi.free_begin + r;
  if (cols[0] != 0) return Status::bad_factor;
  for (uint32_t k = 0; k < roi.free_count; ++k)
    if (cols[k + 1] <= cols[k] || cols[k + 1] - cols[k] > roi.free_count - k) return Status::bad_factor;
  const uint64_t nnz = cols[roi.free_count];
  if (factor_seen + nnz > c.factor_nonzeros) return Status::bad_factor;
  const uint32_t* rows = a.factor_rows + roi.factor_begin;
  for (uint32_t k = 0; k < roi.free_count; ++k) {
    if (rows[cols[k]] != k) return Status::bad_factor;
    for (uint32_t e = cols[k] + 1; e < cols[k + 1]; ++e)
      if (rows[e] <= rows[e - 1] || rows[e] >= roi.free_count) return Status::bad_factor;
  }
  const bool diag_ok = a.is_double ? factor_diagonal_positive<double>(a, roi, r) : factor_diagonal_positive<float>(a, roi, r);
  if (!diag_ok) return Status::bad_factor;
  const bool values_ok = a.is_double ? all_finite<double>(static_cast<const double*>(a.factor_values) + roi.factor_begin, nnz, 1e4)
                                     : all_finite<float>(static_cast<const float*>(a.factor_values) + roi.factor_begin, nnz, 1e4f);
  if (!values_ok) return Status::bad_factor;
  const bool consistent = a.is_double ? factor_matches_laplacian<double>(a, roi, r, scratch) : factor_matches_laplacian<float>(a, roi, r, scratch);
  if (!consistent) return Status::bad_factor;

  const uint64_t weights = uint64_t(roi.free_count) * roi.handle_count;
  if (weight_seen + weights > c.weight_total) return Status::bad_roi;

  free_seen += roi.free_count;
  region_seen += roi.vertex_count;
  constraint_seen += constrained;
  adjacency_seen += adjacency_count;
  factor_seen += nnz;
  weight_seen += weights;
  handle_seen += roi.handle_count;
  return Status::ok;
}

// Marks per vertex: 1 movable (free or handle vertex of some ROI), 2 dirty vertex.
Status check_dirty_sets(const Asset& a, uint8_t* mark, size_t mark_bytes) {
  const Counts& c = *a.counts;
  if (mark_bytes < c.vertex_count) return Status::out_of_memory;
  std::memset(mark, 0, c.vertex_count);
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k) mark[a.dirty_vertices[k]] = 2;
  for (uint32_t r = 0; r < c.roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    const uint32_t* map = a.region_map + roi.region_begin;
    const uint32_t* source = a.constraint_source + roi.constraint_begin;
    for (uint32_t k = 0; k < roi.vertex_count; ++k) {
      const bool movable = k < roi.free_count || source[k - roi.free_count] != format::kNoHandle;
      if (movable && mark[map[k]] != 2) return Status::bad_mesh;  // a movable vertex is always a dirty corner
      if (movable) mark[map[k]] = 3;
    }
  }
  uint32_t next_dirty = 0;
  for (uint32_t f = 0; f < c.face_count; ++f) {
    const bool listed = next_dirty < c.dirty_face_count && a.dirty_faces[next_dirty] == f;
    next_dirty += listed;
    bool moves = false, corners_dirty = true;
    for (int i = 0; i < 3; ++i) {
      const uint8_t m = mark[a.render_map[a.render_faces[3 * size_t(f) + i]]];
      moves |= m == 3;
      corners_dirty &= m >= 2;
    }
    if (moves != listed || (listed && !corners_dirty)) return Status::bad_mesh;
  }
  return Status::ok;
}

// Validates `bytes` (aligned copy of the file) and fills the pointers of `a`.
Status parse(const uint8_t* bytes, size_t size, Asset& a, const Allocator& alloc) {
  using namespace format;
  if (size < sizeof(Header)) return Status::truncated;
  Header h;
  std::memcpy(&h, bytes, sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return Status::bad_magic;
  if (h.byte_order != kByteOrderMark) return h.byte_order == 0x04030201u ? Status::bad_byte_order : Status::bad_header;
  if (h.version != kVersion) return Status::unsupported_version;
  if (h.header_size != sizeof(Header) || h.index_size != 4 || (h.scalar_size != 4 && h.scalar_size != 8) || h.flags != 0)
    return Status::bad_header;
  for (uint8_t b : h.reserved)
    if (b) return Status::bad_header;
  if (h.settings_fingerprint != settings_fingerprint(h.scalar_size, h.index_size)) return Status::bad_header;
  if (h.file_size > size) return Status::truncated;
  if (h.file_size < size) return Status::bad_header;  // trailing bytes: not what the baker wrote
  if (h.section_count != kSectionCount) return Status::bad_section_table;
  const uint64_t table_end = sizeof(Header) + uint64_t(h.section_count) * sizeof(SectionEntry);
  if (table_end > size) return Status::truncated;
  if (crc32(bytes + sizeof(Header), size - sizeof(Header)) != h.checksum) return Status::checksum_mismatch;
  a.is_double = h.scalar_size == 8;
  const size_t scalar = h.scalar_size;

  const uint32_t tags[kSectionCount] = {kCounts, kRestPositions, kRenderMap, kRenderFaces, kRois,
                                        kHandles, kHandleVertices, kRegionMap, kConstraintSource, kAdjacencyBegin,
                                        kAdjacency, kFactorColumns, kFactorRows, kFactorValues, kWeights,
                                        kRestNormals, kDirtyFaces, kDirtyVertices, kDirtyStatic};
  const uint8_t* section[kSectionCount] = {};
  uint64_t section_size[kSectionCount] = {};
  for (uint32_t s = 0; s < h.section_count; ++s) {
    SectionEntry e;
    std::memcpy(&e, bytes + sizeof(Header) + s * sizeof(SectionEntry), sizeof e);
    if (e.alignment != kSectionAlignment || e.offset % kSectionAlignment || e.offset < table_end ||
        e.offset > size || e.size > size - e.offset)
      return Status::bad_section_table;
    int slot = -1;
    for (uint32_t t = 0; t < kSectionCount; ++t)
      if (tags[t] == e.tag) slot = int(t);
    if (slot < 0 || section[slot]) return Status::bad_section_table;  // unknown or duplicated
    section[slot] = bytes + e.offset;
    section_size[slot] = e.size;
  }
  // No two sections may overlap (sections are checked pairwise; the count is fixed and small).
  for (uint32_t s = 0; s < kSectionCount; ++s)
    for (uint32_t t = s + 1; t < kSectionCount; ++t) {
      const uint8_t *a0 = section[s], *b0 = section[t];
      if (a0 < b0 + section_size[t] && b0 < a0 + section_size[s] && section_size[s] && section_size[t])
        return Status::bad_section_table;
    }

  if (section_size[0] != sizeof(Counts)) return Status::bad_section_table;
  a.counts = reinterpret_cast<const Counts*>(section[0]);
  const Counts& c = *a.counts;
  if (c.vertex_count == 0 || c.face_count == 0 || c.render_vertex_count < c.vertex_count) return Status::bad_header;
  if (c.dirty_face_count > c.face_count || c.dirty_vertex_count > c.vertex_count) return Status::bad_header;
  if (c.free_total > c.region_vertex_total || c.handle_count < c.roi_count) return Status::bad_header;
  // Every counted element takes at least one byte: larger counts are lies, and
  // rejecting them here keeps the size products below from overflowing.
  if (c.adjacency_total > size || c.factor_nonzeros > size || c.weight_total > size) return Status::bad_section_table;
  // Each section's size follows exactly from the counts.
  const uint64_t expected[kSectionCount] = {
      sizeof(Counts),
      3ull * c.vertex_count * scalar,
      4ull * c.render_vertex_count,
      12ull * c.face_count,
      uint64_t(sizeof(RoiRecord)) * c.roi_count,
      uint64_t(sizeof(HandleRecord)) * c.handle_count,
      4ull * c.handle_vertex_total,
      4ull * c.region_vertex_total,
      4ull * (uint64_t(c.region_vertex_total) - c.free_total),
      4ull * (uint64_t(c.free_total) + c.roi_count),
      4ull * c.adjacency_total,
      4ull * (uint64_t(c.free_total) + c.roi_count),
      4ull * c.factor_nonzeros,
      c.factor_nonzeros * scalar,
      c.weight_total * scalar,
      12ull * c.vertex_count,
      4ull * c.dirty_face_count,
      4ull * c.dirty_vertex_count,
      12ull * c.dirty_vertex_count,
  };
  for (uint32_t s = 0; s < kSectionCount; ++s)
    if (section_size[s] != expected[s]) return Status::bad_section_table;

  a.rest_positions = section[1];
  a.render_map = reinterpret_cast<const uint32_t*>(section[2]);
  a.render_faces = reinterpret_cast<const uint32_t*>(section[3]);
  a.rois = reinterpret_cast<const RoiRecord*>(section[4]);
  a.handles = reinterpret_cast<const HandleRecord*>(section[5]);
  a.handle_vertices = reinterpret_cast<const uint32_t*>(section[6]);
  a.region_map = reinterpret_cast<const uint32_t*>(section[7]);
  a.constraint_source = reinterpret_cast<const uint32_t*>(section[8]);
  a.adjacency_begin = reinterpret_cast<const uint32_t*>(section[9]);
  a.adjacency = reinterpret_cast<const uint32_t*>(section[10]);
  a.factor_columns = reinterpret_cast<const uint32_t*>(section[11]);
  a.factor_rows = reinterpret_cast<const uint32_t*>(section[12]);
  a.factor_values = section[13];
  a.weights = section[14];
  a.rest_normals = reinterpret_cast<const float*>(section[15]);
  a.dirty_faces = reinterpret_cast<const uint32_t*>(section[16]);
  a.dirty_vertices = reinterpret_cast<const uint32_t*>(section[17]);
  a.dirty_static = reinterpret_cast<const float*>(section[18]);

  // Mesh data.
  const bool finite = a.is_double ? all_finite<double>(a.rest_positions, 3ull * c.vertex_count)
                                  : all_finite<float>(a.rest_positions, 3ull * c.vertex_count);
  if (!finite) return Status::bad_mesh;
  for (uint32_t r = 0; r < c.render_vertex_count; ++r)
    if (a.render_map[r] >= c.vertex_count) return Status::bad_mesh;
  for (uint64_t k = 0; k < 3ull * c.face_count; ++k)
    if (a.render_faces[k] >= c.render_vertex_count) return Status::bad_mesh;
  if (!all_finite<float>(a.rest_normals, 3ull * c.vertex_count, 1.5f) || !all_finite<float>(a.dirty_static, 3ull * c.dirty_vertex_count, 1e30f))
    return Status::bad_mesh;
  for (uint32_t k = 0; k < c.dirty_face_count; ++k)
    if (a.dirty_faces[k] >= c.face_count || (k && a.dirty_faces[k] <= a.dirty_faces[k - 1])) return Status::bad_mesh;
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k)
    if (a.dirty_vertices[k] >= c.vertex_count || (k && a.dirty_vertices[k] <= a.dirty_vertices[k - 1])) return Status::bad_mesh;

  // Handles.
  uint64_t handle_vertices_seen = 0;
  for (uint32_t k = 0; k < c.handle_count; ++k) {
    const HandleRecord& hr = a.handles[k];
    if (!name_ok(hr.name) || hr.roi >= c.roi_count || hr.vertex_count == 0 || hr.vertex_begin != handle_vertices_seen ||
        hr.reserved || hr.reserved1)
      return Status::bad_roi;
    for (double p : hr.pivot)
      if (!(std::fabs(p) <= 1e15)) return Status::bad_roi;
    handle_vertices_seen += hr.vertex_count;
    if (handle_vertices_seen > c.handle_vertex_total) return Status::bad_roi;
  }
  if (handle_vertices_seen != c.handle_vertex_total) return Status::bad_roi;
  for (uint32_t k = 0; k < c.handle_vertex_total; ++k)
    if (a.handle_vertices[k] >= c.vertex_count) return Status::bad_roi;

  // ROIs, then totals must be used up exactly.
  uint64_t free_seen = 0, region_seen = 0, constraint_seen = 0, adjacency_seen = 0, factor_seen = 0, weight_seen = 0;
  uint32_t handle_seen = 0;
  a.max_region_vertices = 0;
  uint32_t max_free = 0;
  for (uint32_t r = 0; r < c.roi_count; ++r) max_free = a.rois[r].free_count > max_free ? a.rois[r].free_count : max_free;
  if (max_free > c.free_total) return Status::bad_roi;
  // Scratch for the factor probe, freed before returning (the asset itself stays one allocation).
  const size_t scratch_bytes = std::max(3 * sizeof(double) * (size_t(max_free) + 1), size_t(c.vertex_count) + 64);
  double* scratch = static_cast<double*>(alloc.allocate(scratch_bytes, 64, alloc.user));
  if (!scratch) return Status::out_of_memory;
  for (uint32_t r = 0; r < c.roi_count; ++r) {
    const Status st = check_roi(a, r, scratch, free_seen, region_seen, constraint_seen, adjacency_seen, factor_seen, weight_seen, handle_seen);
    if (st != Status::ok) {
      alloc.deallocate(scratch, alloc.user);
      return st;
    }
    if (a.rois[r].vertex_count > a.max_region_vertices) a.max_region_vertices = a.rois[r].vertex_count;
  }
  // Every face with a corner that can move must be dirty, and every corner of a
  // dirty face a dirty vertex: otherwise a normal would be stale or read unset.
  const Status dirty = check_dirty_sets(a, reinterpret_cast<uint8_t*>(scratch), scratch_bytes);
  alloc.deallocate(scratch, alloc.user);
  if (dirty != Status::ok) return dirty;
  if (free_seen != c.free_total || region_seen != c.region_vertex_total || adjacency_seen != c.adjacency_total ||
      factor_seen != c.factor_nonzeros || weight_seen != c.weight_total || handle_seen != c.handle_count)
    return Status::bad_roi;
  const bool weights_in_range = a.is_double ? weights_ok<double>(a.weights, c.weight_total) : weights_ok<float>(a.weights, c.weight_total);
  if (!weights_in_range) return Status::bad_roi;
  return Status::ok;
}

}  // namespace

Status load_asset(const void* data, size_t size, Asset** out, const Allocator* allocator) {
  if (!out) return Status::invalid_argument;
  *out = nullptr;
  if (!data || size == 0) return Status::invalid_argument;
  if (size > (size_t(1) << 40)) return Status::bad_header;
  const Allocator alloc = resolve(allocator);

  // One allocation: [Asset | file bytes | float rest positions (double assets)].
  const size_t head = align_up(sizeof(Asset), 64);
  const size_t file_part = align_up(size, 64);
  // The float copy's size is only known after parsing; reserve for the worst case
  // a valid file of this size can need (3 floats per 24 bytes of double positions).
  const size_t extra = align_up(size / 2 + 64, 64);
  const size_t total = head + file_part + extra;
  void* block = alloc.allocate(total, 64, alloc.user);
  if (!block) return Status::out_of_memory;
  uint8_t* base = static_cast<uint8_t*>(block);
  uint8_t* bytes = base + head;
  std::memcpy(bytes, data, size);

  Asset* a = new (base) Asset();
  a->allocator = alloc;
  a->allocation = block;
  a->allocation_size = total;
  const Status st = parse(bytes, size, *a, alloc);
  if (st != Status::ok) {
    a->~Asset();
    alloc.deallocate(block, alloc.user);
    return st;
  }
  if (a->is_double) {
    float* f = reinterpret_cast<float*>(bytes + file_part);
    const double* d = static_cast<const double*>(a->rest_positions);
    for (uint64_t k = 0; k < 3ull * a->counts->vertex_count; ++k) f[k] = static_cast<float>(d[k]);
    a->rest_positions_f32 = f;
  } else {
    a->rest_positions_f32 = static_cast<const float*>(a->rest_positions);
  }
  *out = a;
  return Status::ok;
}

Status load_asset_file(const char* path, Asset** out, const Allocator* allocator) {
  if (!out) return Status::invalid_argument;
  *out = nullptr;
  if (!path) return Status::invalid_argument;
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return Status::io_error;
  Status st = Status::io_error;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long length = std::ftell(f);
    if (length == 0) st = Status::truncated;
    if (length > 0 && std::fseek(f, 0, SEEK_SET) == 0) {
      const Allocator alloc = resolve(allocator);
      void* buffer = alloc.allocate(size_t(length), 64, alloc.user);
      if (!buffer) {
        st = Status::out_of_memory;
      } else {
        if (std::fread(buffer, 1, size_t(length), f) == size_t(length)) st = load_asset(buffer, size_t(length), out, &alloc);
        alloc.deallocate(buffer, alloc.user);
      }
    }
  }
  std::fclose(f);
  return st;
}

void destroy_asset(Asset* asset) {
  if (!asset) return;
  const Allocator alloc = asset->allocator;
  void* block = asset->allocation;
  asset->~Asset();
  alloc.deallocate(block, alloc.user);
}

}  // namespace lrc

