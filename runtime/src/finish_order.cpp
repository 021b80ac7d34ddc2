// The slot order of finish() (finish_order.hpp): Morton codes of the rest positions,
// then each table re-indexed by slot.
#include "finish_order.hpp"

#include "asset_impl.hpp"

#include <algorithm>
#include <cstring>

namespace lrc::detail {

namespace {

constexpr size_t align64(size_t v) { return (v + 63) / 64 * 64; }

// A sort key and the vertex or face it belongs to; ties keep the file's order. A
// trivial type, so the loader's raw scratch bytes can hold an array of them.
struct Key {
  uint64_t key;
  uint32_t index;
  bool operator<(const Key& o) const { return key != o.key ? key < o.key : index < o.index; }
};

// The offsets of the six tables in finish_order_bytes()'s block.
struct Offsets {
  size_t region, render, positions, normals, dirty, faces, total;
};
Offsets offsets_for(const format::Counts& c) {
  Offsets o;
  o.region = 0;
  o.render = o.region + align64(4 * size_t(c.region_vertex_total));
  o.positions = o.render + align64(4 * size_t(c.render_vertex_count));
  o.normals = o.positions + align64(4 * 3 * size_t(c.vertex_count));
  o.dirty = o.normals + align64(16 * size_t(c.vertex_count));
  o.faces = o.dirty + align64(4 * size_t(c.dirty_vertex_count));
  o.total = o.faces + align64(4 * size_t(c.dirty_face_count));
  return o;
}

}  // namespace

uint64_t spread_bits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  return (v | v << 2) & 0x1249249249249249ull;
}

size_t finish_order_bytes(const format::Counts& c) { return offsets_for(c).total; }

bool fill_finish_order(const Asset& a, void* tables, uint32_t* corners, const Allocator& alloc,
                       FinishOrder& out) {
  const format::Counts& c = *a.counts;
  const size_t n = c.vertex_count, nf = c.dirty_face_count;
  const size_t keys_bytes = align64(sizeof(Key) * std::max(n, nf));
  uint8_t* scratch =
      static_cast<uint8_t*>(alloc.allocate(std::max<size_t>(64, keys_bytes + 4 * n), 64, alloc.user));
  if (!scratch) return false;
  Key* keys = reinterpret_cast<Key*>(scratch);
  uint32_t* slot_of = reinterpret_cast<uint32_t*>(scratch + keys_bytes);  // welded vertex -> slot

  uint8_t* base = static_cast<uint8_t*>(tables);
  const Offsets o = offsets_for(c);
  uint32_t* region_slots = reinterpret_cast<uint32_t*>(base + o.region);
  uint32_t* render_slots = reinterpret_cast<uint32_t*>(base + o.render);
  float* positions = reinterpret_cast<float*>(base + o.positions);
  float* normals = reinterpret_cast<float*>(base + o.normals);
  uint32_t* dirty_slots = reinterpret_cast<uint32_t*>(base + o.dirty);
  uint32_t* face_order = reinterpret_cast<uint32_t*>(base + o.faces);

  // Morton codes of the rest positions, quantized to 21 bits per axis of their box
  // (finite: parse() checked them).
  const float* p = a.rest_positions_f32;
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t v = 0; v < n; ++v)
    for (int i = 0; i < 3; ++i) {
      const float x = p[3 * v + i];
      lo[i] = v ? std::min(lo[i], x) : x, hi[i] = v ? std::max(hi[i], x) : x;
    }
  double scale[3];
  for (int i = 0; i < 3; ++i) scale[i] = hi[i] > lo[i] ? 2097151.0 / (double(hi[i]) - double(lo[i])) : 0.0;
  for (size_t v = 0; v < n; ++v) {
    uint64_t code = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = (double(p[3 * v + i]) - double(lo[i])) * scale[i];  // in [0, 2097151] up to rounding
      code |= spread_bits(uint64_t(std::min(std::max(q, 0.0), 2097151.0))) << i;
    }
    keys[v] = {code, uint32_t(v)};
  }
  std::sort(keys, keys + n);

  // Per slot s (vertex keys[s].index): its rest position and its start normal.
  for (size_t s = 0; s < n; ++s) {
    const uint32_t v = keys[s].index;
    slot_of[v] = uint32_t(s);
    std::memcpy(positions + 3 * s, p + 3 * size_t(v), 12);
    std::memcpy(normals + 4 * s, a.rest_normals + 3 * size_t(v), 12);
    normals[4 * s + 3] = 0;
  }
  for (size_t k = 0; k < c.dirty_vertex_count; ++k) {
    dirty_slots[k] = slot_of[a.dirty_vertices[k]];
    std::memcpy(normals + 4 * size_t(dirty_slots[k]), a.dirty_static + 3 * k, 12);
  }
  std::sort(dirty_slots, dirty_slots + c.dirty_vertex_count);
  for (size_t k = 0; k < c.region_vertex_total; ++k) region_slots[k] = slot_of[a.region_map[k]];
  for (size_t r = 0; r < c.render_vertex_count; ++r) render_slots[r] = slot_of[a.render_map[r]];

  // The dirty faces by their lowest corner slot, each with its three slots.
  for (size_t d = 0; d < nf; ++d) {
    const uint32_t* f = a.render_faces + 3 * size_t(a.dirty_faces[d]);
    keys[d] = {
        std::min({slot_of[a.render_map[f[0]]], slot_of[a.render_map[f[1]]], slot_of[a.render_map[f[2]]]}),
        uint32_t(d)};
  }
  std::sort(keys, keys + nf);
  for (size_t k = 0; k < nf; ++k) {
    const uint32_t d = keys[k].index;
    const uint32_t* f = a.render_faces + 3 * size_t(a.dirty_faces[d]);
    face_order[k] = d;
    for (int i = 0; i < 3; ++i) corners[3 * k + i] = slot_of[a.render_map[f[i]]];
  }
  alloc.deallocate(scratch, alloc.user);
  out = {region_slots, render_slots, positions, normals, dirty_slots, face_order};
  return true;
}

}  // namespace lrc::detail
