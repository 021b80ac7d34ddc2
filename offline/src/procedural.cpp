#include "lrc/offline/procedural.hpp"

#include "lrc/offline/rig.hpp"
#include "lrc/offline/topology.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace lrc::offline {

namespace {
constexpr double kPi = 3.14159265358979323846;
uint32_t u32(int v) { return static_cast<uint32_t>(v); }
}  // namespace

Mesh make_uv_sphere(int stacks, int segments, double radius) {
  Mesh m;
  m.positions.push_back({0, 0, radius});  // north pole
  for (int s = 1; s < stacks; ++s) {
    const double theta = kPi * s / stacks;
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * k / segments;
      m.positions.push_back({radius * std::sin(theta) * std::cos(phi),
                             radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta)});
    }
  }
  m.positions.push_back({0, 0, -radius});  // south pole
  const uint32_t south = u32(static_cast<int>(m.positions.size()) - 1);
  auto ring = [&](int s, int k) { return u32(1 + (s - 1) * segments + (k % segments)); };
  for (int k = 0; k < segments; ++k) m.faces.push_back({0, ring(1, k), ring(1, k + 1)});
  for (int s = 1; s + 1 < stacks; ++s)
    for (int k = 0; k < segments; ++k) {
      m.faces.push_back({ring(s, k), ring(s + 1, k), ring(s + 1, k + 1)});
      m.faces.push_back({ring(s, k), ring(s + 1, k + 1), ring(s, k + 1)});
    }
  for (int k = 0; k < segments; ++k) m.faces.push_back({south, ring(stacks - 1, k + 1), ring(stacks - 1, k)});
  return m;
}

Mesh make_grid(int nx, int ny) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = double(i) / nx, y = double(j) / ny;
      m.positions.push_back({x, y, 0.2 * std::exp(-10 * ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)))});
    }
  auto id = [&](int i, int j) { return u32(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

Mesh make_fan(int valence) {
  Mesh m;
  m.positions.push_back({0, 0, 0.3});
  for (int r = 1; r <= 2; ++r)
    for (int k = 0; k < valence; ++k) {
      const double phi = 2 * kPi * (k + 0.5 * (r - 1)) / valence;
      m.positions.push_back({r * std::cos(phi), r * std::sin(phi), 0.3 - 0.15 * r});
    }
  auto ring = [&](int r, int k) { return u32(1 + (r - 1) * valence + ((k % valence) + valence) % valence); };
  for (int k = 0; k < valence; ++k) m.faces.push_back({0, ring(1, k), ring(1, k + 1)});
  for (int k = 0; k < valence; ++k) {
    m.faces.push_back({ring(1, k), ring(2, k), ring(1, k + 1)});
    m.faces.push_back({ring(1, k + 1), ring(2, k), ring(2, k + 1)});
  }
  return m;
}

Mesh make_bar(int segments, int rings, double radius, double length) {
  Mesh m;
  for (int r = 0; r < rings; ++r) {
    const double z = length * r / (rings - 1);
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * k / segments;
      m.positions.push_back({radius * std::cos(phi), radius * std::sin(phi), z});
    }
  }
  const uint32_t bottom = u32(static_cast<int>(m.positions.size()));
  m.positions.push_back({0, 0, 0});
  const uint32_t top = bottom + 1;
  m.positions.push_back({0, 0, length});
  auto id = [&](int r, int k) { return u32(r * segments + (k % segments)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      m.faces.push_back({id(r, k), id(r, k + 1), id(r + 1, k + 1)});
      m.faces.push_back({id(r, k), id(r + 1, k + 1), id(r + 1, k)});
    }
  for (int k = 0; k < segments; ++k) {
    m.faces.push_back({bottom, id(0, k + 1), id(0, k)});
    m.faces.push_back({top, id(rings - 1, k), id(rings - 1, k + 1)});
  }
  return m;
}

namespace {
double smoothstep(double a, double b, double x) {
  const double t = std::fmin(1.0, std::fmax(0.0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
}

// Shoulder, elbow and wrist along z, lifted by `lift`; the elbow's and the wrist's
// rest rotations turn a quarter about the bone and back, so their frames differ.
Skeleton arm_skeleton(const Eigen::Vector3d& lift) {
  Skeleton sk;
  sk.above_roots = Eigen::Matrix4d::Identity();
  sk.above_roots.topRightCorner<3, 1>() = lift;
  const Eigen::Vector3d bone = Eigen::Vector3d::UnitZ();
  Joint shoulder, elbow, wrist;
  shoulder.name = "shoulder";
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.rest.translation = kArmElbow * bone;
  elbow.rest.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, bone));
  wrist.name = "wrist";
  wrist.parent = 1;
  wrist.rest.translation = (kArmWrist - kArmElbow) * bone;
  wrist.rest.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(-kPi / 2, bone));
  sk.joints = {shoulder, elbow, wrist};
  const std::vector<Eigen::Matrix4d> world = sk.rest_world();
  for (size_t j = 0; j < sk.joints.size(); ++j) sk.joints[j].inverse_bind = world[j].inverse();
  return sk;
}

// Weights by the height z along the bone (the cap centres included); per joint, the
// vertices it weighs at least kArmCoreWeight (its handle's core) into `core`.
SkinWeights arm_weights(const Mesh& mesh, std::vector<std::vector<uint32_t>>& core) {
  SkinWeights w;
  w.begin.push_back(0);
  core.assign(3, {});
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const double z = mesh.positions[v].z();
    const double to_elbow = smoothstep(kArmElbow - kArmElbowZone, kArmElbow + kArmElbowZone, z);
    const double to_wrist = smoothstep(kArmWrist - kArmWristZone, kArmWrist + kArmWristZone, z);
    const double weights[3] = {1 - to_elbow, to_elbow * (1 - to_wrist), to_wrist};
    for (uint32_t j = 0; j < 3; ++j) {
      if (weights[j] > 0) w.joint.push_back(j), w.weight.push_back(weights[j]);
      if (weights[j] >= kArmCoreWeight) core[j].push_back(v);
    }
    w.begin.push_back(uint32_t(w.joint.size()));
  }
  return w;
}

// The rotation key `rest` turned by `degrees` about `axis`, as x, y, z, w.
std::vector<double> rotation_key(const Eigen::Quaterniond& rest, const Eigen::Vector3d& axis,
                                 double degrees) {
  const Eigen::Quaterniond q = rest * Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kPi / 180, axis));
  return std::vector<double>{q.x(), q.y(), q.z(), q.w()};
}

// "twist": the wrist twists about the forearm's bone to 135 then 270 degrees
// (LINEAR, keys at 0, 1, 2 s).
Animation arm_twist(const Skeleton& sk) {
  Animation twist;
  twist.name = "twist";
  AnimationChannel turn;
  turn.joint = 2;
  turn.path = ChannelPath::rotation;
  turn.times = {0, 1, 2};
  for (double deg : {0.0, 135.0, 270.0}) {
    const std::vector<double> q = rotation_key(sk.joints[2].rest.rotation, Eigen::Vector3d::UnitZ(), deg);
    turn.values.insert(turn.values.end(), q.begin(), q.end());
  }
  twist.channels = {turn};
  twist.duration = 2;
  return twist;
}

// "wave": the shoulder swings about x (CUBICSPLINE, zero tangents, keys at 0, 1,
// 2 s: 0, 40, 0 degrees) and the wrist's translation steps out by 0.1 along the
// bone at 1 s (STEP).
Animation arm_wave(const Skeleton& sk) {
  Animation wave;
  wave.name = "wave";
  AnimationChannel swing;
  swing.joint = 0;
  swing.path = ChannelPath::rotation;
  swing.interpolation = Interpolation::cubic_spline;
  swing.times = {0, 1, 2};
  for (double deg : {0.0, 40.0, 0.0}) {
    const std::vector<double> q = rotation_key(sk.joints[0].rest.rotation, Eigen::Vector3d::UnitX(), deg);
    swing.values.insert(swing.values.end(), 4, 0.0);  // in-tangent
    swing.values.insert(swing.values.end(), q.begin(), q.end());
    swing.values.insert(swing.values.end(), 4, 0.0);  // out-tangent
  }
  AnimationChannel reach;
  reach.joint = 2;
  reach.path = ChannelPath::translation;
  reach.interpolation = Interpolation::step;
  reach.times = {0, 1};
  const Eigen::Vector3d t0 = sk.joints[2].rest.translation, t1 = t0 + 0.1 * Eigen::Vector3d::UnitZ();
  reach.values = {t0.x(), t0.y(), t0.z(), t1.x(), t1.y(), t1.z()};
  wave.channels = {swing, reach};
  wave.duration = 2;
  return wave;
}
}  // namespace

SkinnedSample make_skinned_arm() {
  SkinnedSample s;
  const int rings = int(std::lround(kArmLength / kArmRingStep)) + 1;
  s.mesh = make_bar(24, rings, kArmRadius, kArmLength);
  const Eigen::Vector3d lift(0, 1, 0);
  for (Eigen::Vector3d& p : s.mesh.positions) p += lift;
  s.rig.skeleton = arm_skeleton(lift);
  const Skeleton& sk = s.rig.skeleton;
  std::vector<std::vector<uint32_t>> core;
  s.rig.weights = arm_weights(s.mesh, core);
  s.rig.animations = {arm_twist(sk), arm_wave(sk)};

  // One ROI over the whole arm, a handle per joint on its core, pivoted at the joint.
  const std::vector<Eigen::Matrix4d> world = sk.rest_world();
  RoiSpec roi;
  roi.name = "arm";
  for (uint32_t v = 0; v < s.mesh.positions.size(); ++v) roi.region.push_back(v);
  for (size_t j = 0; j < 3; ++j) {
    HandleSpec h;
    h.name = sk.joints[j].name;
    h.vertices = core[j];
    h.pivot = Eigen::Vector3d(world[j].topRightCorner<3, 1>());
    roi.handles.push_back(h);
  }
  s.rois.push_back(roi);
  return s;
}

namespace {

// One chain of the creature: a capped tube from `start` along the unit `dir`, on
// `joints` joints spaced evenly from `start`, the first parented to `parent` (-1: a
// root). `blend`: the half width of each bone's weight, in bones.
struct Limb {
  std::string name;
  Eigen::Vector3d start, dir;
  double length, radius, blend;
  int around, rings, joints;
  int32_t parent;
};

// The body and its eight legs (make_skinned_creature, procedural.hpp).
std::vector<Limb> creature_limbs() {
  std::vector<Limb> limbs;
  limbs.push_back(
      {"spine", Eigen::Vector3d(0, 0, 1.2), Eigen::Vector3d::UnitX(), 6.0, 0.5, 1.6, 24, 112, 10, -1});
  for (int k = 0; k < 4; ++k)
    for (int side : {1, -1}) {
      const double x = 0.9 + 1.2 * k;
      const std::string name = "leg" + std::to_string(k) + (side > 0 ? "L" : "R");
      limbs.push_back({name, Eigen::Vector3d(x, 0.35 * side, 1.0),
                       Eigen::Vector3d(0, side, -0.7).normalized(), 3.5, 0.12, 1.15, 16, 104, 7,
                       int32_t(std::floor(x / 0.6))});
    }
  return limbs;
}

std::string creature_joint_name(const Limb& limb, int j) {
  if (limb.parent >= 0) return limb.name + "_" + std::to_string(j);
  return j < 8 ? "spine" + std::to_string(j) : j == 8 ? "neck" : "head";
}

// Appends the limb's joints, their rest world positions to `at` (identity rest
// rotations: a local translation is the offset from the parent's position), and
// returns the index of its first.
uint32_t add_creature_joints(const Limb& limb, Skeleton& sk, std::vector<Eigen::Vector3d>& at) {
  const uint32_t first = uint32_t(sk.joints.size());
  for (int j = 0; j < limb.joints; ++j) {
    Joint joint;
    joint.name = creature_joint_name(limb, j);
    joint.parent = j == 0 ? limb.parent : int32_t(first) + j - 1;
    at.push_back(limb.start + limb.length / limb.joints * j * limb.dir);
    joint.rest.translation =
        joint.parent < 0 ? at.back() : Eigen::Vector3d(at.back() - at[size_t(joint.parent)]);
    joint.inverse_bind.topRightCorner<3, 1>() = -at.back();
    sk.joints.push_back(joint);
  }
  return first;
}

// A vertex at `t` bones along the limb: each bone b (b = -1: the parent joint's)
// weighs cos^2(pi u / (2 blend)) at u = t - (b + 1/2) bones from its middle, within
// `blend`; the four largest kept, normalised, sorted by joint.
void add_creature_weights(const Limb& limb, uint32_t first, double t, SkinWeights& w) {
  std::vector<std::pair<uint32_t, double>> in;
  for (int b = limb.parent >= 0 ? -1 : 0; b < limb.joints; ++b) {
    const double u = t - (b + 0.5);
    if (std::fabs(u) >= limb.blend) continue;
    const double c = std::cos(kPi * u / (2 * limb.blend));
    in.emplace_back(b < 0 ? uint32_t(limb.parent) : first + uint32_t(b), c * c);
  }
  std::sort(in.begin(), in.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  if (in.size() > 4) in.resize(4);
  std::sort(in.begin(), in.end());
  double sum = 0;
  for (const auto& e : in) sum += e.second;
  for (const auto& e : in) w.joint.push_back(e.first), w.weight.push_back(e.second / sum);
  w.begin.push_back(uint32_t(w.joint.size()));
}

// Appends the limb's tube to `mesh` and its vertices' weights to `w`.
void add_creature_tube(const Limb& limb, uint32_t first, Mesh& mesh, SkinWeights& w) {
  const Mesh tube = make_bar(limb.around, limb.rings, limb.radius, limb.length);
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), limb.dir);
  const uint32_t offset = uint32_t(mesh.positions.size());
  for (const Eigen::Vector3d& p : tube.positions) {
    mesh.positions.push_back(limb.start + turn * p);
    add_creature_weights(limb, first, p.z() / (limb.length / limb.joints), w);
  }
  for (const Face& f : tube.faces) mesh.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
}

}  // namespace

SkinnedSample make_skinned_creature() {
  SkinnedSample s;
  s.rig.weights.begin.push_back(0);
  std::vector<Eigen::Vector3d> at;
  for (const Limb& limb : creature_limbs()) {
    const uint32_t first = add_creature_joints(limb, s.rig.skeleton, at);
    add_creature_tube(limb, first, s.mesh, s.rig.weights);
  }
  s.rois.push_back(rig_from_skin(s.mesh, build_topology(s.mesh), s.rig));
  return s;
}

}  // namespace lrc::offline
