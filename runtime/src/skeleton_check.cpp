// Load-time checks of the optional skeleton sections (SKEL, SKIN, BIND, TWST;
// docs/format.md "Skeleton"): every byte is checked before a helper may use it.
#include "asset_impl.hpp"
#include "skeleton_math.hpp"

#include <cmath>
#include <cstring>

namespace lrc {

namespace {

using format::JointRecord;
using format::SkeletonHeader;

// Joints are compared pairwise for unique names: the count is capped so that a
// hostile file cannot make loading quadratic in its size (characters have a few
// hundred joints).
constexpr uint32_t kMaxJoints = 4096;
constexpr double kMaxMagnitude =
    1e7;  // translations and matrix entries, as HandleTransform's translation limit

bool finite_within(const double* v, int n, double limit) {
  for (int k = 0; k < n; ++k)
    if (!(std::fabs(v[k]) <= limit)) return false;  // false for NaN too
  return true;
}

// Finite, bounded, affine (last row exactly 0 0 0 1), with a positive, not
// vanishing determinant (no mirror: D = W W_rest^-1 must be a valid handle map).
bool affine_ok(const double m[16]) {
  if (!finite_within(m, 16, kMaxMagnitude) || m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    return false;
  const detail::Affine a = detail::from_row_major4(m);
  const double n = detail::linear_norm(a);
  return detail::linear_det(a) > 1e-9 * n * n * n && n > 1e-6;
}

bool name_ok(const char (&name)[format::kNameCapacity]) {
  return std::memchr(name, 0, format::kNameCapacity) != nullptr && name[0] != 0;
}

Status check_joint(const Asset& a, const SkeletonHeader& h, const JointRecord* joints, uint32_t j) {
  const JointRecord& r = joints[j];
  if (!name_ok(r.name)) return Status::bad_skeleton;
  for (uint32_t k = 0; k < j; ++k)
    if (std::strcmp(joints[k].name, r.name) == 0) return Status::bad_skeleton;  // names map skeletons: unique
  if (r.parent != format::kNoJoint && r.parent >= j) return Status::bad_skeleton;  // parents before children
  if (r.handle != format::kNoHandle) {
    if (r.handle >= a.counts->handle_count) return Status::bad_skeleton;
    for (uint32_t k = 0; k < j; ++k)
      if (joints[k].handle == r.handle) return Status::bad_skeleton;  // one joint per handle
  }
  if (!finite_within(r.rest_translation, 3, kMaxMagnitude) || !finite_within(r.rest_rotation, 4, 1.001))
    return Status::bad_skeleton;
  const double qq = r.rest_rotation[0] * r.rest_rotation[0] + r.rest_rotation[1] * r.rest_rotation[1] +
                    r.rest_rotation[2] * r.rest_rotation[2] + r.rest_rotation[3] * r.rest_rotation[3];
  if (!(std::fabs(qq - 1) <= 1e-6)) return Status::bad_skeleton;
  for (double s : r.rest_scale)
    if (!(s > detail::kMinJointScale && s <= detail::kMaxJointScale)) return Status::bad_skeleton;
  if (!affine_ok(r.inverse_bind) || !affine_ok(r.rest_world)) return Status::bad_skeleton;
  // rest_world is what forward kinematics of the rest locals gives, to rounding.
  const detail::Affine parent =
      detail::from_row_major4(r.parent == format::kNoJoint ? h.above_roots : joints[r.parent].rest_world);
  const detail::Affine expect =
      detail::mul(parent, detail::from_trs(r.rest_translation, r.rest_rotation, r.rest_scale));
  double scale = 1;
  for (double v : expect.m) scale = std::fmax(scale, std::fabs(v));
  for (int k = 0; k < 12; ++k)
    if (!(std::fabs(expect.m[k] - r.rest_world[k]) <= 1e-6 * scale)) return Status::bad_skeleton;
  return Status::ok;
}

// SKIN: u32 begins[V + 1], u32 joints[I], f32 weights[I]. Every vertex has at least
// one influence; joints increase within a vertex and are in range; weights lie in
// [0, 1] and sum to 1 within 1e-3.
Status check_skin(Asset& a, const SkeletonHeader& h, const uint8_t* skin, uint64_t skin_size) {
  const uint32_t n = a.counts->vertex_count;
  const uint64_t total = h.influence_total;
  if (total < n || skin_size != 4 * (uint64_t(n) + 1 + 2 * total)) return Status::bad_skeleton;
  const uint32_t* begin = reinterpret_cast<const uint32_t*>(skin);
  const uint32_t* joint = begin + n + 1;
  const float* weight = reinterpret_cast<const float*>(joint + total);
  if (begin[0] != 0 || begin[n] != total) return Status::bad_skeleton;
  for (uint32_t v = 0; v < n; ++v) {
    if (begin[v + 1] <= begin[v] || begin[v + 1] > total) return Status::bad_skeleton;
    double sum = 0;
    for (uint32_t e = begin[v]; e < begin[v + 1]; ++e) {
      if (joint[e] >= a.joint_count || (e > begin[v] && joint[e] <= joint[e - 1]))
        return Status::bad_skeleton;
      if (!(weight[e] >= 0.0f && weight[e] <= 1.0f)) return Status::bad_skeleton;
      sum += double(weight[e]);
    }
    if (!(std::fabs(sum - 1.0) <= 1e-3)) return Status::bad_skeleton;
  }
  a.skin_begin = begin;
  a.skin_joint = joint;
  a.skin_weight = weight;
  return Status::ok;
}

}  // namespace

Status check_skeleton(Asset& a, const uint8_t* skel, uint64_t skel_size, const uint8_t* skin,
                      uint64_t skin_size) {
  if (!skel) return skin ? Status::bad_skeleton : Status::ok;  // weights without a skeleton name no joints
  if (skel_size < sizeof(SkeletonHeader)) return Status::bad_skeleton;
  const SkeletonHeader& h = *reinterpret_cast<const SkeletonHeader*>(skel);
  if (h.joint_count == 0 || h.joint_count > kMaxJoints || h.reserved[0] || h.reserved[1])
    return Status::bad_skeleton;
  if (skel_size != sizeof(SkeletonHeader) + uint64_t(h.joint_count) * sizeof(JointRecord))
    return Status::bad_skeleton;
  if (!affine_ok(h.above_roots) || (h.influence_total == 0) != (skin == nullptr)) return Status::bad_skeleton;
  const JointRecord* joints = reinterpret_cast<const JointRecord*>(skel + sizeof(SkeletonHeader));
  for (uint32_t j = 0; j < h.joint_count; ++j) {
    const Status st = check_joint(a, h, joints, j);
    if (st != Status::ok) return st;
  }
  a.skeleton = &h;
  a.joints = joints;
  a.joint_count = h.joint_count;
  if (skin) {
    const Status st = check_skin(a, h, skin, skin_size);
    if (st != Status::ok) {
      a.skeleton = nullptr, a.joints = nullptr, a.joint_count = 0;
      return st;
    }
  }
  return Status::ok;
}

// BIND: float[3V] bind positions, then float[3V] bind normals. Needs the skin
// (the positions are what its inverse bind matrices map); positions finite within
// kMaxMagnitude, normals finite and unit or zero (within 1e-3).
Status check_bind_pose(Asset& a, const uint8_t* bind, uint64_t bind_size) {
  if (!bind) return Status::ok;
  const uint64_t n = a.counts->vertex_count;
  if (!a.skin_begin || bind_size != 24 * n) return Status::bad_skeleton;
  const float* x = reinterpret_cast<const float*>(bind);
  for (uint64_t k = 0; k < 3 * n; ++k)
    if (!(std::fabs(x[k]) <= float(kMaxMagnitude))) return Status::bad_skeleton;
  for (uint64_t v = 0; v < n; ++v) {
    const float* nr = x + 3 * n + 3 * v;
    const double len2 = double(nr[0]) * nr[0] + double(nr[1]) * nr[1] + double(nr[2]) * nr[2];
    if (!(len2 == 0 || std::fabs(len2 - 1) <= 1e-3)) return Status::bad_skeleton;  // false for NaN too
  }
  a.bind_positions = x;
  a.bind_normals = x + 3 * n;
  return Status::ok;
}

namespace {

// Pre-order intervals of the joint forest: k is a strict descendant of b exactly when
// start[b] < start[k] < start[b] + size[b]. Parents precede children, so subtree
// sizes come from one backward pass and starts from one forward pass (`next[p]`: where
// p's next child starts). The three arrays hold joint_count entries each.
void joint_intervals(const format::JointRecord* joints, uint32_t n, uint32_t* start, uint32_t* size,
                     uint32_t* next) {
  for (uint32_t j = 0; j < n; ++j) size[j] = 1;
  for (uint32_t j = n; j-- > 0;)
    if (joints[j].parent != format::kNoJoint) size[joints[j].parent] += size[j];
  uint32_t roots = 0;
  for (uint32_t j = 0; j < n; ++j) {
    const uint32_t p = joints[j].parent;
    start[j] = p == format::kNoJoint ? roots : next[p];
    if (p == format::kNoJoint)
      roots += size[j];
    else
      next[p] += size[j];
    next[j] = start[j] + 1;
  }
}

struct TwistTables {
  uint32_t entry_total;
  const uint32_t* child;
  const uint32_t* base;
  const uint32_t* begin;
  const format::TwistEntry* entries;
};

// Per vertex: the base in range; entry begins non-decreasing up to the total; the
// entries' joints strictly increasing, split and strictly below the base; fractions
// in (0, 1) (false for NaN too).
Status check_twist_vertices(const Asset& a, const TwistTables& t, const uint32_t* start,
                            const uint32_t* size) {
  const uint32_t n = a.counts->vertex_count;
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t b = t.base[v];
    if (b != format::kNoJoint && b >= a.joint_count) return Status::bad_skeleton;
    if (t.begin[v + 1] < t.begin[v] || t.begin[v + 1] > t.entry_total) return Status::bad_skeleton;
    for (uint32_t e = t.begin[v]; e < t.begin[v + 1]; ++e) {
      const format::TwistEntry& x = t.entries[e];
      if (x.joint >= a.joint_count || t.child[x.joint] == format::kNoJoint) return Status::bad_skeleton;
      if (e > t.begin[v] && x.joint <= t.entries[e - 1].joint) return Status::bad_skeleton;
      if (b != format::kNoJoint && !(start[b] < start[x.joint] && start[x.joint] < start[b] + size[b]))
        return Status::bad_skeleton;
      if (!(x.fraction > 0.0f && x.fraction < 1.0f)) return Status::bad_skeleton;
    }
  }
  return Status::ok;
}

}  // namespace

// TWST (format.hpp TwistHeader): needs SKEL and SKIN; its size is exactly what its
// header and the counts give; twist children are children; the per-vertex tables
// as check_twist_vertices() says. The joint intervals live in a scratch from `alloc`.
Status check_twist(Asset& a, const uint8_t* twist, uint64_t twist_size, const Allocator& alloc) {
  if (!twist) return Status::ok;
  if (!a.skeleton || !a.skin_begin || twist_size < sizeof(format::TwistHeader))
    return Status::bad_section_table;
  const format::TwistHeader& h = *reinterpret_cast<const format::TwistHeader*>(twist);
  for (uint32_t r : h.reserved)
    if (r) return Status::bad_section_table;
  const uint64_t n = a.counts->vertex_count, j = a.joint_count;
  if (h.joint_count != a.joint_count ||
      twist_size != sizeof h + 4 * j + 4 * n + 4 * (n + 1) + 8 * uint64_t(h.entry_total))
    return Status::bad_section_table;
  TwistTables t;
  t.entry_total = h.entry_total;
  t.child = reinterpret_cast<const uint32_t*>(twist + sizeof h);
  t.base = t.child + j;
  t.begin = t.base + n;
  t.entries = reinterpret_cast<const format::TwistEntry*>(t.begin + n + 1);
  for (uint32_t k = 0; k < a.joint_count; ++k)
    if (t.child[k] != format::kNoJoint && (t.child[k] >= a.joint_count || a.joints[t.child[k]].parent != k))
      return Status::bad_skeleton;
  if (t.begin[0] != 0 || t.begin[n] != h.entry_total) return Status::bad_skeleton;
  uint32_t* scratch = static_cast<uint32_t*>(alloc.allocate(12 * size_t(j), 64, alloc.user));
  if (!scratch) return Status::out_of_memory;
  joint_intervals(a.joints, a.joint_count, scratch, scratch + j, scratch + 2 * j);
  const Status st = check_twist_vertices(a, t, scratch, scratch + j);
  alloc.deallocate(scratch, alloc.user);
  if (st != Status::ok) return st;
  a.twist = &h;
  a.twist_child = t.child;
  a.twist_base = t.base;
  a.twist_begin = t.begin;
  a.twist_entries = t.entries;
  return Status::ok;
}

}  // namespace lrc
