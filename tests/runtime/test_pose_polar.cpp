// One validation rule for every way a handle
// transform enters, a polar that is robust for every matrix it accepts, quaternion
// and enum reporting, load_asset_file on a directory, normals at extreme scales.
#include "lrc/lrc.h"
#include "lrc/offline/procedural.hpp"
#include "mat3.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

// A bar scaled by `scale`, ROI z > 0.3 of the length, one handle = the one-ring
// of a free vertex at mid-height (that vertex then has harmonic weight exactly 1).
Baked ring_handle_bar(double scale, offline::Precision precision, uint32_t* centre_out = nullptr) {
  offline::Mesh bar = offline::make_bar(8, 20, 0.1, 1.0);
  for (Eigen::Vector3d& p : bar.positions) p *= scale;
  const offline::Topology topo = offline::build_topology(bar);
  uint32_t centre = 0;
  double best = 1e300;
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const double d = std::fabs(bar.positions[v].z() / scale - 0.65) + (topo.boundary[v] ? 1.0 : 0.0);
    if (d < best) best = d, centre = v;
  }
  offline::RoiSpec roi;
  roi.name = "bend";
  for (uint32_t v = 0; v < bar.positions.size(); ++v)
    if (bar.positions[v].z() / scale > 0.3) roi.region.push_back(v);
  offline::HandleSpec h;
  h.name = "ring";
  for (uint32_t e = topo.ring_begin[centre]; e < topo.ring_begin[centre + 1]; ++e)
    h.vertices.push_back(topo.ring[e]);
  roi.handles.push_back(h);
  if (centre_out) *centre_out = centre;
  return bake_and_load(bar, {roi}, precision);
}

Status pose_once(const Asset* a, const HandleTransform& t, Normalize nz, Blend blend,
                 std::vector<float>* positions = nullptr, std::vector<float>* normals = nullptr) {
  PoseBuffers p(a, 7.0f);
  p.handles[0] = t;
  const Status s = p.job(blend, nz).run();
  if (positions) *positions = p.positions;
  if (normals) *normals = p.normals;
  return s;
}

}  // namespace

TEST_CASE(
    "polar: the issue-10 case (1e-6 scale matrix, normalize always, a weight-1 vertex) gives finite "
    "positions") {
  for (auto precision : {offline::Precision::single, offline::Precision::double_precision}) {
    uint32_t centre = 0;
    const Baked b = ring_handle_bar(1.0, precision, &centre);
    const float m[9] = {1e-6f, 0, 0, 0, 1e-6f, 0, 0, 0, 1e-6f};
    for (Blend blend : {Blend::linear, Blend::rotation})
      for (Normalize nz : {Normalize::always, Normalize::never, Normalize::automatic}) {
        std::vector<float> pos, nrm;
        REQUIRE(pose_once(b.asset.get(), transform_matrix(m), nz, blend, &pos, &nrm) == Status::ok);
        for (float f : pos) REQUIRE(std::isfinite(f));
        for (float f : nrm) REQUIRE(std::isfinite(f));
      }
  }
}

TEST_CASE("polar: scale-invariant and finite from 1e-7 to 1e4, in float and double") {
  const double scales[] = {1e-7, 1e-6, 1e-3, 1, 1e3, 1e4};
  for (double s : scales) {
    CAPTURE(s);
    detail::Mat3<float> f{
        {float(s) * 0.9f, float(s) * 0.1f, 0, -float(s) * 0.2f, float(s) * 1.1f, 0, 0, 0, float(s)}};
    detail::Mat3<double> d{{s * 0.9, s * 0.1, 0, -s * 0.2, s * 1.1, 0, 0, 0, s}};
    REQUIRE(detail::polar_rotation(f));
    REQUIRE(detail::polar_rotation(d));
    for (int k = 0; k < 9; ++k) {
      REQUIRE(std::isfinite(f.m[k]));
      CHECK(std::fabs(double(f.m[k]) - d.m[k]) < 1e-5);
    }
    const detail::Mat3<double> g = detail::mul(detail::transpose(d), d);
    for (int k = 0; k < 9; ++k) CHECK(std::fabs(g.m[k] - (k % 4 == 0 ? 1.0 : 0.0)) < 1e-12);
  }
  detail::Mat3<float> zero{{0, 0, 0, 0, 0, 0, 0, 0, 0}};
  CHECK_FALSE(detail::polar_rotation(zero));
  for (float v : zero.m) CHECK(v == 0.0f);  // left unchanged
}

TEST_CASE("transform validation: one rule for matrix, axis-angle, quaternion and C API") {
  const Baked b = ring_handle_bar(1.0, offline::Precision::single);
  const Asset* a = b.asset.get();
  const float axis[3] = {0, 0, 1}, q_identity[4] = {0, 0, 0, 1};
  for (float s : {1e-6f, 1e-3f, 1.0f, 1e3f, 1e-8f, 0.0f, -1.0f}) {
    CAPTURE(s);
    const float m[9] = {s, 0, 0, 0, s, 0, 0, 0, s};
    const Status via_matrix = pose_once(a, transform_matrix(m), Normalize::always, Blend::linear);
    CHECK(via_matrix == (s >= 1e-6f ? Status::ok : Status::bad_transform));
    CHECK(pose_once(a, transform_axis_angle(axis, 0.0f, s), Normalize::always, Blend::linear) == via_matrix);
    CHECK(pose_once(a, transform_axis_angle(axis, 0.5f, s), Normalize::always, Blend::rotation) ==
          via_matrix);
    CHECK(pose_once(a, transform_quaternion(q_identity, s), Normalize::always, Blend::linear) == via_matrix);
    const lrc_handle_transform c = lrc_transform_matrix(m, nullptr);
    HandleTransform viac;
    std::memcpy(viac.linear, c.linear, sizeof viac.linear);
    CHECK(pose_once(a, viac, Normalize::always, Blend::linear) == via_matrix);
  }
}

TEST_CASE("transform_quaternion: NaN, Inf, zero and null quaternions are reported, not the identity") {
  const Baked b = ring_handle_bar(1.0, offline::Precision::single);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float bad[][4] = {{0, 0, 0, 0}, {nan, 0, 0, 1}, {0, 0, 0, nan}, {inf, 0, 0, 1}, {0, -inf, 0, 0}};
  for (const auto& q : bad) {
    for (Blend blend : {Blend::linear, Blend::rotation}) {
      CHECK(pose_once(b.asset.get(), transform_quaternion(q), Normalize::automatic, blend) ==
            Status::bad_transform);
      const lrc_handle_transform c = lrc_transform_quaternion(q, 1.0f, nullptr);
      CHECK(std::isnan(c.linear[0]));
    }
  }
  CHECK(std::isnan(transform_quaternion(nullptr).linear[0]));
  // Tiny and huge finite quaternions are fine (normalized in double).
  const float tiny[4] = {0, 0, 1e-30f, 1e-30f}, huge[4] = {0, 0, 1e30f, 1e30f};
  const HandleTransform t = transform_quaternion(tiny), h = transform_quaternion(huge);
  CHECK(std::fabs(t.linear[1] + 1.0f) < 1e-5f);  // 90 degrees about z: linear[1] = -sin
  CHECK(std::fabs(h.linear[1] + 1.0f) < 1e-5f);
  CHECK(pose_once(b.asset.get(), t, Normalize::automatic, Blend::linear) == Status::ok);
  // A zero axis: NaN fields too (bad_transform; Status has no finer value for it).
  const float zero_axis[3] = {0, 0, 0}, tiny_axis[3] = {0, 0, 1e-25f};
  CHECK(pose_once(b.asset.get(), transform_axis_angle(zero_axis, 0.5f), Normalize::automatic,
                  Blend::linear) == Status::bad_transform);
  CHECK(pose_once(b.asset.get(), transform_axis_angle(tiny_axis, 0.5f), Normalize::automatic,
                  Blend::linear) == Status::ok);
}

TEST_CASE("lrc_pose: out-of-range blend and normalize values fail as integers (no UB), outputs untouched") {
  const Baked b = ring_handle_bar(1.0, offline::Precision::single);
  const lrc_asset* asset = reinterpret_cast<const lrc_asset*>(b.asset.get());
  PoseBuffers p(b.asset.get(), 7.0f);
  std::vector<uint8_t> ws(lrc_pose_workspace_size(asset) + 64);
  void* aligned = reinterpret_cast<void*>((reinterpret_cast<uintptr_t>(ws.data()) + 63) / 64 * 64);
  lrc_handle_transform h = lrc_transform_identity();
  for (uint32_t blend : {0u, 2u, 0x7fffffffu, 0x80000000u, 0xffffffffu})
    for (uint32_t nz : {0u, 3u, 0x80000000u, 0xffffffffu}) {
      CAPTURE(blend);
      CAPTURE(nz);
      std::fill(p.positions.begin(), p.positions.end(), 7.0f);
      lrc_pose_job job;
      std::memset(&job, 0, sizeof job);
      job.asset = asset;
      job.handles = &h;
      job.handle_count = 1;
      std::memcpy(&job.blend, &blend, sizeof blend);  // any bit pattern a C caller can store
      std::memcpy(&job.normalize, &nz, sizeof nz);
      job.workspace = aligned;
      job.workspace_size = lrc_pose_workspace_size(asset);
      job.output.positions = p.positions.data();
      job.output.position_stride = 12;
      job.output.normal_stride = 12;
      job.output.vertex_count = p.positions.size() / 3;
      const bool valid = blend == 0 && nz == 0;
      CHECK(lrc_pose(&job) == (valid ? LRC_STATUS_OK : LRC_STATUS_INVALID_ARGUMENT));
      if (!valid)
        for (float f : p.positions) REQUIRE(f == 7.0f);
    }
}

TEST_CASE("load_asset_file: a directory is an i/o error, not a huge allocation") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  Asset* a = reinterpret_cast<Asset*>(uintptr_t(1));
  CHECK(load_asset_file(dir.c_str(), &a) == Status::io_error);
  CHECK(a == nullptr);
  lrc_asset* c = nullptr;
  CHECK(lrc_load_asset_file(dir.c_str(), &c, nullptr) == LRC_STATUS_IO_ERROR);
}

TEST_CASE("normals: unit length at tiny (1e-8) and huge (1e8, 1e12) mesh scales") {
  for (double scale : {1e-8, 1.0, 1e8, 1e12}) {
    CAPTURE(scale);
    const Baked b = ring_handle_bar(scale, offline::Precision::single);
    const float axis[3] = {1, 0, 0};
    std::vector<float> pos, nrm;
    REQUIRE(pose_once(b.asset.get(), transform_axis_angle(axis, 0.6f), Normalize::automatic, Blend::linear,
                      &pos, &nrm) == Status::ok);
    for (size_t v = 0; v < nrm.size() / 3; ++v) {
      const double len = std::sqrt(double(nrm[3 * v]) * nrm[3 * v] + double(nrm[3 * v + 1]) * nrm[3 * v + 1] +
                                   double(nrm[3 * v + 2]) * nrm[3 * v + 2]);
      CAPTURE(v);
      REQUIRE(std::fabs(len - 1.0) < 1e-5);
    }
  }
}

TEST_CASE("workspace: pose_workspace_size() is a multiple of the alignment and the C size is the same") {
  const Baked b = ring_handle_bar(1.0, offline::Precision::single);
  const size_t size = pose_workspace_size(b.asset.get());
  CHECK(size > 0);
  CHECK(size % kWorkspaceAlignment == 0);
  CHECK(lrc_pose_workspace_size(reinterpret_cast<const lrc_asset*>(b.asset.get())) == size);
  // has_rotation_vector is a fixed-width 0/1 flag in both APIs: 2 is invalid_argument.
  PoseBuffers p(b.asset.get(), 7.0f);
  p.handles[0].has_rotation_vector = 2;
  CHECK(p.job().run() == Status::invalid_argument);
  for (float f : p.positions) REQUIRE(f == 7.0f);
}
