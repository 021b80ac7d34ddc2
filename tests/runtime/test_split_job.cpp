// The split job (PoseJob::begin, solve_roi per ROI, finish): the same bytes as
// run() on multi-ROI assets in every mode, whatever order the ROIs are solved
// in; the error contract (a failed or missing ROI makes finish() refuse and the
// outputs stay untouched); the C mirror; and the workspace bound per ROI vertex
// on a real mesh.
#include <doctest/doctest.h>

#include "lrc/lrc.h"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/cli_run.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

using namespace lrc;
using namespace lrc::test;

namespace {

// Three ROIs along a bar: two ends with one handle each, a middle ROI with two
// handles (the general blend path).
Baked three_roi_bar(offline::Precision precision = offline::Precision::single) {
  const offline::Mesh bar = offline::make_bar(12, 90, 0.1, 3.0);
  offline::RoiSpec top = roi_where(
      bar, "top", [](const Eigen::Vector3d& x) { return x.z() > 2.2; },
      [](const Eigen::Vector3d& x) { return x.z() > 2.9; });
  offline::RoiSpec bottom = roi_where(
      bar, "bottom", [](const Eigen::Vector3d& x) { return x.z() < 0.8; },
      [](const Eigen::Vector3d& x) { return x.z() < 0.1; });
  offline::RoiSpec middle = roi_where(
      bar, "middle", [](const Eigen::Vector3d& x) { return x.z() > 1.1 && x.z() < 1.9; },
      [](const Eigen::Vector3d& x) { return x.z() > 1.45 && x.z() < 1.55; });
  offline::HandleSpec upper;
  upper.name = "upper";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const double z = bar.positions[v].z();
    if (z > 1.8 && z < 1.9) upper.vertices.push_back(v);
  }
  middle.handles.push_back(upper);
  return bake_and_load(bar, {top, bottom, middle}, precision);
}

void set_edit(PoseBuffers& p, int variant, bool position_only) {
  for (size_t k = 0; k < p.handles.size(); ++k) {
    const float axis[3] = {1.0f, 0.3f * float(k), 0.1f * float(variant)};
    const float t[3] = {0.02f * float(k + 1), -0.1f * float(variant), 0.05f};
    p.handles[k] = transform_axis_angle(axis, 0.4f + 0.25f * float(k) + 0.1f * float(variant), 1.0f, t);
    p.handles[k].position_only = position_only && k % 2 == 0;
  }
}

struct Mode {
  Blend blend;
  uint32_t iterations;
  bool position_only;
};
constexpr Mode kModes[] = {{Blend::linear, 0, false},
                           {Blend::rotation, 0, false},
                           {Blend::linear, 5, false},
                           {Blend::linear, 4, true},
                           {Blend::rotation, 3, true}};

// run() and the split job (ROIs in reverse order) on the same edit: same bytes.
void check_split_matches_run(const Asset* a, int variant, const Mode& m) {
  PoseBuffers single(a, -1.0f), split(a, -2.0f);
  set_edit(single, variant, m.position_only);
  set_edit(split, variant, m.position_only);
  PoseJob j1 = single.job(m.blend), j2 = split.job(m.blend);
  j1.iterations = j2.iterations = m.iterations;
  REQUIRE(j1.run() == Status::ok);
  REQUIRE(j2.begin() == Status::ok);
  for (uint32_t r = asset_roi_count(a); r-- > 0;) REQUIRE(j2.solve_roi(r) == Status::ok);
  REQUIRE(j2.finish() == Status::ok);
  CHECK(std::memcmp(single.positions.data(), split.positions.data(),
                    single.positions.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(single.normals.data(), split.normals.data(), single.normals.size() * sizeof(float)) == 0);
}

// The vertices whose height (y, as a fraction of the extent) lies in (f0, f1); the
// handle: those above handle_from.
offline::RoiSpec height_slab(const offline::Mesh& mesh, const std::string& name, double f0, double f1,
                             double handle_from) {
  Eigen::Vector3d lo = mesh.positions[0], hi = lo;
  for (const Eigen::Vector3d& x : mesh.positions) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  offline::RoiSpec roi;
  roi.name = name;
  offline::HandleSpec h;
  h.name = "top";
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const double f = (mesh.positions[v].y() - lo.y()) / (hi.y() - lo.y());
    if (f > f0 && f < f1) roi.region.push_back(v);
    if (f > handle_from && f < f1) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

bool untouched(const std::vector<float>& v, float fill) {
  for (float x : v)
    if (std::memcmp(&x, &fill, sizeof x) != 0) return false;
  return true;
}

}  // namespace

TEST_CASE(
    "split job: begin + solve_roi (any order) + finish writes run()'s bytes, multi-ROI, every mode, float "
    "and double") {
  for (const offline::Precision precision :
       {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = three_roi_bar(precision);
    const Asset* a = b.asset.get();
    REQUIRE(asset_roi_count(a) == 3);
    for (const Mode& m : kModes)
      for (int variant = 0; variant < 2; ++variant) {
        CAPTURE(asset_is_double(a));
        CAPTURE(int(m.blend));
        CAPTURE(m.iterations);
        CAPTURE(m.position_only);
        CAPTURE(variant);
        check_split_matches_run(a, variant, m);
      }
  }
}

TEST_CASE("split job: an idle ROI in the split job is the rest pose, the others match run()") {
  const Baked b = three_roi_bar();
  const Asset* a = b.asset.get();
  PoseBuffers single(a), split(a);
  set_edit(single, 1, false);
  single.handles[1] = transform_identity();  // ROI "bottom" idle
  split.handles = single.handles;
  REQUIRE(single.job().run() == Status::ok);
  const PoseJob j = split.job();
  REQUIRE(j.begin() == Status::ok);
  for (uint32_t r = 0; r < asset_roi_count(a); ++r) REQUIRE(j.solve_roi(r) == Status::ok);
  REQUIRE(j.finish() == Status::ok);
  CHECK(split.positions == single.positions);
  const float* rest = asset_rest_positions(a);
  for (uint32_t v : b.rois[1].region)
    CHECK(std::memcmp(&split.positions[3 * size_t(v)], &rest[3 * size_t(v)], 12) == 0);
}

TEST_CASE("split job: frames in a row on one workspace, each matching run()") {
  const Baked b = three_roi_bar();
  const Asset* a = b.asset.get();
  PoseBuffers single(a), split(a);
  for (int frame = 0; frame < 4; ++frame) {
    set_edit(single, frame, false);
    set_edit(split, frame, false);
    REQUIRE(single.job().run() == Status::ok);
    const PoseJob j = split.job();
    REQUIRE(j.begin() == Status::ok);
    for (uint32_t r = 0; r < asset_roi_count(a); ++r)
      REQUIRE(j.solve_roi((r + uint32_t(frame)) % 3) == Status::ok);
    REQUIRE(j.finish() == Status::ok);
    CHECK(split.positions == single.positions);
    CHECK(split.normals == single.normals);
  }
}

TEST_CASE(
    "split job: a missing, repeated, out-of-range or failed ROI makes finish() refuse with the outputs "
    "untouched") {
  const Baked b = three_roi_bar();
  const Asset* a = b.asset.get();
  PoseBuffers p(a, -3.0f);
  set_edit(p, 0, false);
  const PoseJob j = p.job();

  SUBCASE("no begin(): solve_roi and finish refuse") {
    std::memset(p.workspace, 0, p.workspace_size);
    CHECK(j.solve_roi(0) == Status::invalid_argument);
    CHECK(j.finish() == Status::invalid_argument);
  }
  SUBCASE("a ROI not solved") {
    REQUIRE(j.begin() == Status::ok);
    REQUIRE(j.solve_roi(0) == Status::ok);
    REQUIRE(j.solve_roi(2) == Status::ok);
    CHECK(j.finish() == Status::invalid_argument);
  }
  SUBCASE("a ROI solved twice, a ROI out of range") {
    REQUIRE(j.begin() == Status::ok);
    REQUIRE(j.solve_roi(1) == Status::ok);
    CHECK(j.solve_roi(1) == Status::invalid_argument);
    CHECK(j.solve_roi(3) == Status::invalid_argument);
    CHECK(j.solve_roi(0xffffffffu) == Status::invalid_argument);
  }
  SUBCASE("a ROI whose guard fails: its status from solve_roi and from finish") {
    REQUIRE(j.begin() == Status::ok);
    // Misuse (inputs changed after begin()), caught by the per-ROI guard: NaN displacements.
    p.handles[1].translation[0] = std::nanf("");
    for (uint32_t r = 0; r < 3; ++r) CHECK(j.solve_roi(r) == (r == 1 ? Status::unstable_solve : Status::ok));
    CHECK(j.finish() == Status::unstable_solve);
    CHECK(j.finish() == Status::unstable_solve);  // still refused
  }
  SUBCASE("a refused begin() makes the frame refuse even after an earlier good begin()") {
    REQUIRE(j.begin() == Status::ok);
    p.handles[0].linear[0] = std::nanf("");
    CHECK(j.begin() == Status::bad_transform);
    p.handles[0] = transform_identity();  // valid again, but no begin() since the refusal
    CHECK(j.solve_roi(0) == Status::invalid_argument);
    CHECK(j.finish() == Status::invalid_argument);
  }
  SUBCASE("a second finish() without begin() refuses") {
    REQUIRE(j.run() == Status::ok);
    std::fill(p.positions.begin(), p.positions.end(), -3.0f);
    std::fill(p.normals.begin(), p.normals.end(), -3.0f);
    CHECK(j.finish() == Status::invalid_argument);
  }
  CHECK(untouched(p.positions, -3.0f));
  CHECK(untouched(p.normals, -3.0f));
}

TEST_CASE(
    "split job: the C mirror (lrc_pose_begin / lrc_pose_solve_roi / lrc_pose_finish) writes lrc_pose's "
    "bytes") {
  const Baked b = three_roi_bar();
  const Asset* a = b.asset.get();
  PoseBuffers single(a), split(a);
  set_edit(single, 1, false);
  split.handles = single.handles;
  auto c_job = [&](PoseBuffers& p) {
    lrc_pose_job c{};
    c.asset = reinterpret_cast<const lrc_asset*>(a);
    c.handles = reinterpret_cast<const lrc_handle_transform*>(p.handles.data());
    c.handle_count = p.handles.size();
    c.blend = LRC_BLEND_ROTATION;
    c.normalize = LRC_NORMALIZE_AUTOMATIC;
    c.workspace = p.workspace;
    c.workspace_size = p.workspace_size;
    c.output = {p.positions.data(), 12, p.normals.data(), 12, p.positions.size() / 3, nullptr, 0};
    c.iterations = 2;
    return c;
  };
  const lrc_pose_job c1 = c_job(single), c2 = c_job(split);
  REQUIRE(lrc_pose(&c1) == LRC_STATUS_OK);
  CHECK(lrc_pose_finish(&c2) == LRC_STATUS_INVALID_ARGUMENT);
  REQUIRE(lrc_pose_begin(&c2) == LRC_STATUS_OK);
  CHECK(lrc_pose_finish(&c2) == LRC_STATUS_INVALID_ARGUMENT);
  for (uint32_t r = 0; r < 3; ++r) REQUIRE(lrc_pose_solve_roi(&c2, r) == LRC_STATUS_OK);
  CHECK(lrc_pose_solve_roi(&c2, 3) == LRC_STATUS_INVALID_ARGUMENT);
  CHECK(lrc_pose_solve_roi(nullptr, 0) == LRC_STATUS_INVALID_ARGUMENT);
  REQUIRE(lrc_pose_finish(&c2) == LRC_STATUS_OK);
  CHECK(split.positions == single.positions);
  CHECK(split.normals == single.normals);
}

TEST_CASE("split job: on armadillo-14k with four ROIs, the split job writes run()'s bytes") {
  const std::string path = shared_mesh("armadillo-14k.obj");
  if (path.empty()) return;  // recorded as skipped
  const offline::Mesh mesh = offline::import_mesh_file(path).mesh;
  // Four slabs across the height (disjoint), each with its top as the handle.
  std::vector<offline::RoiSpec> rois;
  for (int k = 0; k < 4; ++k) {
    const double f0 = 0.05 + 0.23 * k, f1 = f0 + 0.18;
    rois.push_back(height_slab(mesh, "slab" + std::to_string(k), f0, f1, f1 - 0.018));
  }
  const Baked b = bake_and_load(mesh, rois);
  for (const Mode& m : {kModes[0], kModes[2]}) {
    CAPTURE(m.iterations);
    check_split_matches_run(b.asset.get(), 0, m);
  }
}

TEST_CASE("workspace: under 60 bytes per ROI vertex on armadillo-43k (one whole-mesh ROI)") {
  const std::string path = shared_mesh("armadillo-43k.obj");
  if (path.empty()) return;  // recorded as skipped
  const offline::Mesh mesh = offline::import_mesh_file(path).mesh;
  // Every vertex in the ROI but a fixed cap at the bottom; the top 5 % the handle.
  const offline::RoiSpec roi = height_slab(mesh, "body", 0.02, 2.0, 0.95);
  const Baked b = bake_and_load(mesh, {roi});
  const Asset* a = b.asset.get();
  RoiInfo info{};
  REQUIRE(asset_roi_info(a, 0, &info) == Status::ok);
  const double per_vertex = double(pose_workspace_size(a)) / double(info.vertex_count);
  MESSAGE("armadillo-43k: " << pose_workspace_size(a) << " workspace bytes, " << info.vertex_count
                            << " ROI vertices (" << asset_vertex_count(a) << " in the mesh): " << per_vertex
                            << " bytes per ROI vertex");
  CHECK(per_vertex < 60.0);
  CHECK(pose_workspace_size(a) < 60 * size_t(asset_vertex_count(a)));
  PoseBuffers p(a);  // and it poses in that workspace
  set_edit(p, 0, false);
  CHECK(p.job().run() == Status::ok);
}

TEST_CASE(
    "batch job: solve_roi_batch over 11 instances (modes, iterations and an idle one mixed) writes each "
    "run()'s bytes") {
  for (const offline::Precision precision :
       {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = three_roi_bar(precision);
    const Asset* a = b.asset.get();
    CAPTURE(asset_is_double(a));
    constexpr int kInstances = 11;  // a chunk of 8 and one of 3 (batches of 2 and 1)
    std::vector<std::unique_ptr<PoseBuffers>> single, batch;
    std::vector<PoseJob> jobs;
    for (int i = 0; i < kInstances; ++i) {
      single.push_back(std::make_unique<PoseBuffers>(a));
      batch.push_back(std::make_unique<PoseBuffers>(a, -5.0f));
      set_edit(*single.back(), i, i % 3 == 2);
      if (i == 4)
        single.back()->handles[2] = transform_identity();  // ROI "middle" (handles 2, 3) partly at rest
      if (i == 6) single.back()->handles[0] = transform_identity();  // ROI "top" idle for instance 6
      batch.back()->handles = single.back()->handles;
      const Blend blend = i % 2 ? Blend::rotation : Blend::linear;
      PoseJob j1 = single.back()->job(blend);
      j1.iterations = uint32_t(i % 4 == 1 ? 3 : 0);
      REQUIRE(j1.run() == Status::ok);
      jobs.push_back(batch.back()->job(blend));
      jobs.back().iterations = j1.iterations;
      REQUIRE(jobs.back().begin() == Status::ok);
    }
    for (uint32_t r = 0; r < asset_roi_count(a); ++r)
      REQUIRE(PoseJob::solve_roi_batch(jobs.data(), kInstances, r) == Status::ok);
    for (int i = 0; i < kInstances; ++i) {
      CAPTURE(i);
      REQUIRE(jobs[size_t(i)].finish() == Status::ok);
      CHECK(batch[size_t(i)]->positions == single[size_t(i)]->positions);
      CHECK(batch[size_t(i)]->normals == single[size_t(i)]->normals);
    }
  }
}

TEST_CASE(
    "batch job: a job of another asset, a workspace twice, a ROI already solved: that job refused, the "
    "others solved") {
  const Baked b = three_roi_bar(), other = three_roi_bar();
  const Asset* a = b.asset.get();
  PoseBuffers p0(a), p1(a), p2(other.asset.get()), expect(a);
  for (PoseBuffers* p : {&p0, &p1, &p2, &expect}) set_edit(*p, 1, false);
  REQUIRE(expect.job().run() == Status::ok);
  const PoseJob j0 = p0.job(), j1 = p1.job(), j2 = p2.job();
  for (const PoseJob& j : {j0, j1, j2}) REQUIRE(j.begin() == Status::ok);
  REQUIRE(j1.solve_roi(0) == Status::ok);
  const PoseJob batch[] = {j0, j0, j1, j2};
  CHECK(PoseJob::solve_roi_batch(batch, 4, 0) ==
        Status::invalid_argument);       // j0 twice, j1 solved, j2 another asset
  CHECK(j2.solve_roi(0) == Status::ok);  // j2's state was left pending
  CHECK(PoseJob::solve_roi_batch(batch, 4, 3) == Status::invalid_argument);  // ROI out of range
  CHECK(PoseJob::solve_roi_batch(nullptr, 1, 0) == Status::invalid_argument);
  CHECK(PoseJob::solve_roi_batch(nullptr, 0, 0) == Status::ok);
  const PoseJob rest[] = {j0, j1};
  REQUIRE(PoseJob::solve_roi_batch(rest, 2, 1) == Status::ok);
  REQUIRE(PoseJob::solve_roi_batch(rest, 2, 2) == Status::ok);
  REQUIRE(j0.finish() == Status::ok);
  REQUIRE(j1.finish() == Status::ok);
  CHECK(p0.positions == expect.positions);
  CHECK(p1.positions == expect.positions);
  // The C mirror: two C jobs in one call.
  lrc_pose_job c[2] = {};
  for (int i = 0; i < 2; ++i) {
    PoseBuffers& p = i ? p1 : p0;
    c[i].asset = reinterpret_cast<const lrc_asset*>(a);
    c[i].handles = reinterpret_cast<const lrc_handle_transform*>(p.handles.data());
    c[i].handle_count = p.handles.size();
    c[i].workspace = p.workspace;
    c[i].workspace_size = p.workspace_size;
    c[i].output = {p.positions.data(), 12, p.normals.data(), 12, p.positions.size() / 3, nullptr, 0};
    std::fill(p.positions.begin(), p.positions.end(), 0.0f);
    REQUIRE(lrc_pose_begin(&c[i]) == LRC_STATUS_OK);
  }
  for (uint32_t r = 0; r < 3; ++r) REQUIRE(lrc_pose_solve_roi_batch(c, 2, r) == LRC_STATUS_OK);
  for (int i = 0; i < 2; ++i) REQUIRE(lrc_pose_finish(&c[i]) == LRC_STATUS_OK);
  CHECK(p0.positions == expect.positions);
  CHECK(p1.positions == expect.positions);
}

TEST_CASE(
    "split job: the creature and figure samples (lrc-make-samples) split give run()'s bytes, with and "
    "without refinement") {
  for (const char* name : {"creature", "figure"}) {
    CAPTURE(name);
    const std::string path = std::string(LRC_BINARY_DIR) + "/samples/" + name + ".lrc";
    if (!file_exists(path)) {
      skip(path + " absent (made by the build's samples step)");
      continue;
    }
    Asset* loaded = nullptr;
    REQUIRE(load_asset_file(path.c_str(), &loaded) == Status::ok);
    const AssetPtr asset(loaded);
    REQUIRE(asset_roi_count(loaded) > 1);
    for (const Mode& m : kModes) {
      CAPTURE(int(m.blend));
      CAPTURE(m.iterations);
      CAPTURE(m.position_only);
      check_split_matches_run(loaded, 1, m);
    }
  }
}
