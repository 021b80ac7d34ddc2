// Skeleton helpers (lrc.hpp "Skeleton of a skinned asset"): joint queries, forward
// kinematics, handle transforms from joints, and linear blend skinning for
// comparison. Everything is allocation-free and validates before it writes.
#include "asset_impl.hpp"
#include "skeleton_math.hpp"

#include <cmath>
#include <cstring>

namespace lrc {

namespace {

using detail::Affine;

bool has_skeleton(const Asset* a) { return a && a->joint_count > 0; }

// A usable local transform: finite, translation within 1e7, a nonzero quaternion,
// every scale in (0, 1e4].
bool local_ok(const JointLocal& l) {
  double qq = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(std::fabs(l.translation[k]) <= 1e7f) || !(l.scale[k] > 0 && l.scale[k] <= 1e4f)) return false;
  }
  for (float q : l.rotation) {
    if (!std::isfinite(q)) return false;
    qq += double(q) * q;
  }
  return qq > 1e-30 && std::isfinite(qq);
}

Affine local_matrix(const JointLocal& l) {
  const double t[3] = {l.translation[0], l.translation[1], l.translation[2]};
  const double s[3] = {l.scale[0], l.scale[1], l.scale[2]};
  double q[4] = {l.rotation[0], l.rotation[1], l.rotation[2], l.rotation[3]};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  return detail::from_trs(t, q, s);
}

// A joint world matrix the engine passed in: finite, bounded, not mirrored or singular.
bool world_ok(const float* m) {
  for (int k = 0; k < 16; ++k)
    if (!(std::fabs(m[k]) <= 1e7f)) return false;
  const Affine a = detail::from_column_major4(m);
  const double n = detail::linear_norm(a);
  return n > 1e-7 && detail::linear_det(a) > 1e-9 * n * n * n;
}

Affine rest_world(const Asset& a, uint32_t j) { return detail::from_row_major4(a.joints[j].rest_world); }

// D = W W_rest^-1 (the rest world matrices were checked invertible at load).
Affine delta(const Asset& a, uint32_t j, const float* worlds) {
  return detail::mul(detail::from_column_major4(worlds + 16 * size_t(j)), detail::inverse(rest_world(a, j)));
}

void write_handle(const Asset& a, const Affine& d, const double rotation_vector[3], HandleTransform& h,
                  uint32_t handle) {
  const double* p = a.handles[handle].pivot;
  HandleTransform t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear[3 * r + c] = float(d.m[4 * r + c]);
    // translation = D(p) - p
    t.translation[r] =
        float(d.m[4 * r] * p[0] + d.m[4 * r + 1] * p[1] + d.m[4 * r + 2] * p[2] + d.m[4 * r + 3] - p[r]);
    t.rotation_vector[r] = float(rotation_vector[r]);
  }
  const double det = detail::linear_det(d);
  t.scale = float(std::cbrt(det));
  t.has_rotation_vector = 1;
  h = t;
}

Status check_common(const Asset* a, size_t joint_count, size_t handle_count, const void* p, const void* q) {
  if (!has_skeleton(a) || !p || !q) return Status::invalid_argument;
  if (joint_count != a->joint_count || handle_count != a->counts->handle_count)
    return Status::invalid_argument;
  return Status::ok;
}

}  // namespace

uint32_t asset_joint_count(const Asset* a) { return a ? a->joint_count : 0; }

Status asset_joint_info(const Asset* a, uint32_t joint, JointInfo* out) {
  if (!has_skeleton(a) || !out || joint >= a->joint_count) return Status::invalid_argument;
  const format::JointRecord& r = a->joints[joint];
  JointInfo info;
  info.name = r.name;
  info.parent = r.parent == format::kNoJoint ? -1 : int32_t(r.parent);
  info.handle = r.handle == format::kNoHandle ? -1 : int32_t(r.handle);
  for (int k = 0; k < 3; ++k) {
    info.rest.translation[k] = float(r.rest_translation[k]);
    info.rest.scale[k] = float(r.rest_scale[k]);
  }
  for (int k = 0; k < 4; ++k) info.rest.rotation[k] = float(r.rest_rotation[k]);
  detail::to_column_major4(detail::from_row_major4(r.inverse_bind), info.inverse_bind);
  detail::to_column_major4(detail::from_row_major4(r.rest_world), info.rest_world);
  *out = info;
  return Status::ok;
}

int32_t find_joint(const Asset* a, const char* name) {
  if (!has_skeleton(a) || !name) return -1;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (std::strcmp(a->joints[j].name, name) == 0) return int32_t(j);
  return -1;
}

Status asset_skeleton_above_roots(const Asset* a, float out[16]) {
  if (!has_skeleton(a) || !out) return Status::invalid_argument;
  detail::to_column_major4(detail::from_row_major4(a->skeleton->above_roots), out);
  return Status::ok;
}

Status joint_rest_locals(const Asset* a, JointLocal* out, size_t count) {
  if (!has_skeleton(a) || !out || count != a->joint_count) return Status::invalid_argument;
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const format::JointRecord& r = a->joints[j];
    for (int k = 0; k < 3; ++k) {
      out[j].translation[k] = float(r.rest_translation[k]);
      out[j].scale[k] = float(r.rest_scale[k]);
    }
    for (int k = 0; k < 4; ++k) out[j].rotation[k] = float(r.rest_rotation[k]);
  }
  return Status::ok;
}

namespace {

// Forward kinematics of the local matrices local_of(j) into world_out (16 floats per
// joint); bad_transform, world_out then identity matrices, when a world overflows float.
template <class LocalOf>
Status forward_kinematics(const Asset* a, const LocalOf& local_of, float* world_out) {
  const Affine above = detail::from_row_major4(a->skeleton->above_roots);
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const uint32_t p = a->joints[j].parent;  // < j: already written
    const Affine parent =
        p == format::kNoJoint ? above : detail::from_column_major4(world_out + 16 * size_t(p));
    float* w = world_out + 16 * size_t(j);
    detail::to_column_major4(detail::mul(parent, local_of(j)), w);
    // Valid locals can still overflow float down a chain (scale 1e4 over 10 joints
    // is 1e40): refuse, and leave no non-finite value for a GPU skinning engine.
    for (int k = 0; k < 16; ++k)
      if (!std::isfinite(w[k])) {
        for (uint32_t i = 0; i < a->joint_count; ++i)
          for (int e = 0; e < 16; ++e) world_out[16 * size_t(i) + e] = e % 5 == 0 ? 1.0f : 0.0f;
        return Status::bad_transform;
      }
  }
  return Status::ok;
}

}  // namespace

Status joint_world_matrices(const Asset* a, const JointLocal* locals, size_t joint_count, float* world_out) {
  if (!has_skeleton(a) || !locals || !world_out || joint_count != a->joint_count)
    return Status::invalid_argument;
  for (size_t j = 0; j < joint_count; ++j)
    if (!local_ok(locals[j])) return Status::bad_transform;
  return forward_kinematics(
      a, [locals](uint32_t j) { return local_matrix(locals[j]); }, world_out);
}

Status handle_transforms_from_joint_worlds(const Asset* a, const float* worlds, size_t joint_count,
                                           HandleTransform* handles, size_t handle_count) {
  Status st = check_common(a, joint_count, handle_count, worlds, handles);
  if (st != Status::ok) return st;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (a->joints[j].handle != format::kNoHandle && !world_ok(worlds + 16 * size_t(j)))
      return Status::bad_transform;
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const uint32_t h = a->joints[j].handle;
    if (h == format::kNoHandle) continue;
    const Affine d = delta(*a, j, worlds);
    double r[9], v[3];
    detail::rotation_part(d, r);
    detail::rotation_matrix_to_vector(r, v);
    write_handle(*a, d, v, handles[h], h);
  }
  return Status::ok;
}

namespace {

// The local delta of `local` after its rest rotation, q_rest^-1 q, as the rotation
// vector nearest `state` (the rest pose's zeros without one). The quaternion's sign
// says nothing: a clip's keys and the node's rest rotation may sit on opposite
// hemispheres, so a joint 5 degrees from rest can arrive as a 355-degree delta.
void unwrapped_local_vector(const format::JointRecord& rec, const JointLocal& local, const double state[3],
                            double local_vector[3]) {
  double q[4] = {local.rotation[0], local.rotation[1], local.rotation[2], local.rotation[3]};
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= qn;
  const double rest_inverse[4] = {-rec.rest_rotation[0], -rec.rest_rotation[1], -rec.rest_rotation[2],
                                  rec.rest_rotation[3]};
  double dq[4], principal[3];
  detail::quat_mul(rest_inverse, q, dq);
  if (dq[3] < 0)
    for (double& c : dq) c = -c;
  detail::quat_to_rotation_vector_unwrapped(dq, principal);  // w >= 0: the principal vector, <= 180 degrees
  detail::nearest_turn(principal, state, local_vector);
}

// Joint j's world rotation vector and driven handle from its local rotation vector
// and the joint world matrices (parents' rotation vectors already written): the
// local vector into world axes (the rest world's rotation), carried by the parent's
// delta, is the estimate; the stored vector is the rotation vector of D_j's
// rotation nearest it.
void joint_rotation_vector(const Asset& a, uint32_t j, const double local_vector[3], const float* worlds,
                           float* rotation_vectors_out, HandleTransform* handles) {
  const format::JointRecord& rec = a.joints[j];
  double rest_r[9], estimate[3] = {0, 0, 0}, c[3];
  detail::rotation_part(rest_world(a, j), rest_r);
  for (int i = 0; i < 3; ++i)
    c[i] = rest_r[3 * i] * local_vector[0] + rest_r[3 * i + 1] * local_vector[1] +
           rest_r[3 * i + 2] * local_vector[2];
  if (rec.parent != format::kNoJoint) {
    double parent_r[9];
    detail::rotation_part(delta(a, rec.parent, worlds), parent_r);
    const float* rp = rotation_vectors_out + 3 * size_t(rec.parent);
    for (int i = 0; i < 3; ++i)
      estimate[i] = rp[i] + parent_r[3 * i] * c[0] + parent_r[3 * i + 1] * c[1] + parent_r[3 * i + 2] * c[2];
  } else {
    for (int i = 0; i < 3; ++i) estimate[i] = c[i];
  }
  // The rotation vector of D_j's rotation nearest the estimate: (theta + 2 pi k) n.
  const Affine d = delta(a, j, worlds);
  double r[9], v[3], rv[3];
  detail::rotation_part(d, r);
  detail::rotation_matrix_to_vector(r, v);
  detail::nearest_turn(v, estimate, rv);
  float* out = rotation_vectors_out + 3 * size_t(j);
  for (int i = 0; i < 3; ++i) out[i] = float(rv[i]);
  if (rec.handle != format::kNoHandle) write_handle(a, d, rv, handles[rec.handle], rec.handle);
}

// The checks handle_transforms_from_joints and its twist form share, in their order:
// the call, the forward kinematics (into world_out) and the unwrap state.
Status joints_call_checks(const Asset* a, const JointLocal* locals, size_t joint_count, float* world_out,
                          const float* rotation_vectors_out, const HandleTransform* handles,
                          size_t handle_count, const float* unwrap) {
  Status st = check_common(a, joint_count, handle_count, locals, handles);
  if (st != Status::ok) return st;
  if (!world_out || !rotation_vectors_out) return Status::invalid_argument;
  st = joint_world_matrices(a, locals, joint_count, world_out);
  if (st != Status::ok) return st;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (!world_ok(world_out + 16 * size_t(j)))
      return Status::bad_transform;  // e.g. a scale chain that underflows
  for (size_t k = 0; unwrap && k < 3 * size_t(a->joint_count); ++k)
    if (!(std::fabs(unwrap[k]) <= 1e3f))
      return Status::bad_transform;  // NaN, Inf or absurd: a corrupted state
  return Status::ok;
}

void state_of(const float* unwrap, uint32_t j, double state[3]) {
  for (int i = 0; i < 3; ++i) state[i] = unwrap ? unwrap[3 * size_t(j) + i] : 0.0;
}

}  // namespace

Status handle_transforms_from_joints(const Asset* a, const JointLocal* locals, size_t joint_count,
                                     float* world_out, float* rotation_vectors_out, HandleTransform* handles,
                                     size_t handle_count, float* unwrap) {
  const Status st = joints_call_checks(a, locals, joint_count, world_out, rotation_vectors_out, handles,
                                       handle_count, unwrap);
  if (st != Status::ok) return st;
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    double state[3], local_vector[3];
    state_of(unwrap, j, state);
    unwrapped_local_vector(a->joints[j], locals[j], state, local_vector);
    if (unwrap)
      for (int i = 0; i < 3; ++i) unwrap[3 * size_t(j) + i] = float(local_vector[i]);
    joint_rotation_vector(*a, j, local_vector, world_out, rotation_vectors_out, handles);
  }
  return Status::ok;
}

bool asset_has_twist(const Asset* a) { return a && a->twist && a->twist_child; }

namespace {

// Joint j's rotation split into swing and twist about its bone (docs/skins.md "Twist").
struct JointSplit {
  double local_vector[3];  // the unwrapped local delta d_j (what `unwrap` holds)
  double swing[4];         // s_j, w >= 0 (d_j itself for a joint without a twist)
  double axis[3];          // u_j, in the local delta's frame
  double angle;            // theta_j
  bool split;              // j has a twist child and a bone of nonzero length
};

constexpr double kFourPi = 12.566370614359172953850;

JointSplit split_joint(const Asset& a, const JointLocal* locals, uint32_t j, const float* unwrap) {
  JointSplit s{};
  double state[3];
  state_of(unwrap, j, state);
  unwrapped_local_vector(a.joints[j], locals[j], state, s.local_vector);
  const double* v = s.local_vector;
  const double turn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  // The double cover of v: past 360 degrees w turns negative, so the twist angle
  // below keeps its turns.
  double qv[4] = {0, 0, 0, 1};
  if (turn > 1e-300) {
    const double k = std::sin(0.5 * turn) / turn;
    qv[0] = k * v[0], qv[1] = k * v[1], qv[2] = k * v[2], qv[3] = std::cos(0.5 * turn);
  }
  const uint32_t c = a.twist_child[j];
  double b[3] = {0, 0, 0};
  if (c != format::kNoJoint && c < a.joint_count)
    for (int i = 0; i < 3; ++i) b[i] = double(locals[j].scale[i]) * locals[c].translation[i];
  const double bl = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  s.split = bl > 1e-30;
  for (int i = 0; i < 4; ++i) s.swing[i] = qv[i];
  if (!s.split) {
    if (s.swing[3] < 0)
      for (double& q : s.swing) q = -q;
    return s;
  }
  for (int i = 0; i < 3; ++i) s.axis[i] = b[i] / bl;
  const double* u = s.axis;
  const double along = qv[0] * u[0] + qv[1] * u[1] + qv[2] * u[2];
  s.angle = 2.0 * std::atan2(along, qv[3]);
  s.angle += kFourPi * std::round((v[0] * u[0] + v[1] * u[1] + v[2] * u[2] - s.angle) / kFourPi);
  const double h = std::sin(0.5 * s.angle),
               twist_inverse[4] = {-h * u[0], -h * u[1], -h * u[2], std::cos(0.5 * s.angle)};
  detail::quat_mul(qv, twist_inverse, s.swing);
  if (s.swing[3] < 0)
    for (double& q : s.swing) q = -q;
  return s;
}

// q_rest s_j, normalized.
void swing_rotation(const format::JointRecord& rec, const JointSplit& s, double q[4]) {
  detail::quat_mul(rec.rest_rotation, s.swing, q);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; ++k) q[k] /= n;
}

Affine swing_local_matrix(const Asset& a, const JointLocal* locals, uint32_t j, const float* unwrap) {
  const JointLocal& l = locals[j];
  const double t[3] = {l.translation[0], l.translation[1], l.translation[2]};
  const double sc[3] = {l.scale[0], l.scale[1], l.scale[2]};
  double q[4];
  swing_rotation(a.joints[j], split_joint(a, locals, j, unwrap), q);
  return detail::from_trs(t, q, sc);
}

void store_3x4(const Affine& m, float out[12]) {
  for (int k = 0; k < 12; ++k) out[k] = float(m.m[k]);
}
Affine load_3x4(const float m[12]) {
  Affine a;
  for (int k = 0; k < 12; ++k) a.m[k] = m[k];
  return a;
}

JointTwist identity_twist() {
  JointTwist t;
  store_3x4(Affine::identity(), t.whole);
  store_3x4(Affine::identity(), t.frame);
  store_3x4(Affine::identity(), t.inverse);
  t.angle = 0;
  return t;
}

// An orthonormal basis (columns) whose third axis is the unit vector u.
Affine basis_along(const double u[3]) {
  // The coordinate axis least aligned with u, crossed with u, is the first axis.
  int m = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(u[i]) < std::fabs(u[m])) m = i;
  double e[3] = {0, 0, 0};
  e[m] = 1;
  double x[3] = {e[1] * u[2] - e[2] * u[1], e[2] * u[0] - e[0] * u[2], e[0] * u[1] - e[1] * u[0]};
  const double xl = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  for (double& c : x) c /= xl;
  const double y[3] = {u[1] * x[2] - u[2] * x[1], u[2] * x[0] - u[0] * x[2], u[0] * x[1] - u[1] * x[0]};
  Affine b = Affine::identity();
  for (int r = 0; r < 3; ++r) b.m[4 * r] = x[r], b.m[4 * r + 1] = y[r], b.m[4 * r + 2] = u[r];
  return b;
}

// Every joint's twist record from the full pose's worlds (world_out), parents first.
void joint_twists(const Asset& a, const JointLocal* locals, const float* worlds, const float* unwrap,
                  JointTwist* twists) {
  const Affine above = detail::from_row_major4(a.skeleton->above_roots);
  for (uint32_t j = 0; j < a.joint_count; ++j) {
    const uint32_t p = a.joints[j].parent;
    const Affine c_parent = p == format::kNoJoint ? Affine::identity() : load_3x4(twists[p].whole);
    const JointSplit s = split_joint(a, locals, j, unwrap);
    JointTwist t = identity_twist();
    store_3x4(c_parent, t.whole);
    if (s.split) {
      const Affine w_parent =
          p == format::kNoJoint ? above : detail::from_column_major4(worlds + 16 * size_t(p));
      const JointLocal& l = locals[j];
      const double tr[3] = {l.translation[0], l.translation[1], l.translation[2]}, one[3] = {1, 1, 1};
      double q[4];
      swing_rotation(a.joints[j], s, q);
      const Affine z = detail::mul(detail::mul(w_parent, detail::from_trs(tr, q, one)), basis_along(s.axis));
      const Affine zi = detail::inverse(z);
      Affine rz = Affine::identity();
      rz.m[0] = rz.m[5] = std::cos(s.angle);
      rz.m[4] = std::sin(s.angle);
      rz.m[1] = -rz.m[4];
      store_3x4(detail::mul(detail::mul(detail::mul(z, rz), zi), c_parent), t.whole);
      store_3x4(z, t.frame);
      store_3x4(zi, t.inverse);
      t.angle = float(s.angle);
    }
    twists[j] = t;
  }
}

}  // namespace

Status handle_transforms_and_twists_from_joints(const Asset* a, const JointLocal* locals, size_t joint_count,
                                                float* world_out, float* rotation_vectors_out,
                                                HandleTransform* handles, size_t handle_count,
                                                JointTwist* twists_out, size_t twist_count, float* unwrap) {
  if (!has_skeleton(a) || !twists_out || twist_count != a->joint_count) return Status::invalid_argument;
  if (!asset_has_twist(a)) {
    const Status st = handle_transforms_from_joints(a, locals, joint_count, world_out, rotation_vectors_out,
                                                    handles, handle_count, unwrap);
    for (uint32_t j = 0; j < a->joint_count && st != Status::invalid_argument; ++j)
      twists_out[j] = identity_twist();
    return st;
  }
  Status st = joints_call_checks(a, locals, joint_count, world_out, rotation_vectors_out, handles,
                                 handle_count, unwrap);
  if (st != Status::ok) {
    for (uint32_t j = 0; j < a->joint_count && st != Status::invalid_argument; ++j)
      twists_out[j] = identity_twist();
    return st;
  }
  joint_twists(*a, locals, world_out, unwrap, twists_out);
  // The handles from the swing-only skeleton, then world_out back to the full pose.
  st = forward_kinematics(
      a, [&](uint32_t j) { return swing_local_matrix(*a, locals, j, unwrap); }, world_out);
  for (uint32_t j = 0; st == Status::ok && j < a->joint_count; ++j)
    if (!world_ok(world_out + 16 * size_t(j))) st = Status::bad_transform;
  if (st == Status::ok)
    for (uint32_t j = 0; j < a->joint_count; ++j) {
      const JointSplit s = split_joint(*a, locals, j, unwrap);
      double swing_vector[3];
      detail::quat_to_rotation_vector_unwrapped(s.swing, swing_vector);
      joint_rotation_vector(*a, j, s.split ? swing_vector : s.local_vector, world_out, rotation_vectors_out,
                            handles);
    }
  joint_world_matrices(a, locals, joint_count, world_out);  // succeeded above: the same bits again
  if (st != Status::ok) {
    for (uint32_t j = 0; j < a->joint_count; ++j) twists_out[j] = identity_twist();
    return st;
  }
  for (uint32_t j = 0; unwrap && j < a->joint_count; ++j) {
    const JointSplit s = split_joint(*a, locals, j, unwrap);
    for (int i = 0; i < 3; ++i) unwrap[3 * size_t(j) + i] = float(s.local_vector[i]);
  }
  return Status::ok;
}

size_t skin_workspace_size(const Asset* a) {
  if (!a || !a->skin_begin) return 0;
  // 12 floats per joint of skinning matrix, 12 more of rest-to-pose delta for the
  // normals of an asset with normal groups (their rest normals are rest-space).
  return (size_t(a->joint_count) * 24 * sizeof(float) + kWorkspaceAlignment - 1) / kWorkspaceAlignment *
         kWorkspaceAlignment;
}

namespace {

// The checks skin_linear_blend and skin_dual_quaternion share, in their order.
Status check_skin_call(const Asset* a, const float* worlds, size_t joint_count, const void* workspace,
                       size_t workspace_size, const VertexOutput& out) {
  if (!a || !a->skin_begin || !worlds || joint_count != a->joint_count || !workspace || !out.positions)
    return Status::invalid_argument;
  if (reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment || out.position_stride < 12 ||
      (out.normals && out.normal_stride < 12))
    return Status::invalid_argument;
  if (workspace_size < skin_workspace_size(a)) return Status::workspace_too_small;
  if (out.vertex_count < a->counts->render_vertex_count) return Status::output_too_small;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (!world_ok(worlds + 16 * size_t(j))) return Status::bad_transform;
  return Status::ok;
}

// The rest normal render vertex r's skinned normal turns: its authored normal
// (ANRM), else its group's rest normal, else `welded` (its welded vertex's, of the
// pose the skinning matrices start from). `rest_space`: it is one of the first two,
// in the rest pose's space, so on the bind pose it takes the rest-to-pose deltas.
const float* skin_rest_normal(const Asset* a, uint32_t r, const float* welded, bool& rest_space) {
  const float* an = a->authored_normals ? a->authored_normals + 3 * size_t(r) : nullptr;
  rest_space = true;
  if (an && (an[0] != 0.0f || an[1] != 0.0f || an[2] != 0.0f)) return an;
  if (a->group_count) return a->group_rest_normals + 3 * size_t(a->normal_group[r]);
  rest_space = false;
  return welded;
}

}  // namespace

Status skin_linear_blend(const Asset* a, const float* worlds, size_t joint_count, void* workspace,
                         size_t workspace_size, const VertexOutput& out) {
  const Status st = check_skin_call(a, worlds, joint_count, workspace, workspace_size, out);
  if (st != Status::ok) return st;
  // Per joint its skinning matrix, 3x4 row-major: W_j IB_j on the bind pose (BIND),
  // else D_j = W_j W_j_rest^-1 on the rest pose (assets baked without BIND).
  const bool bind = a->bind_positions != nullptr;
  // Authored normals, else normal groups (hard edges, flat-shaded primitives): each
  // render vertex turns its authored normal or its group's rest normal, as an engine
  // skins an authored per-corner normal, so a flat character stays flat. Those
  // normals are rest-space, so on the bind pose they take the blended rest-to-pose
  // deltas D_j = W_j W_j_rest^-1 (on the rest pose, D_j is the skinning matrix itself).
  const bool group_deltas = (a->group_count > 0 || a->authored_normals) && bind && out.normals;
  float* d = static_cast<float*>(workspace);
  float* dn = d + 12 * size_t(a->joint_count);
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const Affine dj = bind ? detail::mul(detail::from_column_major4(worlds + 16 * size_t(j)),
                                         detail::from_row_major4(a->joints[j].inverse_bind))
                           : delta(*a, j, worlds);
    for (int k = 0; k < 12; ++k) d[12 * size_t(j) + k] = float(dj.m[k]);
    if (group_deltas) {
      const Affine rj = delta(*a, j, worlds);
      for (int k = 0; k < 12; ++k) dn[12 * size_t(j) + k] = float(rj.m[k]);
    }
  }
  const float* rest = bind ? a->bind_positions : a->rest_positions_f32;
  const float* rest_normals = bind ? a->bind_normals : a->rest_normals;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t v = a->render_map[r];
    float m[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    float mn[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e) {
      const float w = a->skin_weight[e];
      const float* dj = d + 12 * size_t(a->skin_joint[e]);
      for (int k = 0; k < 12; ++k) m[k] += w * dj[k];
      if (group_deltas) {
        const float* nj = dn + 12 * size_t(a->skin_joint[e]);
        for (int k = 0; k < 12; ++k) mn[k] += w * nj[k];
      }
    }
    const float* x = rest + 3 * size_t(v);
    float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(out.positions) + r * out.position_stride);
    for (int i = 0; i < 3; ++i)
      p[i] = m[4 * i] * x[0] + m[4 * i + 1] * x[1] + m[4 * i + 2] * x[2] + m[4 * i + 3];
    if (out.normals) {
      bool rest_space;
      const float* nr = skin_rest_normal(a, r, rest_normals + 3 * size_t(v), rest_space);
      const float* mm = group_deltas && rest_space ? mn : m;
      float nn[3];
      for (int i = 0; i < 3; ++i) nn[i] = mm[4 * i] * nr[0] + mm[4 * i + 1] * nr[1] + mm[4 * i + 2] * nr[2];
      const float len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
      const float inv = len > 0 ? 1.0f / len : 0.0f;
      float* np = reinterpret_cast<float*>(reinterpret_cast<char*>(out.normals) + r * out.normal_stride);
      for (int i = 0; i < 3; ++i) np[i] = nn[i] * inv;
    }
  }
  return Status::ok;
}

namespace {

// A joint's skinning motion as a unit quaternion q (x, y, z, w), its dual part
// d = 1/2 (t, 0) q, and its uniform scale, in 16 floats of the skin workspace;
// floats 8..11 hold the quaternion of its rest-to-pose delta (normal groups).
constexpr size_t kDqFloats = 16;

void store_dual_quaternion(const Affine& m, float* out) {
  double r[9], q[4];
  detail::rotation_part(m, r);
  detail::rotation_matrix_to_quat(r, q);
  const double t[4] = {m.m[3], m.m[7], m.m[11], 0};
  double d[4];
  detail::quat_mul(t, q, d);
  for (int k = 0; k < 4; ++k) out[k] = float(q[k]), out[4 + k] = float(0.5 * d[k]);
  out[12] = float(std::cbrt(detail::linear_det(m)));
}

// v + 2 q.xyz x (q.xyz x v + q.w v): v turned by the unit quaternion q.
void rotate_by(const float q[4], const float v[3], float out[3]) {
  const float c[3] = {q[1] * v[2] - q[2] * v[1] + q[3] * v[0], q[2] * v[0] - q[0] * v[2] + q[3] * v[1],
                      q[0] * v[1] - q[1] * v[0] + q[3] * v[2]};
  out[0] = v[0] + 2 * (q[1] * c[2] - q[2] * c[1]);
  out[1] = v[1] + 2 * (q[2] * c[0] - q[0] * c[2]);
  out[2] = v[2] + 2 * (q[0] * c[1] - q[1] * c[0]);
}

}  // namespace

Status skin_dual_quaternion(const Asset* a, const float* worlds, size_t joint_count, void* workspace,
                            size_t workspace_size, const VertexOutput& out) {
  const Status st = check_skin_call(a, worlds, joint_count, workspace, workspace_size, out);
  if (st != Status::ok) return st;
  static_assert(kDqFloats <= 24, "skin_workspace_size() holds 24 floats per joint");
  const bool bind = a->bind_positions != nullptr;
  // Rest-space (authored or group) normals turn by the deltas, as in LBS.
  const bool group_deltas = (a->group_count > 0 || a->authored_normals) && bind && out.normals;
  float* dq = static_cast<float*>(workspace);
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    float* e = dq + kDqFloats * j;
    store_dual_quaternion(bind ? detail::mul(detail::from_column_major4(worlds + 16 * size_t(j)),
                                             detail::from_row_major4(a->joints[j].inverse_bind))
                               : delta(*a, j, worlds),
                          e);
    if (group_deltas) {
      float g[kDqFloats];
      store_dual_quaternion(delta(*a, j, worlds), g);
      for (int k = 0; k < 4; ++k) e[8 + k] = g[k];
    }
  }
  const float* rest = bind ? a->bind_positions : a->rest_positions_f32;
  const float* rest_normals = bind ? a->bind_normals : a->rest_normals;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t v = a->render_map[r];
    // Antipodality (Kavan et al. 2008, Sec. 4.1): every joint's quaternion on the
    // hemisphere of the vertex's strongest joint, so the blend takes the shorter arc.
    uint32_t strongest = a->skin_begin[v];
    for (uint32_t e = a->skin_begin[v] + 1; e < a->skin_begin[v + 1]; ++e)
      if (a->skin_weight[e] > a->skin_weight[strongest]) strongest = e;
    const float* pivot = dq + kDqFloats * a->skin_joint[strongest];
    float b[8] = {0, 0, 0, 0, 0, 0, 0, 0}, bn[4] = {0, 0, 0, 0}, scale = 0;
    for (uint32_t e = a->skin_begin[v]; e < a->skin_begin[v + 1]; ++e) {
      const float* j = dq + kDqFloats * a->skin_joint[e];
      const float w = a->skin_weight[e];
      const float sw = j[0] * pivot[0] + j[1] * pivot[1] + j[2] * pivot[2] + j[3] * pivot[3] < 0 ? -w : w;
      for (int k = 0; k < 8; ++k) b[k] += sw * j[k];
      scale += w * j[12];
      if (group_deltas) {
        const float gw =
            j[8] * pivot[8] + j[9] * pivot[9] + j[10] * pivot[10] + j[11] * pivot[11] < 0 ? -w : w;
        for (int k = 0; k < 4; ++k) bn[k] += gw * j[8 + k];
      }
    }
    // |b0| >= the strongest weight > 0: every term leans towards the pivot's quaternion.
    const float inv = 1.0f / std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    for (float& c : b) c *= inv;
    const float* x = rest + 3 * size_t(v);
    const float xs[3] = {scale * x[0], scale * x[1], scale * x[2]};
    float turned[3];
    rotate_by(b, xs, turned);
    // Translation 2 (w0 ve - we v0 + v0 x ve) of the normalized dual quaternion.
    const float t[3] = {2 * (b[3] * b[4] - b[7] * b[0] + b[1] * b[6] - b[2] * b[5]),
                        2 * (b[3] * b[5] - b[7] * b[1] + b[2] * b[4] - b[0] * b[6]),
                        2 * (b[3] * b[6] - b[7] * b[2] + b[0] * b[5] - b[1] * b[4])};
    float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(out.positions) + r * out.position_stride);
    for (int i = 0; i < 3; ++i) p[i] = turned[i] + t[i];
    if (out.normals) {
      bool rest_space;
      const float* nr = skin_rest_normal(a, r, rest_normals + 3 * size_t(v), rest_space);
      float nn[3];
      if (group_deltas && rest_space) {
        const float gi = 1.0f / std::sqrt(bn[0] * bn[0] + bn[1] * bn[1] + bn[2] * bn[2] + bn[3] * bn[3]);
        for (float& c : bn) c *= gi;
        rotate_by(bn, nr, nn);
      } else {
        rotate_by(b, nr, nn);
      }
      const float len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
      const float il = len > 0 ? 1.0f / len : 0.0f;
      float* np = reinterpret_cast<float*>(reinterpret_cast<char*>(out.normals) + r * out.normal_stride);
      for (int i = 0; i < 3; ++i) np[i] = nn[i] * il;
    }
  }
  return Status::ok;
}

}  // namespace lrc
