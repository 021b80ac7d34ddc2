// Untrusted twist fields (TWST, docs/format.md "Twist"): a section without the skin
// or of the wrong size is bad_section_table, checksum-valid but inconsistent tables
// are bad_skeleton, and random resealed corruptions never crash and, when accepted,
// pose finitely; on the fox (../shared/meshes, skipped with a message when absent)
// every joint is tried as a base.
#include "skinned_arm.hpp"

#include "support/asset_edit.hpp"
#include "support/test_support.hpp"

#include "lrc/format.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

using namespace lrc;
using namespace lrc::test;

namespace {

// The skinned arm baked with its twist fields: joints shoulder -> elbow -> wrist,
// so shoulder and elbow are split, every vertex's base is the shoulder (its subtree
// weight is 1 everywhere) and the elbow's blend zone holds one entry per vertex.
const std::vector<uint8_t>& twisted_arm() {
  static const std::vector<uint8_t> bytes = [] {
    const offline::SkinnedSample s = offline::make_skinned_arm();
    offline::BakeOptions options;
    options.rig = &s.rig;
    options.twist_fields = true;
    return offline::bake_asset(s.mesh, {}, offline::build_topology(s.mesh), s.rois, options).bytes;
  }();
  return bytes;
}

struct TwistEdit : AssetEdit {
  using AssetEdit::AssetEdit;
  uint8_t* twist() { return b.data() + entry(format::kTwist).offset; }
  format::TwistHeader& header_of_twist() { return *reinterpret_cast<format::TwistHeader*>(twist()); }
  uint32_t vertex_count() {
    return reinterpret_cast<const format::Counts*>(b.data() + entry(format::kCounts).offset)->vertex_count;
  }
  uint32_t* child() { return reinterpret_cast<uint32_t*>(twist() + sizeof(format::TwistHeader)); }
  uint32_t* base() { return child() + header_of_twist().joint_count; }
  uint32_t* begin() { return base() + vertex_count(); }
  format::TwistEntry* entries() {
    return reinterpret_cast<format::TwistEntry*>(begin() + vertex_count() + 1);
  }
  // The first vertex with an entry whose next vertex has one too.
  uint32_t blended_pair() {
    for (uint32_t v = 0; v + 2 <= vertex_count(); ++v)
      if (begin()[v + 1] == begin()[v] + 1 && begin()[v + 2] == begin()[v + 1] + 1) return v;
    FAIL("no two neighbouring vertices with one entry each");
    return 0;
  }
  // The section of `tag`, if the asset has it, taken out of the table (its bytes
  // stay, unreferenced).
  void drop(uint32_t tag) {
    auto* table = reinterpret_cast<format::SectionEntry*>(b.data() + sizeof(format::Header));
    format::SectionEntry* end = table + header().section_count;
    format::SectionEntry* e =
        std::find_if(table, end, [&](const format::SectionEntry& s) { return s.tag == tag; });
    if (e == end) return;
    std::memmove(e, e + 1, size_t(end - (e + 1)) * sizeof *e);
    --header().section_count;
  }
};

using Cases = std::vector<std::pair<const char*, std::function<void(TwistEdit&)>>>;

void check_cases(const Cases& cases, Status expected) {
  for (const auto& [what, edit] : cases) {
    TwistEdit e(twisted_arm());
    edit(e);
    CHECK_MESSAGE(load_status(e.seal()) == expected, what);
  }
}

}  // namespace

TEST_CASE("twist load: the baked arm's fields are accepted; the shape the corruptions below assume") {
  TwistEdit e(twisted_arm());
  REQUIRE(load_status(e.b) == Status::ok);
  REQUIRE(e.header_of_twist().joint_count == 3);
  CHECK(e.child()[0] == 1);
  CHECK(e.child()[1] == 2);
  CHECK(e.child()[2] == format::kNoJoint);
  CHECK(e.base()[0] == 0);
  CHECK(e.header_of_twist().entry_total > 0);
  CHECK(e.entries()[0].joint == 1);
  // A vertex without base may take the twist of any split joint.
  const uint32_t v = e.blended_pair();
  e.base()[v] = format::kNoJoint;
  CHECK(load_status(e.seal()) == Status::ok);
}

TEST_CASE("twist load: TWST without the skin or of the wrong size is bad_section_table (corrupt: twist)") {
  check_cases(
      {
          {"TWST without SKIN",
           [](TwistEdit& e) {
             e.drop(format::kSkinWeights);
             e.drop(format::kBindPose);
             reinterpret_cast<format::SkeletonHeader*>(e.b.data() + e.entry(format::kSkeleton).offset)
                 ->influence_total = 0;
           }},
          {"TWST without SKEL and SKIN",
           [](TwistEdit& e) {
             for (uint32_t tag :
                  {format::kSkeleton, format::kSkinWeights, format::kBindPose, format::kAnimations})
               e.drop(tag);
           }},
          {"joint count not SKEL's", [](TwistEdit& e) { e.header_of_twist().joint_count = 4; }},
          {"reserved word set", [](TwistEdit& e) { e.header_of_twist().reserved[13] = 1; }},
          {"entry total one more than the section holds",
           [](TwistEdit& e) { e.header_of_twist().entry_total++; }},
          {"section one entry short", [](TwistEdit& e) { e.entry(format::kTwist).size -= 8; }},
          {"section shorter than its header", [](TwistEdit& e) { e.entry(format::kTwist).size = 60; }},
          {"section not a multiple of 4 bytes", [](TwistEdit& e) { e.entry(format::kTwist).size -= 1; }},
          {"empty section", [](TwistEdit& e) { e.entry(format::kTwist).size = 0; }},
      },
      Status::bad_section_table);
}

TEST_CASE("twist load: checksum-valid inconsistent twist tables are bad_skeleton (corrupt: twist)") {
  check_cases(
      {
          {"twist child a grandchild", [](TwistEdit& e) { e.child()[0] = 2; }},
          {"twist child the joint itself", [](TwistEdit& e) { e.child()[1] = 1; }},
          {"twist child its parent", [](TwistEdit& e) { e.child()[1] = 0; }},
          {"twist child out of range", [](TwistEdit& e) { e.child()[2] = 3; }},
          {"base out of range", [](TwistEdit& e) { e.base()[7] = 3; }},
          {"first entry begin not zero", [](TwistEdit& e) { e.begin()[0] = 1; }},
          {"last entry begin not the total", [](TwistEdit& e) { e.begin()[e.vertex_count()]--; }},
          {"entry begins decreasing",
           [](TwistEdit& e) {
             const uint32_t v = e.blended_pair();
             e.begin()[v + 1] = e.begin()[v] - 1;
           }},
          {"entry begin beyond the total",
           [](TwistEdit& e) { e.begin()[1] = e.header_of_twist().entry_total + 1; }},
          {"one joint twice on a vertex",
           [](TwistEdit& e) {
             const uint32_t v = e.blended_pair();
             e.begin()[v + 1] = e.begin()[v + 2];  // v takes both entries, both the elbow's
           }},
          {"entry joint out of range", [](TwistEdit& e) { e.entries()[0].joint = 3; }},
          {"entry joint not split (a leaf)", [](TwistEdit& e) { e.entries()[0].joint = 2; }},
          {"entry joint the base itself", [](TwistEdit& e) { e.entries()[0].joint = 0; }},
          {"entry joint not below the base",
           [](TwistEdit& e) {
             const uint32_t v = e.blended_pair();
             e.base()[v] = 1;  // the elbow: its entry is the elbow, not strictly below
           }},
          {"entry of a joint a split child no longer has",
           [](TwistEdit& e) { e.child()[1] = format::kNoJoint; }},
          {"fraction zero", [](TwistEdit& e) { e.entries()[0].fraction = 0.0f; }},
          {"fraction one", [](TwistEdit& e) { e.entries()[0].fraction = 1.0f; }},
          {"fraction negative", [](TwistEdit& e) { e.entries()[0].fraction = -0.25f; }},
          {"fraction NaN", [](TwistEdit& e) { e.entries()[0].fraction = std::nanf(""); }},
          {"fraction infinite",
           [](TwistEdit& e) { e.entries()[0].fraction = std::numeric_limits<float>::infinity(); }},
      },
      Status::bad_skeleton);
}

TEST_CASE("twist load: every truncated TWST size is refused") {
  TwistEdit base(twisted_arm());
  const uint64_t size = base.entry(format::kTwist).size;
  for (uint64_t cut : {uint64_t(4), uint64_t(64), uint64_t(68), size - 12, size - 8, size - 4, size - 1}) {
    TwistEdit e(twisted_arm());
    e.entry(format::kTwist).size = cut;
    CHECK_MESSAGE(load_status(e.seal()) == Status::bad_section_table,
                  "TWST of " << cut << " of " << size << " bytes");
  }
}

TEST_CASE(
    "twist load: resealed random corruptions of TWST are refused or pose finitely (corrupt: twist random)") {
  TwistEdit base(twisted_arm());
  const size_t at = base.entry(format::kTwist).offset, size = base.entry(format::kTwist).size;
  // Corrupt the header, the child table and the first tables most often: the
  // entries of a 10k-vertex arm would otherwise take most hits.
  const size_t hot = sizeof(format::TwistHeader) + 4 * 3 + 64;
  std::mt19937 rng(26);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 600; ++trial) {
    TwistEdit e(twisted_arm());
    const size_t offset = at + (trial % 2 ? rng() % hot : rng() % size);
    if (rng() % 2)
      e.b[offset] ^= uint8_t(1u << (rng() % 8));
    else
      e.b[offset] = uint8_t(rng());
    const Status s = load_status(e.seal());
    CHECK((s == Status::ok || s == Status::bad_skeleton || s == Status::bad_section_table));
    if (s != Status::ok) {
      ++refused;
      continue;
    }
    ++accepted;
    Asset* a = nullptr;
    REQUIRE(load_asset(e.b.data(), e.b.size(), &a) == Status::ok);
    AssetPtr keep(a);
    SkeletonPose p(a);  // a twist of the wrist about its bone
    p.rotate("wrist", 0, 0, 1, 150);
    bool finite = true;
    for (const auto& x : p.lrc()) finite = finite && x.allFinite();
    CHECK(finite);
  }
  CHECK(refused > 0);
  MESSAGE("twist corruptions: " << refused << " refused, " << accepted << " accepted and posed finitely");
}

TEST_CASE("twist load: on the fox's branching skeleton a base must be a strict ancestor (shared meshes)") {
  const std::string path = shared_mesh("fox.glb");
  if (path.empty()) return;
  const offline::ImportedMesh m = offline::import_mesh_file(path);
  const offline::Topology topo = offline::build_topology(m.mesh);
  offline::BakeOptions options;
  options.rig = &m.rig;
  options.twist_fields = true;
  const std::vector<uint8_t> bytes =
      offline::bake_asset(m.mesh, m.render, m.attributes, topo, {offline::rig_from_skin(m.mesh, topo, m.rig)},
                          options)
          .bytes;
  REQUIRE(load_status(bytes) == Status::ok);
  const std::vector<offline::Joint>& joints = m.rig.skeleton.joints;
  const auto strictly_above = [&](uint32_t b, uint32_t k) {
    for (int32_t p = joints[k].parent; p >= 0; p = joints[size_t(p)].parent)
      if (uint32_t(p) == b) return true;
    return false;
  };
  // Per entry joint, its first vertex with that one entry: every joint as its base.
  TwistEdit probe(bytes);
  std::vector<uint8_t> tried(joints.size(), 0);
  size_t cases = 0, wrong = 0;
  for (uint32_t v = 0; v < probe.vertex_count(); ++v) {
    if (probe.begin()[v + 1] != probe.begin()[v] + 1) continue;
    const uint32_t k = probe.entries()[probe.begin()[v]].joint;
    if (tried[k]++) continue;
    for (uint32_t b = 0; b < joints.size(); ++b) {
      TwistEdit e(bytes);
      e.base()[v] = b;
      const Status expect = strictly_above(b, k) ? Status::ok : Status::bad_skeleton;
      wrong += load_status(e.seal()) != expect;
      ++cases;
    }
  }
  CHECK(cases >= 10 * joints.size());  // the fox's blends lie below at least ten joints
  CHECK(wrong == 0);
}
