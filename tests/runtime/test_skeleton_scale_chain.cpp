// Forward kinematics of valid locals that overflow float down a chain, and the
// load-time range of scale keys: a bar rigged with a 24-joint
// chain and a clip that scales every joint by 1e4.
#include "skinned_arm.hpp"

#include "lrc/animation.hpp"
#include "lrc/format.hpp"
#include "lrc/lrc.h"
#include "support/asset_edit.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr uint32_t kChain = 24;

// The bar, every vertex on joint 0 of a 24-joint chain ("j0" .. "j23", each 1/12
// above its parent), and one clip "grow": every joint's scale keyed to `scale`.
std::vector<uint8_t> bake_chain(double scale, const std::string& clip_name = "grow") {
  offline::SkinnedSample s;
  s.mesh = offline::make_bar(4, 8, 0.5, 2.0);
  for (uint32_t j = 0; j < kChain; ++j) {
    offline::Joint joint;
    joint.name = "j" + std::to_string(j);
    joint.parent = int32_t(j) - 1;
    if (j) joint.rest.translation = Eigen::Vector3d(0, 0, 1.0 / 12);
    s.rig.skeleton.joints.push_back(joint);
  }
  for (size_t v = 0; v <= s.mesh.positions.size(); ++v) s.rig.weights.begin.push_back(uint32_t(v));
  s.rig.weights.joint.assign(s.mesh.positions.size(), 0);
  s.rig.weights.weight.assign(s.mesh.positions.size(), 1.0);
  s.rig.bind_positions = s.mesh.positions;
  offline::Animation clip;
  clip.name = clip_name;
  for (uint32_t j = 0; j < kChain; ++j) {
    offline::AnimationChannel ch;
    ch.joint = j;
    ch.path = offline::ChannelPath::scale;
    ch.times = {0, 1};
    ch.values = {1, 1, 1, scale, scale, scale};
    clip.channels.push_back(ch);
  }
  s.rig.animations = {clip};
  s.rois = {bar_roi(s.mesh.positions)};
  offline::BakeOptions options;
  options.rig = &s.rig;
  return offline::bake_asset(s.mesh, {}, offline::build_topology(s.mesh), s.rois, options).bytes;
}

struct ScaleKeys : AssetEdit {
  using AssetEdit::AssetEdit;
  // The clip's values: channel c's key k, component i (one channel per joint, 2 keys of 3).
  double& value(size_t c, size_t k, size_t i) {
    uint8_t* section = b.data() + entry(format::kAnimations).offset;
    const auto& h = *reinterpret_cast<const format::AnimationHeader*>(section);
    auto* times = reinterpret_cast<double*>(section + sizeof h + h.clip_count * sizeof(format::ClipRecord) +
                                            h.channel_count * sizeof(format::ChannelRecord));
    return (times + h.key_count)[6 * c + 3 * k + i];
  }
};

}  // namespace

TEST_CASE(
    "skeleton: scale keys of 1e4 along a 24-joint chain: joint_world_matrices refuses the overflow, no "
    "non-finite value") {
  const std::vector<uint8_t> bytes = bake_chain(1e4);
  Asset* raw = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &raw) == Status::ok);
  AssetPtr asset(raw);
  REQUIRE(asset_joint_count(raw) == kChain);
  SkeletonPose p(raw);
  // At the start the chain is the rest pose: fine.
  REQUIRE(sample_animation(raw, 0, 0.0f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK(joint_world_matrices(raw, p.locals.data(), p.locals.size(), p.worlds.data()) == Status::ok);
  // At the end every local scale is 1e4 (valid alone); 1e4^24 overflows float.
  REQUIRE(sample_animation(raw, 0, 1.0f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK(p.locals[kChain - 1].scale[0] == 1e4f);
  std::fill(p.worlds.begin(), p.worlds.end(), 7.0f);
  CHECK(joint_world_matrices(raw, p.locals.data(), p.locals.size(), p.worlds.data()) ==
        Status::bad_transform);
  size_t non_finite = 0, not_identity = 0;
  for (size_t k = 0; k < p.worlds.size(); ++k) {
    non_finite += !std::isfinite(p.worlds[k]);
    not_identity += p.worlds[k] != (k % 16 % 5 == 0 ? 1.0f : 0.0f);
  }
  CHECK(non_finite == 0);
  CHECK(not_identity == 0);
  CHECK(lrc_joint_world_matrices(reinterpret_cast<const lrc_asset*>(raw),
                                 reinterpret_cast<const lrc_joint_local*>(p.locals.data()), p.locals.size(),
                                 p.worlds.data()) == LRC_STATUS_BAD_TRANSFORM);
  CHECK(p.solve() == Status::bad_transform);
  // Halfway (scale ~5000 each: 5000^24 ~ 6e88) overflows too; at 1.5 per joint it does not.
  REQUIRE(sample_animation(raw, 0, 0.5f, p.locals.data(), p.locals.size()) == Status::ok);
  CHECK(joint_world_matrices(raw, p.locals.data(), p.locals.size(), p.worlds.data()) ==
        Status::bad_transform);
  for (JointLocal& l : p.locals) l.scale[0] = l.scale[1] = l.scale[2] = 1.5f;
  REQUIRE(joint_world_matrices(raw, p.locals.data(), p.locals.size(), p.worlds.data()) == Status::ok);
  CHECK(p.worlds[16 * (kChain - 1)] == doctest::Approx(std::pow(1.5, double(kChain))).epsilon(1e-5));
}

TEST_CASE("skeleton: scale keys outside the rest scales' range (1e-6, 1e4] are refused at load and at bake") {
  const std::vector<uint8_t> bytes = bake_chain(2.0);
  REQUIRE(load_status(bytes) == Status::ok);
  for (const double bad : {0.0, -1.0, 1e-7, 2e4, 1e7}) {
    ScaleKeys e(bytes);
    REQUIRE(e.value(5, 1, 0) == 2.0);
    e.value(5, 1, 1) = bad;
    CHECK_MESSAGE(load_status(e.seal()) == Status::bad_skeleton, bad);
  }
  ScaleKeys edge(bytes);
  edge.value(3, 0, 2) = 1e4;
  edge.value(4, 0, 2) = 2e-6;
  CHECK(load_status(edge.seal()) == Status::ok);
  // The baker names the clip, the channel and the key instead of writing it.
  try {
    bake_chain(0.0);
    FAIL("a zero scale key was baked");
  } catch (const offline::Error& e) {
    CHECK(std::string(e.what()).find(
              "animation 0 \"grow\" channel 0: key 1 scale 0.000000 is not in (1e-6, 1e4]") !=
          std::string::npos);
  }
}

TEST_CASE("skeleton: the baker quotes a clip name of 1 MB by its first 64 bytes") {
  try {
    bake_chain(2.0, std::string(1000000, 'c'));
    FAIL("a 1 MB clip name was baked");
  } catch (const offline::Error& e) {
    const std::string message = e.what();
    CHECK(message.size() < 300);
    CHECK_MESSAGE(message.find("rig: animation 0 \"" + std::string(64, 'c') +
                               "... (1000000 bytes)\": a clip name must be 1 to " +
                               std::to_string(format::kNameCapacity - 1) + " bytes") == 0,
                  message.substr(0, 300));
  }
}
