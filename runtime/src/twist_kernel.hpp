// The twists after the solve (PoseJob::twists; docs/skins.md "Twist"). The solve
// sees only each joint's swing, so a twist concentrated in a short blend zone is
// not smeared through the frame field; finish() turns each welded vertex after the
// solve: first by C of its base joint (every whole twist of the chain from a root
// to it), then by the fraction g of each of its entries' joints, in increasing
// joint order, p = Z_k R_z(g theta_k) Z_k^-1 p. Positions are in finish()'s slot
// order (finish_order.hpp), the tangent frames in the file's welded order. Scalar,
// allocation-free; the workspace slice `slot_vertex` (u32[vertex_count]) is scratch.
#pragma once

#include "asset_impl.hpp"

#include <cmath>
#include <cstdint>

namespace lrc::detail {

// Matrix entries of a twist record: within 1e18, so that the kernel's products of
// positions (within 1e7) stay far from float's range.
constexpr float kMaxTwistEntry = 1e18f;
constexpr float kMaxTwistAngle = 1e3f;

inline double det_3x4(const float m[12]) {
  return double(m[0]) * (double(m[5]) * m[10] - double(m[6]) * m[9]) -
         double(m[1]) * (double(m[4]) * m[10] - double(m[6]) * m[8]) +
         double(m[2]) * (double(m[4]) * m[9] - double(m[5]) * m[8]);
}

inline bool twist_matrix_ok(const float m[12]) {
  for (int k = 0; k < 12; ++k)
    if (!(std::fabs(m[k]) <= kMaxTwistEntry)) return false;  // NaN and Inf fail too
  return det_3x4(m) > 0;
}

// PoseJob::validate()'s rule for one record.
inline Status check_twist(const JointTwist& t) {
  if (!twist_matrix_ok(t.whole) || !twist_matrix_ok(t.frame) || !twist_matrix_ok(t.inverse))
    return Status::bad_transform;
  return std::fabs(t.angle) <= kMaxTwistAngle ? Status::ok : Status::bad_transform;
}

// p = M p for a 3x4 row-major affine M.
inline void apply_affine(const float m[12], float p[3]) {
  const float x = p[0], y = p[1], z = p[2];
  for (int i = 0; i < 3; ++i) p[i] = m[4 * i] * x + m[4 * i + 1] * y + m[4 * i + 2] * z + m[4 * i + 3];
}

// f = L f for L the linear part of a 3x4 M and f a row-major 3x3.
inline void apply_linear(const float m[12], float f[9]) {
  float r[9];
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c)
      r[3 * i + c] = m[4 * i] * f[c] + m[4 * i + 1] * f[3 + c] + m[4 * i + 2] * f[6 + c];
  for (int k = 0; k < 9; ++k) f[k] = r[k];
}

// The rotation (cos c, sin s) about z of rows 0 and 1 of `columns` columns, row 1
// `stride` floats after row 0: a point (1 column, stride 1) or a row-major 3x3 (3, 3).
inline void rotate_z(float c, float s, float* x, int columns, int stride) {
  for (int k = 0; k < columns; ++k) {
    const float a = x[k], b = x[stride + k];
    x[k] = c * a - s * b;
    x[stride + k] = s * a + c * b;
  }
}

// One welded vertex v: its position p and, when `frame` is not null, its tangent frame.
inline void twist_vertex(const Asset& a, const JointTwist* twists, uint32_t v, float p[3], float* frame) {
  const uint32_t base = a.twist_base[v];
  if (base != format::kNoJoint) {
    apply_affine(twists[base].whole, p);
    if (frame) apply_linear(twists[base].whole, frame);
  }
  for (uint32_t e = a.twist_begin[v]; e < a.twist_begin[v + 1]; ++e) {
    const JointTwist& t = twists[a.twist_entries[e].joint];
    const float angle = a.twist_entries[e].fraction * t.angle;
    const float c = std::cos(angle), s = std::sin(angle);
    apply_affine(t.inverse, p);
    rotate_z(c, s, p, 1, 1);
    apply_affine(t.frame, p);
    if (frame) {
      apply_linear(t.inverse, frame);
      rotate_z(c, s, frame, 3, 3);
      apply_linear(t.frame, frame);
    }
  }
}

// Every welded vertex's twist, on `positions` in slot order (3 floats per slot)
// and, when not null, `frames` (9 floats per welded vertex, file order).
// slot_vertex: scratch, u32[vertex_count], filled here with each slot's welded
// vertex (from the render vertices: a welded vertex no render vertex uses is on no
// face and reaches no output).
inline void apply_twists(const Asset& a, const JointTwist* twists, uint32_t* slot_vertex, float* positions,
                         float* frames) {
  const uint32_t n = a.counts->vertex_count;
  for (uint32_t s = 0; s < n; ++s) slot_vertex[s] = format::kNoJoint;
  for (uint32_t r = 0; r < a.counts->render_vertex_count; ++r)
    slot_vertex[a.finish.render_slots[r]] = a.render_map[r];
  for (uint32_t s = 0; s < n; ++s) {
    const uint32_t v = slot_vertex[s];
    if (v == format::kNoJoint ||
        (a.twist_base[v] == format::kNoJoint && a.twist_begin[v] == a.twist_begin[v + 1]))
      continue;
    twist_vertex(a, twists, v, positions + 3 * size_t(s), frames ? frames + 9 * size_t(v) : nullptr);
  }
}

}  // namespace lrc::detail
