// The per-frame job (lrc-math.md §4 and §4b). On a baked mesh the paper's frame
// system (Eq. 1) is the scalar Laplacian problem for a per-vertex transform M_i
// with F_i = M_i F_i_rest, solved once at bake time as one harmonic weight field
// per handle: M_i = I + sum_k s_ik (A_k - I). So per frame and ROI:
//   1. M_i from the weights (blend mode), nearest-rotation normalization;
//   2. the position right-hand side of 2 L x = b (Eq. 5 with t_ij = M_i e_ij),
//      b_i = -sum_j (M_i + M_j) e_ij + 2 sum_{j constrained} x_j, solved for the
//      displacement from the rest pose (see the right-hand side below);
//   3. forward and back substitution with the ROI's Cholesky factor L L^T = L_ff;
//   4. with PoseJob::iterations, that many as-rigid-as-possible iterations on the
//      same factor (lrc-math.md §4c; arap_refine.hpp), guarded like the first solve;
// then area-weighted normals and the scatter to every render vertex.
// Nothing here allocates; the workspace layout is fixed by pose_workspace_size().
#include "arap_refine.hpp"
#include "asset_impl.hpp"
#include "cholesky_solve.hpp"
#include "mat3.hpp"
#include "solve_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lrc {

namespace {

using detail::Mat3;

constexpr size_t align64(size_t v) { return (v + 63) / 64 * 64; }

// Lanes per vertex in the solve vector: float rows are padded to 4 for the SIMD
// substitution (cholesky_solve4), double rows use the scalar 3-lane form.
template <class T>
constexpr int kLanes = sizeof(T) == 4 ? 4 : 3;

// Per-handle data derived once per frame.
template <class T>
struct HandleFrame {
  Mat3<T> a;        // the frame transform of the handle's vertices (A, or exp(w) S in rotation mode)
  Mat3<T> delta;    // linear: A - I; rotation: S - I (stretch)
  T w[3];           // rotation vector (rotation mode)
  bool has_axis;    // linear mode, A a rotation: its axis and angle below are set
  T angle;          // rotation angle of A in [0, pi]
  Mat3<T> axis_outer;  // n n^T for A's unit axis n
  T pivot[3];
  T translation[3];
};

struct Layout {
  size_t positions, normals, transforms, local_positions, handles, refine, group_normals, frames, total;
};

Layout layout_for(const Asset* a) {
  const size_t scalar = a->is_double ? 8 : 4;
  const size_t n = a->counts->vertex_count, nv = a->max_region_vertices, nh = a->counts->handle_count;
  const size_t handle_bytes = a->is_double ? sizeof(HandleFrame<double>) : sizeof(HandleFrame<float>);
  Layout l;
  l.positions = 0;
  l.normals = l.positions + align64(3 * n * sizeof(float));
  l.transforms = l.normals + align64(3 * n * sizeof(float));
  l.local_positions = l.transforms + align64(9 * nv * scalar);
  l.handles = l.local_positions + align64(4 * nv * scalar);
  l.refine = l.handles + align64(nh * handle_bytes);
  const size_t refine_bytes = a->is_double ? sizeof(detail::RefineHandle<double>) : sizeof(detail::RefineHandle<float>);
  l.group_normals = l.refine + align64(nh * refine_bytes);
  l.frames = l.group_normals + align64(3 * size_t(a->group_count) * sizeof(float));  // split normals: one per group
  l.total = l.frames + (a->rest_tangents ? align64(9 * n * sizeof(float)) : 0);      // tangents: a rotation per welded vertex
  return l;
}

bool finite(float v) { return std::isfinite(v); }

// The one rule for every handle transform, however it was made (matrix,
// axis-angle, quaternion, C API): what PoseJob accepts is decided by A, the
// translation and (when used) the rotation vector alone.
//  * every entry finite; |A_ij| <= 1e4, |t_i| <= 1e7, |rotation_vector_i| <= 1e3;
//  * det(A) > 0 (no mirror) and det(A) > 1e-9 |A|_F^3 (not singular relative to
//    its size: bounds the conditioning, whatever the scale);
//  * uniform scale |A|_F / sqrt(3) >= kMinScale = 1e-7 (a 1e-6 scale is accepted
//    by every route; the polar is scale-invariant, see mat3.hpp).
// HandleTransform::scale is not read: the helpers fold it into A. A position-only
// handle is checked on its translation alone (its A is inferred).
constexpr double kMinScale = 1e-7;

Status check_transform(const HandleTransform& h) {
  for (float v : h.translation)
    if (!finite(v) || std::fabs(v) > 1e7f) return Status::bad_transform;
  if (h.position_only) return Status::ok;
  for (float v : h.linear)
    if (!finite(v) || std::fabs(v) > 1e4f) return Status::bad_transform;
  if (h.has_rotation_vector)
    for (float v : h.rotation_vector)
      if (!finite(v) || std::fabs(v) > 1e3f) return Status::bad_transform;
  Mat3<double> m;
  for (int k = 0; k < 9; ++k) m.m[k] = h.linear[k];
  const double det = detail::determinant(m);
  double norm2 = 0;
  for (double v : m.m) norm2 += v * v;
  if (!(norm2 >= 3 * kMinScale * kMinScale)) return Status::bad_transform;
  // Singular relative to its size (|det| vs |A|^3), or mirrored: frames would flip.
  if (!(det > 1e-9 * norm2 * std::sqrt(norm2))) return Status::bad_transform;
  return Status::ok;
}

bool is_rotation(const HandleTransform& h) {
  if (h.position_only) return true;  // its A is a fitted rotation
  Mat3<double> m;
  for (int k = 0; k < 9; ++k) m.m[k] = h.linear[k];
  const Mat3<double> g = detail::mul(detail::transpose(m), m);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::fabs(g(r, c) - (r == c ? 1.0 : 0.0)) > 1e-3) return false;
  return detail::determinant(m) > 0;
}

// One ROI as the refinement reads it (arap_refine.hpp).
template <class T>
detail::RoiView<T> roi_view(const Asset* a, uint32_t roi_index) {
  const format::RoiRecord& roi = a->rois[roi_index];
  return {roi.free_count, roi.vertex_count, roi.handle_begin, roi.handle_count, a->region_map + roi.region_begin,
          a->constraint_source + roi.constraint_begin, a->adjacency_begin + roi.free_begin + roi_index,
          a->adjacency + roi.adjacency_begin, static_cast<const T*>(a->rest_positions)};
}

template <class T>
Mat3<double> swing_of(const Asset* a, const format::HandleRecord& rec, const HandleTransform& h) {
  T c[3];
  if (!detail::fixed_centroid(roi_view<T>(a, rec.roi), c)) return Mat3<double>::identity();
  const double centroid[3] = {c[0], c[1], c[2]}, t[3] = {h.translation[0], h.translation[1], h.translation[2]};
  return detail::initial_swing(centroid, rec.pivot, t);
}

// A position-only handle's transform for the LRC solve: its linear part is the
// swing of the fixed boundary's centroid-to-pivot direction onto the target's
// (arap_refine.hpp), a rotation, so the one-shot result bends towards the target.
HandleTransform position_only_transform(const Asset* a, uint32_t k, const HandleTransform& h) {
  HandleTransform out = h;
  out.has_rotation_vector = 0;
  const Mat3<double> r = a->is_double ? swing_of<double>(a, a->handles[k], h) : swing_of<float>(a, a->handles[k], h);
  for (int i = 0; i < 9; ++i) out.linear[i] = float(r.m[i]);
  return out;
}

template <class T>
void prepare_handles(const PoseJob& job, HandleFrame<T>* out) {
  const Asset* a = job.asset;
  for (uint32_t k = 0; k < a->counts->handle_count; ++k) {
    const HandleTransform h = job.handles[k].position_only ? position_only_transform(a, k, job.handles[k]) : job.handles[k];
    HandleFrame<T>& f = out[k];
    Mat3<double> m;
    for (int i = 0; i < 9; ++i) m.m[i] = h.linear[i];
    for (int i = 0; i < 3; ++i) {
      f.pivot[i] = T(a->handles[k].pivot[i]);
      f.translation[i] = T(h.translation[i]);
    }
    f.has_axis = false;
    if (job.blend == Blend::linear) {
      for (int i = 0; i < 9; ++i) f.a.m[i] = T(m.m[i]), f.delta.m[i] = T(m.m[i] - (i % 4 == 0 ? 1.0 : 0.0));
      f.w[0] = f.w[1] = f.w[2] = 0;
      if (is_rotation(h)) {
        Mat3<double> r = m;
        detail::polar_rotation(r);  // exact rotation before taking its log
        double w[3];
        detail::rotation_to_vector(r, w);
        const double angle = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        const double n[3] = {angle > 0 ? w[0] / angle : 1.0, angle > 0 ? w[1] / angle : 0.0, angle > 0 ? w[2] / angle : 0.0};
        f.has_axis = true;
        f.angle = T(angle);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) f.axis_outer(i, j) = T(n[i] * n[j]);
      }
      continue;
    }
    // Rotation mode: A = R S. The rotation vector comes from the caller when given
    // (so 315 degrees stays 315), else from the polar rotation of A (<= 180 degrees).
    Mat3<double> r = m;
    detail::polar_rotation(r);
    double w[3];
    if (h.has_rotation_vector)
      for (int i = 0; i < 3; ++i) w[i] = h.rotation_vector[i];
    else
      detail::rotation_to_vector(r, w);
    const Mat3<double> s = detail::mul(detail::transpose(r), m);
    for (int i = 0; i < 9; ++i) f.a.m[i] = T(m.m[i]), f.delta.m[i] = T(s.m[i] - (i % 4 == 0 ? 1.0 : 0.0));
    for (int i = 0; i < 3; ++i) f.w[i] = T(w[i]);
  }
}

// One ROI's slice of the asset and of the workspace, for the solve's stages.
template <class T>
struct RoiSolve {
  const format::RoiRecord& roi;
  uint32_t index, nf, nv, nh;
  const uint32_t* map;               // ROI-local -> welded vertex
  const uint32_t* source;            // per constrained vertex: kNoHandle or handle index
  const T* rest;                     // welded rest positions
  const T* weights;                  // free_count x handle_count
  const HandleFrame<T>* hf;          // this ROI's handles
  const uint32_t* adj_begin;
  const uint32_t* adj;
  Mat3<T>* m;                        // per ROI-local vertex: frame transform M
  T* x;                              // per ROI-local vertex: displacement from rest (kLanes<T> lanes)

  RoiSolve(const PoseJob& job, uint32_t r, const Layout& layout)
      : roi(job.asset->rois[r]), index(r), nf(roi.free_count), nv(roi.vertex_count), nh(roi.handle_count),
        map(job.asset->region_map + roi.region_begin), source(job.asset->constraint_source + roi.constraint_begin),
        rest(static_cast<const T*>(job.asset->rest_positions)),
        weights(static_cast<const T*>(job.asset->weights) + roi.weight_begin),
        hf(reinterpret_cast<const HandleFrame<T>*>(static_cast<uint8_t*>(job.workspace) + layout.handles) + roi.handle_begin),
        adj_begin(job.asset->adjacency_begin + roi.free_begin + r), adj(job.asset->adjacency + roi.adjacency_begin),
        m(reinterpret_cast<Mat3<T>*>(static_cast<uint8_t*>(job.workspace) + layout.transforms)),
        x(reinterpret_cast<T*>(static_cast<uint8_t*>(job.workspace) + layout.local_positions)) {}
};

template <class T>
T deviation2(const Mat3<T>& mk) {  // |M - I|_F^2
  T s = 0;
  for (int i = 0; i < 9; ++i) {
    const T d = mk.m[i] - (i % 4 == 0 ? T(1) : T(0));
    s += d * d;
  }
  return s;
}

// What the per-frame guard needs (squared): the largest handle displacement D,
// edge length h and frame deviation sigma = max |M_i - I|_F over the ROI.
template <class T>
struct GuardInputs {
  T displacement2 = 0, edge2 = 0, deviation2 = 0;
};

// Constrained vertices: the fixed boundary keeps its rest frame and position,
// handle vertices follow x = A (x_rest - p) + p + t with frames A F_rest.
template <class T>
void constrain(const RoiSolve<T>& s, GuardInputs<T>& g) {
  for (uint32_t k = s.nf; k < s.nv; ++k) {
    const T* xr = s.rest + 3 * size_t(s.map[k]);
    const uint32_t src = s.source[k - s.nf];
    T* xk = s.x + kLanes<T> * size_t(k);
    if (kLanes<T> == 4) xk[kLanes<T> - 1] = 0;
    if (src == format::kNoHandle) {
      s.m[k] = Mat3<T>::identity();
      for (int i = 0; i < 3; ++i) xk[i] = 0;
      continue;
    }
    const HandleFrame<T>& h = s.hf[src - s.roi.handle_begin];
    const Mat3<T>& A = h.a;  // in rotation mode too: exp(w) S equals A for the handle itself
    s.m[k] = A;
    const T d[3] = {xr[0] - h.pivot[0], xr[1] - h.pivot[1], xr[2] - h.pivot[2]};
    for (int i = 0; i < 3; ++i)  // displacement of A (x_rest - p) + p + t from x_rest
      xk[i] = A(i, 0) * d[0] + A(i, 1) * d[1] + A(i, 2) * d[2] - d[i] + h.translation[i];
    g.displacement2 = std::max(g.displacement2, xk[0] * xk[0] + xk[1] * xk[1] + xk[2] * xk[2]);
    g.deviation2 = std::max(g.deviation2, deviation2(A));
  }
}

// Free vertices' frame transforms M from the handle transforms and harmonic weights.
template <class T>
void blend(const PoseJob& job, const RoiSolve<T>& s, bool normalize) {
  // One rigid handle in linear mode (the common case): M = (1 - s) I + s R commutes
  // with R, so its nearest rotation is closed-form: the axis part n n^T stays, the
  // rest is divided by rho = |(1 - s) + s e^{i theta}|, which is rotation by
  // atan2(s sin theta, 1 - s + s cos theta). Newton's polar is the general path.
  if (job.blend == Blend::linear && normalize && s.nh == 1 && s.hf[0].has_axis) {
    const HandleFrame<T>& h = s.hf[0];
    const T c = std::cos(h.angle), sn = std::sin(h.angle);
    for (uint32_t k = 0; k < s.nf; ++k) {
      const T w = s.weights[k];
      const T re = 1 - w + w * c, im = w * sn;
      const T rho = std::sqrt(re * re + im * im);
      Mat3<T> mk;
      for (int i = 0; i < 9; ++i) mk.m[i] = (i % 4 == 0 ? T(1) : T(0)) + w * h.delta.m[i];
      if (rho > T(1e-6)) {
        const T inv = T(1) / rho;
        for (int i = 0; i < 9; ++i) mk.m[i] = h.axis_outer.m[i] + (mk.m[i] - h.axis_outer.m[i]) * inv;
      }
      s.m[k] = mk;
    }
    return;
  }
  // General path: M_i = I + sum_k s_ik (A_k - I), or exp(sum_k s_ik w_k) times the blended stretch.
  for (uint32_t k = 0; k < s.nf; ++k) {
    const T* w = s.weights + size_t(k) * s.nh;
    Mat3<T> mk;
    if (job.blend == Blend::linear) {
      mk = Mat3<T>::identity();
      for (uint32_t j = 0; j < s.nh; ++j)
        for (int i = 0; i < 9; ++i) mk.m[i] += w[j] * s.hf[j].delta.m[i];
    } else {
      T rv[3] = {0, 0, 0};
      Mat3<T> stretch = Mat3<T>::identity();
      for (uint32_t j = 0; j < s.nh; ++j) {
        for (int i = 0; i < 3; ++i) rv[i] += w[j] * s.hf[j].w[i];
        for (int i = 0; i < 9; ++i) stretch.m[i] += w[j] * s.hf[j].delta.m[i];
      }
      mk = detail::mul(detail::rotation_from_vector(rv), stretch);
    }
    if (normalize) detail::polar_rotation(mk);  // commutes with F_rest
    s.m[k] = mk;
  }
}

// Right-hand side of L_ff x_f = b / 2 (the factor is of L, the matrix of Eq. 5 is 2L),
// written for the displacement x - x_rest: the rest pose satisfies the system with
// M = I, so subtracting it leaves b_i = -sum_j (M_i + M_j - 2I) e_ij + 2 sum_c d_c.
// Float round-off then scales with the deformation, not with the coordinates, and
// the identity edit is exact. -(M_k + M_j - 2I) e_kj is split into
// -(M_k - I) sum_j e_kj - sum_j (M_j - I) e_kj: one 3x3 product per vertex, not per edge.
template <class T>
void rhs(const RoiSolve<T>& s, GuardInputs<T>& g) {
  for (uint32_t k = 0; k < s.nf; ++k) {
    const T* xi = s.rest + 3 * size_t(s.map[k]);
    T b[3] = {0, 0, 0}, sum[3] = {0, 0, 0};
    for (uint32_t e = s.adj_begin[k]; e < s.adj_begin[k + 1]; ++e) {
      const uint32_t j = s.adj[e];
      const T* xj = s.rest + 3 * size_t(s.map[j]);
      const T d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
      const Mat3<T>& mj = s.m[j];
      b[0] -= (mj.m[0] - 1) * d[0] + mj.m[1] * d[1] + mj.m[2] * d[2];
      b[1] -= mj.m[3] * d[0] + (mj.m[4] - 1) * d[1] + mj.m[5] * d[2];
      b[2] -= mj.m[6] * d[0] + mj.m[7] * d[1] + (mj.m[8] - 1) * d[2];
      for (int i = 0; i < 3; ++i) sum[i] += d[i];
      g.edge2 = std::max(g.edge2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (j >= s.nf)
        for (int i = 0; i < 3; ++i) b[i] += 2 * s.x[kLanes<T> * j + i];
    }
    const Mat3<T>& mk = s.m[k];
    g.deviation2 = std::max(g.deviation2, deviation2(mk));
    b[0] -= (mk.m[0] - 1) * sum[0] + mk.m[1] * sum[1] + mk.m[2] * sum[2];
    b[1] -= mk.m[3] * sum[0] + (mk.m[4] - 1) * sum[1] + mk.m[5] * sum[2];
    b[2] -= mk.m[6] * sum[0] + mk.m[7] * sum[1] + (mk.m[8] - 1) * sum[2];
    for (int i = 0; i < 3; ++i) s.x[kLanes<T> * k + i] = T(0.5) * b[i];
    if (kLanes<T> == 4) s.x[kLanes<T> * k + 3] = 0;
  }
}

// Forward and back substitution with the ROI's Cholesky factor L L^T = L_ff.
template <class T>
void substitute(const Asset* a, const RoiSolve<T>& s) {
  const uint32_t* col = a->factor_columns + s.roi.free_begin + s.index;
  const uint32_t* row = a->factor_rows + s.roi.factor_begin;
  const T* val = static_cast<const T*>(a->factor_values) + s.roi.factor_begin;
  if constexpr (kLanes<T> == 4)
    detail::cholesky_solve4(col, row, val, s.nf, s.x);
  else
    detail::cholesky_solve3(col, row, val, s.nf, s.x);
}

template <class T>
bool solution_plausible(const RoiSolve<T>& s, const GuardInputs<T>& g) {
  return detail::displacements_plausible(s.x, kLanes<T>, s.nf, s.adj_begin[s.nf], double(g.displacement2), double(g.edge2),
                                         double(g.deviation2));
}

// As-rigid-as-possible refinement from the LRC solution (lrc-math.md §4c): each
// iteration fits the free vertices' rotations (and position-only handles') to the
// current solution (arap_refine.hpp), places the position-only handles again, then
// the same right-hand side and substitution with M := R, and the same guard.
template <class T>
Status refine_roi(const PoseJob& job, const RoiSolve<T>& s, const Layout& layout, bool normalize) {
  detail::RefineHandle<T>* rh = reinterpret_cast<detail::RefineHandle<T>*>(static_cast<uint8_t*>(job.workspace) + layout.refine);
  bool any_position_only = false;
  for (uint32_t j = 0; j < s.nh; ++j) {
    rh[j].a = s.hf[j].a;
    for (int i = 0; i < 3; ++i) rh[j].pivot[i] = s.hf[j].pivot[i], rh[j].translation[i] = s.hf[j].translation[i];
    rh[j].position_only = job.handles[s.roi.handle_begin + j].position_only != 0;
    any_position_only = any_position_only || rh[j].position_only;
  }
  const detail::RoiView<T> view = roi_view<T>(job.asset, s.index);
  detail::start_rotations<T>(view, normalize, s.m);
  for (uint32_t it = 0; it < job.iterations; ++it) {
    detail::local_step<T, kLanes<T>>(view, rh, any_position_only, s.m, s.x);
    GuardInputs<T> g;
    if (any_position_only) detail::place_constrained<T, kLanes<T>>(view, rh, s.m, s.x, true);
    for (uint32_t k = s.nf; k < s.nv; ++k) {  // the guard's constrained inputs, as constrain() takes them
      const T* xk = s.x + kLanes<T> * size_t(k);
      g.displacement2 = std::max(g.displacement2, xk[0] * xk[0] + xk[1] * xk[1] + xk[2] * xk[2]);
      g.deviation2 = std::max(g.deviation2, deviation2(s.m[k]));
    }
    rhs(s, g);
    substitute(job.asset, s);
    if (!solution_plausible(s, g)) return Status::unstable_solve;
  }
  return Status::ok;
}

// The rotation of every movable vertex of the ROI (free: its solved frame
// transform M_i, or the refinement's rotation; handle: A), polar-normalized, for
// the tangent output. Fixed vertices keep the identity written before the solves.
template <class T>
void store_frames(const RoiSolve<T>& s, bool normalized, float* frames) {
  for (uint32_t k = 0; k < s.nv; ++k) {
    if (k >= s.nf && s.source[k - s.nf] == format::kNoHandle) continue;
    Mat3<T> r = s.m[k];
    if (!normalized || k >= s.nf) detail::polar_rotation(r);
    float* f = frames + 9 * size_t(s.map[k]);
    for (int i = 0; i < 9; ++i) f[i] = float(r.m[i]);
  }
}

// One ROI: constrain, blend, right-hand side, substitute, guard, then write the
// ROI's welded positions into the workspace (outputs are written by the scatter).
template <class T>
Status solve_roi(const PoseJob& job, uint32_t roi_index, const Layout& layout, bool normalize, float* positions, float* frames) {
  const RoiSolve<T> s(job, roi_index, layout);
  GuardInputs<T> g;
  constrain(s, g);
  blend(job, s, normalize);
  rhs(s, g);
  substitute(job.asset, s);
  if (!solution_plausible(s, g)) return Status::unstable_solve;
  if (job.iterations > 0) {
    const Status st = refine_roi(job, s, layout, normalize);
    if (st != Status::ok) return st;
  }
  for (uint32_t k = 0; k < s.nv; ++k) {
    const T* xr = s.rest + 3 * size_t(s.map[k]);
    for (int i = 0; i < 3; ++i) positions[3 * size_t(s.map[k]) + i] = static_cast<float>(xr[i] + s.x[kLanes<T> * k + i]);
  }
  if (frames) store_frames(s, normalize || job.iterations > 0, frames);
  return Status::ok;
}

// A normal sum divided by its largest component (so |.|^2 is in [1, 3]), then made
// unit: the same at any mesh scale; zero for a degenerate (zero-area) neighbourhood.
void normalize_sum(float* s) {
  const float big = std::max(std::fabs(s[0]), std::max(std::fabs(s[1]), std::fabs(s[2])));
  if (!(big > 0) || !std::isfinite(big)) {
    s[0] = s[1] = s[2] = 0;
    return;
  }
  const float x = s[0] / big, y = s[1] / big, z = s[2] / big;
  const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
  s[0] = x * inv, s[1] = y * inv, s[2] = z * inv;
}

// Area-weighted normals of the deformed welded mesh, recomputed only where a
// vertex can move: rest normals elsewhere, and for the corners of the dirty faces
// the baked sum of their static faces plus the dirty faces' products. Each sum is
// divided by its largest component before the length is taken, so the result is
// the same at any mesh scale (no underflow of |n|^2 at 1e-8, no overflow at 1e8).
void deformed_normals(const Asset* a, const float* positions, float* normals) {
  const uint32_t* to_vertex = a->render_map;
  const uint32_t* faces = a->render_faces;
  std::memcpy(normals, a->rest_normals, 3 * size_t(a->counts->vertex_count) * sizeof(float));
  const uint32_t nd = a->counts->dirty_vertex_count;
  for (uint32_t k = 0; k < nd; ++k) std::memcpy(normals + 3 * size_t(a->dirty_vertices[k]), a->dirty_static + 3 * size_t(k), 12);
  for (uint32_t d = 0; d < a->counts->dirty_face_count; ++d) {
    const uint32_t f = a->dirty_faces[d];
    const uint32_t v0 = to_vertex[faces[3 * f]], v1 = to_vertex[faces[3 * f + 1]], v2 = to_vertex[faces[3 * f + 2]];
    const float* p0 = positions + 3 * size_t(v0);
    const float* p1 = positions + 3 * size_t(v1);
    const float* p2 = positions + 3 * size_t(v2);
    const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const float c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const uint32_t corners[3] = {v0, v1, v2};
    for (uint32_t v : corners)
      for (int i = 0; i < 3; ++i) normals[3 * size_t(v) + i] += c[i];
  }
  for (uint32_t k = 0; k < nd; ++k) normalize_sum(normals + 3 * size_t(a->dirty_vertices[k]));
}

// Split normals (assets with a normal-group section): one area-weighted normal per
// group over the faces with a corner in it, so hard edges and flat faces stay so.
// As in deformed_normals, only the groups with a corner in a dirty face are
// recomputed: their baked static sum plus the dirty faces' products, each face
// added to the group of each of its three render corners.
void deformed_group_normals(const Asset* a, const float* positions, float* groups) {
  const uint32_t* to_vertex = a->render_map;
  const uint32_t* faces = a->render_faces;
  std::memcpy(groups, a->group_rest_normals, 3 * size_t(a->group_count) * sizeof(float));
  for (uint32_t k = 0; k < a->dirty_group_count; ++k) std::memcpy(groups + 3 * size_t(a->dirty_groups[k]), a->group_static + 3 * size_t(k), 12);
  for (uint32_t d = 0; d < a->counts->dirty_face_count; ++d) {
    const uint32_t* f = faces + 3 * size_t(a->dirty_faces[d]);
    const float* p0 = positions + 3 * size_t(to_vertex[f[0]]);
    const float* p1 = positions + 3 * size_t(to_vertex[f[1]]);
    const float* p2 = positions + 3 * size_t(to_vertex[f[2]]);
    const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const float c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (int corner = 0; corner < 3; ++corner) {
      float* g = groups + 3 * size_t(a->normal_group[f[corner]]);
      for (int i = 0; i < 3; ++i) g[i] += c[i];
    }
  }
  for (uint32_t k = 0; k < a->dirty_group_count; ++k) normalize_sum(groups + 3 * size_t(a->dirty_groups[k]));
}

// Where render vertex r's normal is: normals[3 * index[r]] (index: the normal
// groups, or the render map for welded normals).
struct NormalSource {
  const float* normals;
  const uint32_t* index;
};

// Scatter to every render vertex (welded vertices split at seams share a position).
void scatter(const Asset* a, const float* positions, const NormalSource& n, const VertexOutput& out) {
  const uint32_t* to_vertex = a->render_map;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t v = to_vertex[r];
    float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(out.positions) + r * out.position_stride);
    std::memcpy(p, positions + 3 * size_t(v), 3 * sizeof(float));
    if (out.normals)
      std::memcpy(reinterpret_cast<char*>(out.normals) + r * out.normal_stride, n.normals + 3 * size_t(n.index[r]), 3 * sizeof(float));
  }
}

// Posed tangents: the rest tangent rotated by its welded vertex's frame rotation,
// made orthogonal to the posed normal (Gram-Schmidt) and unit; w is kept. A
// tangent parallel to the normal (possible only under extreme deformation) falls
// back to the rotated tangent unprojected.
void posed_tangents(const Asset* a, const float* frames, const NormalSource& n, const VertexOutput& out) {
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const float* t = a->rest_tangents + 4 * size_t(r);
    const float* m = frames + 9 * size_t(a->render_map[r]);
    const float* nr = n.normals + 3 * size_t(n.index[r]);
    float x[3] = {m[0] * t[0] + m[1] * t[1] + m[2] * t[2], m[3] * t[0] + m[4] * t[1] + m[5] * t[2], m[6] * t[0] + m[7] * t[1] + m[8] * t[2]};
    const float d = nr[0] * x[0] + nr[1] * x[1] + nr[2] * x[2];
    const float y[3] = {x[0] - d * nr[0], x[1] - d * nr[1], x[2] - d * nr[2]};
    const float len2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    if (len2 > 1e-12f) {
      const float inv = 1.0f / std::sqrt(len2);
      for (int i = 0; i < 3; ++i) x[i] = y[i] * inv;
    }
    float* o = reinterpret_cast<float*>(reinterpret_cast<char*>(out.tangents) + r * out.tangent_stride);
    o[0] = x[0], o[1] = x[1], o[2] = x[2], o[3] = t[3];
  }
}

// A ROI whose handles are all exactly at rest (A = I, t = 0, no rotation vector)
// has the rest pose as its exact solution in every mode: the displacement system's
// right-hand side is zero, and so is every refinement step's (the rest pose is the
// ARAP energy's minimum). Its vertices keep the rest positions copied at the start,
// so an idle ROI costs nothing but that copy (and its dirty normals).
bool roi_at_rest(const PoseJob& job, const format::RoiRecord& roi) {
  for (uint32_t j = 0; j < roi.handle_count; ++j) {
    const HandleTransform& h = job.handles[roi.handle_begin + j];
    for (int i = 0; i < 3; ++i)
      if (h.translation[i] != 0.0f) return false;
    if (h.position_only) continue;  // linear and rotation_vector are ignored
    for (int i = 0; i < 9; ++i)
      if (h.linear[i] != (i % 4 == 0 ? 1.0f : 0.0f)) return false;
    if (h.has_rotation_vector)
      for (float w : h.rotation_vector)
        if (w != 0.0f) return false;
  }
  return true;
}

// Everything is computed in the workspace; the outputs are written only by the
// final scatter, after every ROI's solve passed the guard.
template <class T>
Status run_typed(const PoseJob& job, const Layout& layout, bool normalize) {
  const Asset* a = job.asset;
  uint8_t* ws = static_cast<uint8_t*>(job.workspace);
  float* positions = reinterpret_cast<float*>(ws + layout.positions);
  float* normals = reinterpret_cast<float*>(ws + layout.normals);
  std::memcpy(positions, a->rest_positions_f32, 3 * size_t(a->counts->vertex_count) * sizeof(float));
  float* frames = job.output.tangents ? reinterpret_cast<float*>(ws + layout.frames) : nullptr;
  if (frames)  // identity for every vertex a solve does not move
    for (uint32_t v = 0; v < a->counts->vertex_count; ++v)
      for (int i = 0; i < 9; ++i) frames[9 * size_t(v) + i] = i % 4 == 0 ? 1.0f : 0.0f;
  prepare_handles<T>(job, reinterpret_cast<HandleFrame<T>*>(ws + layout.handles));
  for (uint32_t r = 0; r < a->counts->roi_count; ++r) {
    if (roi_at_rest(job, a->rois[r])) continue;
    const Status st = solve_roi<T>(job, r, layout, normalize, positions, frames);
    if (st != Status::ok) return st;
  }
  NormalSource source{normals, a->render_map};
  if (job.output.normals || frames) {
    if (a->group_count) {
      source = {reinterpret_cast<float*>(ws + layout.group_normals), a->normal_group};
      deformed_group_normals(a, positions, reinterpret_cast<float*>(ws + layout.group_normals));
    } else {
      deformed_normals(a, positions, normals);
    }
  }
  scatter(a, positions, source, job.output);
  if (frames) posed_tangents(a, frames, source, job.output);
  return Status::ok;
}

}  // namespace

size_t pose_workspace_size(const Asset* asset) { return asset ? layout_for(asset).total : 0; }

Status PoseJob::validate() const {
  if (!asset || !workspace || !output.positions) return Status::invalid_argument;
  if (handle_count != asset->counts->handle_count || (handle_count && !handles)) return Status::invalid_argument;
  if (blend != Blend::linear && blend != Blend::rotation) return Status::invalid_argument;
  if (normalize != Normalize::automatic && normalize != Normalize::never && normalize != Normalize::always)
    return Status::invalid_argument;
  if (iterations > kMaxIterations) return Status::invalid_argument;
  if (reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment) return Status::invalid_argument;
  if (workspace_size < layout_for(asset).total) return Status::workspace_too_small;
  if (output.vertex_count < asset->counts->render_vertex_count) return Status::output_too_small;
  if (output.position_stride < 3 * sizeof(float) || (output.normals && output.normal_stride < 3 * sizeof(float)))
    return Status::invalid_argument;
  if (output.tangents && (!asset->rest_tangents || output.tangent_stride < 4 * sizeof(float))) return Status::invalid_argument;
  for (size_t k = 0; k < handle_count; ++k)
    if (handles[k].has_rotation_vector > 1 || handles[k].position_only > 1) return Status::invalid_argument;
  for (size_t k = 0; k < handle_count; ++k) {
    const Status s = check_transform(handles[k]);
    if (s != Status::ok) return s;
  }
  return Status::ok;
}

Status PoseJob::run() const {
  const Status s = validate();
  if (s != Status::ok) return s;
  bool normalize_frames = normalize == Normalize::always;
  if (normalize == Normalize::automatic && blend == Blend::linear) {
    // The paper normalizes rigid edits only: scale and shear must survive.
    normalize_frames = true;
    for (size_t k = 0; k < handle_count; ++k) normalize_frames = normalize_frames && is_rotation(handles[k]);
  }
  const Layout layout = layout_for(asset);
  return asset->is_double ? run_typed<double>(*this, layout, normalize_frames) : run_typed<float>(*this, layout, normalize_frames);
}

}  // namespace lrc
