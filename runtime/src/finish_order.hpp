// The order finish() keeps the welded positions and normals in: a spatial one,
// derived at load, so that the dirty-face loop and the per-vertex passes touch
// memory near what they touched last whatever order the file's vertices are in.
//
// Scan files number vertices in scan order (armadillo-43k: the median index gap
// along an edge is about a thousand), so in the welded order each face's three
// positions and three normal sums are six scattered cache lines. The loader numbers
// the welded vertices by the Morton code of their rest position ("slots") and sorts
// the dirty faces by their lowest slot; finish() gathers the solved positions into
// slot order, runs the normal loops there and scatters through a render-vertex ->
// slot table. The slot order is internal: no format change, no API change (every
// welded index an asset or a job exposes is still the file's), and the rest of the
// frame (the solve, its ROI-local order) does not see it.
#pragma once

#include "lrc/format.hpp"
#include "lrc/lrc.hpp"

#include <cstddef>
#include <cstdint>

namespace lrc {

struct Asset;

namespace detail {

// The tables, in the asset's one allocation, after the other frame tables.
struct FinishOrder {
  const uint32_t* region_slots;  // u32[region_vertex_total]: per region map entry, the slot of its vertex
  const uint32_t* render_slots;  // u32[render_vertex_count]: per render vertex, the slot of its welded vertex
  const float* rest_positions;   // float[3 * vertex_count]: rest positions in slot order
  const float*
      start_normals;  // float[4 * vertex_count]: in slot order, (x, y, z, 0) of the rest normal, or for a
                      // dirty vertex its static sum (DSUM): the normal sums before the dirty faces' products
  const uint32_t* dirty_slots;  // u32[dirty_vertex_count]: the dirty vertices' slots, increasing
  const uint32_t*
      dirty_face_order;  // u32[dirty_face_count]: DFCE entries in the order of Asset::dirty_corners
};

// Bit i of v's low 21 bits to bit 3i: one axis of a 63-bit Morton code.
uint64_t spread_bits(uint64_t v);

// Bytes of those tables for `c` (each table from a 64-byte boundary). The counts are
// the file's, peeked before parse(): the caller reserves nothing unless each is at
// most the file's size over 4 (every one of them indexes a section of >= 4 bytes an item).
size_t finish_order_bytes(const format::Counts& c);

// Derives the slots and fills the tables at `tables` (finish_order_bytes() bytes)
// and the slot corners of each dirty face, in the sorted face order, at `corners`
// (u32[3 * dirty_face_count]). Needs the parsed asset's rest_positions_f32,
// rest_normals, dirty_* tables, render map, render faces and region map. Takes
// 16 * max(vertex_count, dirty_face_count) + 4 * vertex_count bytes of scratch from
// `alloc` for the sorts and gives them back; false if that allocation fails.
bool fill_finish_order(const Asset& a, void* tables, uint32_t* corners, const Allocator& alloc,
                       FinishOrder& out);

}  // namespace detail
}  // namespace lrc
