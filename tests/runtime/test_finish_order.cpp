// finish()'s slot order (runtime/src/finish_order.hpp): the loader's tables are one
// spatial permutation of the welded vertices applied consistently to every table
// finish() reads, and a pose does not depend on the order of the file's vertices.
#include "asset_impl.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

// The mesh with its vertices renumbered by `to_new` (old -> new), faces remapped.
offline::Mesh renumbered(const offline::Mesh& mesh, const std::vector<uint32_t>& to_new) {
  offline::Mesh out;
  out.positions.resize(mesh.positions.size());
  for (size_t v = 0; v < to_new.size(); ++v) out.positions[to_new[v]] = mesh.positions[v];
  out.faces = mesh.faces;
  for (offline::Face& f : out.faces)
    for (uint32_t& i : f) i = to_new[i];
  return out;
}

// A fixed pseudo-random permutation (Fisher-Yates on mt19937's specified sequence).
std::vector<uint32_t> shuffled_indices(size_t n, uint32_t seed) {
  std::vector<uint32_t> p(n);
  for (size_t k = 0; k < n; ++k) p[k] = uint32_t(k);
  std::mt19937 rng(seed);
  for (size_t k = n; k > 1; --k) std::swap(p[k - 1], p[rng() % k]);
  return p;
}

size_t median(std::vector<size_t> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Every table of a->finish against the file's tables, through the slot map the
// render map and the render slots give. Returns the median |slot difference| along
// the mesh's edges (and the file's, in `file_gap`).
size_t check_tables(const Asset* a, const offline::Mesh& mesh, size_t& file_gap) {
  const format::Counts& c = *a->counts;
  const uint32_t n = c.vertex_count;
  const detail::FinishOrder& f = a->finish;
  // The slot of each welded vertex: one per vertex, and a permutation.
  std::vector<uint32_t> slot_of(n, ~0u);
  for (uint32_t r = 0; r < c.render_vertex_count; ++r) {
    const uint32_t v = a->render_map[r];
    if (slot_of[v] == ~0u) slot_of[v] = f.render_slots[r];
    REQUIRE(slot_of[v] == f.render_slots[r]);  // render vertices of one welded vertex share its slot
  }
  std::vector<uint32_t> vertex_in(n, ~0u);
  for (uint32_t v = 0; v < n; ++v) {
    REQUIRE(slot_of[v] < n);
    REQUIRE(vertex_in[slot_of[v]] == ~0u);
    vertex_in[slot_of[v]] = v;
  }
  for (uint32_t v = 0; v < n; ++v) {
    CHECK(std::memcmp(f.rest_positions + 3 * size_t(slot_of[v]), a->rest_positions_f32 + 3 * size_t(v), 12) ==
          0);
    CHECK(f.start_normals[4 * size_t(slot_of[v]) + 3] == 0.0f);
  }
  for (uint32_t k = 0; k < c.region_vertex_total; ++k) CHECK(f.region_slots[k] == slot_of[a->region_map[k]]);
  // Start normals: the rest normal, or on a dirty vertex its static sum.
  std::vector<bool> dirty(n, false);
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k) {
    const uint32_t v = a->dirty_vertices[k];
    dirty[v] = true;
    CHECK(std::memcmp(f.start_normals + 4 * size_t(slot_of[v]), a->dirty_static + 3 * size_t(k), 12) == 0);
  }
  for (uint32_t v = 0; v < n; ++v)
    if (!dirty[v])
      CHECK(std::memcmp(f.start_normals + 4 * size_t(slot_of[v]), a->rest_normals + 3 * size_t(v), 12) == 0);
  std::vector<uint32_t> expected_dirty;
  for (uint32_t k = 0; k < c.dirty_vertex_count; ++k) expected_dirty.push_back(slot_of[a->dirty_vertices[k]]);
  std::sort(expected_dirty.begin(), expected_dirty.end());
  CHECK(std::equal(expected_dirty.begin(), expected_dirty.end(), f.dirty_slots));
  // The dirty faces: a permutation of DFCE, each with its corners' slots, by lowest slot.
  std::vector<bool> seen(c.dirty_face_count, false);
  uint32_t last_low = 0;
  for (uint32_t k = 0; k < c.dirty_face_count; ++k) {
    const uint32_t d = f.dirty_face_order[k];
    REQUIRE(d < c.dirty_face_count);
    CHECK(!seen[d]);
    seen[d] = true;
    const uint32_t* rf = a->render_faces + 3 * size_t(a->dirty_faces[d]);
    for (int i = 0; i < 3; ++i) CHECK(a->dirty_corners[3 * size_t(k) + i] == slot_of[a->render_map[rf[i]]]);
    const uint32_t low = std::min({a->dirty_corners[3 * size_t(k)], a->dirty_corners[3 * size_t(k) + 1],
                                   a->dirty_corners[3 * size_t(k) + 2]});
    CHECK(low >= last_low);
    last_low = low;
  }
  // Spatial: neighbours get near slots. Edges of the mesh, in welded indices (the
  // procedural and OBJ bakes here keep the mesh's vertex numbering as welded).
  REQUIRE(mesh.positions.size() == n);
  std::vector<size_t> slot_gaps, file_gaps;
  for (const offline::Face& face : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const uint32_t u = face[i], w = face[(i + 1) % 3];
      slot_gaps.push_back(size_t(std::max(slot_of[u], slot_of[w]) - std::min(slot_of[u], slot_of[w])));
      file_gaps.push_back(size_t(std::max(u, w) - std::min(u, w)));
    }
  file_gap = median(file_gaps);
  return median(slot_gaps);
}

}  // namespace

TEST_CASE(
    "finish order: the loader's slot tables are one spatial permutation, applied to every table finish() "
    "reads") {
  const offline::Mesh bar = offline::make_bar(24, 160, 0.1, 1.0);
  const offline::Mesh shuffled = renumbered(bar, shuffled_indices(bar.positions.size(), 7));
  const auto region = [](const Eigen::Vector3d& x) { return x.z() > 0.3; };
  const auto handle = [](const Eigen::Vector3d& x) { return x.z() > 0.95; };
  for (const offline::Precision precision :
       {offline::Precision::single, offline::Precision::double_precision}) {
    CAPTURE(int(precision));
    const Baked b = bake_and_load(shuffled, {roi_where(shuffled, "bend", region, handle)}, precision);
    size_t file_gap = 0;
    const size_t slot_gap = check_tables(b.asset.get(), shuffled, file_gap);
    MESSAGE("shuffled bar, " << shuffled.positions.size() << " vertices: median index gap along an edge "
                             << file_gap << " in the file, " << slot_gap << " in slots");
    CHECK(slot_gap * 20 < file_gap);
  }
}

TEST_CASE(
    "finish order: on armadillo-14k (scan order) the slots bring an edge's ends nearer than the file does") {
  const std::string path = shared_mesh("armadillo-14k.obj");
  if (path.empty()) return;  // recorded as skipped
  const offline::Mesh mesh = offline::import_mesh_file(path).mesh;
  const Baked b = bake_and_load(mesh, {roi_above(mesh, 0.05, 0.93)});
  size_t file_gap = 0;
  const size_t slot_gap = check_tables(b.asset.get(), mesh, file_gap);
  MESSAGE("armadillo-14k: median index gap along an edge " << file_gap << " in the file, " << slot_gap
                                                           << " in slots");
  CHECK(slot_gap * 10 < file_gap);
}

TEST_CASE("finish order: a pose does not depend on the order of the file's vertices") {
  // The same bar in its own order and shuffled: finish() sees different welded
  // orders (and the solve a different AMD order), so positions agree to rounding.
  const offline::Mesh bar = offline::make_bar(24, 160, 0.1, 1.0);
  const std::vector<uint32_t> to_new = shuffled_indices(bar.positions.size(), 11);
  const offline::Mesh shuffled = renumbered(bar, to_new);
  const auto region = [](const Eigen::Vector3d& x) { return x.z() > 0.3; };
  const auto handle = [](const Eigen::Vector3d& x) { return x.z() > 0.95; };
  const Baked plain = bake_and_load(bar, {roi_where(bar, "bend", region, handle)});
  const Baked mixed = bake_and_load(shuffled, {roi_where(shuffled, "bend", region, handle)});
  const float axis[3] = {1, 0, 0}, move[3] = {0.2f, 0.0f, -0.1f};
  const std::vector<HandleTransform> t = {transform_axis_angle(axis, 1.2f, 1.0f, move)};
  std::vector<Eigen::Vector3d> plain_normals, mixed_normals;
  const std::vector<Eigen::Vector3d> p =
      pose(plain.asset.get(), t, Blend::linear, Normalize::automatic, &plain_normals);
  const std::vector<Eigen::Vector3d> q =
      pose(mixed.asset.get(), t, Blend::linear, Normalize::automatic, &mixed_normals);
  REQUIRE(p.size() == bar.positions.size());
  REQUIRE(q.size() == p.size());
  double worst = 0, worst_normal = 0, moved = 0;
  for (size_t v = 0; v < p.size(); ++v) {
    worst = std::max(worst, (p[v] - q[to_new[v]]).norm());
    worst_normal = std::max(worst_normal, (plain_normals[v] - mixed_normals[to_new[v]]).norm());
    moved = std::max(moved, (p[v] - bar.positions[v]).norm());
  }
  MESSAGE("bar posed in file order and shuffled: max position difference "
          << worst << ", normal " << worst_normal << " (largest move " << moved << ")");
  CHECK(moved > 0.1);
  CHECK(worst < 1e-5);
  CHECK(worst_normal < 1e-4);
}
