// Untrusted skeleton sections (SKEL, SKIN): checksum-valid but inconsistent joints
// and influences are refused with Status::bad_skeleton, random resealed
// corruptions of those sections never crash and, when accepted, pose finitely.
#include "skinned_arm.hpp"

#include "support/asset_edit.hpp"

#include "lrc/format.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

using namespace lrc;
using namespace lrc::test;

namespace {

struct SkelEdit : AssetEdit {
  using AssetEdit::AssetEdit;
  format::SkeletonHeader& skeleton() {
    return *reinterpret_cast<format::SkeletonHeader*>(b.data() + entry(format::kSkeleton).offset);
  }
  format::JointRecord& joint(size_t j) {
    return reinterpret_cast<format::JointRecord*>(b.data() + entry(format::kSkeleton).offset +
                                                  sizeof(format::SkeletonHeader))[j];
  }
  uint32_t* skin() { return reinterpret_cast<uint32_t*>(b.data() + entry(format::kSkinWeights).offset); }
  uint32_t vertex_count() {
    return reinterpret_cast<const format::Counts*>(b.data() + entry(format::kCounts).offset)->vertex_count;
  }
  float* weights() {
    return reinterpret_cast<float*>(skin() + vertex_count() + 1 + skeleton().influence_total);
  }
};

Status load(const std::vector<uint8_t>& bytes) {
  Asset* a = nullptr;
  const Status s = load_asset(bytes.data(), bytes.size(), &a);
  if (s != Status::ok) REQUIRE(a == nullptr);
  destroy_asset(a);
  return s;
}

}  // namespace

TEST_CASE(
    "skeleton load: checksum-valid inconsistent joints and influences are bad_skeleton (corrupt: skeleton)") {
  const std::vector<uint8_t>& bytes = arm().bytes;
  REQUIRE(load(bytes) == Status::ok);
  const std::vector<std::pair<const char*, std::function<void(SkelEdit&)>>> cases = {
      {"name without NUL", [](SkelEdit& e) { std::memset(e.joint(1).name, 'x', format::kNameCapacity); }},
      {"empty name", [](SkelEdit& e) { e.joint(2).name[0] = 0; }},
      {"duplicate name", [](SkelEdit& e) { std::strcpy(e.joint(2).name, "shoulder"); }},
      {"parent is itself", [](SkelEdit& e) { e.joint(1).parent = 1; }},
      {"parent after the child", [](SkelEdit& e) { e.joint(0).parent = 2; }},
      {"handle out of range", [](SkelEdit& e) { e.joint(1).handle = 3; }},
      {"two joints drive one handle", [](SkelEdit& e) { e.joint(2).handle = e.joint(1).handle; }},
      {"NaN rest rotation", [](SkelEdit& e) { e.joint(1).rest_rotation[0] = std::nan(""); }},
      {"non-unit rest rotation", [](SkelEdit& e) { e.joint(1).rest_rotation[3] *= 1.01; }},
      {"zero rest scale", [](SkelEdit& e) { e.joint(0).rest_scale[2] = 0; }},
      {"huge rest translation", [](SkelEdit& e) { e.joint(0).rest_translation[0] = 1e300; }},
      {"rest world disagrees with the rest locals", [](SkelEdit& e) { e.joint(2).rest_world[3] += 1e-3; }},
      {"singular rest world",
       [](SkelEdit& e) { std::memset(e.joint(0).rest_world, 0, 12 * sizeof(double)); }},
      {"inverse bind not affine", [](SkelEdit& e) { e.joint(1).inverse_bind[14] = 0.5; }},
      {"NaN above_roots", [](SkelEdit& e) { e.skeleton().above_roots[5] = std::nan(""); }},
      {"mirrored above_roots", [](SkelEdit& e) { e.skeleton().above_roots[0] = -1; }},
      {"joint count beyond the section", [](SkelEdit& e) { e.skeleton().joint_count = 4; }},
      {"joint count zero", [](SkelEdit& e) { e.skeleton().joint_count = 0; }},
      {"reserved bytes set", [](SkelEdit& e) { e.skeleton().reserved[1] = 1; }},
      {"influence total disagrees with SKIN", [](SkelEdit& e) { e.skeleton().influence_total += 1; }},
      {"influence total zero with SKIN present", [](SkelEdit& e) { e.skeleton().influence_total = 0; }},
      {"first begin not zero", [](SkelEdit& e) { e.skin()[0] = 1; }},
      {"vertex without influences", [](SkelEdit& e) { e.skin()[2] = e.skin()[1]; }},
      {"begins decreasing", [](SkelEdit& e) { e.skin()[5] = e.skin()[4] - 1; }},
      {"joint index out of range", [](SkelEdit& e) { e.skin()[e.vertex_count() + 1] = 3; }},
      {"weight above one", [](SkelEdit& e) { e.weights()[0] = 1.5f; }},
      {"weight NaN", [](SkelEdit& e) { e.weights()[0] = std::nanf(""); }},
      {"weights summing to 0.9", [](SkelEdit& e) { e.weights()[0] = 0.9f; }},
      {"negative weight", [](SkelEdit& e) { e.weights()[0] = -0.0001f; }},
  };
  for (const auto& [what, edit] : cases) {
    SkelEdit e(bytes);
    edit(e);
    CHECK_MESSAGE(load(e.seal()) == Status::bad_skeleton, what);
  }
  // An unknown tag (a runtime older than the feature sees SKEL so) is refused.
  SkelEdit e(bytes);
  e.entry(format::kSkeleton).tag = format::fourcc('S', 'K', 'E', 'X');
  CHECK(load(e.seal()) == Status::bad_section_table);
  // Sections of a size that is not a multiple of 4 (the declared rule).
  SkelEdit f(bytes);
  f.entry(format::kSkinWeights).size -= 2;
  CHECK(load(f.seal()) == Status::bad_section_table);
}

TEST_CASE(
    "skeleton load: resealed random corruptions of the skeleton sections are refused or pose finitely "
    "(corrupt: skeleton random)") {
  const std::vector<uint8_t>& bytes = arm().bytes;
  SkelEdit base(bytes);
  const size_t skel_at = base.entry(format::kSkeleton).offset, skel_size = base.entry(format::kSkeleton).size;
  const size_t skin_at = base.entry(format::kSkinWeights).offset,
               skin_size = base.entry(format::kSkinWeights).size;
  std::mt19937 rng(14);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    SkelEdit e(bytes);
    const bool in_skel = trial % 2 == 0;
    const size_t at = in_skel ? skel_at + rng() % skel_size : skin_at + rng() % skin_size;
    if (rng() % 2)
      e.b[at] ^= uint8_t(1u << (rng() % 8));
    else
      e.b[at] = uint8_t(rng());
    Asset* a = nullptr;
    const Status s = load_asset(e.seal().data(), e.b.size(), &a);
    if (s != Status::ok) {
      CHECK(a == nullptr);
      CHECK((s == Status::bad_skeleton || s == Status::bad_section_table));
      ++refused;
      continue;
    }
    ++accepted;
    AssetPtr keep(a);
    if (find_joint(a, "elbow") < 0) continue;  // a renamed joint: still a valid skeleton
    SkeletonPose p(a);
    p.rotate("elbow", 0.2, 0.1, 1, 200);
    const Status st = p.solve();
    CHECK((st == Status::ok || st == Status::bad_transform));
    if (st != Status::ok) continue;
    bool finite = true;
    for (const std::vector<Eigen::Vector3d>& x : {p.lrc(), p.lbs()})
      for (const auto& v : x) finite = finite && v.allFinite();
    CHECK(finite);
  }
  MESSAGE("skeleton corruptions: " << refused << " refused, " << accepted << " accepted and posed finitely");
  CHECK(refused > 300);
}

TEST_CASE("skeleton load: every truncated SKEL/SKIN section size is refused") {
  const std::vector<uint8_t>& bytes = arm().bytes;
  for (uint32_t tag : {format::kSkeleton, format::kSkinWeights})
    for (uint64_t cut : {4u, 8u, 64u, 144u, 392u}) {
      SkelEdit e(bytes);
      if (e.entry(tag).size <= cut) continue;
      e.entry(tag).size -= cut;
      CHECK(load(e.seal()) == Status::bad_skeleton);
    }
}
