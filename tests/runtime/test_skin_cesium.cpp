// lrc against linear blend skinning on a real character:
// CesiumMan (../shared/meshes/cesium-man.glb; skipped with a message when absent),
// baked as `lrc-bake --rig skin --weights uniform` does, posed by joints through the runtime's path
// (handle_transforms_from_joints, Blend::rotation, PoseJob) beside the runtime's
// LBS (exact LBS of the bind pose, test_skin_bind_pose.cpp). The left forearm
// (Skeleton_arm_joint_L__3_, child of the upper arm L__4_, parent of the hand
// L__2_) is twisted about its bone and bent at the elbow.
#include "skinned_arm.hpp"

#include "support/test_support.hpp"

#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kUpper = "Skeleton_arm_joint_L__4_";
constexpr const char* kFore = "Skeleton_arm_joint_L__3_";
constexpr const char* kHand = "Skeleton_arm_joint_L__2_";

struct Cesium {
  offline::ImportedMesh m;
  std::vector<uint8_t> bytes;
  AssetPtr asset;
  // Per welded vertex its weight on the upper arm, forearm and hand joints.
  std::vector<double> w_upper, w_fore, w_hand;
  Eigen::Vector3d elbow,
      bone;  // the forearm joint's rest world origin and unit bone direction (to the hand joint)
  std::vector<std::pair<uint32_t, uint32_t>> edges;  // unique mesh edges
};

// CesiumMan baked with --rig skin at `core_weight` (docs/skins.md) and `weights`; null when the mesh is
// absent.
const Cesium* cesium(double core_weight = 0.9,
                     offline::LaplacianWeights weights = offline::LaplacianWeights::uniform) {
  static std::map<std::pair<double, int>, std::unique_ptr<Cesium>> cache;
  const std::pair<double, int> key(core_weight, int(weights));
  if (cache.count(key)) return cache[key].get();
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) return nullptr;  // skipped, with a message
  auto c = std::make_unique<Cesium>();
  c->m = offline::import_mesh_file(path);
  const offline::Topology topo = offline::build_topology(c->m.mesh);
  offline::SkinRigOptions rig;
  rig.core_weight = core_weight;
  offline::BakeOptions options;
  options.rig = &c->m.rig;
  options.weights = weights;
  c->bytes = offline::bake_asset(c->m.mesh, c->m.render, c->m.attributes, topo,
                                 {offline::rig_from_skin(c->m.mesh, topo, c->m.rig, rig)}, options)
                 .bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(c->bytes.data(), c->bytes.size(), &a) == Status::ok);
  c->asset.reset(a);
  const int32_t upper = find_joint(a, kUpper), fore = find_joint(a, kFore), hand = find_joint(a, kHand);
  REQUIRE(upper >= 0);
  REQUIRE(fore >= 0);
  REQUIRE(hand >= 0);
  JointInfo fi, hi;
  REQUIRE(asset_joint_info(a, uint32_t(fore), &fi) == Status::ok);
  REQUIRE(asset_joint_info(a, uint32_t(hand), &hi) == Status::ok);
  REQUIRE(fi.parent == upper);
  REQUIRE(hi.parent == fore);
  c->elbow = Eigen::Vector3d(fi.rest_world[12], fi.rest_world[13], fi.rest_world[14]);
  c->bone =
      (Eigen::Vector3d(hi.rest_world[12], hi.rest_world[13], hi.rest_world[14]) - c->elbow).normalized();
  const offline::SkinWeights& sw = c->m.rig.weights;
  const size_t n = c->m.mesh.positions.size();
  c->w_upper.assign(n, 0), c->w_fore.assign(n, 0), c->w_hand.assign(n, 0);
  for (size_t v = 0; v < n; ++v)
    for (uint32_t e = sw.begin[v]; e < sw.begin[v + 1]; ++e) {
      if (int32_t(sw.joint[e]) == upper) c->w_upper[v] = sw.weight[e];
      if (int32_t(sw.joint[e]) == fore) c->w_fore[v] = sw.weight[e];
      if (int32_t(sw.joint[e]) == hand) c->w_hand[v] = sw.weight[e];
    }
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const offline::Face& f : c->m.mesh.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  c->edges.assign(edges.begin(), edges.end());
  cache[key] = std::move(c);
  return cache[key].get();
}

// The elbow's blend zone: vertices weighted on both the upper arm and the forearm
// (each at least 0.05, together at least 0.95). Fixed by the weights, whatever the core threshold.
bool in_elbow_zone(const Cesium& c, size_t v) {
  return c.w_upper[v] >= 0.05 && c.w_fore[v] >= 0.05 && c.w_upper[v] + c.w_fore[v] >= 0.95;
}

double axis_distance(const Cesium& c, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - c.elbow;
  return (d - d.dot(c.bone) * c.bone).norm();
}

struct Measures {
  double radius = 0;  // the elbow zone's mean distance to the forearm bone's axis, over rest
  double volume = 0;  // the whole mesh's signed volume, over rest
  double edge_mean =
      0;  // |l / l_rest - 1| over the edges touching the forearm's blend zones (0.01 <= w_fore <= 0.99)
  double edge_max = 0;
};

Measures measure(const Cesium& c, const std::vector<Eigen::Vector3d>& x) {
  const std::vector<Eigen::Vector3d>& rest = c.m.mesh.positions;
  Measures m;
  double r0 = 0, r1 = 0;
  int n = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    if (!in_elbow_zone(c, v)) continue;
    r0 += axis_distance(c, rest[v]), r1 += axis_distance(c, x[v]), ++n;
  }
  REQUIRE(n > 20);
  m.radius = r1 / r0;
  m.volume = volume(x, c.m.mesh.faces) / volume(rest, c.m.mesh.faces);
  auto blend = [&](uint32_t v) { return c.w_fore[v] >= 0.01 && c.w_fore[v] <= 0.99; };
  int edges = 0;
  for (const auto& [a, b] : c.edges) {
    if (!blend(a) && !blend(b)) continue;
    const double s = std::fabs((x[a] - x[b]).norm() / (rest[a] - rest[b]).norm() - 1);
    m.edge_mean += s, m.edge_max = std::max(m.edge_max, s), ++edges;
  }
  REQUIRE(edges > 100);
  m.edge_mean /= edges;
  return m;
}

// The forearm's bone in its own frame: the hand joint's rest translation.
Eigen::Vector3d bone_local(const Asset* a) {
  JointInfo hi;
  REQUIRE(asset_joint_info(a, uint32_t(find_joint(a, kHand)), &hi) == Status::ok);
  return Eigen::Vector3d(hi.rest.translation[0], hi.rest.translation[1], hi.rest.translation[2]).normalized();
}

void twist(SkeletonPose& p, double degrees) {
  const Eigen::Vector3d b = bone_local(p.asset);
  p.rotate(kFore, b.x(), b.y(), b.z(), degrees);
}

// The elbow bend: about the local axis perpendicular to the bone that moves the
// hand farthest from the chest (so the forearm does not pass through the body).
void bend(SkeletonPose& p, double degrees) {
  const Eigen::Vector3d b = bone_local(p.asset);
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(b[i]) < std::fabs(b[k])) k = i;
  const Eigen::Vector3d axis = b.cross(Eigen::Vector3d::Unit(k)).normalized();
  const int32_t chest = find_joint(p.asset, "torso_joint_3"), hand = find_joint(p.asset, kHand);
  REQUIRE(chest >= 0);
  double best = -1, sign = 1;
  for (double s : {1.0, -1.0}) {
    SkeletonPose q(p.asset);
    q.locals = p.locals;
    q.rotate(kFore, s * axis.x(), s * axis.y(), s * axis.z(), degrees);
    REQUIRE(joint_world_matrices(q.asset, q.locals.data(), q.locals.size(), q.worlds.data()) == Status::ok);
    const float* h = &q.worlds[16 * size_t(hand)];
    const float* t = &q.worlds[16 * size_t(chest)];
    const double d = std::hypot(h[12] - t[12], h[13] - t[13], h[14] - t[14]);
    if (d > best) best = d, sign = s;
  }
  p.rotate(kFore, sign * axis.x(), sign * axis.y(), sign * axis.z(), degrees);
}

// Per cross-section of the arm along the forearm's bone (bins of the rest
// projection onto the bone axis, from the elbow zone's upper-arm end to the hand's
// core, whose vertices have weight >= 0.9 on the hand joint), the rotation angle
// about the bone from rest to `x` (the circular mean over the section's vertices,
// weighted by their squared distance to the axis), unwrapped section by section
// from the upper-arm side. Sections with fewer than 3 vertices are left out.
std::vector<double> section_angles(const Cesium& c, const std::vector<Eigen::Vector3d>& x, int bins) {
  const std::vector<Eigen::Vector3d>& rest = c.m.mesh.positions;
  double lo = 1e30, hi = -1e30;
  for (size_t v = 0; v < rest.size(); ++v) {
    const double t = (rest[v] - c.elbow).dot(c.bone);
    if (in_elbow_zone(c, v)) lo = std::min(lo, t);
    if (c.w_hand[v] >= 0.9) hi = std::max(hi, t);
  }
  hi += 1e-9;
  std::vector<double> s(size_t(bins), 0), co(size_t(bins), 0);
  std::vector<int> count(size_t(bins), 0);
  for (size_t v = 0; v < rest.size(); ++v) {
    if (c.w_upper[v] + c.w_fore[v] + c.w_hand[v] < 0.99) continue;  // the arm only
    const Eigen::Vector3d d0 = rest[v] - c.elbow, d1 = x[v] - c.elbow;
    const double t = d0.dot(c.bone);
    if (t < lo || t >= hi) continue;
    const size_t b = size_t((t - lo) / (hi - lo) * bins);
    const Eigen::Vector3d r0 = d0 - d0.dot(c.bone) * c.bone, r1 = d1 - d1.dot(c.bone) * c.bone;
    s[b] += r0.cross(r1).dot(c.bone), co[b] += r0.dot(r1), ++count[b];
  }
  std::vector<double> angles;
  double previous = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[size_t(b)] < 3) continue;
    double a = std::atan2(s[size_t(b)], co[size_t(b)]);
    if (!angles.empty()) {
      while (a - previous > kPi) a -= 2 * kPi;
      while (a - previous <= -kPi) a += 2 * kPi;
    }
    angles.push_back(a);
    previous = a;
  }
  return angles;
}

}  // namespace

// Measured (core weight 0.9, uniform weights; docs/skins.md has the
// table over core weights, cotangent weights and refinement): one-shot radius 0.976
// (LBS 0.471), volume 0.9968 (LBS 0.9838), edges 0.074 / 0.507 (LBS 0.110 / 0.812);
// with kRecommendedIterations (3) refinement iterations 0.979, 0.9979, 0.058 / 0.402.
TEST_CASE(
    "CesiumMan: a forearm twisted 150 degrees keeps its elbow zone's radius and the volume; no seam (edges "
    "below LBS's)") {
  const Cesium* c = cesium();
  if (!c) return;
  for (uint32_t iterations : {0u, kRecommendedIterations}) {
    CAPTURE(iterations);
    SkeletonPose p(c->asset.get());
    twist(p, 150);
    const Measures l = measure(*c, p.lrc(Blend::rotation, iterations)), s = measure(*c, p.lbs());
    MESSAGE("150-degree twist, k = " << iterations << ": radius lrc " << l.radius << " LBS " << s.radius
                                     << "; volume lrc " << l.volume << " LBS " << s.volume
                                     << "; edges mean/max lrc " << l.edge_mean << " / " << l.edge_max
                                     << " LBS " << s.edge_mean << " / " << s.edge_max);
    CHECK(l.radius >= 0.97);                  // the target: 0.95
    CHECK(s.radius < 0.5);                    // LBS candy-wraps
    CHECK(std::fabs(l.volume - 1) <= 0.005);  // the target: 1 %
    CHECK(l.edge_mean <= 0.08);
    CHECK(l.edge_max <= 0.55);
    CHECK(l.edge_mean < s.edge_mean);  // no seam: below LBS's, mean and max
    CHECK(l.edge_max < s.edge_max);
  }
}

// Measured: volume one-shot 0.9886, with kRecommendedIterations (3) 0.9939 (LBS 0.9906).
TEST_CASE("CesiumMan: a 120-degree elbow bend loses at most 2 % of the volume; refined, less than LBS") {
  const Cesium* c = cesium();
  if (!c) return;
  SkeletonPose p(c->asset.get());
  bend(p, 120);
  const double one_shot = measure(*c, p.lrc()).volume,
               refined = measure(*c, p.lrc(Blend::rotation, kRecommendedIterations)).volume;
  const double lbs = measure(*c, p.lbs()).volume;
  MESSAGE("120-degree bend: volume lrc one-shot " << one_shot << ", refined (k = " << kRecommendedIterations
                                                  << ") " << refined << ", LBS " << lbs);
  CHECK(one_shot >= 0.98);  // the target: at most 2 % lost
  CHECK(one_shot <= 1.02);
  CHECK(refined >= 0.99);
  CHECK(refined <= 1.01);
  CHECK(std::fabs(refined - 1) < std::fabs(lbs - 1));
  // The hand's core follows its joint rigidly.
  JointInfo hand;
  REQUIRE(asset_joint_info(c->asset.get(), uint32_t(find_joint(c->asset.get(), kHand)), &hand) == Status::ok);
  REQUIRE(hand.handle >= 0);
  Eigen::Matrix4d world, rest;
  for (int k = 0; k < 16; ++k)
    world(k % 4, k / 4) = p.worlds[16 * size_t(find_joint(c->asset.get(), kHand)) + size_t(k)],
                     rest(k % 4, k / 4) = hand.rest_world[k];
  const Eigen::Matrix4d d = world * rest.inverse();
  HandleInfo h;
  REQUIRE(asset_handle_info(c->asset.get(), uint32_t(hand.handle), &h) == Status::ok);
  const std::vector<Eigen::Vector3d> x = p.lrc();
  double worst = 0;
  for (uint32_t k = 0; k < h.vertex_count; ++k)
    worst = std::max(
        worst, (x[h.vertices[k]] - (d * c->m.mesh.positions[h.vertices[k]].homogeneous()).head<3>()).norm());
  CHECK(worst < 1e-5);
}

// Measured (16 sections, 11 with 3 or more vertices): lrc 75 81 110 129 155 208 247
// 263 270 270 270 degrees; LBS -44 ... -90 (the matrix blend takes 270 as -90).
TEST_CASE(
    "CesiumMan: a 270-degree forearm twist spreads monotonically along the arm; LBS turns the other way") {
  const Cesium* c = cesium();
  if (!c) return;
  SkeletonPose p(c->asset.get());
  twist(p, 270);
  const std::vector<double> a = section_angles(*c, p.lrc(), 16), l = section_angles(*c, p.lbs(), 16);
  std::ostringstream text;
  for (double v : a) text << int(std::lround(v * 180 / kPi)) << " ";
  MESSAGE("270-degree twist, section angles (degrees, upper arm to hand): " << text.str() << "; LBS ends at "
                                                                            << l.back() * 180 / kPi);
  REQUIRE(a.size() >= 8);
  for (size_t k = 1; k < a.size(); ++k) CHECK(a[k] >= a[k - 1] - 1e-3);  // monotonic
  CHECK(a.back() == doctest::Approx(1.5 * kPi).epsilon(0.01));           // the hand's core: 270 degrees
  CHECK(a.front() < 0.5 * kPi);
  CHECK(l.back() == doctest::Approx(-0.5 * kPi).epsilon(0.02));  // LBS: -90
}
