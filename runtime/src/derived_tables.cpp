// The derived tables (derived_tables.hpp): their one list, and per table its size
// rule and its fill, all from data parse_asset() has checked.
#include "derived_tables.hpp"

#include "asset_impl.hpp"
#include "cholesky_solve.hpp"
#include "finish_order.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace lrc {

namespace {

using format::Counts;
using format::RoiRecord;

constexpr size_t align_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

// A size rule's answer for counts no file of the given size can hold: nothing is
// reserved for them, and the check after parsing refuses them.
constexpr size_t kUnfit = SIZE_MAX;

// Calls fill(T*) with `at` as the asset's scalar type T (float or double).
template <class Fill>
void in_asset_scalar(const Asset& a, uint8_t* at, Fill fill) {
  if (a.is_double)
    fill(reinterpret_cast<double*>(at));
  else
    fill(reinterpret_cast<float*>(at));
}

// ---- Float rest positions: for double assets, a float copy of RPOS (the public
// asset_rest_positions() and finish()'s float path read it); float assets point at
// RPOS itself and need no bytes. RPOS holds 24 bytes a vertex in double.
size_t rest_f32_bytes(const Counts& c, uint32_t scalar_size, size_t size) {
  if (scalar_size != 8) return 0;
  return uint64_t(c.vertex_count) * 24 > size ? kUnfit : 12 * size_t(c.vertex_count);
}

bool fill_rest_f32(Asset& a, uint8_t* at, const Allocator&) {
  if (!a.is_double) {
    a.rest_positions_f32 = static_cast<const float*>(a.rest_positions);
    return true;
  }
  float* f = reinterpret_cast<float*>(at);
  const double* d = static_cast<const double*>(a.rest_positions);
  for (uint64_t k = 0; k < 3ull * a.counts->vertex_count; ++k) f[k] = static_cast<float>(d[k]);
  a.rest_positions_f32 = f;
  return true;
}

// ---- Rest edges (Asset::rest_edges): 3 scalars per adjacency entry, and one more:
// the frame's SSE2 loop loads each float edge as 16 bytes (its 3 floats and a dead
// lane), so the last edge's load stays in the table.
size_t rest_edge_bytes(const Counts& c, uint32_t scalar_size, size_t size) {
  if (c.adjacency_total > size) return kUnfit;
  return size_t((3 * uint64_t(c.adjacency_total) + 1) * scalar_size);
}

// Per adjacency entry k -> j of every ROI, the rest edge x_j_rest - x_k_rest in the
// asset's scalar, computed as the solve computed it (so the table changes no bit).
template <class T>
void fill_rest_edges_as(const Asset& a, T* out) {
  const T* rest = static_cast<const T*>(a.rest_positions);
  for (uint32_t r = 0; r < a.counts->roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    const uint32_t* map = a.region_map + roi.region_begin;
    const uint32_t* begin = a.adjacency_begin + roi.free_begin + r;
    const uint32_t* adj = a.adjacency + roi.adjacency_begin;
    T* o = out + 3 * roi.adjacency_begin;
    for (uint32_t k = 0; k < roi.free_count; ++k) {
      const T* xi = rest + 3 * size_t(map[k]);
      for (uint32_t e = begin[k]; e < begin[k + 1]; ++e) {
        const T* xj = rest + 3 * size_t(map[adj[e]]);
        for (int i = 0; i < 3; ++i) o[3 * size_t(e) + i] = xj[i] - xi[i];
      }
    }
  }
  out[3 * size_t(a.counts->adjacency_total)] = 0;  // the padding scalar (rest_edge_bytes)
}

bool fill_rest_edges(Asset& a, uint8_t* at, const Allocator&) {
  in_asset_scalar(a, at, [&](auto* out) { fill_rest_edges_as(a, out); });
  a.rest_edges = at;
  return true;
}

// ---- The factor's supernode partition (Asset::supernode_count, supernode_first):
// per ROI a run count, then per ROI free_count + 1 run starts at worst. FCOL alone
// holds free_total + roi_count words.
size_t supernode_bytes(const Counts& c, uint32_t, size_t size) {
  const uint64_t words = uint64_t(c.free_total) + 2 * uint64_t(c.roi_count);
  return 4 * words > size ? kUnfit : size_t(4 * words);
}

// Per ROI, the supernode partition of its checked factor (find_supernodes) into
// first[free_begin + r ..] and count[r].
bool fill_supernodes(Asset& a, uint8_t* at, const Allocator&) {
  uint32_t* count = reinterpret_cast<uint32_t*>(at);
  uint32_t* first = count + a.counts->roi_count;
  for (uint32_t r = 0; r < a.counts->roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    count[r] = detail::find_supernodes(
        a.factor_columns + roi.free_begin + r, a.factor_rows + roi.factor_begin, roi.free_count,
        detail::kMaxSupernodeWidth, first + roi.free_begin + r, detail::kMaxGroupColumns);
  }
  a.supernode_count = count;
  a.supernode_first = first;
  return true;
}

// ---- Guard edges (Asset::roi_edge2): one scalar a ROI (a RoiRecord is 112 bytes).
size_t roi_edge2_bytes(const Counts& c, uint32_t scalar_size, size_t size) {
  return c.roi_count > size ? kUnfit : size_t(c.roi_count) * scalar_size;
}

// Per ROI, the longest rest edge from a free vertex, squared: the guard's h^2
// (solve_guard.hpp), the maximum the right-hand side took per edge, computed here
// from the rest-edge table in the same arithmetic so that no bit changes.
template <class T>
void fill_roi_edge2_as(const Asset& a, T* out) {
  const T* edges = static_cast<const T*>(a.rest_edges);
  for (uint32_t r = 0; r < a.counts->roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    const uint32_t* begin = a.adjacency_begin + roi.free_begin + r;
    const T* re = edges + 3 * size_t(roi.adjacency_begin);
    T m = 0;
    for (uint32_t e = begin[0]; e < begin[roi.free_count]; ++e) {
      const T* d = re + 3 * size_t(e);
      m = std::max(m, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    out[r] = m;
  }
}

bool fill_roi_edge2(Asset& a, uint8_t* at, const Allocator&) {
  in_asset_scalar(a, at, [&](auto* out) { fill_roi_edge2_as(a, out); });
  a.roi_edge2 = at;
  return true;
}

// ---- Linear edge sums (Asset::linear_edge_sums): 4 scalars a free vertex, reserved
// for every ROI's and written for the one-handle ROIs'. FCOL holds a word per free
// vertex.
size_t linear_edge_sum_bytes(const Counts& c, uint32_t scalar_size, size_t size) {
  return c.free_total > size / 4 ? kUnfit : 4 * size_t(c.free_total) * scalar_size;
}

// Per free vertex k of a one-handle ROI, the right-hand side's neighbour sum when the
// frame transforms are M_i = I + b_i D (Blend::linear, not normalized: pose_job.cpp's
// compact path with a = 0), s_k = sum_j (b_k + b_j) w_kj e_kj, with b the handle's
// weight for a free vertex, 1 for a handle vertex and 0 for a fixed one. Nothing in
// it changes from frame to frame, so the frame computes x_k = 1/2 (c_k - D s_k) from
// it instead of gathering every neighbour (c_k: the constrained neighbours' part).
// The same multiplies and adds in the same order as rhs_compact_kernel.hpp's loop,
// so the frame's bits do not change. Lane 3: 1 where k has a constrained neighbour
// (the frame then walks its row for c_k), else 0. ROIs with other handle counts
// leave their rows unwritten: the frame never reads them.
template <class T>
void fill_linear_edge_sums_as(const Asset& a, T* out) {
  for (uint32_t r = 0; r < a.counts->roi_count; ++r) {
    const RoiRecord& roi = a.rois[r];
    if (roi.handle_count != 1) continue;
    const uint32_t nf = roi.free_count;
    const uint32_t* begin = a.adjacency_begin + roi.free_begin + r;
    const uint32_t* adj = a.adjacency + roi.adjacency_begin;
    const T* ew = a.edge_weights ? static_cast<const T*>(a.edge_weights) + roi.adjacency_begin : nullptr;
    const T* re = static_cast<const T*>(a.rest_edges) + 3 * size_t(roi.adjacency_begin);
    const T* w = static_cast<const T*>(a.weights) + roi.weight_begin;
    const uint32_t* source = a.constraint_source + roi.constraint_begin;
    const auto coefficient = [&](uint32_t j) {
      return j < nf ? w[j] : source[j - nf] == format::kNoHandle ? T(0) : T(1);
    };
    for (uint32_t k = 0; k < nf; ++k) {
      T s[3] = {0, 0, 0};
      bool constrained = false;
      for (uint32_t e = begin[k]; e < begin[k + 1]; ++e) {
        const uint32_t j = adj[e];
        T d[3] = {re[3 * size_t(e)], re[3 * size_t(e) + 1], re[3 * size_t(e) + 2]};
        if (ew)
          for (T& di : d) di *= ew[e];
        const T b = w[k] + coefficient(j);
        for (int i = 0; i < 3; ++i) s[i] += b * d[i];
        constrained = constrained || j >= nf;
      }
      T* o = out + 4 * (size_t(roi.free_begin) + k);
      for (int i = 0; i < 3; ++i) o[i] = s[i];
      o[3] = constrained ? T(1) : T(0);
    }
  }
}

bool fill_linear_edge_sums(Asset& a, uint8_t* at, const Allocator&) {
  in_asset_scalar(a, at, [&](auto* out) { fill_linear_edge_sums_as(a, out); });
  a.linear_edge_sums = at;
  return true;
}

// ---- finish()'s order (finish_order.hpp): the dirty faces' corner slots
// (Asset::dirty_corners, 3 u32 a dirty face), then from a 64-byte boundary the
// order's own tables (Asset::finish). Every count they are sized by indexes a
// section of at least 4 bytes an item (DFCE, RPOS, RMAP, RVMP, DVTX).
size_t dirty_corner_bytes(const Counts& c) {
  return align_up(3 * size_t(c.dirty_face_count) * sizeof(uint32_t), 64);
}

size_t finish_bytes(const Counts& c, uint32_t, size_t size) {
  const size_t q = size / 4;
  if (c.dirty_face_count > q || c.vertex_count > q || c.render_vertex_count > q ||
      c.region_vertex_total > q || c.dirty_vertex_count > q)
    return kUnfit;
  return dirty_corner_bytes(c) + detail::finish_order_bytes(c);
}

bool fill_finish(Asset& a, uint8_t* at, const Allocator& alloc) {
  uint32_t* corners = reinterpret_cast<uint32_t*>(at);
  if (!detail::fill_finish_order(a, at + dirty_corner_bytes(*a.counts), corners, alloc, a.finish))
    return false;
  a.dirty_corners = corners;
  return true;
}

// One derived table: its size rule (bytes for the counts, or kUnfit), and its fill,
// which writes the table at `at` from the checked asset and points the asset at it
// (false when its scratch allocation fails).
struct DerivedTable {
  size_t (*bytes)(const Counts& c, uint32_t scalar_size, size_t file_size);
  bool (*fill)(Asset& a, uint8_t* at, const Allocator& alloc);
};

// In fill order: a fill may read the tables above it (the guard edges and the
// linear sums read the rest edges, finish()'s order the float rest positions).
constexpr DerivedTable kDerivedTables[] = {
    {rest_f32_bytes, fill_rest_f32},                 // Asset::rest_positions_f32
    {rest_edge_bytes, fill_rest_edges},              // Asset::rest_edges
    {supernode_bytes, fill_supernodes},              // Asset::supernode_count, supernode_first
    {roi_edge2_bytes, fill_roi_edge2},               // Asset::roi_edge2
    {linear_edge_sum_bytes, fill_linear_edge_sums},  // Asset::linear_edge_sums
    {finish_bytes, fill_finish},                     // Asset::dirty_corners, finish
};
static_assert(sizeof kDerivedTables / sizeof kDerivedTables[0] == kDerivedTableCount,
              "kDerivedTableCount counts kDerivedTables");

}  // namespace

DerivedLayout plan_derived_tables(const Counts& counts, uint32_t scalar_size, size_t file_size) {
  DerivedLayout layout{};
  const bool scalar_ok = scalar_size == 4 || scalar_size == 8;  // else parse_asset() refuses the file
  for (uint32_t t = 0; t < kDerivedTableCount; ++t) {
    const size_t bytes = scalar_ok ? kDerivedTables[t].bytes(counts, scalar_size, file_size) : kUnfit;
    layout.offset[t] = layout.total;
    layout.bytes[t] = bytes == kUnfit ? 0 : align_up(bytes, 64);
    layout.total += layout.bytes[t];
  }
  return layout;
}

Status build_derived_tables(Asset& a, uint8_t* tables, const DerivedLayout& reserved, size_t file_size,
                            const Allocator& alloc) {
  const uint32_t scalar_size = a.is_double ? 8 : 4;
  for (uint32_t t = 0; t < kDerivedTableCount; ++t) {
    const size_t bytes = kDerivedTables[t].bytes(*a.counts, scalar_size, file_size);
    if (bytes == kUnfit || bytes > reserved.bytes[t]) return Status::bad_section_table;
  }
  for (uint32_t t = 0; t < kDerivedTableCount; ++t)
    if (!kDerivedTables[t].fill(a, tables + reserved.offset[t], alloc)) return Status::out_of_memory;
  return Status::ok;
}

}  // namespace lrc
