// Per-frame inputs are untrusted too: bad handle transforms and bad job setups
// return the documented Status and leave the output buffers byte-for-byte untouched.
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

using namespace lrc;
using namespace lrc::test;

namespace {

const Baked& small_asset(bool dbl) {
  static const offline::Mesh bar = offline::make_bar(8, 20, 0.1, 1.0);
  auto rois = [] {
    offline::RoiSpec roi = roi_where(
        bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
        [](const Eigen::Vector3d& x) { return x.z() > 0.95; });
    offline::HandleSpec mid;
    mid.name = "mid";
    for (uint32_t v : roi.region)
      if (std::fabs(bar.positions[v].z() - 0.65) < 0.03) mid.vertices.push_back(v);
    roi.handles.push_back(mid);
    return std::vector<offline::RoiSpec>{roi};
  };
  static const Baked f = bake_and_load(bar, rois(), offline::Precision::single);
  static const Baked d = bake_and_load(bar, rois(), offline::Precision::double_precision);
  return dbl ? d : f;
}

constexpr uint8_t kSentinel = 0xA5;

// Buffers for one job, filled with a sentinel so that any write shows.
struct Frame {
  const Asset* asset;
  size_t ws_size;
  void* ws;
  std::vector<uint8_t> positions, normals;
  std::vector<HandleTransform> handles;
  explicit Frame(const Asset* a)
      : asset(a),
        ws_size(pose_workspace_size(a)),
        ws(std::aligned_alloc(kWorkspaceAlignment, ws_size + 64)),
        positions(12 * size_t(asset_render_vertex_count(a)) + 64, kSentinel),
        normals(positions.size(), kSentinel),
        handles(asset_handle_count(a)) {}
  ~Frame() { std::free(ws); }
  PoseJob job() {
    PoseJob j;
    j.asset = asset;
    j.handles = handles.data();
    j.handle_count = handles.size();
    j.workspace = ws;
    j.workspace_size = ws_size;
    j.output.positions = reinterpret_cast<float*>(positions.data());
    j.output.normals = reinterpret_cast<float*>(normals.data());
    j.output.vertex_count = asset_render_vertex_count(asset);
    return j;
  }
  bool untouched() const {
    for (uint8_t b : positions)
      if (b != kSentinel) return false;
    for (uint8_t b : normals)
      if (b != kSentinel) return false;
    return true;
  }
};

HandleTransform with_linear(std::initializer_list<float> m) {
  HandleTransform t;
  std::copy(m.begin(), m.end(), t.linear);
  return t;
}

}  // namespace

TEST_CASE("pose inputs: bad handle transforms give bad_transform and leave the outputs untouched") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  struct Case {
    std::string what;
    HandleTransform t;
  };
  std::vector<Case> cases;
  for (int k = 0; k < 9; ++k) {
    HandleTransform t;
    t.linear[k] = nan;
    cases.push_back({"NaN in linear[" + std::to_string(k) + "]", t});
    t.linear[k] = (k % 2) ? inf : -inf;
    cases.push_back({"Inf in linear[" + std::to_string(k) + "]", t});
    t = HandleTransform();
    t.linear[k] = 1e9f;
    cases.push_back({"1e9 in linear[" + std::to_string(k) + "]", t});
  }
  for (int k = 0; k < 3; ++k) {
    HandleTransform t;
    t.translation[k] = nan;
    cases.push_back({"NaN translation[" + std::to_string(k) + "]", t});
    t.translation[k] = -inf;
    cases.push_back({"-Inf translation[" + std::to_string(k) + "]", t});
    t.translation[k] = 1e9f;
    cases.push_back({"1e9 translation[" + std::to_string(k) + "]", t});
  }
  cases.push_back({"all-zero A", with_linear({0, 0, 0, 0, 0, 0, 0, 0, 0})});
  cases.push_back({"rank-1 A", with_linear({1, 2, 3, 2, 4, 6, -1, -2, -3})});
  cases.push_back({"rank-2 A", with_linear({1, 0, 0, 0, 1, 0, 0, 0, 0})});
  cases.push_back(
      {"nearly singular A (1e-10 scale on one axis)", with_linear({1, 0, 0, 0, 1, 0, 0, 0, 1e-10f})});
  cases.push_back({"mirror A (det -1)", with_linear({-1, 0, 0, 0, 1, 0, 0, 0, 1})});
  cases.push_back({"point reflection A (det -1)", with_linear({-1, 0, 0, 0, -1, 0, 0, 0, -1})});
  cases.push_back({"scaled mirror A (det -8)", with_linear({0, 2, 0, 2, 0, 0, 0, 0, 2})});
  cases.push_back({"absurd uniform A (1e9 I)", with_linear({1e9f, 0, 0, 0, 1e9f, 0, 0, 0, 1e9f})});
  {
    const float axis[3] = {0, 0, 1};
    HandleTransform t = transform_axis_angle(axis, 0.5f);
    t.rotation_vector[0] = nan;
    cases.push_back({"NaN rotation vector", t});
    t = transform_axis_angle(axis, 0.5f);
    t.rotation_vector[2] = 1e9f;
    cases.push_back({"absurd rotation vector", t});
    // The scale reaches the job only through A (HandleTransform::scale is not read).
    cases.push_back({"NaN scale through transform_axis_angle", transform_axis_angle(axis, 0.5f, nan)});
    cases.push_back({"zero scale through transform_axis_angle", transform_axis_angle(axis, 0.5f, 0.0f)});
    cases.push_back({"1e-8 scale through transform_axis_angle (below the one scale floor)",
                     transform_axis_angle(axis, 0.5f, 1e-8f)});
    cases.push_back({"1e-8 scale through transform_matrix (the same floor)",
                     with_linear({1e-8f, 0, 0, 0, 1e-8f, 0, 0, 0, 1e-8f})});
  }
  for (bool dbl : {false, true}) {
    const Asset* a = small_asset(dbl).asset.get();
    REQUIRE(asset_handle_count(a) == 2);
    for (const Case& c : cases)
      for (size_t which = 0; which < 2; ++which)
        for (Blend blend : {Blend::linear, Blend::rotation}) {
          Frame f(a);
          f.handles[which] = c.t;
          PoseJob job = f.job();
          job.blend = blend;
          CHECK_MESSAGE(job.validate() == Status::bad_transform, c.what);
          CHECK_MESSAGE(job.run() == Status::bad_transform, c.what << " (handle " << which << ")");
          CHECK_MESSAGE(f.untouched(), c.what << ": outputs were written");
        }
    // The same frame with good transforms writes the outputs.
    Frame f(a);
    CHECK(f.job().run() == Status::ok);
    CHECK(!f.untouched());
  }
}

TEST_CASE("pose inputs: bad job setups give the documented status and leave the outputs untouched") {
  for (bool dbl : {false, true}) {
    const Asset* a = small_asset(dbl).asset.get();
    struct Case {
      const char* what;
      void (*edit)(PoseJob&);
      Status expect;
    };
    const Case cases[] = {
        {"null asset", [](PoseJob& j) { j.asset = nullptr; }, Status::invalid_argument},
        {"null workspace", [](PoseJob& j) { j.workspace = nullptr; }, Status::invalid_argument},
        {"null positions", [](PoseJob& j) { j.output.positions = nullptr; }, Status::invalid_argument},
        {"null handles", [](PoseJob& j) { j.handles = nullptr; }, Status::invalid_argument},
        {"handle_count - 1", [](PoseJob& j) { j.handle_count -= 1; }, Status::invalid_argument},
        {"handle_count + 1", [](PoseJob& j) { j.handle_count += 1; }, Status::invalid_argument},
        {"handle_count 0", [](PoseJob& j) { j.handle_count = 0; }, Status::invalid_argument},
        {"bad blend", [](PoseJob& j) { j.blend = Blend(7); }, Status::invalid_argument},
        {"bad normalize", [](PoseJob& j) { j.normalize = Normalize(9); }, Status::invalid_argument},
        {"misaligned workspace (+8)", [](PoseJob& j) { j.workspace = static_cast<char*>(j.workspace) + 8; },
         Status::invalid_argument},
        {"misaligned workspace (+32)", [](PoseJob& j) { j.workspace = static_cast<char*>(j.workspace) + 32; },
         Status::invalid_argument},
        {"workspace one byte too small", [](PoseJob& j) { j.workspace_size -= 1; },
         Status::workspace_too_small},
        {"workspace size 0", [](PoseJob& j) { j.workspace_size = 0; }, Status::workspace_too_small},
        {"output one vertex too small", [](PoseJob& j) { j.output.vertex_count -= 1; },
         Status::output_too_small},
        {"output vertex_count 0", [](PoseJob& j) { j.output.vertex_count = 0; }, Status::output_too_small},
        {"position stride 8", [](PoseJob& j) { j.output.position_stride = 8; }, Status::invalid_argument},
        {"normal stride 0", [](PoseJob& j) { j.output.normal_stride = 0; }, Status::invalid_argument},
    };
    for (const Case& c : cases) {
      Frame f(a);
      PoseJob job = f.job();
      c.edit(job);
      CHECK_MESSAGE(job.validate() == c.expect, std::string(c.what));
      CHECK_MESSAGE(job.run() == c.expect, std::string(c.what)
                                               << ": " << std::string(status_message(job.run())));
      CHECK_MESSAGE(f.untouched(), std::string(c.what) << ": outputs were written");
    }
    // Null normals are allowed (stride ignored), a larger output and a bigger workspace too.
    Frame f(a);
    PoseJob job = f.job();
    job.output.normals = nullptr;
    job.output.normal_stride = 0;
    job.output.vertex_count += 5;
    job.workspace_size += 64;
    CHECK(job.run() == Status::ok);
    CHECK(std::all_of(f.normals.begin(), f.normals.end(), [](uint8_t b) { return b == kSentinel; }));
  }
  CHECK(pose_workspace_size(nullptr) == 0);
}
