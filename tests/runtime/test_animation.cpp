// Animation clips kept in a skinned asset (ANIM, lrc/animation.hpp): sampling
// LINEAR / STEP / CUBICSPLINE channels into joint locals, a clip pose equal to the
// same pose given by joints, the section's load-time checks, and lrc-pose --animation.
#include "skinned_arm.hpp"

#include "lrc/animation.hpp"
#include "lrc/format.hpp"
#include "support/asset_edit.hpp"
#include "support/cli_run.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

using namespace lrc;
using namespace lrc::test;

namespace {

// q = rest * R(axis, degrees), as floats (x, y, z, w).
Eigen::Vector4d rotated(const JointLocal& rest, const Eigen::Vector3d& axis, double degrees) {
  const Eigen::Quaterniond r(double(rest.rotation[3]), double(rest.rotation[0]), double(rest.rotation[1]),
                             double(rest.rotation[2]));
  const Eigen::Quaterniond q =
      r * Eigen::Quaterniond(Eigen::AngleAxisd(degrees * 3.14159265358979323846 / 180, axis.normalized()));
  return q.coeffs();
}

Eigen::Vector4d rotation_of(const JointLocal& l) {
  return {l.rotation[0], l.rotation[1], l.rotation[2], l.rotation[3]};
}

struct AnimEdit : AssetEdit {
  using AssetEdit::AssetEdit;
  uint8_t* section() { return b.data() + entry(format::kAnimations).offset; }
  format::AnimationHeader& header_() { return *reinterpret_cast<format::AnimationHeader*>(section()); }
  format::ClipRecord& clip(size_t c) {
    return reinterpret_cast<format::ClipRecord*>(section() + sizeof(format::AnimationHeader))[c];
  }
  format::ChannelRecord& channel(size_t c) {
    return reinterpret_cast<format::ChannelRecord*>(section() + sizeof(format::AnimationHeader) +
                                                    header_().clip_count * sizeof(format::ClipRecord))[c];
  }
  double* times() { return reinterpret_cast<double*>(&channel(header_().channel_count)); }
  double* values() { return times() + header_().key_count; }
};

Status load(const std::vector<uint8_t>& bytes) { return load_status(bytes); }

}  // namespace

TEST_CASE("animation: the bake keeps the rig's clips; names, durations, channels") {
  const Asset* a = arm().asset.get();
  REQUIRE(asset_animation_count(a) == 2);
  AnimationInfo info;
  REQUIRE(asset_animation_info(a, 0, &info) == Status::ok);
  CHECK(std::string(info.name) == "twist");
  CHECK(info.duration == 2.0f);
  CHECK(info.channel_count == 1);
  REQUIRE(asset_animation_info(a, 1, &info) == Status::ok);
  CHECK(std::string(info.name) == "wave");
  CHECK(info.channel_count == 2);
  CHECK(find_animation(a, "wave") == 1);
  CHECK(find_animation(a, "run") == -1);
  CHECK(asset_animation_info(a, 2, &info) == Status::invalid_argument);
  CHECK(asset_animation_count(nullptr) == 0);
}

TEST_CASE("animation: LINEAR rotation keys slerp, keep the sign past 180 degrees, and hold at the ends") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  const JointLocal rest = p.locals[2];
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (const auto& [time, degrees] : std::vector<std::pair<float, double>>{
           {0.f, 0}, {0.5f, 67.5}, {1.f, 135}, {1.5f, 202.5}, {2.f, 270}, {-1.f, 0}, {9.f, 270}}) {
    CAPTURE(time);
    REQUIRE(sample_animation(a, 0, time, p.locals.data(), p.locals.size()) == Status::ok);
    CHECK((rotation_of(p.locals[2]) - rotated(rest, z, degrees)).norm() < 1e-5);
  }
  // Played to 2 s at 60 fps with the unwrap state carried, the clip's pose is the pose
  // "wrist turned 270 degrees about the bone", rotation vector included; sampled at 2 s
  // from rest (a fresh state) it is the rotation nearest rest, -90 degrees.
  REQUIRE(sample_animation(a, 0, 2.0f, p.locals.data(), p.locals.size()) == Status::ok);
  REQUIRE(p.solve() == Status::ok);
  CHECK(p.rotation_vectors[8] == doctest::Approx(-0.5 * 3.14159265358979323846).epsilon(1e-5));
  std::fill(p.unwrap.begin(), p.unwrap.end(), 0.0f);
  for (int frame = 0; frame <= 120; ++frame) {
    REQUIRE(sample_animation(a, 0, float(frame) / 60.0f, p.locals.data(), p.locals.size()) == Status::ok);
    REQUIRE(p.solve() == Status::ok);
  }
  const std::vector<Eigen::Vector3d> clip = p.lrc();
  CHECK(p.rotation_vectors[8] == doctest::Approx(1.5 * 3.14159265358979323846).epsilon(1e-5));
  SkeletonPose q(a);
  q.rotate("wrist", 0, 0, 1, 270);
  CHECK(max_distance(clip, q.lrc()) < 1e-5);
}

TEST_CASE("animation: CUBICSPLINE and STEP channels; joints no channel animates keep the caller's values") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  const JointLocal shoulder = p.locals[0], wrist = p.locals[2];
  p.locals[1].translation[0] = 0.25f;  // the elbow: not animated by "wave"
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  REQUIRE(sample_animation(a, 1, 1.0f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK((rotation_of(p.locals[0]) - rotated(shoulder, x, 40)).norm() < 1e-6);
  CHECK(p.locals[2].translation[2] == doctest::Approx(wrist.translation[2] + 0.1));
  CHECK(p.locals[1].translation[0] == 0.25f);
  // Zero tangents, symmetric keys: halfway is halfway; STEP holds the earlier key.
  REQUIRE(sample_animation(a, 1, 0.5f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK((rotation_of(p.locals[0]) - rotated(shoulder, x, 20)).norm() < 1e-6);
  REQUIRE(sample_animation(a, 1, 0.999f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK(p.locals[2].translation[2] == wrist.translation[2]);
  // Hermite with zero tangents eases: at a quarter the angle is below a quarter of 40.
  REQUIRE(sample_animation(a, 1, 0.25f, p.locals.data(), p.locals.size()) == Status::ok);
  const double eased = 2 * std::acos(std::fabs(rotation_of(p.locals[0]).dot(rotated(shoulder, x, 0)))) * 180 /
                       3.14159265358979323846;
  CHECK(eased == doctest::Approx(40 * (3 * 0.0625 - 2 * 0.015625)).epsilon(0.02));
}

TEST_CASE("animation: bad arguments") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  const std::vector<JointLocal> before = p.locals;
  CHECK(sample_animation(a, 2, 0.f, p.locals.data(), 3) == Status::invalid_argument);
  CHECK(sample_animation(a, 0, 0.f, p.locals.data(), 2) == Status::invalid_argument);
  CHECK(sample_animation(a, 0, 0.f, nullptr, 3) == Status::invalid_argument);
  CHECK(sample_animation(a, 0, std::nanf(""), p.locals.data(), 3) == Status::bad_transform);
  CHECK(sample_animation(nullptr, 0, 0.f, p.locals.data(), 3) == Status::invalid_argument);
  CHECK(std::memcmp(before.data(), p.locals.data(), before.size() * sizeof(JointLocal)) == 0);
}

TEST_CASE("animation load: checksum-valid inconsistent clips are bad_skeleton (corrupt: animation)") {
  const std::vector<uint8_t>& bytes = arm().bytes;
  REQUIRE(load(bytes) == Status::ok);
  const std::vector<std::pair<const char*, std::function<void(AnimEdit&)>>> cases = {
      {"clip name without NUL", [](AnimEdit& e) { std::memset(e.clip(0).name, 'c', format::kNameCapacity); }},
      {"duplicate clip name", [](AnimEdit& e) { std::strcpy(e.clip(1).name, "twist"); }},
      {"clip channels not contiguous", [](AnimEdit& e) { e.clip(1).channel_begin = 0; }},
      {"duration below the last key", [](AnimEdit& e) { e.clip(0).duration = 1.5; }},
      {"NaN duration", [](AnimEdit& e) { e.clip(0).duration = std::nan(""); }},
      {"channel on a missing joint", [](AnimEdit& e) { e.channel(0).joint = 3; }},
      {"unknown path", [](AnimEdit& e) { e.channel(0).path = 3; }},
      {"unknown interpolation", [](AnimEdit& e) { e.channel(0).interpolation = 3; }},
      {"cubic keys without tangents", [](AnimEdit& e) { e.channel(0).interpolation = 2; }},
      {"no keys", [](AnimEdit& e) { e.channel(0).key_count = 0; }},
      {"keys not contiguous", [](AnimEdit& e) { e.channel(1).key_begin = 0; }},
      {"times not increasing", [](AnimEdit& e) { e.times()[1] = e.times()[0]; }},
      {"negative time", [](AnimEdit& e) { e.times()[0] = -0.5; }},
      {"NaN value", [](AnimEdit& e) { e.values()[2] = std::nan(""); }},
      {"zero rotation key", [](AnimEdit& e) { std::memset(e.values(), 0, 4 * sizeof(double)); }},
      {"clip count beyond the section", [](AnimEdit& e) { e.header_().clip_count = 3; }},
      {"value count disagrees", [](AnimEdit& e) { e.header_().value_count -= 1; }},
  };
  for (const auto& [what, edit] : cases) {
    AnimEdit e(bytes);
    edit(e);
    CHECK_MESSAGE(load(e.seal()) == Status::bad_skeleton, what);
  }
  // Resealed random corruptions of the section: refused or sampled and posed finitely.
  AnimEdit base(bytes);
  const size_t at0 = base.entry(format::kAnimations).offset, size = base.entry(format::kAnimations).size;
  std::mt19937 rng(1414);
  int refused = 0;
  for (int trial = 0; trial < 800; ++trial) {
    AnimEdit e(bytes);
    e.b[at0 + rng() % size] ^= uint8_t(1u << (rng() % 8));
    Asset* a = nullptr;
    const Status s = load_asset(e.seal().data(), e.b.size(), &a);
    if (s != Status::ok) {
      CHECK(s == Status::bad_skeleton);
      ++refused;
      continue;
    }
    AssetPtr keep(a);
    SkeletonPose p(a);
    for (uint32_t c = 0; c < asset_animation_count(a); ++c)
      for (float t : {-1.f, 0.3f, 1.f, 1.7f, 5.f}) {
        REQUIRE(sample_animation(a, c, t, p.locals.data(), p.locals.size()) == Status::ok);
        for (const JointLocal& l : p.locals)
          for (int k = 0; k < 4; ++k) CHECK(std::isfinite(l.rotation[k]));
      }
  }
  MESSAGE("animation corruptions: " << refused << " of 800 refused");
  CHECK(refused > 40);
}

TEST_CASE("lrc-pose: --animation CLIP --time T poses from the baked clip") {
  const std::string tool = LRC_BINARY_DIR "/runtime/lrc-pose";
  REQUIRE(file_exists(tool));
  const BakedArm& b = arm();
  TempDir dir("lrc-anim-cli");
  write_file(dir / "arm.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  const std::string asset = quote(dir / "arm.lrc");
  const ToolRun clip =
      run_tool(tool, dir, asset + " --animation twist --time 2 -o " + quote(dir / "clip.obj"));
  REQUIRE_MESSAGE(clip.code == 0, clip.err);
  const ToolRun joint =
      run_tool(tool, dir, asset + " --joint wrist --rotate 0,0,1,270 -o " + quote(dir / "joint.obj"));
  REQUIRE_MESSAGE(joint.code == 0, joint.err);
  // Same pose up to float rounding of the quaternions.
  const std::vector<Eigen::Vector3d> c = obj_positions(read_file(dir / "clip.obj")),
                                     j = obj_positions(read_file(dir / "joint.obj"));
  REQUIRE(c.size() == b.sample.mesh.positions.size());
  CHECK(max_distance(c, j) < 1e-5);
  const ToolRun missing =
      run_tool(tool, dir, asset + " --animation run --time 1 -o " + quote(dir / "bad.obj"));
  CHECK(missing.code == 1);
  CHECK(missing.err.find("no animation \"run\"") != std::string::npos);
  CHECK(missing.err.find("(it has: twist, wave)") != std::string::npos);
  const ToolRun no_time = run_tool(tool, dir, asset + " --animation twist -o " + quote(dir / "bad.obj"));
  CHECK(no_time.code == 2);
  CHECK_FALSE(file_exists(dir / "bad.obj"));
}
