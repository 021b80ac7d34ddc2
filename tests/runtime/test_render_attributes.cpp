// Render attributes through bake, load and pose: split normals
// per normal group (hard edges stay hard, flat faces stay flat), tangents rotated
// by the solved frames and orthonormal to the posed normal, UVs queryable; an asset
// without attributes keeps its bytes; corrupted attribute sections are rejected.
#include "lrc/format.hpp"
#include "lrc/lrc.h"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <algorithm>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Render vertices split by a class per face: one render vertex (and one normal
// group) per (welded vertex, class of a face around it).
struct Split {
  offline::RenderTopology render;
  offline::RenderAttributes attributes;
  std::vector<uint32_t> class_of_render;
};

Split split_by_class(const offline::Mesh& mesh, const std::function<uint32_t(uint32_t)>& class_of_face) {
  Split s;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> index;
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    offline::Face rf;
    for (int c = 0; c < 3; ++c) {
      const auto key = std::make_pair(mesh.faces[f][c], class_of_face(f));
      const auto [it, added] = index.emplace(key, uint32_t(s.render.render_to_vertex.size()));
      if (added) s.render.render_to_vertex.push_back(key.first), s.class_of_render.push_back(key.second);
      rf[c] = it->second;
    }
    s.render.faces.push_back(rf);
  }
  s.attributes.normal_groups.resize(s.render.render_to_vertex.size());
  for (uint32_t r = 0; r < s.attributes.normal_groups.size(); ++r) s.attributes.normal_groups[r] = r;
  return s;
}

struct Loaded {
  std::vector<uint8_t> bytes;
  AssetPtr asset;
};

Loaded bake_with(const offline::Mesh& mesh, const offline::RenderTopology& render,
                 const offline::RenderAttributes& attributes, const std::vector<offline::RoiSpec>& rois) {
  Loaded l;
  l.bytes = offline::bake_asset(mesh, render, attributes, offline::build_topology(mesh), rois).bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(l.bytes.data(), l.bytes.size(), &a) == Status::ok);
  l.asset.reset(a);
  return l;
}

// The bar's top half bends; its tip is the handle.
offline::RoiSpec bend_roi(const offline::Mesh& bar) {
  return roi_where(
      bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.4; },
      [](const Eigen::Vector3d& x) { return x.z() > 0.95; });
}

HandleTransform bend() {
  const float axis[3] = {1, 0, 0}, t[3] = {0, -0.3f, -0.1f};
  return transform_axis_angle(axis, 1.0f, 1.0f, t);
}

struct Posed {
  std::vector<float> positions, normals, tangents;
};

Posed run_pose(const Asset* a, const HandleTransform& h, bool tangents, uint32_t iterations = 0) {
  PoseBuffers b(a);
  std::fill(b.handles.begin(), b.handles.end(), h);
  std::vector<float> t(tangents ? 4 * size_t(asset_render_vertex_count(a)) : 0);
  PoseJob job = b.job();
  job.iterations = iterations;
  if (tangents) job.output.tangents = t.data();
  REQUIRE(job.run() == Status::ok);
  return {b.positions, b.normals, t};
}

Eigen::Vector3d at3(const std::vector<float>& v, size_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }

// Per render vertex, the normalized sum of the posed face normals (cross products)
// of the faces with a corner in its group (here: the render vertex itself).
std::vector<Eigen::Vector3d> reference_group_normals(const Asset* a, const std::vector<float>& positions) {
  const uint32_t nr = asset_render_vertex_count(a);
  const uint32_t* faces = asset_render_indices(a);
  const uint32_t* groups = asset_normal_groups(a);
  std::vector<Eigen::Vector3d> sum(nr, Eigen::Vector3d::Zero());
  for (uint32_t f = 0; f < asset_face_count(a); ++f) {
    const uint32_t* c = faces + 3 * size_t(f);
    const Eigen::Vector3d n =
        (at3(positions, c[1]) - at3(positions, c[0])).cross(at3(positions, c[2]) - at3(positions, c[0]));
    for (int k = 0; k < 3; ++k) sum[groups ? groups[c[k]] : c[k]] += n;
  }
  std::vector<Eigen::Vector3d> out(nr);
  for (uint32_t r = 0; r < nr; ++r) out[r] = sum[groups ? groups[r] : r].normalized();
  return out;
}

}  // namespace

TEST_CASE("render attributes: a hard edge stays hard under a bend (box bar with split normals)") {
  const offline::Mesh bar =
      offline::make_bar(4, 20, 0.1, 1.0);  // square cross-section: 4 flat sides and 2 caps
  const uint32_t side_faces = 2 * 4 * 19;
  const Split split = split_by_class(
      bar, [&](uint32_t f) { return f < side_faces ? (f / 2) % 4 : 4 + (f - side_faces) % 2; });
  const Loaded l = bake_with(bar, split.render, split.attributes, {bend_roi(bar)});
  REQUIRE(asset_normal_groups(l.asset.get()) != nullptr);
  const Posed p = run_pose(l.asset.get(), bend(), false);
  const std::vector<Eigen::Vector3d> ref = reference_group_normals(l.asset.get(), p.positions);
  double worst = 0, smallest_crease = 1e9;
  const uint32_t* to_vertex = asset_render_to_vertex(l.asset.get());
  std::map<uint32_t, std::vector<uint32_t>> by_vertex;
  for (uint32_t r = 0; r < ref.size(); ++r) {
    worst = std::max(worst, (at3(p.normals, r) - ref[r]).norm());
    by_vertex[to_vertex[r]].push_back(r);
  }
  CHECK(worst < 1e-4);
  // At every side corner the two sides' normals stay about 90 degrees apart.
  for (const auto& [v, rs] : by_vertex)
    for (size_t i = 0; i + 1 < rs.size(); ++i)
      if (split.class_of_render[rs[i]] < 4 && split.class_of_render[rs[i + 1]] < 4)
        smallest_crease =
            std::min(smallest_crease,
                     std::acos(std::clamp(at3(p.normals, rs[i]).dot(at3(p.normals, rs[i + 1])), -1.0, 1.0)));
  MESSAGE("hard edge: smallest angle between the split normals of a side corner "
          << smallest_crease * 180 / kPi << " deg");
  CHECK(smallest_crease > 80 * kPi / 180);
}

TEST_CASE("render attributes: flat-shaded faces: every corner's posed normal is its face normal") {
  const offline::Mesh bar = offline::make_bar(8, 12, 0.1, 1.0);
  const Split split = split_by_class(bar, [](uint32_t f) { return f; });
  const Loaded l = bake_with(bar, split.render, split.attributes, {bend_roi(bar)});
  for (uint32_t iterations : {0u, 3u}) {
    const Posed p = run_pose(l.asset.get(), bend(), false, iterations);
    const uint32_t* faces = asset_render_indices(l.asset.get());
    double worst = 0;
    for (uint32_t f = 0; f < asset_face_count(l.asset.get()); ++f) {
      const uint32_t* c = faces + 3 * size_t(f);
      const Eigen::Vector3d n = (at3(p.positions, c[1]) - at3(p.positions, c[0]))
                                    .cross(at3(p.positions, c[2]) - at3(p.positions, c[0]))
                                    .normalized();
      for (int k = 0; k < 3; ++k) worst = std::max(worst, (at3(p.normals, c[k]) - n).norm());
    }
    CHECK(worst < 1e-4);
  }
}

TEST_CASE(
    "render attributes: without normal groups the bytes are the plain bake's; smooth groups are dropped") {
  const offline::Mesh bar = offline::make_bar(8, 12, 0.1, 1.0);
  const offline::Topology topo = offline::build_topology(bar);
  const std::vector<uint8_t> plain = offline::bake_asset(bar, {}, topo, {bend_roi(bar)}).bytes;
  CHECK(offline::bake_asset(bar, {}, offline::RenderAttributes{}, topo, {bend_roi(bar)}).bytes == plain);
  offline::RenderAttributes smooth;  // one group per welded vertex: the welded normals, no section
  for (uint32_t v = 0; v < bar.positions.size(); ++v) smooth.normal_groups.push_back(v);
  CHECK(offline::bake_asset(bar, {}, smooth, topo, {bend_roi(bar)}).bytes == plain);
}

namespace {

// A smooth bar with a circumferential tangent field (w alternating per vertex) and
// cylindrical UVs (u = angle / 2 pi, v = z).
struct TangentBar {
  offline::Mesh mesh = offline::make_bar(16, 24, 0.1, 1.0);
  offline::RenderAttributes attributes;
  TangentBar() {
    attributes.uv_sets.emplace_back();
    for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
      const Eigen::Vector3d& x = mesh.positions[v];
      const double phi = std::atan2(x.y(), x.x());
      const bool axis = std::hypot(x.x(), x.y()) < 1e-9;  // cap centres
      attributes.tangents.emplace_back(axis ? 1.0f : float(-std::sin(phi)),
                                       axis ? 0.0f : float(std::cos(phi)), 0.0f, v % 2 ? -1.0f : 1.0f);
      attributes.uv_sets[0].emplace_back(float(phi / (2 * kPi)), float(x.z()));
    }
  }
};

}  // namespace

TEST_CASE("render attributes: tangents: rest at identity, orthonormal to the posed normal, handedness kept") {
  const TangentBar tb;
  const Loaded l = bake_with(tb.mesh, {}, tb.attributes, {bend_roi(tb.mesh)});
  const Asset* a = l.asset.get();
  REQUIRE(asset_has_tangents(a));
  REQUIRE(asset_uv_set_count(a) == 1);
  REQUIRE(asset_render_uvs(a, 1) == nullptr);
  const float* uv = asset_render_uvs(a, 0);
  for (uint32_t r = 0; r < asset_render_vertex_count(a); ++r) {
    CHECK(uv[2 * r] == tb.attributes.uv_sets[0][r].x());
    CHECK(uv[2 * r + 1] == tb.attributes.uv_sets[0][r].y());
  }
  // The C API mirrors the queries.
  const lrc_asset* ca = reinterpret_cast<const lrc_asset*>(a);
  CHECK(lrc_asset_uv_set_count(ca) == 1);
  CHECK(lrc_asset_render_uvs(ca, 0) == uv);
  CHECK(lrc_asset_render_uvs(ca, 1) == nullptr);
  CHECK(lrc_asset_has_tangents(ca) == 1);
  CHECK(lrc_asset_rest_tangents(ca) == asset_rest_tangents(a));
  CHECK(lrc_asset_normal_groups(ca) == nullptr);  // smooth: no split
  const float* rest = asset_rest_tangents(a);
  const Posed idle = run_pose(a, transform_identity(), true);
  double worst_rest = 0;
  for (uint32_t r = 0; r < asset_render_vertex_count(a); ++r)
    for (int k = 0; k < 4; ++k)
      worst_rest = std::max(worst_rest, double(std::fabs(idle.tangents[4 * r + k] - rest[4 * r + k])));
  CHECK(worst_rest < 1e-5);
  for (uint32_t iterations : {0u, 5u}) {
    const Posed p = run_pose(a, bend(), true, iterations);
    double worst_dot = 0, worst_len = 0;
    bool handedness = true;
    for (uint32_t r = 0; r < asset_render_vertex_count(a); ++r) {
      const Eigen::Vector3d t(p.tangents[4 * r], p.tangents[4 * r + 1], p.tangents[4 * r + 2]);
      worst_dot = std::max(worst_dot, std::fabs(t.dot(at3(p.normals, r))));
      worst_len = std::max(worst_len, std::fabs(t.norm() - 1));
      handedness = handedness && p.tangents[4 * r + 3] == rest[4 * r + 3];
    }
    CHECK(worst_dot < 1e-4);
    CHECK(worst_len < 1e-4);
    CHECK(handedness);
  }
  // The same request on an asset without tangents is a misuse.
  const Loaded plain = bake_with(tb.mesh, {}, {}, {bend_roi(tb.mesh)});
  CHECK_FALSE(asset_has_tangents(plain.asset.get()));
  PoseBuffers b(plain.asset.get());
  std::vector<float> tan(4 * asset_render_vertex_count(plain.asset.get()));
  PoseJob job = b.job();
  job.output.tangents = tan.data();
  CHECK(job.run() == Status::invalid_argument);
  job.output.tangents = nullptr;
  CHECK(job.run() == Status::ok);
}

namespace {

// Tangents recomputed from the UVs of the posed mesh (per face dP/du from the UV
// gradient, area-weighted per vertex, Gram-Schmidt against the normal): the
// alternative to rotating the rest tangents, for the agreement and cost figures.
void tangents_from_uvs(const Asset* a, const float* positions, const float* normals, const float* uv,
                       float* out, std::vector<float>& acc) {
  const uint32_t nr = asset_render_vertex_count(a);
  const uint32_t* faces = asset_render_indices(a);
  acc.assign(3 * size_t(nr), 0.0f);
  for (uint32_t f = 0; f < asset_face_count(a); ++f) {
    const uint32_t* c = faces + 3 * size_t(f);
    const float* p0 = positions + 3 * size_t(c[0]);
    const float* p1 = positions + 3 * size_t(c[1]);
    const float* p2 = positions + 3 * size_t(c[2]);
    const float du1 = uv[2 * c[1]] - uv[2 * c[0]], dv1 = uv[2 * c[1] + 1] - uv[2 * c[0] + 1];
    const float du2 = uv[2 * c[2]] - uv[2 * c[0]], dv2 = uv[2 * c[2] + 1] - uv[2 * c[0] + 1];
    const float det = du1 * dv2 - du2 * dv1;
    if (std::fabs(det) < 1e-12f || std::fabs(du1) > 0.5f || std::fabs(du2) > 0.5f)
      continue;                                // degenerate or across the UV seam
    const float s = (det > 0 ? 1.0f : -1.0f);  // dP/du scaled by |det|: area weighting
    for (int k = 0; k < 3; ++k) {
      const float t = s * ((p1[k] - p0[k]) * dv2 - (p2[k] - p0[k]) * dv1);
      for (int i = 0; i < 3; ++i) acc[3 * size_t(c[i]) + k] += t;
    }
  }
  for (uint32_t r = 0; r < nr; ++r) {
    float* t = &acc[3 * size_t(r)];
    const float* n = normals + 3 * size_t(r);
    const float d = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
    float y[3] = {t[0] - d * n[0], t[1] - d * n[1], t[2] - d * n[2]};
    const float len = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    for (int k = 0; k < 3; ++k) out[4 * size_t(r) + k] = len > 0 ? y[k] / len : 0.0f;
    out[4 * size_t(r) + 3] = 1.0f;
  }
}

}  // namespace

TEST_CASE("render attributes: rotated tangents agree with tangents recomputed from the UVs; cost of each") {
  TangentBar tb;
  for (size_t v = 0; v < tb.attributes.tangents.size(); ++v) tb.attributes.tangents[v].w() = 1.0f;
  const Loaded l = bake_with(tb.mesh, {}, tb.attributes, {bend_roi(tb.mesh)});
  const Asset* a = l.asset.get();
  const uint32_t nr = asset_render_vertex_count(a);
  const Posed p = run_pose(a, bend(), true);
  std::vector<float> recomputed(4 * size_t(nr)), acc;
  tangents_from_uvs(a, p.positions.data(), p.normals.data(), asset_render_uvs(a, 0), recomputed.data(), acc);
  // Compare on the ring vertices away from the UV seam (u = +-0.5) and the caps.
  double worst = 0, mean = 0;
  int counted = 0;
  const float* uv = asset_render_uvs(a, 0);
  for (uint32_t r = 0; r < nr; ++r) {
    if (std::fabs(uv[2 * r]) > 0.4f || uv[2 * r + 1] < 0.05f || uv[2 * r + 1] > 0.95f) continue;
    const Eigen::Vector3d t1(p.tangents[4 * r], p.tangents[4 * r + 1], p.tangents[4 * r + 2]);
    const Eigen::Vector3d t2(recomputed[4 * r], recomputed[4 * r + 1], recomputed[4 * r + 2]);
    const double angle = std::acos(std::clamp(t1.dot(t2), -1.0, 1.0));
    worst = std::max(worst, angle), mean += angle, ++counted;
  }
  mean /= counted;
  MESSAGE("rotated vs recomputed-from-UV tangents under the bend: mean "
          << mean * 180 / kPi << " deg, max " << worst * 180 / kPi << " deg over " << counted << " vertices");
  CHECK(worst < 10 * kPi / 180);  // two different estimates of one field: close, not equal

  // Cost: the pose job without and with tangents, and the recomputation alone.
  const auto time_ms = [](const std::function<void()>& f) {
    std::vector<double> t;
    for (int i = 0; i < 31; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      f();
      t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  };
  PoseBuffers b(a);
  std::fill(b.handles.begin(), b.handles.end(), bend());
  PoseJob job = b.job();
  const double without = time_ms([&] { CHECK(job.run() == Status::ok); });
  std::vector<float> t(4 * size_t(nr));
  job.output.tangents = t.data();
  const double with = time_ms([&] { CHECK(job.run() == Status::ok); });
  const double recompute = time_ms(
      [&] { tangents_from_uvs(a, p.positions.data(), p.normals.data(), uv, recomputed.data(), acc); });
  MESSAGE("pose " << nr << " render vertices: " << without << " ms without tangents, " << with
                  << " ms with rotated tangents; recomputing from UVs alone " << recompute << " ms");
}

TEST_CASE("render attributes: corrupted attribute sections are rejected") {
  const TangentBar tb;
  offline::RenderAttributes attributes = tb.attributes;
  const offline::Mesh& bar = tb.mesh;
  // Add a hard split: the cap faces get their own render vertices and groups.
  const uint32_t side_faces = 2 * 16 * 23;
  Split split = split_by_class(bar, [&](uint32_t f) { return f < side_faces ? 0u : 1u; });
  attributes.normal_groups = split.attributes.normal_groups;
  offline::RenderAttributes mapped;
  mapped.normal_groups = split.attributes.normal_groups;
  mapped.uv_sets.assign(2, {});
  for (uint32_t r = 0; r < split.render.render_to_vertex.size(); ++r) {
    const uint32_t v = split.render.render_to_vertex[r];
    mapped.uv_sets[0].push_back(tb.attributes.uv_sets[0][v]);
    mapped.uv_sets[1].push_back(tb.attributes.uv_sets[0][v] * 2.0f);
    mapped.tangents.push_back(tb.attributes.tangents[v]);
  }
  const Loaded l = bake_with(bar, split.render, mapped, {bend_roi(bar)});
  CHECK(asset_uv_set_count(l.asset.get()) == 2);
  CHECK(asset_render_uvs(l.asset.get(), 1)[0] == 2.0f * asset_render_uvs(l.asset.get(), 0)[0]);

  // Locate a section, change it, fix the checksum: only the feature's check can catch it.
  const auto section = [&](std::vector<uint8_t>& bytes, uint32_t tag) -> format::SectionEntry* {
    format::Header h;
    std::memcpy(&h, bytes.data(), sizeof h);
    for (uint32_t s = 0; s < h.section_count; ++s) {
      auto* e =
          reinterpret_cast<format::SectionEntry*>(bytes.data() + sizeof h + s * sizeof(format::SectionEntry));
      if (e->tag == tag) return e;
    }
    return nullptr;
  };
  const auto reload = [](std::vector<uint8_t> bytes) {
    format::Header h;
    std::memcpy(&h, bytes.data(), sizeof h);
    h.checksum = format::crc32(bytes.data() + sizeof h, bytes.size() - sizeof h);
    std::memcpy(bytes.data(), &h, sizeof h);
    Asset* a = nullptr;
    const Status s = load_asset(bytes.data(), bytes.size(), &a);
    destroy_asset(a);
    return s;
  };
  const uint32_t nr = asset_render_vertex_count(l.asset.get());
  CHECK(reload(l.bytes) == Status::ok);
  const auto mutate = [&](uint32_t tag, size_t byte_offset, const void* value, size_t size) {
    std::vector<uint8_t> b = l.bytes;
    format::SectionEntry* e = section(b, tag);
    REQUIRE(e);
    std::memcpy(b.data() + e->offset + byte_offset, value, size);
    return reload(b);
  };
  const float nan = std::nanf(""), half = 0.5f, big = 1e8f, two = 2.0f;
  const uint32_t out_of_range = 0xFFFFFFF0u, other_group = 5;
  CHECK(mutate(format::kRenderUvs, 12, &nan, 4) == Status::bad_mesh);
  CHECK(mutate(format::kRenderUvs, 8 * size_t(nr) + 4, &big, 4) == Status::bad_mesh);
  CHECK(mutate(format::kRestTangents, 16 * 7 + 12, &half, 4) == Status::bad_mesh);  // w not +-1
  CHECK(mutate(format::kRestTangents, 16 * 7 + 4, &two, 4) == Status::bad_mesh);    // not unit
  CHECK(mutate(format::kNormalGroups, 64 + 4 * 3, &out_of_range, 4) == Status::bad_mesh);
  CHECK(mutate(format::kNormalGroups, 64 + 4 * 300, &other_group, 4) ==
        Status::bad_mesh);  // a group spanning two welded vertices
  format::NormalGroupsHeader h{};
  std::memcpy(
      &h, l.bytes.data() + section(const_cast<std::vector<uint8_t>&>(l.bytes), format::kNormalGroups)->offset,
      sizeof h);
  const uint32_t one_fewer = h.group_count - 1, fewer_dirty = h.dirty_group_count - 1, reserved = 1;
  CHECK(mutate(format::kNormalGroups, 0, &one_fewer, 4) ==
        Status::bad_section_table);  // the sizes do not add up
  CHECK(mutate(format::kNormalGroups, 4, &fewer_dirty, 4) == Status::bad_section_table);
  CHECK(mutate(format::kNormalGroups, 8, &reserved, 4) == Status::bad_mesh);
  // A dirty group dropped from the list (its slot given to its successor): a dirty face's corner is then not
  // listed.
  const size_t dirty_at = 64 + 4 * size_t(nr) + 12 * size_t(h.group_count);
  uint32_t first_two[2];
  std::memcpy(first_two,
              l.bytes.data() +
                  section(const_cast<std::vector<uint8_t>&>(l.bytes), format::kNormalGroups)->offset +
                  dirty_at,
              8);
  CHECK(mutate(format::kNormalGroups, dirty_at, &first_two[1], 4) == Status::bad_mesh);  // not increasing
  // A UV section that is not a whole number of sets.
  std::vector<uint8_t> b = l.bytes;
  section(b, format::kRenderUvs)->size -= 8;
  CHECK(reload(b) == Status::bad_section_table);
}
