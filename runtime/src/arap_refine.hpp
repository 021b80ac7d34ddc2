// As-rigid-as-possible refinement on the baked factor (lrc-math.md §4c). The LRC
// solve is ARAP's global step with the normalized frames as the rotations, so k
// local/global alternations need nothing new in the asset:
//   local:  per free vertex, R_i <- the rotation fitting its rest edge fan to the
//           current one, i.e. maximizing tr(R^T S_i) with the edge-fan covariance
//           S_i = sum_j (x_j - x_i) e_ij^T: one Newton step from R_i, over-relaxed
//           (fit_rotations, kOverRelaxation);
//           position-only handles refit their rotation to their one-ring and are
//           placed again;
//   global: the position right-hand side with M_i := R_i, then the same forward
//           and back substitution with the ROI's factor of L_ff (pose_job.cpp's
//           rhs() and substitute(): this file has the local step only).
// The plain alternation lowers the ARAP energy at each step (the rotation step only
// accepts improvements, the global step is its exact minimizer); the over-relaxed
// one keeps that to first order (below), and the tests check it on real meshes.
//
// Everything works on the runtime's solve vector: per ROI vertex k the displacement
// d_k = x_k - x_k_rest in `L` lanes (4 for float, 3 for double), free vertices first.
// No allocation; the caller owns every buffer.
#pragma once

#include "lrc/format.hpp"
#include "covariance_kernel.hpp"
#include "mat3.hpp"
#include "mat3_lanes.hpp"

#include <cmath>
#include <cstdint>

namespace lrc::detail {

// The local step fits each vertex's rotation with one Newton step from its warm
// start (fit_rotations), and over-relaxes it: the rotation is turned on by
// kOverRelaxation times that step, which over-relaxes the global step (below).
// Measured (docs/benchmarks.md, "Refinement and position-only handles"): one Newton
// step fits as well as three or more torque steps (cesium arm, k = 3: 0.0541 /
// 0.0540 mean edge change with 2 / 1 Newton steps, 0.0543 with 3 torque steps) for
// about the same instructions, and faster (bar-10k: 0.90 against 1.00 ms per
// iteration); over-relaxation 1.9 takes the cesium arm from 0.0540 to 0.0491 at
// k = 3 (the plain iteration needs k ~ 10 for that; 1.7 / 1.8 give 0.0504 / 0.0498).
//
// Why over-relaxing the rotations over-relaxes the global step: the global step
// x(M) = L_ff^-1 b(M) is linear in the M of the right-hand side, so x(M_warm +
// omega (R - M_warm)) = x_warm + omega (x(R) - x_warm): the over-relaxed position
// update of Gauss-Seidel-like alternations. With 0 < omega < 2 it still lowers the
// energy: E(., R) is a quadratic with minimizer x(R), and x_warm + omega (x(R) -
// x_warm) is as far from it as x_warm times |omega - 1| < 1, in its own metric. The
// rotation R_warm turned on by omega times its step is that M to first order (the
// second-order rest is what the monotone-energy tests bound).
constexpr float kOverRelaxation = 1.9f;
// Steps of the position-only handles' ring fit (fit_rotation, torque steps: one per
// handle, so it can afford to converge).
constexpr int kHandleRotationSteps = 16;
// Vertices per lane-parallel rotation fit: one SSE register of floats, two of doubles.
template <class T>
constexpr int kBatch = sizeof(T) == 4 ? 8 : 4;

// One ROI as the refinement reads it (pointers into the loaded asset, ROI-local).
template <class T>
struct RoiView {
  uint32_t free_count, vertex_count;
  uint32_t handle_begin, handle_count;  // the ROI's handles in asset order
  const uint32_t* region_map;           // ROI vertex -> welded vertex
  const uint32_t* constraint_source;    // per constrained vertex: global handle index or kNoHandle
  const uint32_t* adjacency_begin;      // free_count + 1 entries
  const uint32_t* adjacency;
  const T* edge_weights;  // parallel to adjacency; null: uniform (w = 1)
  const T* rest;          // welded rest positions, xyz
  const T* rest_edges;    // parallel to adjacency: x_j_rest - x_k_rest, 3 each
  // Weighted bakes with CFAN: per constrained vertex its rest fan covariance over
  // its non-free edges (6 scalars, format.hpp), and the caller's scratch of 9 per
  // constrained vertex for the free edges' part. Null: constrained rotations held.
  const T* fans;
  T* fan_scratch;
};

// Per handle of the ROI: the placement x = A (x_rest - p) + p + t. For a
// position-only handle A is the fitted rotation, rewritten by each iteration.
template <class T>
struct RefineHandle {
  Mat3<T> a;
  T pivot[3];
  T translation[3];
  bool position_only;
  Mat3<T> covariance;  // scratch of the ring fit
};

// The rotation carrying direction `from` onto direction `to` about their common
// normal (identity when either is ~0 or they agree; half a turn when opposite).
template <class T>
Mat3<T> swing_rotation(const T from[3], const T to[3]) {
  const T a2 = from[0] * from[0] + from[1] * from[1] + from[2] * from[2];
  const T b2 = to[0] * to[0] + to[1] * to[1] + to[2] * to[2];
  if (!(a2 > T(1e-30)) || !(b2 > T(1e-30))) return Mat3<T>::identity();
  const T inv = T(1) / std::sqrt(a2 * b2);
  const T c[3] = {from[1] * to[2] - from[2] * to[1], from[2] * to[0] - from[0] * to[2],
                  from[0] * to[1] - from[1] * to[0]};
  const T sn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) * inv;
  const T cs = (from[0] * to[0] + from[1] * to[1] + from[2] * to[2]) * inv;
  const T angle = std::atan2(sn, cs);
  if (sn < T(1e-7)) {
    if (cs > 0) return Mat3<T>::identity();
    // Opposite: half a turn about an axis perpendicular to `from`.
    const int k = std::fabs(from[0]) < std::fabs(from[1]) ? 0 : 1;
    T e[3] = {0, 0, 0};
    e[k] = 1;
    T p[3] = {from[1] * e[2] - from[2] * e[1], from[2] * e[0] - from[0] * e[2],
              from[0] * e[1] - from[1] * e[0]};
    const T pn = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (T& v : p) v *= angle / pn;
    return rotation_from_vector(p);
  }
  const T cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  const T w[3] = {c[0] / cn * angle, c[1] / cn * angle, c[2] / cn * angle};
  return rotation_from_vector(w);
}

// Rest centroid of the ROI's fixed boundary (its constrained vertices of no handle).
// False when the ROI has none (every constraint is a handle).
template <class T>
bool fixed_centroid(const RoiView<T>& roi, T out[3]) {
  T s[3] = {0, 0, 0};
  uint32_t count = 0;
  for (uint32_t k = roi.free_count; k < roi.vertex_count; ++k) {
    if (roi.constraint_source[k - roi.free_count] != format::kNoHandle) continue;
    const T* xr = roi.rest + 3 * size_t(roi.region_map[k]);
    for (int i = 0; i < 3; ++i) s[i] += xr[i];
    ++count;
  }
  if (!count) return false;
  for (int i = 0; i < 3; ++i) out[i] = s[i] / T(count);
  return true;
}

// The k = 0 rotation of a position-only handle: the swing of (p - c_fixed) onto
// (p + t - c_fixed), c_fixed the fixed boundary's rest centroid. Identity for t = 0.
template <class T>
Mat3<T> initial_swing(const T centroid[3], const T pivot[3], const T translation[3]) {
  const T from[3] = {pivot[0] - centroid[0], pivot[1] - centroid[1], pivot[2] - centroid[2]};
  const T to[3] = {from[0] + translation[0], from[1] + translation[1], from[2] + translation[2]};
  return swing_rotation(from, to);
}

// The rotation step of the local step, warm-started from the current rotation r
// (Mueller et al. 2016, "A robust method to extract the rotational part of
// deformations"): r <- Cay(w) r with the torque step w = sum_c r_c x s_c /
// |sum_c r_c . s_c| (columns of r and s), Cay the Cayley map (an exact rotation, no
// trigonometry). Each step is kept only when it raises tr(r^T s), i.e. lowers the
// vertex's ARAP energy, so the alternation stays monotone; its fixed points are the
// stationary points of tr(r^T s), ARAP's (r^T s symmetric). Unlike a polar
// decomposition of s it needs no inverse: flat fans (s of rank 2) are fine.
// About 80 flops per step against ~5 Newton steps of a polar factor.
template <class T>
void fit_rotation(const Mat3<T>& s, Mat3<T>& r, int steps) {
  T trace = 0;
  for (int c = 0; c < 3; ++c) trace += r(0, c) * s(0, c) + r(1, c) * s(1, c) + r(2, c) * s(2, c);
  for (int step = 0; step < steps; ++step) {
    T tau[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c) {
      tau[0] += r(1, c) * s(2, c) - r(2, c) * s(1, c);
      tau[1] += r(2, c) * s(0, c) - r(0, c) * s(2, c);
      tau[2] += r(0, c) * s(1, c) - r(1, c) * s(0, c);
    }
    const T inv = T(0.5) / (std::fabs(trace) +
                            T(1e-3) * (std::fabs(tau[0]) + std::fabs(tau[1]) + std::fabs(tau[2])) + T(1e-30));
    const T v[3] = {tau[0] * inv, tau[1] * inv, tau[2] * inv};  // half the step: Cay(w) with w = 2 v
    const T vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (!(vv > T(1e-12))) return;  // converged to ~1e-6 rad (or NaN: keep r)
    const T f = T(2) / (T(1) + vv);
    // Cay = I + f (V + V^2), V = skew(v), V^2 = v v^T - |v|^2 I.
    const Mat3<T> cay{{T(1) + f * (v[0] * v[0] - vv), f * (v[0] * v[1] - v[2]), f * (v[0] * v[2] + v[1]),
                       f * (v[1] * v[0] + v[2]), T(1) + f * (v[1] * v[1] - vv), f * (v[1] * v[2] - v[0]),
                       f * (v[2] * v[0] - v[1]), f * (v[2] * v[1] + v[0]), T(1) + f * (v[2] * v[2] - vv)}};
    const Mat3<T> next = mul(cay, r);
    T next_trace = 0;
    for (int c = 0; c < 3; ++c)
      next_trace += next(0, c) * s(0, c) + next(1, c) * s(1, c) + next(2, c) * s(2, c);
    if (!(next_trace > trace)) return;
    r = next, trace = next_trace;
  }
}

// The local step's rotation fit on W vertices at once, structure of arrays (entry i
// of lane l: s[i][l], row-major 3x3), written so that the compiler vectorizes over
// the lanes (no branch: a lane that has converged or would not improve keeps its r).
// One Newton step on tr(r^T s) along r <- Cay(w) r from the warm start r: with M =
// s r^T, the gradient is tau = vee(M - M^T) (fit_rotation's torque) and the Hessian
// H = tr(M) I - sym(M), so w = H^-1 tau; where H is not safely positive definite
// (far from the fit, or a degenerate fan), fit_rotation's torque step w = tau /
// tr(M). The step is taken only when it raises tr(r^T s) (so the plain alternation
// stays monotone), and then over-relaxed: r <- Cay(omega w) r (kOverRelaxation;
// omega = 1: the plain fit). Cay is the Cayley map (an exact rotation, no
// trigonometry): Cay(2 v) = I + f (V + V^2), V = skew(v), f = 2 / (1 + |v|^2).
template <class T, int W>
void fit_rotations(const T (&s)[9][W], T (&r)[9][W], T omega) {
  for (int l = 0; l < W; ++l) {
    T m[3][3];  // M = s r^T
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        m[i][j] =
            s[3 * i][l] * r[3 * j][l] + s[3 * i + 1][l] * r[3 * j + 1][l] + s[3 * i + 2][l] * r[3 * j + 2][l];
    const T trace = m[0][0] + m[1][1] + m[2][2];  // tr(r^T s)
    const T tau[3] = {m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]};
    // The torque step; |w| <= 1e3 even where tr(r^T s) ~ 0, so nothing below overflows.
    const T inv = T(0.5) / (std::fabs(trace) +
                            T(1e-3) * (std::fabs(tau[0]) + std::fabs(tau[1]) + std::fabs(tau[2])) + T(1e-30));
    // H and tau scaled by 1 / sum |M_ij| (the step is scale-free), so that the
    // adjugate and determinant below neither overflow nor underflow: |entries| <= 3.
    T norm = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) norm += std::fabs(m[i][j]);
    const T sc = T(1) / (norm + T(1e-30));
    const T ts = trace * sc;
    const T h00 = ts - m[0][0] * sc, h11 = ts - m[1][1] * sc, h22 = ts - m[2][2] * sc;
    const T h01 = T(-0.5) * sc * (m[0][1] + m[1][0]), h02 = T(-0.5) * sc * (m[0][2] + m[2][0]),
            h12 = T(-0.5) * sc * (m[1][2] + m[2][1]);
    const T a00 = h11 * h22 - h12 * h12, a01 = h02 * h12 - h01 * h22, a02 = h01 * h12 - h02 * h11;
    const T a11 = h00 * h22 - h02 * h02, a12 = h01 * h02 - h00 * h12, a22 = h00 * h11 - h01 * h01;
    const T det = h00 * a00 + h01 * a01 + h02 * a02;
    // Positive definite (leading minors) and not near singular (H's entries are at
    // most 3 here). A 0/1 blend, no branch, so that the lanes vectorize.
    const T nt = T((h00 > 0) & (a22 > 0) & (det > T(1e-6)));
    const T hi = T(0.5) * sc * nt / (nt * det + (T(1) - nt));
    const T ti = (T(1) - nt) * inv;
    // v = w / 2: the Newton step H^-1 tau (adj(H) / det), else the torque step.
    const T v0 = (a00 * tau[0] + a01 * tau[1] + a02 * tau[2]) * hi + tau[0] * ti;
    const T v1 = (a01 * tau[0] + a11 * tau[1] + a12 * tau[2]) * hi + tau[1] * ti;
    const T v2 = (a02 * tau[0] + a12 * tau[1] + a22 * tau[2]) * hi + tau[2] * ti;
    const T vv = v0 * v0 + v1 * v1 + v2 * v2;
    const T f = T(2) / (T(1) + vv);
    // tr((Cay r)^T s) = sum_ij Cay_ij M_ij: the plain step's gain without forming Cay r.
    const T next_trace =
        (T(1) + f * (v0 * v0 - vv)) * m[0][0] + f * (v0 * v1 - v2) * m[0][1] + f * (v0 * v2 + v1) * m[0][2] +
        f * (v1 * v0 + v2) * m[1][0] + (T(1) + f * (v1 * v1 - vv)) * m[1][1] + f * (v1 * v2 - v0) * m[1][2] +
        f * (v2 * v0 - v1) * m[2][0] + f * (v2 * v1 + v0) * m[2][1] + (T(1) + f * (v2 * v2 - vv)) * m[2][2];
    // The over-relaxed step, or none (Cay(0) = I: r is kept exactly).
    const T g = omega * T((vv > T(1e-12)) & (next_trace > trace));
    const T u0 = g * v0, u1 = g * v1, u2 = g * v2;
    const T uu = u0 * u0 + u1 * u1 + u2 * u2;
    const T fu = T(2) / (T(1) + uu);
    const T cay[9] = {T(1) + fu * (u0 * u0 - uu), fu * (u0 * u1 - u2),        fu * (u0 * u2 + u1),
                      fu * (u1 * u0 + u2),        T(1) + fu * (u1 * u1 - uu), fu * (u1 * u2 - u0),
                      fu * (u2 * u0 - u1),        fu * (u2 * u1 + u0),        T(1) + fu * (u2 * u2 - uu)};
    T next[9];
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c)
        next[3 * i + c] = cay[3 * i] * r[c][l] + cay[3 * i + 1] * r[3 + c][l] + cay[3 * i + 2] * r[6 + c][l];
    for (int i = 0; i < 9; ++i) r[i][l] = next[i];
  }
}

// The fit's gain over the first `lanes` lanes: sum tr(r'^T s) - tr(r^T s), r' the
// fitted rotations (local_step_impl's gain), as sum_ij (r' - r)_ij s_ij per lane in
// T (it vectorizes, and needs no difference of two large traces), summed in double.
template <class T, int W>
double fit_gain(const T (&s)[9][W], const T (&before)[9][W], const T (&after)[9][W], uint32_t lanes) {
  T lane[W] = {};
  for (int i = 0; i < 9; ++i)
    for (int l = 0; l < W; ++l) lane[l] += (after[i][l] - before[i][l]) * s[i][l];
  double sum = 0;
  for (uint32_t l = 0; l < lanes; ++l) sum += double(lane[l]);
  return sum;
}

// Constrained vertices' transforms and displacements: identity and 0 on the fixed
// set, A and A (x_rest - p) + p + t - x_rest on a handle's vertices. With
// `position_only_only`, only the vertices of position-only handles are rewritten.
template <class T, int L>
void place_constrained(const RoiView<T>& roi, const RefineHandle<T>* handles, Mat3<T>* m, T* d,
                       bool position_only_only) {
  for (uint32_t k = roi.free_count; k < roi.vertex_count; ++k) {
    const uint32_t s = roi.constraint_source[k - roi.free_count];
    T* dk = d + L * size_t(k);
    if (s == format::kNoHandle) {
      if (position_only_only) continue;
      m[k] = Mat3<T>::identity();
      for (int i = 0; i < L; ++i) dk[i] = 0;
      continue;
    }
    const RefineHandle<T>& h = handles[s - roi.handle_begin];
    if (position_only_only && !h.position_only) continue;
    const T* xr = roi.rest + 3 * size_t(roi.region_map[k]);
    const T r[3] = {xr[0] - h.pivot[0], xr[1] - h.pivot[1], xr[2] - h.pivot[2]};
    if (!roi.fans) m[k] = h.a;  // with fans, m[k] is the vertex's own fitted rotation
    for (int i = 0; i < 3; ++i)
      dk[i] = h.a(i, 0) * r[0] + h.a(i, 1) * r[1] + h.a(i, 2) * r[2] - r[i] + h.translation[i];
    if (L == 4) dk[3] = 0;
  }
}

// The constrained vertices' rotations from their fans (see local_step_impl):
// S_c = fan_scratch_c + P_c K_c, fitted from m[c] (warm start: I or A at first).
// Only a vertex with a free neighbour has a rotation that any right-hand side reads;
// the others (a handle's interior: most of the armadillo hand's 542) have an
// all-zero scratch and are skipped.
template <class T>
void fit_constrained(const RoiView<T>& roi, const RefineHandle<T>* handles, Mat3<T>* m, T omega) {
  for (uint32_t k = roi.free_count; k < roi.vertex_count; ++k) {
    const uint32_t c = k - roi.free_count;
    const T* acc = roi.fan_scratch + 9 * size_t(c);
    bool touched = false;
    for (int i = 0; i < 9; ++i) touched = touched || acc[i] != T(0);
    if (!touched) continue;
    const T* f = roi.fans + 6 * size_t(c);
    const Mat3<T> rest{{f[0], f[1], f[2], f[1], f[3], f[4], f[2], f[4], f[5]}};
    const uint32_t src = roi.constraint_source[c];
    Mat3<T> s = src == format::kNoHandle ? rest : mul(handles[src - roi.handle_begin].a, rest);
    for (int i = 0; i < 9; ++i) s.m[i] += acc[i];
    T sl[9][1], rl[9][1];
    for (int i = 0; i < 9; ++i) sl[i][0] = s.m[i], rl[i][0] = m[k].m[i];
    fit_rotations<T, 1>(sl, rl, omega);
    for (int i = 0; i < 9; ++i) m[k].m[i] = rl[i][0];
  }
}

// Local step over the free vertices: m[k] <- fit_rotation(S_k) from m[k], with the
// weighted covariance S_k = sum_j w_kj (x_j - x_k) e_kj^T (w = 1 without EWGT). When
// `handles` has position-only handles, their ring covariances are accumulated in
// the same pass (each edge from a free vertex k to a vertex of the handle adds
// (x_k - p - t)(x_k_rest - p)^T) and their rotations refitted.
// With CFAN (roi.fans) the constrained vertices' rotations are fitted too, as CGAL's
// ARAP does for its control vertices: S_c = sum_j w_cj (x_j - x_c) e_cj^T is, over
// c's free neighbours k, the same term w_kc (x_c - x_k) e_kc^T that S_k gets from
// that edge (both factors change sign), accumulated in the same pass, plus over its
// non-free neighbours P_c K_c, K_c the baked rest covariance and P_c the rotation
// that places c (I on the fixed set, the handle's A): exact where those neighbours
// move rigidly with c (the fixed set, c's own handle; a constrained vertex next to
// another handle's is approximated so).
// With `energy` (Energy), the pass also adds to *energy the free vertices' ARAP
// energy at the current positions and the rotations they were solved with (m on
// entry): sum_k sum_j w_kj |(x_j - x_k) - R_k e_kj|^2, each term formed directly
// (no cancellation near rest), in double across vertices. The covariances and fits
// are the same operations either way, so the same bits. With `gain` too, it adds
// the free rotations' fit gain sum_k tr(R_k'^T S_k) - tr(R_k^T S_k) (R' the fitted
// rotation; fit_gain): the energy at the fitted rotations is *energy - 2 *gain,
// since E_k(R) = sum_j w_kj (|x_j - x_k|^2 + |e_kj|^2) - 2 tr(R^T S_k).
template <class T, int L, bool Weighted, bool Energy>
void local_step_impl(const RoiView<T>& roi, RefineHandle<T>* handles, bool fit_handles, Mat3<T>* m,
                     const T* d, T omega, double* energy, double* gain) {
  if (fit_handles)
    for (uint32_t h = 0; h < roi.handle_count; ++h)
      handles[h].covariance = Mat3<T>{{0, 0, 0, 0, 0, 0, 0, 0, 0}};
  const bool fans = Weighted && roi.fans;
  if (fans)
    for (size_t i = 0; i < 9 * size_t(roi.vertex_count - roi.free_count); ++i) roi.fan_scratch[i] = 0;
  // The covariances of W vertices at a time, then their rotations in one lane-parallel
  // fit. A short last batch repeats its first vertex in the unused lanes (not written back).
  constexpr int W = kBatch<T>;
  T sb[9][W], rb[9][W];
  for (uint32_t first = 0; first < roi.free_count; first += W) {
    const uint32_t lanes = roi.free_count - first < uint32_t(W) ? roi.free_count - first : uint32_t(W);
    for (uint32_t l = 0; l < uint32_t(W); ++l) {
      const uint32_t k = first + (l < lanes ? l : 0);
      const T* xi = roi.rest + 3 * size_t(roi.region_map[k]);
      const T* di = d + L * size_t(k);
      // The edge k-j to a constrained j: its part of j's fan, and of a position-only
      // handle's ring (x_k - p - t)(x_k_rest - p)^T.
      const auto constrained = [&](uint32_t e, uint32_t j, const T* c) {
        if (l >= lanes) return;  // a repeated vertex
        const T* r = roi.rest_edges + 3 * size_t(e);
        if (fans) {
          T* sc = roi.fan_scratch + 9 * size_t(j - roi.free_count);
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) sc[3 * a + b] += c[a] * r[b];
        }
        if (!fit_handles) return;
        const uint32_t src = roi.constraint_source[j - roi.free_count];
        if (src == format::kNoHandle) return;
        RefineHandle<T>& h = handles[src - roi.handle_begin];
        if (!h.position_only) return;
        const T q[3] = {xi[0] - h.pivot[0], xi[1] - h.pivot[1], xi[2] - h.pivot[2]};
        const T p[3] = {q[0] + di[0] - h.translation[0], q[1] + di[1] - h.translation[1],
                        q[2] + di[2] - h.translation[2]};
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) h.covariance.m[3 * a + b] += p[a] * q[b];
      };
      Mat3<T> s;
      T vertex_energy = 0;
      if constexpr (L == 4)
        fan_covariance4<Weighted, Energy>(roi, m, d, k, s, vertex_energy, constrained);
      else
        fan_covariance_scalar<T, L, Weighted, Energy>(roi, m, d, k, s, vertex_energy, constrained);
      for (int i = 0; i < 9; ++i) sb[i][l] = s.m[i], rb[i][l] = m[k].m[i];
      if constexpr (Energy)
        if (l < lanes) *energy += double(vertex_energy);
    }
    T before[9][W];
    if constexpr (Energy)
      if (gain)
        for (int i = 0; i < 9; ++i)
          for (int l = 0; l < W; ++l) before[i][l] = rb[i][l];
    fit_rotations<T, W>(sb, rb, omega);
    if constexpr (Energy)
      if (gain) *gain += fit_gain<T, W>(sb, before, rb, lanes);
    for (uint32_t l = 0; l < lanes; ++l)
      for (int i = 0; i < 9; ++i) m[first + l].m[i] = rb[i][l];
  }
  if (fit_handles)
    for (uint32_t h = 0; h < roi.handle_count; ++h)
      if (handles[h].position_only) fit_rotation(handles[h].covariance, handles[h].a, kHandleRotationSteps);
  if (fans) fit_constrained<T>(roi, handles, m, omega);
}

// `energy` null: no energy; `gain` (only with `energy`) null: no fit gain (local_step_impl).
template <class T, int L>
void local_step(const RoiView<T>& roi, RefineHandle<T>* handles, bool fit_handles, Mat3<T>* m, const T* d,
                T omega, double* energy = nullptr, double* gain = nullptr) {
  if (roi.edge_weights) {
    if (energy)
      local_step_impl<T, L, true, true>(roi, handles, fit_handles, m, d, omega, energy, gain);
    else
      local_step_impl<T, L, true, false>(roi, handles, fit_handles, m, d, omega, nullptr, nullptr);
  } else if (energy) {
    local_step_impl<T, L, false, true>(roi, handles, fit_handles, m, d, omega, energy, gain);
  } else {
    local_step_impl<T, L, false, false>(roi, handles, fit_handles, m, d, omega, nullptr, nullptr);
  }
}

// Anderson acceleration of the plain alternation (omega = 1), type II (Walker and
// Ni 2011) with an energy safeguard (Peng et al. 2018, pose_job.cpp's refinement):
// the alternation is a fixed-point map x -> G(x) on the free vertices' rows of the
// solve vector; with the residual f = G(x) - x and the last `count` differences
// dF_j = f_j+1 - f_j, dG_j = G(x_j+1) - G(x_j) (ring buffers of `depth` columns of n
// scalars), the next iterate is G(x) - dG gamma, gamma the least-squares fit of f by
// dF: (dF^T dF + lambda I) gamma = dF^T f, lambda = 1e-10 tr(dF^T dF) (Tikhonov, so
// that near-parallel columns do not blow gamma up), in double (float round-off in
// dF^T dF), Cholesky on the stack. dF^T dF and dF^T f are kept from step to step:
// a step adds one column, so it forms one row of dF^T dF, and dF^T f gains that
// row (f_new = f_old + the new column), so a step reads each history column once.
constexpr uint32_t kMaxAndersonDepth = 8;
template <class T>
struct AndersonHistory {
  T* df;          // depth columns of n
  T* dg;          // depth columns of n
  T* f_prev;      // the last residual G(x) - x
  T* g_prev;      // the last G(x): the iterate a rejected mix falls back to
  T* x_in;        // the iterate the running step started from
  double* gram;   // depth x depth: dF^T dF by ring slot
  double* dot_f;  // depth: dF^T f_prev by ring slot
  size_t n;
  uint32_t depth, count, next;
  bool primed;  // f_prev and g_prev hold a step
};

// gamma from the kept dF^T dF and dF^T f (ring slots 0..count-1, the fit does not
// depend on their order); false when the system is singular or not finite.
template <class T>
bool anderson_coefficients(const AndersonHistory<T>& h, double* gamma) {
  double a[kMaxAndersonDepth][kMaxAndersonDepth], b[kMaxAndersonDepth];
  const uint32_t c = h.count;
  double trace = 0;
  for (uint32_t i = 0; i < c; ++i) {
    for (uint32_t j = 0; j < c; ++j) a[i][j] = h.gram[h.depth * i + j];
    b[i] = h.dot_f[i];
    trace += a[i][i];
  }
  if (!(trace > 0) || !std::isfinite(trace)) return false;
  for (uint32_t i = 0; i < c; ++i) a[i][i] += 1e-10 * trace;
  for (uint32_t j = 0; j < c; ++j) {  // a = L L^T in place (lower triangle)
    for (uint32_t k = 0; k < j; ++k) a[j][j] -= a[j][k] * a[j][k];
    if (!(a[j][j] > 0)) return false;
    a[j][j] = std::sqrt(a[j][j]);
    for (uint32_t i = j + 1; i < c; ++i) {
      for (uint32_t k = 0; k < j; ++k) a[i][j] -= a[i][k] * a[j][k];
      a[i][j] /= a[j][j];
    }
  }
  for (uint32_t i = 0; i < c; ++i) {  // L y = b, then L^T gamma = y
    for (uint32_t k = 0; k < i; ++k) b[i] -= a[i][k] * b[k];
    b[i] /= a[i][i];
  }
  for (uint32_t i = c; i-- > 0;) {
    for (uint32_t k = i + 1; k < c; ++k) b[i] -= a[k][i] * b[k];
    b[i] /= a[i][i];
  }
  bool finite = true;
  for (uint32_t i = 0; i < c; ++i) gamma[i] = b[i], finite = finite && std::isfinite(b[i]);
  return finite;
}

// a^T b over n scalars in double, in 4 partial sums (so that it vectorizes).
template <class T>
double dot_double(const T* a, const T* b, size_t n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  size_t r = 0;
  for (; r + 4 <= n; r += 4) {
    s0 += double(a[r]) * double(b[r]), s1 += double(a[r + 1]) * double(b[r + 1]);
    s2 += double(a[r + 2]) * double(b[r + 2]), s3 += double(a[r + 3]) * double(b[r + 3]);
  }
  for (; r < n; ++r) s0 += double(a[r]) * double(b[r]);
  return (s0 + s1) + (s2 + s3);
}

// The new column (slot `slot`) of dF and dG from the step x_in -> g, f_prev and
// g_prev moved on (f_prev is then f), and the column's products with the `kept`
// columns in use and with f.
template <class T>
void anderson_column(AndersonHistory<T>& h, const T* g, uint32_t slot, uint32_t kept, double* products,
                     double& with_f) {
  T* df = h.df + h.n * slot;
  T* dg = h.dg + h.n * slot;
  for (size_t r = 0; r < h.n; ++r) {
    const T f = g[r] - h.x_in[r];
    df[r] = f - h.f_prev[r];
    dg[r] = g[r] - h.g_prev[r];
    h.f_prev[r] = f, h.g_prev[r] = g[r];
  }
  for (uint32_t j = 0; j < kept; ++j) products[j] = dot_double(df, h.df + h.n * j, h.n);
  with_f = dot_double(df, h.f_prev, h.n);
}

// After a step x_in -> g (g: the free rows of the solve vector, overwritten): the new
// differences into the history, then g <- g - dG gamma. True when g was mixed (a
// history to mix with and a regular system), false when it is left as G(x_in).
template <class T>
bool anderson_mix(AndersonHistory<T>& h, T* g) {
  if (!h.primed) {
    for (size_t r = 0; r < h.n; ++r) h.f_prev[r] = g[r] - h.x_in[r], h.g_prev[r] = g[r];
    h.primed = true;
    return false;
  }
  const uint32_t slot = h.next;
  const uint32_t kept = h.count < h.depth ? h.count + 1 : h.depth;  // slots in use after this step
  double products[kMaxAndersonDepth], with_f = 0;
  anderson_column(h, g, slot, kept, products, with_f);
  // dF_j^T f_new = dF_j^T f_old + dF_j^T dF_new for the older columns; the new one's directly.
  for (uint32_t j = 0; j < kept; ++j) {
    h.gram[h.depth * slot + j] = h.gram[h.depth * j + slot] = products[j];
    h.dot_f[j] = j == slot ? with_f : h.dot_f[j] + products[j];
  }
  h.next = (h.next + 1) % h.depth;
  h.count = kept;
  double gamma[kMaxAndersonDepth];
  if (!anderson_coefficients(h, gamma)) return false;
  for (uint32_t j = 0; j < h.count; ++j) {  // column by column, in T (it vectorizes)
    const T c = T(gamma[j]);
    const T* dg = h.dg + h.n * j;
    for (size_t r = 0; r < h.n; ++r) g[r] -= c * dg[r];
  }
  return true;
}

// Before the first iteration: the free vertices' m must be rotations (the rotation
// fit's warm start). They are when the job normalized its frames; else each is
// replaced by its polar rotation (identity where singular or mirrored: polar_rotations).
template <class T>
void start_rotations(const RoiView<T>& roi, bool rotations, Mat3<T>* m) {
  if (rotations) return;
  if constexpr (sizeof(T) == 4)
    polar_rotations(m, roi.free_count);
  else
    polar_rotations_scalar(m, 0, roi.free_count);
}

}  // namespace lrc::detail
