// The twist stage (PoseJob::twists, handle_transforms_and_twists_from_joints): each
// joint's rotation split into swing and twist about its bone, the solve fed the
// swing only, the twists applied after it. Checked against an Eigen swing-twist
// split and forward kinematics written here, against LBS on rigid vertices, by the
// blend zone's radius about the posed bone, and bit for bit against the paths that
// must not change. The twist tables are made here from the skin weights (the
// subtree weight as the fraction) and bound into the loaded asset, so the runtime
// half is tested whatever the bake writes.
#include "skinned_arm.hpp"

#include "asset_impl.hpp"
#include "lrc/lrc.h"
#include "support/cli_run.hpp"
#include "support/counting_allocator.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Hand-made twist fields in TWST's layout (format.hpp TwistHeader).
struct TwistTables {
  format::TwistHeader header{};
  std::vector<uint32_t> child, base, begin;
  std::vector<format::TwistEntry> entries;
};

bool is_ancestor(const Asset* a, uint32_t ancestor, uint32_t j) {
  for (uint32_t k = j; k != format::kNoJoint; k = a->joints[k].parent)
    if (k == ancestor) return true;
  return false;
}

// Per vertex and split joint k the subtree weight of k: base the deepest split joint
// at >= 0.999, entries the split joints below it with a weight in (1e-6, 0.999).
TwistTables tables_from_weights(const Asset* a, const std::vector<uint32_t>& child) {
  TwistTables t;
  t.child = child;
  const uint32_t nj = a->joint_count, n = a->counts->vertex_count;
  t.begin.push_back(0);
  for (uint32_t v = 0; v < n; ++v) {
    std::vector<double> sub(nj, 0.0);
    for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e)
      for (uint32_t k = 0; k < nj; ++k)
        if (is_ancestor(a, k, a->skin_joint[e])) sub[k] += a->skin_weight[e];
    uint32_t base = format::kNoJoint;
    for (uint32_t k = 0; k < nj; ++k)
      if (child[k] != format::kNoJoint && sub[k] >= 0.999) base = k;
    for (uint32_t k = 0; k < nj; ++k)
      if (child[k] != format::kNoJoint && sub[k] > 1e-6 && sub[k] < 0.999 &&
          (base == format::kNoJoint || (k != base && is_ancestor(a, base, k))))
        t.entries.push_back({k, float(sub[k])});
    t.base.push_back(base);
    t.begin.push_back(uint32_t(t.entries.size()));
  }
  t.header.joint_count = nj;
  t.header.entry_total = uint32_t(t.entries.size());
  return t;
}

void bind(const Asset* asset, const TwistTables& t) {
  Asset* a = const_cast<Asset*>(asset);
  a->twist = &t.header;
  a->twist_child = t.child.data();
  a->twist_base = t.base.data();
  a->twist_begin = t.begin.data();
  a->twist_entries = t.entries.data();
}

// The arm with its elbow split (twist child: the wrist) and the shoulder split
// (twist child: the elbow), tables bound.
struct TwistArm {
  BakedArm arm;
  TwistTables tables;
  explicit TwistArm(offline::Precision precision = offline::Precision::single) : arm(bake_arm(precision)) {
    tables = tables_from_weights(arm.asset.get(), {1, 2, format::kNoJoint});
    bind(arm.asset.get(), tables);
  }
};

Eigen::Quaterniond quat(const float q[4]) { return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized(); }
Eigen::Matrix4d trs(const JointLocal& l, const Eigen::Quaterniond& q) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() =
      q.toRotationMatrix() * Eigen::Vector3d(l.scale[0], l.scale[1], l.scale[2]).asDiagonal();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(l.translation[0], l.translation[1], l.translation[2]);
  return m;
}
Eigen::Matrix4d from_3x4(const float m[12]) {
  Eigen::Matrix4d r = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 4; ++c) r(i, c) = m[4 * i + c];
  return r;
}
Eigen::Matrix4d from_cm4(const float* m) {
  Eigen::Matrix4d r;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) r(i, c) = m[4 * c + i];
  return r;
}

// The swing-only skeleton's worlds by an Eigen swing-twist split (twists within 180
// degrees: the principal split is the unwrapped one).
std::vector<Eigen::Matrix4d> swing_worlds(const Asset* a, const std::vector<JointLocal>& locals) {
  std::vector<Eigen::Matrix4d> w(a->joint_count);
  Eigen::Matrix4d above;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) above(i, c) = i == 3 ? (c == 3 ? 1 : 0) : a->skeleton->above_roots[4 * i + c];
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const double* rr = a->joints[j].rest_rotation;
    const Eigen::Quaterniond rest(rr[3], rr[0], rr[1], rr[2]);
    Eigen::Quaterniond d = rest.conjugate() * quat(locals[j].rotation);
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    Eigen::Quaterniond s = d;
    const uint32_t c = a->twist_child[j];
    if (c != format::kNoJoint) {
      const Eigen::Vector3d u =
          (Eigen::Vector3d(locals[j].scale[0], locals[j].scale[1], locals[j].scale[2])
               .cwiseProduct(Eigen::Vector3d(locals[c].translation[0], locals[c].translation[1],
                                             locals[c].translation[2])))
              .normalized();
      const Eigen::Vector3d along = d.vec().dot(u) * u;
      const Eigen::Quaterniond t = Eigen::Quaterniond(d.w(), along.x(), along.y(), along.z()).normalized();
      s = d * t.conjugate();
    }
    const uint32_t p = a->joints[j].parent;
    w[j] = (p == format::kNoJoint ? above : w[p]) * trs(locals[j], rest * s);
  }
  return w;
}

double relative_error(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return (a - b).topRows<3>().norm() / std::max(1.0, b.topRows<3>().norm());
}

// A branching skeleton on a bar: a -> b -> {c, d}, d -> e, with rest rotations.
struct BranchBar {
  AssetPtr asset;
  TwistTables tables;
  BranchBar() {
    offline::SkinnedSample s;
    s.mesh = offline::make_bar(6, 9, 0.2, 2.0);
    offline::Skeleton sk;
    const char* names[5] = {"a", "b", "c", "d", "e"};
    const int parents[5] = {-1, 0, 1, 1, 3};
    const double ts[5][3] = {{0, 0, 0}, {0, 0, 1}, {0.3, 0, 0.6}, {-0.2, 0.1, 0.5}, {0, -0.2, 0.4}};
    for (int j = 0; j < 5; ++j) {
      offline::Joint joint;
      joint.name = names[j];
      joint.parent = parents[j];
      joint.rest.translation = Eigen::Vector3d(ts[j][0], ts[j][1], ts[j][2]);
      joint.rest.rotation =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * j, Eigen::Vector3d(1, 2, 3).normalized()));
      sk.joints.push_back(joint);
    }
    const std::vector<Eigen::Matrix4d> world = sk.rest_world();
    for (size_t j = 0; j < sk.joints.size(); ++j) sk.joints[j].inverse_bind = world[j].inverse();
    s.rig.skeleton = sk;
    for (uint32_t v = 0; v < s.mesh.positions.size(); ++v) {
      s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
      s.rig.weights.joint.insert(s.rig.weights.joint.end(), {0, 1});
      s.rig.weights.weight.insert(s.rig.weights.weight.end(), {0.5, 0.5});
    }
    s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
    offline::BakeOptions options;
    options.rig = &s.rig;
    const std::vector<uint8_t> bytes =
        offline::bake_asset(s.mesh, {}, offline::build_topology(s.mesh), {bar_roi(s.mesh.positions)}, options)
            .bytes;
    Asset* a = nullptr;
    REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
    asset.reset(a);
    tables = tables_from_weights(a, {1, 3, format::kNoJoint, 4, format::kNoJoint});
    bind(a, tables);
  }
};

// One pose through the twist call: SkeletonPose's buffers (its skinned() runs the
// plain call, whose worlds are the same bits) and the twists.
struct TwistPose : SkeletonPose {
  std::vector<JointTwist> twists;
  explicit TwistPose(const Asset* a) : SkeletonPose(a), twists(locals.size()) {}
  Status solve() {
    return handle_transforms_and_twists_from_joints(asset, locals.data(), locals.size(), worlds.data(),
                                                    rotation_vectors.data(), handles.data(), handles.size(),
                                                    twists.data(), twists.size(), unwrap.data());
  }
  // The twisted job's welded positions.
  std::vector<Eigen::Vector3d> lrc() {
    REQUIRE(solve() == Status::ok);
    return job_positions(Blend::rotation, 0, &twists);
  }
};

double bbox_diagonal(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const Eigen::Vector3d& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

double max_weight(const Asset* a, uint32_t v) {
  double w = 0;
  for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e)
    w = std::max(w, double(a->skin_weight[e]));
  return w;
}

// The posed forearm bone: from the elbow's world origin towards the wrist's.
struct Line {
  Eigen::Vector3d o, d;
  double distance(const Eigen::Vector3d& p) const { return ((p - o) - (p - o).dot(d) * d).norm(); }
};
Line posed_bone(const std::vector<float>& worlds, uint32_t j, uint32_t c) {
  const Eigen::Vector3d o = from_cm4(worlds.data() + 16 * j).topRightCorner<3, 1>();
  const Eigen::Vector3d e = from_cm4(worlds.data() + 16 * c).topRightCorner<3, 1>();
  return {o, (e - o).normalized()};
}

// The blend-zone radius (skin-quality's metric): over the elbow zone's ring vertices (weight on the
// elbow's subtree in (0.02, 0.98)), mean posed distance to the posed bone over the
// rest distance to the rest bone.
double zone_radius(const TwistArm& t, const std::vector<Eigen::Vector3d>& x,
                   const std::vector<float>& worlds) {
  const Asset* a = t.arm.asset.get();
  const Line posed = posed_bone(worlds, 1, 2);
  const Line rest{Eigen::Vector3d(0, 1, 1.6), Eigen::Vector3d(0, 0, 1)};
  double sum = 0;
  int count = 0;
  for (uint32_t v = 0; v < x.size(); ++v) {
    double sub = 0;
    for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e)
      if (a->skin_joint[e] >= 1) sub += a->skin_weight[e];
    const Eigen::Vector3d r = t.arm.sample.mesh.positions[v];
    if (sub <= 0.02 || sub >= 0.98 || rest.distance(r) < 1e-3) continue;
    sum += posed.distance(x[v]) / rest.distance(r);
    ++count;
  }
  REQUIRE(count > 0);
  return sum / count;
}

// Largest |l / l0 - 1| over edges with an end in the elbow zone.
double zone_edge_max(const TwistArm& t, const std::vector<Eigen::Vector3d>& x) {
  const Asset* a = t.arm.asset.get();
  const std::vector<Eigen::Vector3d>& r = t.arm.sample.mesh.positions;
  auto in_zone = [&](uint32_t v) {
    double sub = 0;
    for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e)
      if (a->skin_joint[e] >= 1) sub += a->skin_weight[e];
    return sub > 0.02 && sub < 0.98;
  };
  double worst = 0;
  for (const offline::Face& f : t.arm.sample.mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = f[k], j = f[(k + 1) % 3];
      if (!in_zone(i) && !in_zone(j)) continue;
      worst = std::max(worst, std::fabs((x[i] - x[j]).norm() / (r[i] - r[j]).norm() - 1));
    }
  return worst;
}

// The turn of each ring of the forearm about the posed bone from rest, unwrapped ring
// by ring along z, in degrees (ring vertices off the axis only).
std::vector<double> ring_angles(const TwistArm& t, const std::vector<Eigen::Vector3d>& x,
                                const std::vector<float>& worlds) {
  const Line bone = posed_bone(worlds, 1, 2);
  const std::vector<Eigen::Vector3d>& r = t.arm.sample.mesh.positions;
  std::vector<std::pair<double, double>> by_z;  // (z, angle)
  for (uint32_t v = 0; v < x.size(); ++v) {
    const Eigen::Vector2d rr(r[v].x(), r[v].y() - 1);
    if (rr.norm() < 1e-3 || r[v].z() < 1.0 || r[v].z() > 3.0) continue;
    const Eigen::Vector3d q = (x[v] - bone.o) - (x[v] - bone.o).dot(bone.d) * bone.d;
    by_z.push_back({r[v].z(), std::atan2(q.y(), q.x()) - std::atan2(rr.y(), rr.x())});
  }
  std::sort(by_z.begin(), by_z.end());
  std::vector<double> rings;
  double last_z = -1, previous = 0;
  for (const auto& [z, angle] : by_z) {
    if (z - last_z < 1e-6) continue;  // one vertex per ring
    last_z = z;
    double a = angle;
    while (a - previous > kPi) a -= 2 * kPi;
    while (a - previous < -kPi) a += 2 * kPi;
    previous = a;
    rings.push_back(a * 180 / kPi);
  }
  return rings;
}

}  // namespace

TEST_CASE("twist: W_j = C_j W'_j on a branching chain with non-uniform scales") {
  BranchBar b;
  const Asset* a = b.asset.get();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-150, 150), scale(0.6, 1.7), axis(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    TwistPose p(a);
    for (uint32_t j = 0; j < asset_joint_count(a); ++j) {
      for (float& s : p.locals[j].scale) s = float(scale(rng));
      Eigen::Vector3d n(axis(rng), axis(rng), axis(rng));
      tools::rotate_joint_local(p.locals[j], n.x(), n.y(), n.z(), angle(rng));
    }
    p.unwrap.assign(p.unwrap.size(), 0.0f);
    REQUIRE(p.solve() == Status::ok);
    const std::vector<Eigen::Matrix4d> swing = swing_worlds(a, p.locals);
    std::vector<float> full(p.worlds.size());
    REQUIRE(joint_world_matrices(a, p.locals.data(), p.locals.size(), full.data()) == Status::ok);
    CHECK(std::memcmp(full.data(), p.worlds.data(), full.size() * sizeof(float)) ==
          0);  // world_out: the full pose
    for (uint32_t j = 0; j < asset_joint_count(a); ++j) {
      const Eigen::Matrix4d w = from_cm4(p.worlds.data() + 16 * j);
      CHECK(relative_error(from_3x4(p.twists[j].whole) * swing[j], w) < 1e-5);
      const int32_t h = a->joints[j].handle == format::kNoHandle ? -1 : int32_t(a->joints[j].handle);
      if (h >= 0) {  // the handle is the swing pose's delta
        Eigen::Matrix3d lin;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) lin(r, c) = p.handles[size_t(h)].linear[3 * r + c];
        Eigen::Matrix4d rest;
        for (int i = 0; i < 16; ++i) rest(i / 4, i % 4) = a->joints[j].rest_world[i];  // row-major
        const Eigen::Matrix3d expect = (swing[j] * rest.inverse()).topLeftCorner<3, 3>();
        CHECK((lin - expect).norm() < 1e-5 * std::max(1.0, expect.norm()));
      }
      if (a->twist_child[j] != format::kNoJoint) {  // Z's z axis along the posed bone
        const Eigen::Vector3d z = from_3x4(p.twists[j].frame).block<3, 1>(0, 2).normalized();
        const Eigen::Vector3d bone =
            (from_cm4(p.worlds.data() + 16 * a->twist_child[j]).topRightCorner<3, 1>() -
             w.topRightCorner<3, 1>())
                .normalized();
        CHECK((z - bone).norm() < 1e-5);
        CHECK((from_3x4(p.twists[j].frame) * from_3x4(p.twists[j].inverse) - Eigen::Matrix4d::Identity())
                  .norm() < 1e-5);
      }
    }
  }
}

// The arm's smoothstep weights reach exactly 0 and 1, so its rigid vertices are those
// weighted 1: a vertex at 0.999 takes a thousandth of a neighbour's turn under LBS
// (up to 5e-4 of the diagonal in these poses), which no rigid motion reproduces.
TEST_CASE("twist: vertices weighted 1 on one joint stay on LBS") {
  TwistArm t;
  const Asset* a = t.arm.asset.get();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-160, 160), axis(-1, 1);
  for (int trial = 0; trial < 22; ++trial) {
    TwistPose p(a);
    if (trial == 0) {
      p.rotate("elbow", 0, 0, 1, 150);  // a twist
    } else if (trial == 1) {
      p.rotate("elbow", 1, 0, 0, 150);  // a bend
    } else {
      for (const char* j : {"shoulder", "elbow", "wrist"})
        p.rotate(j, axis(rng), axis(rng), axis(rng), angle(rng));
    }
    const std::vector<Eigen::Vector3d> x = p.lrc(), l = p.skinned(skin_linear_blend);
    const double tol = 1e-5 * bbox_diagonal(l);
    double worst = 0;
    int rigid = 0;
    for (uint32_t v = 0; v < x.size(); ++v)
      if (max_weight(a, v) >= 1 - 1e-6) worst = std::max(worst, (x[v] - l[v]).norm()), ++rigid;
    CHECK(rigid > 100);
    INFO("trial " << trial);
    CHECK(worst <= tol);
  }
}

TEST_CASE("twist: a forearm twist of 150 degrees keeps the blend zone's radius") {
  TwistArm t;
  TwistPose p(t.arm.asset.get());
  p.rotate("elbow", 0, 0, 1, 150);
  SkeletonPose today(t.arm.asset.get());  // the full rotation through the solve
  today.rotate("elbow", 0, 0, 1, 150);
  const std::vector<Eigen::Vector3d> twisted = p.lrc(), solved = today.lrc(),
                                     dqs = p.skinned(skin_dual_quaternion);
  const double r_twist = zone_radius(t, twisted, p.worlds), r_solve = zone_radius(t, solved, p.worlds);
  const double e_twist = zone_edge_max(t, twisted), e_dqs = zone_edge_max(t, dqs);
  MESSAGE("arm twist 150: radius " << r_twist << " (without the twist stage " << r_solve << "), edge max "
                                   << e_twist << " against DQS " << e_dqs);
  CHECK(r_twist >= 0.999);
  CHECK(r_solve < 0.99);  // the solve alone does lose radius: the check above can fail
  CHECK(e_twist <= 0.8 * e_dqs);
}

TEST_CASE("twist: a 270-degree forearm twist spreads monotonically") {
  TwistArm t;
  TwistPose p(t.arm.asset.get());
  p.rotate("elbow", 0, 0, 1, 270);
  const std::vector<double> rings = ring_angles(t, p.lrc(), p.worlds);
  REQUIRE(rings.size() > 100);
  for (size_t k = 1; k < rings.size(); ++k) CHECK(rings[k] >= rings[k - 1] - 1e-3);
  CHECK(std::fabs(rings.front()) < 0.1);
  CHECK(std::fabs(rings.back() - 270) < 0.1);
}

TEST_CASE("twist: no twists, or an asset without twist fields, give today's bits") {
  const Asset* plain = arm().asset.get();
  SkeletonPose today(plain);
  TwistPose p(plain);
  today.rotate("elbow", 0.3, 0.2, 1, 150);
  p.rotate("elbow", 0.3, 0.2, 1, 150);
  REQUIRE(today.solve() == Status::ok);
  REQUIRE(p.solve() == Status::ok);
  CHECK(std::memcmp(today.worlds.data(), p.worlds.data(), p.worlds.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(today.rotation_vectors.data(), p.rotation_vectors.data(),
                    p.rotation_vectors.size() * 4) == 0);
  CHECK(std::memcmp(today.unwrap.data(), p.unwrap.data(), p.unwrap.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(today.handles.data(), p.handles.data(), p.handles.size() * sizeof(HandleTransform)) == 0);
  CHECK(!asset_has_twist(plain));
  for (const JointTwist& tw : p.twists) {
    CHECK(tw.angle == 0);
    for (int k = 0; k < 12; ++k) CHECK(tw.whole[k] == (k % 5 == 0 ? 1.0f : 0.0f));
  }
  // A job on it: with or without the (identity) records, the same bits.
  PoseBuffers b0(plain), b1(plain);
  b0.handles = b1.handles = p.handles;
  PoseJob j0 = b0.job(Blend::rotation), j1 = b1.job(Blend::rotation);
  j1.twists = p.twists.data();
  j1.twist_count = p.twists.size();
  REQUIRE(j0.run() == Status::ok);
  REQUIRE(j1.run() == Status::ok);
  CHECK(b0.positions == b1.positions);
  CHECK(b0.normals == b1.normals);
  // Twist fields bound and twists == nullptr: the same bits as the asset without them.
  const TwistArm t;
  CHECK(asset_has_twist(t.arm.asset.get()));
  PoseBuffers c0(t.arm.asset.get());
  c0.handles = p.handles;
  REQUIRE(c0.job(Blend::rotation).run() == Status::ok);
  CHECK(c0.positions == b0.positions);
  CHECK(c0.normals == b0.normals);
}

TEST_CASE("twist: split job, batch and C API give run()'s bits, without allocating; bad records refused") {
  for (int precision = 0; precision < 2; ++precision) {
    const TwistArm t(precision == 1 ? offline::Precision::double_precision : offline::Precision::single);
    const Asset* a = t.arm.asset.get();
    TwistPose p(a);
    p.rotate("shoulder", 1, 0, 0, 40);
    p.rotate("elbow", 0.2, 0, 1, 200);
    REQUIRE(p.solve() == Status::ok);
    PoseBuffers run_b(a), split_b(a), batch_b(a), c_b(a);
    auto twisted = [&](PoseBuffers& b) {
      b.handles = p.handles;
      PoseJob j = b.job(Blend::rotation);
      j.twists = p.twists.data();
      j.twist_count = p.twists.size();
      return j;
    };
    const PoseJob run_j = twisted(run_b), split_j = twisted(split_b), batch_j = twisted(batch_b);
    {
      CountingScope scope;
      REQUIRE(run_j.run() == Status::ok);
      REQUIRE(split_j.begin() == Status::ok);
      for (uint32_t r = 0; r < asset_roi_count(a); ++r) REQUIRE(split_j.solve_roi(r) == Status::ok);
      REQUIRE(split_j.finish() == Status::ok);
      REQUIRE(batch_j.begin() == Status::ok);
      for (uint32_t r = 0; r < asset_roi_count(a); ++r)
        REQUIRE(PoseJob::solve_roi_batch(&batch_j, 1, r) == Status::ok);
      REQUIRE(batch_j.finish() == Status::ok);
      CHECK(scope.counts().allocations == 0);
    }
    c_b.handles = p.handles;
    lrc_pose_job cj = lrc_pose_job_default();
    cj.asset = reinterpret_cast<const lrc_asset*>(a);
    cj.handles = reinterpret_cast<const lrc_handle_transform*>(c_b.handles.data());
    cj.handle_count = c_b.handles.size();
    cj.blend = LRC_BLEND_ROTATION;
    cj.workspace = c_b.workspace;
    cj.workspace_size = c_b.workspace_size;
    cj.output.positions = c_b.positions.data();
    cj.output.normals = c_b.normals.data();
    cj.output.vertex_count = asset_render_vertex_count(a);
    cj.twists = reinterpret_cast<const lrc_joint_twist*>(p.twists.data());
    cj.twist_count = p.twists.size();
    REQUIRE(lrc_pose(&cj) == LRC_STATUS_OK);
    for (PoseBuffers* b : {&split_b, &batch_b, &c_b}) {
      CHECK(b->positions == run_b.positions);
      CHECK(b->normals == run_b.normals);
    }
    // The C call's twists are the C++ call's.
    std::vector<lrc_joint_twist> ct(p.twists.size());
    std::vector<float> w(p.worlds.size()), rv(p.rotation_vectors.size());
    std::vector<lrc_handle_transform> ch(p.handles.size());
    std::vector<JointLocal> locals = p.locals;
    std::vector<float> unwrap = p.unwrap;  // the turns the pose means (200 degrees, not -160)
    REQUIRE(lrc_handle_transforms_and_twists_from_joints(
                reinterpret_cast<const lrc_asset*>(a),
                reinterpret_cast<const lrc_joint_local*>(locals.data()), locals.size(), w.data(), rv.data(),
                ch.data(), ch.size(), ct.data(), ct.size(), unwrap.data()) == LRC_STATUS_OK);
    CHECK(lrc_asset_has_twist(reinterpret_cast<const lrc_asset*>(a)) == 1);
    CHECK(std::memcmp(ct.data(), p.twists.data(), ct.size() * sizeof(JointTwist)) == 0);
    // Bad records and counts.
    PoseBuffers bad_b(a);
    bad_b.handles = p.handles;
    PoseJob bad = bad_b.job(Blend::rotation);
    std::vector<JointTwist> records = p.twists;
    bad.twists = records.data();
    bad.twist_count = records.size() - 1;
    CHECK(bad.run() == Status::invalid_argument);
    bad.twists = nullptr;
    CHECK(bad.run() == Status::invalid_argument);  // a count without records
    bad.twists = records.data();
    bad.twist_count = records.size();
    records[1].whole[3] = std::nanf("");
    CHECK(bad.run() == Status::bad_transform);
    records = p.twists;
    records[1].frame[0] = -records[1].frame[0], records[1].frame[4] = -records[1].frame[4];
    records[1].frame[8] = -records[1].frame[8];  // det < 0
    CHECK(bad.run() == Status::bad_transform);
    records = p.twists;
    records[1].angle = 2e3f;
    CHECK(bad.run() == Status::bad_transform);
    records = p.twists;
    records[2].inverse[5] = 1e30f;
    CHECK(bad.run() == Status::bad_transform);
    records = p.twists;
    CHECK(bad.run() == Status::ok);
    CHECK(bad_b.positions == run_b.positions);
    // The twist call's own refusals.
    CHECK(handle_transforms_and_twists_from_joints(a, p.locals.data(), p.locals.size(), p.worlds.data(),
                                                   p.rotation_vectors.data(), p.handles.data(),
                                                   p.handles.size(), p.twists.data(),
                                                   p.twists.size() - 1) == Status::invalid_argument);
    CHECK(handle_transforms_and_twists_from_joints(
              a, p.locals.data(), p.locals.size(), p.worlds.data(), p.rotation_vectors.data(),
              p.handles.data(), p.handles.size(), nullptr, p.twists.size()) == Status::invalid_argument);
  }
}

TEST_CASE("lrc-pose --twist on|off: the flag; without twist fields one path, with them the twist stage") {
  const std::string tool = LRC_BINARY_DIR "/runtime/lrc-pose";
  REQUIRE(file_exists(tool));
  const BakedArm& b = arm();
  TempDir dir("lrc-twist-cli");
  write_file(dir / "arm.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  auto run = [&](const std::string& args) {
    return run_tool(tool, dir,
                    quote(dir / "arm.lrc") + " --joint elbow --rotate 0,0,1,150 " + args + " -o " +
                        quote(dir / "out.obj"));
  };
  const ToolRun bad = run("--twist maybe");
  CHECK(bad.code == 2);
  CHECK_MESSAGE(bad.err.find("--twist must be on or off") != std::string::npos, bad.err);
  REQUIRE(run("--twist off").code == 0);
  const std::string off = read_file(dir / "out.obj");
  REQUIRE(run("").code == 0);
  CHECK(read_file(dir / "out.obj") == off);
  // The arm baked with its twist fields (TWST): on is the twist stage, off the solve alone.
  const BakedArm tw = bake_arm(offline::Precision::single, true);
  REQUIRE(asset_has_twist(tw.asset.get()));
  write_file(dir / "arm.lrc", std::string(tw.bytes.begin(), tw.bytes.end()));
  TwistPose on(tw.asset.get());
  SkeletonPose plain(tw.asset.get());
  on.rotate("elbow", 0, 0, 1, 150);
  plain.rotate("elbow", 0, 0, 1, 150);
  REQUIRE(run("").code == 0);
  const std::vector<Eigen::Vector3d> twisted = obj_positions(read_file(dir / "out.obj"));
  REQUIRE(run("--twist off").code == 0);
  const std::vector<Eigen::Vector3d> solved = obj_positions(read_file(dir / "out.obj"));
  CHECK(max_distance(twisted, on.lrc()) < 1e-5);
  CHECK(max_distance(solved, plain.lrc()) < 1e-5);
  CHECK(max_distance(twisted, solved) > 1e-2);  // the two paths differ at this pose
}

namespace {

// A shared character baked with twist fields, as `lrc-bake CHAR.glb --rig skin` bakes it.
struct Character {
  AssetPtr asset;
  std::vector<Eigen::Vector3d> rest;  // welded rest positions
  std::vector<std::pair<uint32_t, uint32_t>> edges;
};

const Character* character(const char* file) {
  static std::map<std::string, std::unique_ptr<Character>> cache;
  if (cache.count(file)) return cache[file].get();
  const std::string path = shared_mesh(file);
  if (path.empty()) return nullptr;  // skipped, with a message
  const offline::ImportedMesh m = offline::import_mesh_file(path);
  auto c = std::make_unique<Character>();
  const std::vector<uint8_t> bytes = bake_skin_rig(m, true);
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  c->asset.reset(a);
  REQUIRE(asset_has_twist(a));
  for (uint32_t v = 0; v < a->counts->vertex_count; ++v)
    c->rest.emplace_back(a->rest_positions_f32[3 * v], a->rest_positions_f32[3 * v + 1],
                         a->rest_positions_f32[3 * v + 2]);
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (uint32_t f = 0; f < a->counts->face_count; ++f)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(a->render_map[a->render_faces[3 * f + k]],
                               a->render_map[a->render_faces[3 * f + (k + 1) % 3]]));
  for (const auto& e : edges)
    if (e.first != e.second) c->edges.push_back(e);
  cache[file] = std::move(c);
  return cache[file].get();
}

double own_weight(const Asset* a, uint32_t v, uint32_t j) {
  for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e)
    if (a->skin_joint[e] == j) return a->skin_weight[e];
  return 0;
}

// The skin-quality metrics for joint j (parent p, twist child c): the blend zone's
// radius about the posed bone over rest, and the edge max over the joint's blend.
struct ZoneMeasures {
  double radius, edge_max;
};
ZoneMeasures zone_measures(const Character& ch, uint32_t j, const std::vector<Eigen::Vector3d>& x,
                           const std::vector<float>& worlds) {
  const Asset* a = ch.asset.get();
  const uint32_t p = a->joints[j].parent, c = a->twist_child[j];
  REQUIRE(c != format::kNoJoint);
  const Line posed = posed_bone(worlds, j, c);
  auto rest_origin = [&](uint32_t k) {
    return Eigen::Vector3d(a->joints[k].rest_world[3], a->joints[k].rest_world[7],
                           a->joints[k].rest_world[11]);
  };
  const Line rest{rest_origin(j), (rest_origin(c) - rest_origin(j)).normalized()};
  double r0 = 0, r1 = 0;
  int n = 0;
  for (uint32_t v = 0; v < x.size(); ++v) {
    const double wj = own_weight(a, v, j), wp = own_weight(a, v, p);
    if (wj < 0.05 || wp < 0.05 || wj + wp < 0.95) continue;
    r0 += rest.distance(ch.rest[v]), r1 += posed.distance(x[v]), ++n;
  }
  REQUIRE(n > 5);
  auto blend = [&](uint32_t v) {
    const double wj = own_weight(a, v, j), wp = own_weight(a, v, p);
    return (wj >= 0.02 && wj <= 0.98) || (wp >= 0.02 && wp <= 0.98);
  };
  double worst = 0;
  for (const auto& [u, v] : ch.edges)
    if (blend(u) || blend(v))
      worst = std::max(worst, std::fabs((x[u] - x[v]).norm() / (ch.rest[u] - ch.rest[v]).norm() - 1));
  return {r1 / r0, worst};
}

// The shared characters and their left forearm joints.
constexpr std::pair<const char*, const char*> kForearms[] = {{"cesium-man.glb", "Skeleton_arm_joint_L__3_"},
                                                             {"fox.glb", "b_LeftForeArm_010"}};

// A rotation of `joint` about its bone (the twist child's rest translation, in its frame).
void twist_about_bone(TwistPose& p, uint32_t j, double degrees) {
  const JointLocal& c = p.locals[p.asset->twist_child[j]];
  p.rotate(p.asset->joints[j].name, c.translation[0], c.translation[1], c.translation[2], degrees);
}

}  // namespace

TEST_CASE("twist: CesiumMan and the fox, forearm twist 150 against DQS; rigid vertices on LBS") {
  for (const auto& [file, forearm] : kForearms) {
    const Character* ch = character(file);
    if (!ch) continue;
    CAPTURE(std::string(file));
    const Asset* a = ch->asset.get();
    const int32_t j = find_joint(a, forearm);
    REQUIRE(j >= 0);
    TwistPose p(a);
    twist_about_bone(p, uint32_t(j), 150);
    const std::vector<Eigen::Vector3d> x = p.lrc();
    const ZoneMeasures m = zone_measures(*ch, uint32_t(j), x, p.worlds);
    SkeletonPose plain(a);
    plain.locals = p.locals;
    plain.unwrap = p.unwrap;
    const ZoneMeasures solved = zone_measures(*ch, uint32_t(j), plain.lrc(), p.worlds);
    const ZoneMeasures dqs = zone_measures(*ch, uint32_t(j), p.dqs(), p.worlds);
    MESSAGE(std::string(file) << " twist 150: radius " << m.radius << " edge max " << m.edge_max
                              << " (through the solve " << solved.radius << " / " << solved.edge_max
                              << "; DQS " << dqs.radius << " / " << dqs.edge_max << ")");
    CHECK(m.radius >= 0.97);
    CHECK(m.edge_max <= 0.8 * dqs.edge_max);
  }
}

TEST_CASE("twist: CesiumMan and the fox, vertices weighted >= 0.999 on one joint stay on LBS") {
  for (const auto& [file, forearm] : kForearms) {
    const Character* ch = character(file);
    if (!ch) continue;
    CAPTURE(std::string(file));
    const Asset* a = ch->asset.get();
    const uint32_t fore = uint32_t(find_joint(a, forearm));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(-60, 60), axis(-1, 1);
    std::uniform_int_distribution<uint32_t> joint(0, a->joint_count - 1);
    double worst_all = 0;
    for (int trial = 0; trial < 22; ++trial) {
      TwistPose p(a);
      if (trial == 0) {
        twist_about_bone(p, fore, 150);
      } else if (trial == 1) {
        p.rotate(a->joints[fore].name, 1, 0, 0, 150);  // a bend (about the frame's x)
      } else {
        for (int k = 0; k < 4; ++k)
          p.rotate(a->joints[joint(rng)].name, axis(rng), axis(rng), axis(rng), angle(rng));
      }
      const std::vector<Eigen::Vector3d> x = p.lrc(), l = p.lbs();
      double worst = 0;
      for (uint32_t v = 0; v < x.size(); ++v)
        if (max_weight(a, v) >= 0.999) worst = std::max(worst, (x[v] - l[v]).norm());
      CAPTURE(trial);
      worst_all = std::max(worst_all, worst / bbox_diagonal(l));
      CHECK(worst <= 1e-5 * bbox_diagonal(l));
    }
    MESSAGE(std::string(file) << ": rigid vertices at most " << worst_all
                              << " of the diagonal off LBS over 22 poses");
  }
}

TEST_CASE("twist: CesiumMan's 270-degree forearm twist spreads monotonically along the forearm") {
  const Character* ch = character("cesium-man.glb");
  if (!ch) return;
  const Asset* a = ch->asset.get();
  const uint32_t fore = uint32_t(find_joint(a, kForearms[0].second));
  const uint32_t upper = a->joints[fore].parent, hand = a->twist_child[fore];
  TwistPose p(a);
  twist_about_bone(p, fore, 270);
  const std::vector<Eigen::Vector3d> x = p.lrc();
  const Line bone = posed_bone(p.worlds, fore, hand);  // a twist leaves the bone where it was
  const double length = (from_cm4(p.worlds.data() + 16 * hand).topRightCorner<3, 1>() - bone.o).norm();
  // Per section of the forearm (rest position along the bone), the circular mean of the
  // turn about the bone, unwrapped section by section from the elbow.
  constexpr int kBins = 12;
  std::vector<Eigen::Vector2d> sums(kBins, Eigen::Vector2d::Zero());
  for (uint32_t v = 0; v < x.size(); ++v) {
    if (own_weight(a, v, upper) + own_weight(a, v, fore) + own_weight(a, v, hand) < 0.99) continue;
    const Eigen::Vector3d r = ch->rest[v] - bone.o, q = x[v] - bone.o;
    const double t = r.dot(bone.d) / length;
    if (t < 0 || t >= 1) continue;
    const Eigen::Vector3d rp = r - r.dot(bone.d) * bone.d, qp = q - q.dot(bone.d) * bone.d;
    if (rp.norm() < 1e-6) continue;
    sums[size_t(t * kBins)] += Eigen::Vector2d(rp.dot(qp), rp.cross(qp).dot(bone.d)) / rp.norm();
  }
  std::vector<double> angles;
  double previous = 0;
  for (const Eigen::Vector2d& s : sums) {
    if (s.norm() == 0) continue;
    double angle = std::atan2(s.y(), s.x()) * 180 / kPi;
    while (angle - previous > 180) angle -= 360;
    while (angle - previous < -180) angle += 360;
    angles.push_back(previous = angle);
  }
  std::ostringstream text;
  for (double d : angles) text << " " << std::lround(d);
  MESSAGE("CesiumMan 270-degree twist with the twist stage, section angles elbow to wrist:" << text.str());
  REQUIRE(angles.size() >= 6);
  // Measured: 117 129 144 152 184 196 240 237 265 270. With a pure twist the solve is
  // idle and each section's turn is 270 times its mean fraction g (the bake's harmonic
  // field), which falls back 3 degrees in one section where the elbow's inner side
  // shares it: allowed up to 5; the solve alone (test_skin_cesium.cpp) and LBS (which
  // ends at -90) are what this separates from.
  for (size_t k = 1; k < angles.size(); ++k) CHECK(angles[k] >= angles[k - 1] - 5);
  CHECK(std::fabs(angles.back() - 270) < 1);
  CHECK(angles.back() - angles.front() > 90);
}
