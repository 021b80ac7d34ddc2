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
constexpr double kTwoPi = 6.283185307179586476925;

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

void write_handle(const Asset& a, const Affine& d, const double rotation_vector[3], HandleTransform& h, uint32_t handle) {
  const double* p = a.handles[handle].pivot;
  HandleTransform t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear[3 * r + c] = float(d.m[4 * r + c]);
    // translation = D(p) - p
    t.translation[r] = float(d.m[4 * r] * p[0] + d.m[4 * r + 1] * p[1] + d.m[4 * r + 2] * p[2] + d.m[4 * r + 3] - p[r]);
    t.rotation_vector[r] = float(rotation_vector[r]);
  }
  const double det = detail::linear_det(d);
  t.scale = float(std::cbrt(det));
  t.has_rotation_vector = 1;
  h = t;
}

Status check_common(const Asset* a, size_t joint_count, size_t handle_count, const void* p, const void* q) {
  if (!has_skeleton(a) || !p || !q) return Status::invalid_argument;
  if (joint_count != a->joint_count || handle_count != a->counts->handle_count) return Status::invalid_argument;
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

Status joint_world_matrices(const Asset* a, const JointLocal* locals, size_t joint_count, float* world_out) {
  if (!has_skeleton(a) || !locals || !world_out || joint_count != a->joint_count) return Status::invalid_argument;
  for (size_t j = 0; j < joint_count; ++j)
    if (!local_ok(locals[j])) return Status::bad_transform;
  const Affine above = detail::from_row_major4(a->skeleton->above_roots);
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const uint32_t p = a->joints[j].parent;  // < j: already written
    const Affine parent = p == format::kNoJoint ? above : detail::from_column_major4(world_out + 16 * size_t(p));
    float* w = world_out + 16 * size_t(j);
    detail::to_column_major4(detail::mul(parent, local_matrix(locals[j])), w);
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

Status handle_transforms_from_joint_worlds(const Asset* a, const float* worlds, size_t joint_count, HandleTransform* handles,
                                           size_t handle_count) {
  Status st = check_common(a, joint_count, handle_count, worlds, handles);
  if (st != Status::ok) return st;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (a->joints[j].handle != format::kNoHandle && !world_ok(worlds + 16 * size_t(j))) return Status::bad_transform;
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

Status handle_transforms_from_joints(const Asset* a, const JointLocal* locals, size_t joint_count, float* world_out,
                                     float* rotation_vectors_out, HandleTransform* handles, size_t handle_count) {
  Status st = check_common(a, joint_count, handle_count, locals, handles);
  if (st != Status::ok) return st;
  if (!world_out || !rotation_vectors_out) return Status::invalid_argument;
  st = joint_world_matrices(a, locals, joint_count, world_out);
  if (st != Status::ok) return st;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (!world_ok(world_out + 16 * size_t(j))) return Status::bad_transform;  // e.g. a scale chain that underflows
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const format::JointRecord& rec = a->joints[j];
    // The local delta after the rest rotation, sign kept: q_rest^-1 q, angle in [0, 2 pi).
    double q[4] = {locals[j].rotation[0], locals[j].rotation[1], locals[j].rotation[2], locals[j].rotation[3]};
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= qn;
    const double rest_inverse[4] = {-rec.rest_rotation[0], -rec.rest_rotation[1], -rec.rest_rotation[2], rec.rest_rotation[3]};
    double dq[4], local_vector[3];
    detail::quat_mul(rest_inverse, q, dq);
    detail::quat_to_rotation_vector_unwrapped(dq, local_vector);
    // Into world axes (the rest world's rotation), carried by the parent's delta.
    double rest_r[9], estimate[3] = {0, 0, 0}, c[3];
    detail::rotation_part(rest_world(*a, j), rest_r);
    for (int i = 0; i < 3; ++i) c[i] = rest_r[3 * i] * local_vector[0] + rest_r[3 * i + 1] * local_vector[1] + rest_r[3 * i + 2] * local_vector[2];
    if (rec.parent != format::kNoJoint) {
      double parent_r[9];
      detail::rotation_part(delta(*a, rec.parent, world_out), parent_r);
      const float* rp = rotation_vectors_out + 3 * size_t(rec.parent);
      for (int i = 0; i < 3; ++i) estimate[i] = rp[i] + parent_r[3 * i] * c[0] + parent_r[3 * i + 1] * c[1] + parent_r[3 * i + 2] * c[2];
    } else {
      for (int i = 0; i < 3; ++i) estimate[i] = c[i];
    }
    // The rotation vector of D_j's rotation nearest the estimate: (theta + 2 pi k) n.
    const Affine d = delta(*a, j, world_out);
    double r[9], v[3];
    detail::rotation_part(d, r);
    detail::rotation_matrix_to_vector(r, v);
    const double theta = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double n[3];
    if (theta > 1e-9) {
      for (int i = 0; i < 3; ++i) n[i] = v[i] / theta;
    } else {  // the identity: its axis is free, take the estimate's
      const double e = std::sqrt(estimate[0] * estimate[0] + estimate[1] * estimate[1] + estimate[2] * estimate[2]);
      for (int i = 0; i < 3; ++i) n[i] = e > 1e-9 ? estimate[i] / e : (i == 0 ? 1.0 : 0.0);
    }
    const double along = estimate[0] * n[0] + estimate[1] * n[1] + estimate[2] * n[2];
    const double k = std::round((along - theta) / kTwoPi);
    const double angle = theta + kTwoPi * k;
    float* out = rotation_vectors_out + 3 * size_t(j);
    double rv[3];
    for (int i = 0; i < 3; ++i) rv[i] = angle * n[i], out[i] = float(rv[i]);
    if (rec.handle != format::kNoHandle) write_handle(*a, d, rv, handles[rec.handle], rec.handle);
  }
  return Status::ok;
}

size_t skin_workspace_size(const Asset* a) {
  if (!a || !a->skin_begin) return 0;
  // 12 floats per joint of skinning matrix, 12 more of rest-to-pose delta for the
  // normals of an asset with normal groups (their rest normals are rest-space).
  return (size_t(a->joint_count) * 24 * sizeof(float) + kWorkspaceAlignment - 1) / kWorkspaceAlignment * kWorkspaceAlignment;
}

Status skin_linear_blend(const Asset* a, const float* worlds, size_t joint_count, void* workspace, size_t workspace_size,
                         const VertexOutput& out) {
  if (!a || !a->skin_begin || !worlds || joint_count != a->joint_count || !workspace || !out.positions) return Status::invalid_argument;
  if (reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment || out.position_stride < 12 || (out.normals && out.normal_stride < 12))
    return Status::invalid_argument;
  if (workspace_size < skin_workspace_size(a)) return Status::workspace_too_small;
  if (out.vertex_count < a->counts->render_vertex_count) return Status::output_too_small;
  for (uint32_t j = 0; j < a->joint_count; ++j)
    if (!world_ok(worlds + 16 * size_t(j))) return Status::bad_transform;
  // Per joint its skinning matrix, 3x4 row-major: W_j IB_j on the bind pose (BIND),
  // else D_j = W_j W_j_rest^-1 on the rest pose (assets baked without BIND).
  const bool bind = a->bind_positions != nullptr;
  // Normal groups (hard edges, flat-shaded primitives): each render vertex turns its
  // group's rest normal, as an engine skins an authored per-corner normal, so a flat
  // character stays flat. Those normals are rest-space, so on the bind pose they take
  // the blended rest-to-pose deltas D_j = W_j W_j_rest^-1 (on the rest pose, D_j is the
  // skinning matrix itself).
  const bool groups = a->group_count > 0;
  const bool group_deltas = groups && bind && out.normals;
  float* d = static_cast<float*>(workspace);
  float* dn = d + 12 * size_t(a->joint_count);
  for (uint32_t j = 0; j < a->joint_count; ++j) {
    const Affine dj = bind ? detail::mul(detail::from_column_major4(worlds + 16 * size_t(j)), detail::from_row_major4(a->joints[j].inverse_bind))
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
    for (int i = 0; i < 3; ++i) p[i] = m[4 * i] * x[0] + m[4 * i + 1] * x[1] + m[4 * i + 2] * x[2] + m[4 * i + 3];
    if (out.normals) {
      const float* nr = groups ? a->group_rest_normals + 3 * size_t(a->normal_group[r]) : rest_normals + 3 * size_t(v);
      const float* mm = group_deltas ? mn : m;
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

}  // namespace lrc
