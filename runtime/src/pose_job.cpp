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
// The frame's kernels (blend, right-hand sides, substitution, gather, normals, the
// refinement's covariances) live in their own headers, each with its scalar and
// SIMD forms (docs/runtime.md, "SIMD: where it lives"); this file is the job.
#include "arap_refine.hpp"
#include "asset_impl.hpp"
#include "authored_normal_kernel.hpp"
#include "blend_kernel.hpp"
#include "cholesky_solve.hpp"
#include "gather_kernel.hpp"
#include "mat3.hpp"
#include "normal_sums.hpp"
#include "rhs_compact_kernel.hpp"
#include "rhs_kernel.hpp"
#include "solve_guard.hpp"
#include "twist_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lrc {

static_assert(kMaxAcceleration == detail::kMaxAndersonDepth, "one bound on the history");

namespace {

using detail::Mat3;
using detail::normalize_sums4;

constexpr size_t align64(size_t v) { return (v + 63) / 64 * 64; }

// Lanes per vertex in the solve vector: float rows are padded to 4 for the SIMD
// substitution (cholesky_solve4), double rows use the scalar 3-lane form.
template <class T>
constexpr int kLanes = sizeof(T) == 4 ? 4 : 3;

// Per-handle data derived once per frame.
template <class T>
struct HandleFrame {
  Mat3<T> a;           // the frame transform of the handle's vertices (A, or exp(w) S in rotation mode)
  Mat3<T> delta;       // linear: A - I; rotation: S - I (stretch)
  T w[3];              // rotation vector (rotation mode)
  bool has_axis;       // linear mode, A a rotation: its axis and angle below are set
  T angle;             // rotation angle of A in [0, pi]
  Mat3<T> axis_outer;  // n n^T for A's unit axis n
  T pivot[3];
  T translation[3];
  T deviation2;  // |a - I|_F^2: the guard's frame deviation of every vertex of the handle
};

// The workspace (fixed per asset; pose_workspace_size()). Every ROI has its own
// slice of the solve scratch, so distinct ROIs of one instance can be solved at the
// same time (PoseJob::solve_roi), and its displacements stay there until finish():
//   frame     the frame record: a begin() mark, the normalization decision and one
//             state word per ROI (pending, idle, or the Status its solve returned);
//   handles   HandleFrame per handle, refine: RefineHandle per handle (a ROI's
//             handles are its own range);
//   x         per ROI: displacements, kLanes<T> per region vertex (kept to finish());
//   m         per ROI: frame transforms M, 9 per region vertex (dead after its solve),
//             or the compact path's two coefficients per vertex (FrameCoef below).
// finish() needs the welded positions (12 bytes per vertex) and normals (16: x, y,
// z, 0, so that the face loop adds a face's product with one vector add per corner)
// only after every solve, so they alias `m`, which is sized to hold them when the
// ROIs cover at least 28/36 of the mesh. Float assets: 16 + 36 = 52 bytes per
// region vertex (the float positions and normals fit in the 36), plus the frame
// record and the per-handle data.
struct Layout {
  size_t frame, handles, refine, x, m, positions, normals, group_normals, frames, fans, total;
  size_t twist_slots;  // assets with twist fields: u32[vertex_count] of finish()'s scratch (twist_kernel.hpp)
};

struct FrameRecord {
  uint32_t mark;       // kFrameMark between begin() and a successful finish()
  uint32_t normalize;  // 0/1: the frames are polar-normalized this frame
};                     // then per ROI: a state word, its refinement iterations this frame, its warm word
constexpr uint32_t kWarmMark =
    0x4c525741u;  // "LRWA": the ROI's x and RefineHandles are its last refined solution
constexpr uint32_t kFrameMark = 0x4c524346u;   // "LRCF"
constexpr uint32_t kRoiPending = 0xfffffffeu;  // begin() ran, solve_roi() did not yet
constexpr uint32_t kRoiIdle = 0xfffffffdu;     // solved: all handles at rest, the rest pose stands
constexpr uint32_t kRoiBusy = 0xfffffffcu;     // inside solve_roi_batch()

size_t scalar_bytes(const Asset* a) { return a->is_double ? 8 : 4; }
size_t x_slice_bytes(const Asset* a, uint32_t r) {
  return align64(size_t(a->is_double ? kLanes<double> : kLanes<float>) * scalar_bytes(a) *
                 a->rois[r].vertex_count);
}
size_t m_slice_bytes(const Asset* a, uint32_t r) {
  return align64(9 * scalar_bytes(a) * a->rois[r].vertex_count);
}
// Weighted bakes with CFAN: per ROI, 9 scalars per constrained vertex (the free
// edges' part of its fan covariance, arap_refine.hpp).
size_t fan_slice_bytes(const Asset* a, uint32_t r) {
  return a->constrained_fans
             ? align64(9 * scalar_bytes(a) * (a->rois[r].vertex_count - a->rois[r].free_count))
             : 0;
}

Layout layout_for(const Asset* a) {
  const size_t n = a->counts->vertex_count, nh = a->counts->handle_count, nr = a->counts->roi_count;
  const size_t handle_bytes = a->is_double ? sizeof(HandleFrame<double>) : sizeof(HandleFrame<float>);
  const size_t refine_bytes =
      a->is_double ? sizeof(detail::RefineHandle<double>) : sizeof(detail::RefineHandle<float>);
  size_t x_bytes = 0, m_bytes = 0;
  for (uint32_t r = 0; r < nr; ++r) x_bytes += x_slice_bytes(a, r), m_bytes += m_slice_bytes(a, r);
  Layout l;
  l.frame = 0;
  l.handles = l.frame + align64(sizeof(FrameRecord) + 3 * nr * sizeof(uint32_t));
  l.refine = l.handles + align64(nh * handle_bytes);
  l.x = l.refine + align64(nh * refine_bytes);
  l.m = l.x + x_bytes;
  l.positions = l.m;
  l.normals = l.positions + align64((3 * n + 1) * sizeof(float));  // + the face loops' padding float
  l.total = l.m + std::max(m_bytes, l.normals - l.positions + align64(4 * n * sizeof(float)));
  // Split normals (one per normal group) and the frames (a rotation per welded
  // vertex, written by the solves, read by finish() for the tangents and the
  // authored normals) live after the rest.
  l.group_normals = l.total;
  l.frames = l.group_normals + align64(4 * size_t(a->group_count) * sizeof(float));  // x, y, z, 0 per group
  l.fans = l.frames + (a->rest_tangents || a->authored_normals ? align64(9 * n * sizeof(float)) : 0);
  l.total = l.fans;
  for (uint32_t r = 0; r < nr; ++r) l.total += fan_slice_bytes(a, r);
  l.twist_slots = l.total;
  if (a->twist) l.total += align64(n * sizeof(uint32_t));
  return l;
}

// ROI r's slices of x and m.
struct RoiSlices {
  size_t x, m, fans;
};
RoiSlices slices_for(const Asset* a, const Layout& l, uint32_t roi) {
  RoiSlices s{l.x, l.m, l.fans};
  for (uint32_t r = 0; r < roi; ++r)
    s.x += x_slice_bytes(a, r), s.m += m_slice_bytes(a, r), s.fans += fan_slice_bytes(a, r);
  return s;
}

// PoseJob::acceleration = depth: per ROI a slice after the whole plain layout
// (arap_refine.hpp's AndersonHistory): 2 depth + 3 rows of kLanes per free vertex,
// then the state a rejected mix restores, the frame transforms of every ROI vertex
// and a rotation per handle.
size_t accel_rows_bytes(const Asset* a, uint32_t r, uint32_t depth) {
  return align64((2 * size_t(depth) + 3) * (a->is_double ? kLanes<double> : kLanes<float>)*scalar_bytes(a) *
                 a->rois[r].free_count);
}
size_t accel_slice_bytes(const Asset* a, uint32_t r, uint32_t depth) {
  if (!depth) return 0;
  return accel_rows_bytes(a, r, depth) + align64(9 * scalar_bytes(a) * a->rois[r].vertex_count) +
         align64(9 * scalar_bytes(a) * a->rois[r].handle_count) +
         align64((depth + 1) * depth * sizeof(double));
}
// The workspace a job needs: the plain layout, and the acceleration's slices.
size_t workspace_needed(const Asset* a, uint32_t depth) {
  size_t total = layout_for(a).total;
  for (uint32_t r = 0; depth && r < a->counts->roi_count; ++r) total += accel_slice_bytes(a, r, depth);
  return total;
}

FrameRecord* frame_record(const PoseJob& job) { return static_cast<FrameRecord*>(job.workspace); }
uint32_t* roi_states(const PoseJob& job) {
  return reinterpret_cast<uint32_t*>(static_cast<uint8_t*>(job.workspace) + sizeof(FrameRecord));
}
uint32_t* roi_iterations(const PoseJob& job) { return roi_states(job) + job.asset->counts->roi_count; }
// Per ROI: kWarmMark once a solve refined it successfully, cleared when a solve of it
// starts (begin() leaves it: it carries across frames, PoseJob::warm_start).
uint32_t* roi_warm(const PoseJob& job) { return roi_states(job) + 2 * size_t(job.asset->counts->roi_count); }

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
  return {roi.free_count,
          roi.vertex_count,
          roi.handle_begin,
          roi.handle_count,
          a->region_map + roi.region_begin,
          a->constraint_source + roi.constraint_begin,
          a->adjacency_begin + roi.free_begin + roi_index,
          a->adjacency + roi.adjacency_begin,
          a->edge_weights ? static_cast<const T*>(a->edge_weights) + roi.adjacency_begin : nullptr,
          static_cast<const T*>(a->rest_positions),
          static_cast<const T*>(a->rest_edges) + 3 * roi.adjacency_begin,
          a->constrained_fans ? static_cast<const T*>(a->constrained_fans) + 6 * size_t(roi.constraint_begin)
                              : nullptr,
          nullptr};
}

template <class T>
Mat3<double> swing_of(const Asset* a, const format::HandleRecord& rec, const HandleTransform& h) {
  T c[3];
  if (!detail::fixed_centroid(roi_view<T>(a, rec.roi), c)) return Mat3<double>::identity();
  const double centroid[3] = {c[0], c[1], c[2]},
               t[3] = {h.translation[0], h.translation[1], h.translation[2]};
  return detail::initial_swing(centroid, rec.pivot, t);
}

// A position-only handle's transform for the LRC solve: its linear part is the
// swing of the fixed boundary's centroid-to-pivot direction onto the target's
// (arap_refine.hpp), a rotation, so the one-shot result bends towards the target.
HandleTransform position_only_transform(const Asset* a, uint32_t k, const HandleTransform& h) {
  HandleTransform out = h;
  out.has_rotation_vector = 0;
  const Mat3<double> r =
      a->is_double ? swing_of<double>(a, a->handles[k], h) : swing_of<float>(a, a->handles[k], h);
  for (int i = 0; i < 9; ++i) out.linear[i] = float(r.m[i]);
  return out;
}

template <class T>
void prepare_handles(const PoseJob& job, uint32_t first, uint32_t end, HandleFrame<T>* out) {
  const Asset* a = job.asset;
  for (uint32_t k = first; k < end; ++k) {
    const HandleTransform h =
        job.handles[k].position_only ? position_only_transform(a, k, job.handles[k]) : job.handles[k];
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
      f.deviation2 = detail::frame_deviation2(f.a);
      f.w[0] = f.w[1] = f.w[2] = 0;
      if (is_rotation(h)) {
        Mat3<double> r = m;
        detail::polar_rotation(r);  // exact rotation before taking its log
        double w[3];
        detail::rotation_to_vector(r, w);
        const double angle = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        const double n[3] = {angle > 0 ? w[0] / angle : 1.0, angle > 0 ? w[1] / angle : 0.0,
                             angle > 0 ? w[2] / angle : 0.0};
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
    f.deviation2 = detail::frame_deviation2(f.a);
    for (int i = 0; i < 3; ++i) f.w[i] = T(w[i]);
  }
}

// One ROI's slice of the asset and of the workspace, for the solve's stages.
template <class T>
struct RoiSolve {
  const format::RoiRecord& roi;
  uint32_t index, nf, nv, nh;
  const uint32_t* map;       // ROI-local -> welded vertex
  const uint32_t* source;    // per constrained vertex: kNoHandle or handle index
  const T* rest;             // welded rest positions
  const T* weights;          // free_count x handle_count
  const HandleFrame<T>* hf;  // this ROI's handles
  const uint32_t* adj_begin;
  const uint32_t* adj;
  const T* edge_w;      // parallel to adj; null: uniform weights
  const T* rest_edges;  // parallel to adj: x_j_rest - x_k_rest, 3 each
  T edge2;              // the longest of them, squared (Asset::roi_edge2)
  Mat3<T>* m;           // per ROI-local vertex: frame transform M
  T* x;                 // per ROI-local vertex: displacement from rest (kLanes<T> lanes)

  RoiSolve(const PoseJob& job, uint32_t r, const Layout& layout, const RoiSlices& slices)
      : roi(job.asset->rois[r]),
        index(r),
        nf(roi.free_count),
        nv(roi.vertex_count),
        nh(roi.handle_count),
        map(job.asset->region_map + roi.region_begin),
        source(job.asset->constraint_source + roi.constraint_begin),
        rest(static_cast<const T*>(job.asset->rest_positions)),
        weights(static_cast<const T*>(job.asset->weights) + roi.weight_begin),
        hf(reinterpret_cast<const HandleFrame<T>*>(static_cast<uint8_t*>(job.workspace) + layout.handles) +
           roi.handle_begin),
        adj_begin(job.asset->adjacency_begin + roi.free_begin + r),
        adj(job.asset->adjacency + roi.adjacency_begin),
        edge_w(job.asset->edge_weights ? static_cast<const T*>(job.asset->edge_weights) + roi.adjacency_begin
                                       : nullptr),
        rest_edges(static_cast<const T*>(job.asset->rest_edges) + 3 * roi.adjacency_begin),
        edge2(static_cast<const T*>(job.asset->roi_edge2)[r]),
        m(reinterpret_cast<Mat3<T>*>(static_cast<uint8_t*>(job.workspace) + slices.m)),
        x(reinterpret_cast<T*>(static_cast<uint8_t*>(job.workspace) + slices.x)) {}
};

// What the per-frame guard needs (squared): the largest handle displacement D,
// edge length h and frame deviation sigma = max |M_i - I|_F over the ROI.
template <class T>
struct GuardInputs {
  T displacement2 = 0, edge2 = 0, deviation2 = 0;
};

// Constrained vertices: the fixed boundary keeps its rest frame and position,
// handle vertices follow x = A (x_rest - p) + p + t with frames A F_rest.
// Frames: write M (A or I) for each constrained vertex; without, only the
// displacements and the guard's inputs (the compact path below keeps its own table).
template <class T>
void constrain(const RoiSolve<T>& s, GuardInputs<T>& g, bool frames = true) {
  for (uint32_t k = s.nf; k < s.nv; ++k) {
    const T* xr = s.rest + 3 * size_t(s.map[k]);
    const uint32_t src = s.source[k - s.nf];
    T* xk = s.x + kLanes<T> * size_t(k);
    if (kLanes<T> == 4) xk[kLanes<T> - 1] = 0;
    if (src == format::kNoHandle) {
      if (frames) s.m[k] = Mat3<T>::identity();
      for (int i = 0; i < 3; ++i) xk[i] = 0;
      continue;
    }
    const HandleFrame<T>& h = s.hf[src - s.roi.handle_begin];
    const Mat3<T>& A = h.a;  // in rotation mode too: exp(w) S equals A for the handle itself
    if (frames) s.m[k] = A;
    const T d[3] = {xr[0] - h.pivot[0], xr[1] - h.pivot[1], xr[2] - h.pivot[2]};
    for (int i = 0; i < 3; ++i)  // displacement of A (x_rest - p) + p + t from x_rest
      xk[i] = A(i, 0) * d[0] + A(i, 1) * d[1] + A(i, 2) * d[2] - d[i] + h.translation[i];
    g.displacement2 = std::max(g.displacement2, xk[0] * xk[0] + xk[1] * xk[1] + xk[2] * xk[2]);
    g.deviation2 = std::max(g.deviation2, h.deviation2);
  }
}

// The constrained vertices' frames alone (as constrain() writes them).
template <class T>
void constrained_frames(const RoiSolve<T>& s) {
  for (uint32_t k = s.nf; k < s.nv; ++k) {
    const uint32_t src = s.source[k - s.nf];
    s.m[k] = src == format::kNoHandle ? Mat3<T>::identity() : s.hf[src - s.roi.handle_begin].a;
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
  const bool rotation = job.blend != Blend::linear;
  if constexpr (sizeof(T) == 4)
    detail::blend_frames(s.weights, s.nf, s.nh, s.hf, rotation, normalize, s.m);
  else
    detail::blend_frames_scalar(s.weights, 0, s.nf, s.nh, s.hf, rotation, normalize, s.m);
}

// Right-hand side of L_ff x_f = b / 2 (the factor is of L, the matrix of Eq. 5 is 2L),
// written for the displacement x - x_rest: the rest pose satisfies the system with
// M = I, so subtracting it leaves b_i = -sum_j (M_i + M_j - 2I) e_ij + 2 sum_c d_c.
// Float round-off then scales with the deformation, not with the coordinates, and
// the identity edit is exact. -(M_k + M_j - 2I) e_kj is split into
// -(M_k - I) sum_j e_kj - sum_j (M_j - I) e_kj: one 3x3 product per vertex, not per edge.
// With edge weights (EWGT) every edge term is scaled by w_kj (the factor is of the
// weighted L_ff): b_k = -sum_j w_kj (M_k + M_j - 2I) e_kj + 2 sum_c w_kc d_c.
// The guard's edge length is the ROI's longest free-vertex rest edge, a constant
// the loader derives (Asset::roi_edge2, from the same rest-edge table and the same
// arithmetic as the per-edge maximum it replaces, so the guard changes no bit).
template <class T>
void rhs(const RoiSolve<T>& s, GuardInputs<T>& g) {
  g.edge2 = std::max(g.edge2, s.edge2);
  const detail::FrameRhs<T> rows{s.nf, s.adj_begin, s.adj, s.edge_w, s.rest_edges, s.m, s.x};
  if constexpr (kLanes<T> == 4)
    g.deviation2 = detail::rhs_frames4(rows, g.deviation2);
  else
    g.deviation2 = detail::rhs_frames_scalar<T, kLanes<T>>(rows, g.deviation2);
}

// One handle in linear mode (the bench's and a rig's common case; normalized only
// when its A is a rotation, the closed form of blend()): every frame transform of
// the ROI is M_i = I + a_i P + b_i D with P = I - n n^T (n: A's axis) and D = A - I,
// two scalars per vertex. Normalized, blend()'s M = n n^T + (I + w D - n n^T) / rho
// gives a = 1/rho - 1, b = w/rho (a = 0, b = w where rho <= 1e-6, as blend()); raw,
// a = 0, b = w; a handle vertex has (0, 1), a fixed one (0, 0). The right-hand side
// then gathers 2 scalars per neighbour instead of M_j's 9:
//   sum_j (M_k + M_j - 2I) e_kj = P sum_j (a_k + a_j) e_kj + D sum_j (b_k + b_j) e_kj.
// Raw, those sums are rest-only, and rhs_linear() reads them from the loader instead
// (no table then); the table and rhs_compact() serve the normalized case.
// The same M as blend() up to rounding (the bits differ, within float tolerance);
// where the refinement or the tangents need M itself, blend() writes it after the
// substitution (roi_after_substitution).
template <class T>
struct FrameCoef {
  T a, b;
};

template <class T>
bool compact_frames(const PoseJob& job, const RoiSolve<T>& s, bool normalize) {
  return job.blend == Blend::linear && s.nh == 1 && (!normalize || s.hf[0].has_axis);
}

// The table lives in the ROI's m slice (8 or 16 bytes of its 36 or 72 per vertex).
template <class T>
FrameCoef<T>* frame_coefs(const RoiSolve<T>& s) {
  return reinterpret_cast<FrameCoef<T>*>(s.m);
}

template <class T>
struct CompactBasis {
  T p[9], d[9];  // P = I - n n^T (identity when raw: unused, a = 0), D = A - I
  T pp, pd, dd;  // <P, P>, <P, D>, <D, D> (Frobenius): |a P + b D|^2 for the guard
};

template <class T>
CompactBasis<T> compact_basis(const RoiSolve<T>& s, bool normalize) {
  const HandleFrame<T>& h = s.hf[0];
  CompactBasis<T> c;
  c.pp = c.pd = c.dd = 0;
  for (int i = 0; i < 9; ++i) {
    c.p[i] = normalize ? (i % 4 == 0 ? T(1) : T(0)) - h.axis_outer.m[i] : T(0);
    c.d[i] = h.delta.m[i];
    c.pp += c.p[i] * c.p[i], c.pd += c.p[i] * c.d[i], c.dd += c.d[i] * c.d[i];
  }
  return c;
}

// The normalized coefficient table for every ROI vertex, and the guard's frame deviation.
template <class T>
void blend_compact(const RoiSolve<T>& s, const CompactBasis<T>& basis, GuardInputs<T>& g) {
  FrameCoef<T>* coef = frame_coefs(s);
  T dev = g.deviation2;
  const HandleFrame<T>& h = s.hf[0];
  const T c = std::cos(h.angle), sn = std::sin(h.angle);
  T* ab = &coef->a;  // (a, b) per vertex
  if constexpr (sizeof(T) == 4)
    dev = detail::compact_coefs(s.weights, s.nf, c, sn, basis.pp, basis.pd, basis.dd, ab, dev);
  else
    dev = detail::compact_coefs_scalar(s.weights, 0, s.nf, c, sn, basis.pp, basis.pd, basis.dd, ab, dev);
  for (uint32_t k = s.nf; k < s.nv; ++k)
    coef[k] = {T(0), s.source[k - s.nf] == format::kNoHandle ? T(0) : T(1)};
  g.deviation2 = dev;  // the constrained vertices' deviations (|D|^2 or 0) came from constrain()
}

template <class T>
void rhs_compact(const Asset* a, const RoiSolve<T>& s, const CompactBasis<T>& c, GuardInputs<T>& g) {
  g.edge2 = std::max(g.edge2, s.edge2);
  detail::CompactRhs<T> rows{s.nf, s.adj_begin, s.adj, s.edge_w, s.rest_edges, &frame_coefs(s)->a,
                             {},   {},          s.x};
  std::copy(c.p, c.p + 9, rows.p);
  std::copy(c.d, c.d + 9, rows.d);
  if constexpr (kLanes<T> == 4)
    a->rhs_compact4(rows);  // rhs_compact_kernel.hpp's build for this CPU
  else
    detail::rhs_compact_scalar<T, kLanes<T>>(rows);
}

// One handle, linear, not normalized: every frame transform is M_i = I + b_i D with
// b the handle's weights (a = 0 in the compact table), so rhs_compact's neighbour
// sums v_k are rest-only: the loader's linear_edge_sums (derived_tables.cpp) holds them.
// The frame reads v_k and walks only the rows that have a constrained neighbour:
//   x_k = 1/2 (c_k - D v_k),  c_k = sum_{j fixed or handle} 2 w_kj x_j.
// The same bits as rhs_compact: there u = +0 (each of its terms is +0 times an edge),
// so P u put only +0 ahead of D v in t, which can turn t = -0 into +0 and nothing
// else; and c_k - t is then the same, since c_k is a sum that starts at +0 and so is
// never -0.
// The guard's frame deviation is blend_compact's raw one, max w^2 <D, D>.
template <class T>
void rhs_linear(const Asset* a, const RoiSolve<T>& s, const CompactBasis<T>& c, GuardInputs<T>& g) {
  g.edge2 = std::max(g.edge2, s.edge2);
  T dev = g.deviation2;
  for (uint32_t k = 0; k < s.nf; ++k) dev = std::max(dev, s.weights[k] * s.weights[k] * c.dd);
  g.deviation2 = dev;
  detail::LinearRhs<T> rows{s.nf,
                            s.adj_begin,
                            s.adj,
                            s.edge_w,
                            static_cast<const T*>(a->linear_edge_sums) + 4 * size_t(s.roi.free_begin),
                            {},
                            s.x};
  std::copy(c.d, c.d + 9, rows.d);
  if constexpr (kLanes<T> == 4)
    detail::rhs_linear4(rows);
  else
    detail::rhs_linear_scalar<T, kLanes<T>>(rows);
}

// Forward and back substitution with the ROI's Cholesky factor L L^T = L_ff, by the
// loader's supernode partition.
template <class T>
void substitute(const Asset* a, const RoiSolve<T>& s) {
  const uint32_t* col = a->factor_columns + s.roi.free_begin + s.index;
  const uint32_t* row = a->factor_rows + s.roi.factor_begin;
  const T* val = static_cast<const T*>(a->factor_values) + s.roi.factor_begin;
  const uint32_t* first = a->supernode_first + s.roi.free_begin + s.index;
  if constexpr (kLanes<T> == 4)
    a->solve4(col, row, val, first, a->supernode_count[s.index],
              s.x);  // cholesky_solve4_supernodal, built for this CPU
  else
    detail::cholesky_solve3_supernodal(col, row, val, first, a->supernode_count[s.index], s.x);
}

// With edge weights the guard's energy argument (solve_guard.hpp) carries a factor
// w_max / w_min under its square root: bounded by the loader's spread limit.
template <class T>
bool solution_plausible(const RoiSolve<T>& s, const GuardInputs<T>& g) {
  const uint64_t entries = s.adj_begin[s.nf];
  const uint64_t effective = s.edge_w ? entries * uint64_t(format::kMaxEdgeWeightSpread) : entries;
  return detail::displacements_plausible(s.x, kLanes<T>, s.nf, effective, double(g.displacement2),
                                         double(g.edge2), double(g.deviation2));
}

constexpr int kWarmFits = 3;  // local steps of a warm start's first iteration

// The global step of a refinement iteration: the position-only handles placed
// again, the guard's constrained inputs (as constrain() takes them), the
// right-hand side with M := R and the substitution; false when the guard rejects.
template <class T>
bool refine_solve(const PoseJob& job, const RoiSolve<T>& s, const detail::RoiView<T>& view,
                  const detail::RefineHandle<T>* rh, bool any_position_only) {
  GuardInputs<T> g;
  if (any_position_only) detail::place_constrained<T, kLanes<T>>(view, rh, s.m, s.x, true);
  for (uint32_t k = s.nf; k < s.nv; ++k) {
    const T* xk = s.x + kLanes<T> * size_t(k);
    g.displacement2 = std::max(g.displacement2, xk[0] * xk[0] + xk[1] * xk[1] + xk[2] * xk[2]);
    g.deviation2 = std::max(g.deviation2, detail::frame_deviation2(s.m[k]));
  }
  rhs(s, g);
  substitute(job.asset, s);
  return solution_plausible(s, g);
}

// ROI s's slice of the acceleration (accel_slice_bytes): its history, and the
// frame transforms and handle rotations a rejected mix restores.
template <class T>
struct AccelSlice {
  detail::AndersonHistory<T> history;
  Mat3<T>* m;
  Mat3<T>* handles;
};
template <class T>
AccelSlice<T> accel_slice(const PoseJob& job, const Layout& layout, const RoiSolve<T>& s) {
  size_t at = layout.total;  // workspace_needed(): the slices follow the plain layout
  for (uint32_t r = 0; r < s.index; ++r) at += accel_slice_bytes(job.asset, r, job.acceleration);
  uint8_t* base = static_cast<uint8_t*>(job.workspace) + at;
  const size_t n = kLanes<T> * size_t(s.nf);
  T* rows = reinterpret_cast<T*>(base);
  AccelSlice<T> a;
  const uint32_t depth = job.acceleration;
  a.history = {rows,
               rows + n * depth,
               rows + 2 * n * depth,
               rows + (2 * depth + 1) * n,
               rows + (2 * depth + 2) * n,
               nullptr,
               nullptr,
               n,
               depth,
               0,
               0,
               false};
  a.m = reinterpret_cast<Mat3<T>*>(base + accel_rows_bytes(job.asset, s.index, depth));
  a.handles = reinterpret_cast<Mat3<T>*>(reinterpret_cast<uint8_t*>(a.m) + align64(sizeof(Mat3<T>) * s.nv));
  a.history.gram =
      reinterpret_cast<double*>(reinterpret_cast<uint8_t*>(a.handles) + align64(sizeof(Mat3<T>) * s.nh));
  a.history.dot_f = a.history.gram + depth * depth;
  return a;
}

// The local step of the accelerated refinement (omega = 1, the plain alternation,
// which is what Anderson mixing extrapolates: on the over-relaxed one a numpy
// study of the armadillo pull saw the safeguard refuse every mix). Returns the free
// vertices' ARAP energy at the current positions and the rotations just fitted to
// them (local_step_impl's gain): the energy of the positions themselves, which a mix
// must lower. The energy at the rotations that gave the positions (the plain stop's)
// is no test for a mix: the plain iterate minimizes it, so a mix is never below it.
template <class T>
double accelerated_local_step(const detail::RoiView<T>& view, detail::RefineHandle<T>* rh,
                              bool any_position_only, const RoiSolve<T>& s, bool warm_first) {
  double energy = 0, gain = 0;
  for (int f = 1; warm_first && f < kWarmFits; ++f)
    detail::local_step<T, kLanes<T>>(view, rh, any_position_only, s.m, s.x, T(1));
  detail::local_step<T, kLanes<T>>(view, rh, any_position_only, s.m, s.x, T(1), &energy, &gain);
  return energy - 2 * gain;
}

// The rotations a mixed iterate's local step starts from, saved (save) or put back.
template <class T>
void accel_state(const RoiSolve<T>& s, detail::RefineHandle<T>* rh, const AccelSlice<T>& a, bool save) {
  if (save) {
    std::copy(s.m, s.m + s.nv, a.m);
    for (uint32_t j = 0; j < s.nh; ++j) a.handles[j] = rh[j].a;
  } else {
    std::copy(a.m, a.m + s.nv, s.m);
    for (uint32_t j = 0; j < s.nh; ++j) rh[j].a = a.handles[j];
  }
}

// PoseJob::acceleration: Anderson acceleration of the plain alternation
// (arap_refine.hpp's anderson_mix), with the energy safeguard of Peng et al. 2018:
// the local step after a mix measures the mix's energy at the rotations fitted to
// it; where that is not below the last accepted energy, or (with a tolerance) below
// it by less than the tolerance, the mix is refused: the positions go back to the
// plain iterate it came from, the rotations to those that gave it, the history is
// cleared, and the local step runs again there (one extra local step). So the
// accepted energies do not rise, the tolerance stop is decided on a plain step, and
// a stop after k iterations leaves the positions a cap of k gives. No mix after the
// last iteration.
template <class T>
Status refine_accelerated(const PoseJob& job, const RoiSolve<T>& s, const Layout& layout,
                          const detail::RoiView<T>& view, detail::RefineHandle<T>* rh, bool any_position_only,
                          bool warm) {
  AccelSlice<T> a = accel_slice(job, layout, s);
  detail::AndersonHistory<T>& h = a.history;
  const bool converge = job.tolerance > 0;
  double accepted = 0;
  bool mixed = false;
  uint32_t& used = roi_iterations(job)[s.index];
  used = 0;
  for (uint32_t it = 0; it < job.iterations; ++it) {
    if (mixed) accel_state(s, rh, a, true);
    double energy = accelerated_local_step(view, rh, any_position_only, s, warm && it == 0);
    const bool small = converge && !(accepted - energy > double(job.tolerance) * accepted);
    if (mixed && (small || !(energy <= accepted))) {  // the mix is refused: back to the plain iterate
      std::copy(h.g_prev, h.g_prev + h.n, s.x);
      accel_state(s, rh, a, false);
      h.count = h.next = 0, h.primed = false;
      energy = accelerated_local_step(view, rh, any_position_only, s, false);
    }
    if (converge && it > 0 && !(accepted - energy > double(job.tolerance) * accepted)) break;
    accepted = energy;
    std::copy(s.x, s.x + h.n, h.x_in);
    if (!refine_solve(job, s, view, rh, any_position_only)) return Status::unstable_solve;
    used = it + 1;
    mixed = it + 1 < job.iterations && detail::anderson_mix(h, s.x);
  }
  if (used > 0) roi_warm(job)[s.index] = kWarmMark;
  return Status::ok;
}

// As-rigid-as-possible refinement from the LRC solution (lrc-math.md §4c): each
// iteration fits the free vertices' rotations (and position-only handles') to the
// current solution (arap_refine.hpp: one Newton step each, over-relaxed by
// kOverRelaxation, which over-relaxes the position update), places the position-only
// handles again, then the same right-hand side and substitution with M := R, and the
// same guard. With a tolerance, the local step also measures the energy that the last
// solve reached, and the refinement stops there when it fell by less than tolerance
// times the one before (PoseJob::tolerance); the count of completed iterations goes
// to the workspace (PoseJob::iterations_used). With PoseJob::acceleration, the
// accelerated iteration instead (refine_accelerated).
// Warm (PoseJob::warm_start): s.x holds the last refined solution, whose constrained
// vertices are placed again here, and a position-only handle keeps its fitted rotation.
template <class T>
Status refine_roi(const PoseJob& job, const RoiSolve<T>& s, const Layout& layout, bool normalize,
                  bool warm = false) {
  detail::RefineHandle<T>* rh =
      reinterpret_cast<detail::RefineHandle<T>*>(static_cast<uint8_t*>(job.workspace) + layout.refine) +
      s.roi.handle_begin;
  bool any_position_only = false;
  for (uint32_t j = 0; j < s.nh; ++j) {
    const bool position_only = job.handles[s.roi.handle_begin + j].position_only != 0;
    if (!(warm && position_only && rh[j].position_only)) rh[j].a = s.hf[j].a;
    for (int i = 0; i < 3; ++i)
      rh[j].pivot[i] = s.hf[j].pivot[i], rh[j].translation[i] = s.hf[j].translation[i];
    rh[j].position_only = job.handles[s.roi.handle_begin + j].position_only != 0;
    any_position_only = any_position_only || rh[j].position_only;
  }
  detail::RoiView<T> view = roi_view<T>(job.asset, s.index);
  if (view.fans)
    view.fan_scratch = reinterpret_cast<T*>(static_cast<uint8_t*>(job.workspace) +
                                            slices_for(job.asset, layout, s.index).fans);
  detail::start_rotations<T>(view, normalize, s.m);
  if (warm) detail::place_constrained<T, kLanes<T>>(view, rh, s.m, s.x, false);
  if (job.acceleration) return refine_accelerated(job, s, layout, view, rh, any_position_only, warm);
  const T omega = T(detail::kOverRelaxation);
  const bool converge = job.tolerance > 0;
  double previous = 0;
  uint32_t& used = roi_iterations(job)[s.index];
  used = 0;
  for (uint32_t it = 0; it < job.iterations; ++it) {
    double energy = 0;
    detail::local_step<T, kLanes<T>>(view, rh, any_position_only, s.m, s.x, warm && it == 0 ? T(1) : omega,
                                     converge ? &energy : nullptr);
    // Warm: the rotations start from this frame's blend, not from the ones that gave
    // s.x, so the first update is not over-relaxed (that extrapolates from the
    // rotations' own solution, kOverRelaxation's comment) and the fit gets more steps.
    for (int f = 1; warm && it == 0 && f < kWarmFits; ++f)
      detail::local_step<T, kLanes<T>>(view, rh, any_position_only, s.m, s.x, T(1));
    if (converge && it > 0 && !(previous - energy > double(job.tolerance) * previous))
      break;  // converged, or it rose (or NaN)
    previous = energy;
    if (!refine_solve(job, s, view, rh, any_position_only)) return Status::unstable_solve;
    used = it + 1;
  }
  if (used > 0) roi_warm(job)[s.index] = kWarmMark;
  return Status::ok;
}

// Whether M^T M = I within 1e-5 entry by entry.
template <class T>
bool near_rotation(const Mat3<T>& m) {
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      const T d = m(0, i) * m(0, j) + m(1, i) * m(1, j) + m(2, i) * m(2, j) - (i == j ? T(1) : T(0));
      if (!(std::fabs(d) <= T(1e-5))) return false;
    }
  return true;
}

// The rotation of every movable vertex of the ROI (free: its solved frame
// transform M_i, or the refinement's rotation; handle: A), polar-normalized, for
// the tangents and authored normals. Fixed vertices keep the identity written
// before the solves. A handle's vertices mostly share one M (its A): the polar of
// the previous vertex's M is reused while M is bitwise the same (the same bits).
// `keep_near`: a free vertex's M that is a rotation within 1e-5 (Blend::rotation of
// rigid handles) is stored as it is, without the polar; only where the frames turn
// authored normals and no tangents (whose contract is the polar rotation), since
// posed_authored() corrects the normal's direction anyway.
template <class T>
void store_frames(const RoiSolve<T>& s, bool normalized, bool keep_near, float* frames) {
  Mat3<T> last_m, last_r;
  bool have_last = false;
  for (uint32_t k = 0; k < s.nv; ++k) {
    if (k >= s.nf && s.source[k - s.nf] == format::kNoHandle) continue;
    Mat3<T> r = s.m[k];
    if (k >= s.nf && have_last && std::memcmp(last_m.m, r.m, sizeof r.m) == 0) {
      r = last_r;
    } else if (k < s.nf && !normalized && keep_near && near_rotation(r)) {
      // r stands
    } else if (!normalized || k >= s.nf) {
      last_m = r;
      detail::polar_rotation(r);
      last_r = r;
      have_last = k >= s.nf;
    }
    float* f = frames + 9 * size_t(s.map[k]);
    for (int i = 0; i < 9; ++i) f[i] = float(r.m[i]);
  }
}

// The frames of the workspace when this job writes tangents, or normals of an asset
// with authored ones (both turn by them), else null.
float* render_frames(const PoseJob& job, const Layout& layout) {
  const bool tangents = job.output.tangents && job.asset->rest_tangents;
  const bool authored = job.output.normals && job.asset->authored_normals;
  if (!tangents && !authored) return nullptr;
  return reinterpret_cast<float*>(static_cast<uint8_t*>(job.workspace) + layout.frames);
}

// store_frames' keep_near: the frames turn authored normals only (no tangents).
bool keep_near_frames(const PoseJob& job) { return job.asset->authored_normals && !job.output.tangents; }

// One ROI, before the substitution: its handles' frames, constrain, blend, the
// right-hand side (in the ROI's x slice). Nothing outside the ROI's slices and
// handle range is written.
template <class T>
RoiSolve<T> roi_rhs(const PoseJob& job, uint32_t roi_index, const Layout& layout, bool normalize,
                    GuardInputs<T>& g) {
  const format::RoiRecord& roi = job.asset->rois[roi_index];
  prepare_handles<T>(
      job, roi.handle_begin, roi.handle_begin + roi.handle_count,
      reinterpret_cast<HandleFrame<T>*>(static_cast<uint8_t*>(job.workspace) + layout.handles));
  const RoiSolve<T> s(job, roi_index, layout, slices_for(job.asset, layout, roi_index));
  if (compact_frames(job, s, normalize)) {
    const CompactBasis<T> basis = compact_basis(s, normalize);
    constrain(s, g, false);
    // Not normalized, or A = I exactly (a translation: every M_i is I, and normalizing
    // it changes only its rounding): the neighbour sums are the loader's (rhs_linear).
    if (!normalize || std::all_of(basis.d, basis.d + 9, [](T d) { return d == T(0); })) {
      rhs_linear(job.asset, s, basis, g);
      return s;
    }
    blend_compact(s, basis, g);
    rhs_compact(job.asset, s, basis, g);
    return s;
  }
  constrain(s, g);
  blend(job, s, normalize);
  rhs(s, g);
  return s;
}

// After the substitution: the guard, then the refinement. The displacements stay
// in the ROI's x slice for finish().
template <class T>
Status roi_after_substitution(const PoseJob& job, const RoiSolve<T>& s, const Layout& layout, bool normalize,
                              const GuardInputs<T>& g) {
  if (!solution_plausible(s, g)) return Status::unstable_solve;
  const bool need_frames = job.iterations > 0 || render_frames(job, layout);
  if (need_frames &&
      compact_frames(job, s, normalize)) {  // the compact table gave no M: blend() writes it now
    constrained_frames(s);
    blend(job, s, normalize);
  }
  if (job.iterations > 0) {
    const Status st = refine_roi(job, s, layout, normalize);
    if (st != Status::ok) return st;
  }
  if (float* frames = render_frames(job, layout))
    store_frames(s, normalize || job.iterations > 0, keep_near_frames(job), frames);
  return Status::ok;
}

// Whether ROI `roi` starts from the workspace's last refined solution this frame.
bool starts_warm(const PoseJob& job, uint32_t roi) {
  return job.warm_start && job.iterations > 0 && roi_warm(job)[roi] == kWarmMark;
}

// A warm start: no one-shot solve; the frames of this frame's blend are the rotation
// fit's start, the last solution the positions', then the refinement as usual.
template <class T>
Status solve_roi_warm(const PoseJob& job, uint32_t roi_index, const Layout& layout, bool normalize) {
  const format::RoiRecord& roi = job.asset->rois[roi_index];
  prepare_handles<T>(
      job, roi.handle_begin, roi.handle_begin + roi.handle_count,
      reinterpret_cast<HandleFrame<T>*>(static_cast<uint8_t*>(job.workspace) + layout.handles));
  const RoiSolve<T> s(job, roi_index, layout, slices_for(job.asset, layout, roi_index));
  constrained_frames(s);
  blend(job, s, normalize);
  const Status st = refine_roi(job, s, layout, normalize, true);
  if (st != Status::ok) return st;
  if (float* frames = render_frames(job, layout)) store_frames(s, true, keep_near_frames(job), frames);
  return Status::ok;
}

template <class T>
Status solve_roi_typed(const PoseJob& job, uint32_t roi_index, const Layout& layout, bool normalize) {
  if (starts_warm(job, roi_index)) {
    roi_warm(job)[roi_index] = 0;  // set again only when this solve refines successfully
    return solve_roi_warm<T>(job, roi_index, layout, normalize);
  }
  roi_warm(job)[roi_index] = 0;
  GuardInputs<T> g;
  const RoiSolve<T> s = roi_rhs<T>(job, roi_index, layout, normalize, g);
  substitute(job.asset, s);
  return roi_after_substitution(job, s, layout, normalize, g);
}

// The solved ROIs' welded positions, rest + displacement. A vertex in several
// regions is movable in one at most (the loader checks) and fixed, displacement
// exactly 0, in the others, so it gets the movable one's value whatever the ROIs'
// order. Like the normals below, in finish()'s slot order (finish_order.hpp), not
// the file's.
template <class T>
void gather_positions(const PoseJob& job, const Layout& layout, float* positions) {
  const Asset* a = job.asset;
  const uint32_t* state = roi_states(job);
  const size_t n = a->counts->vertex_count;
  std::memcpy(positions, a->finish.rest_positions, 3 * n * sizeof(float));
  // The face loops load 4 floats per corner, the last slot's reaching one float past
  // the positions, into this padding. With finite positions the products' fourth lane
  // is then exactly 0 (a b - a b), and it never reaches a result.
  positions[3 * n] = 0;
  const T* rest = static_cast<const T*>(a->rest_positions);
  for (uint32_t r = 0; r < a->counts->roi_count; ++r) {
    if (state[r] == kRoiIdle) continue;
    const format::RoiRecord& roi = a->rois[r];
    const uint32_t* map = a->region_map + roi.region_begin;
    const uint32_t* slot = a->finish.region_slots + roi.region_begin;
    const uint32_t* source = a->constraint_source + roi.constraint_begin;
    const T* x =
        reinterpret_cast<const T*>(static_cast<const uint8_t*>(job.workspace) + slices_for(a, layout, r).x);
    if constexpr (sizeof(T) == 4) {
      // The slot already holds the float rest position (the copy above): add in place,
      // one random line per vertex where reading the file-order rest as well made two.
      detail::add_displacements4(positions, slot, x, roi.vertex_count);
    } else {  // double rest positions: the sum in double, then rounded once
      for (uint32_t k = 0; k < roi.vertex_count; ++k) {
        if (k >= roi.free_count && source[k - roi.free_count] == format::kNoHandle)
          continue;  // fixed: the rest stands
        const T* xr = rest + 3 * size_t(map[k]);
        for (int i = 0; i < 3; ++i)
          positions[3 * size_t(slot[k]) + i] = static_cast<float>(xr[i] + x[kLanes<T> * k + i]);
      }
    }
  }
}

// Area-weighted normals of the deformed welded mesh, recomputed only where a
// vertex can move: rest normals elsewhere, and for the corners of the dirty faces
// the baked sum of their static faces plus the dirty faces' products. Each sum is
// divided by its largest component before the length is taken, so the result is
// the same at any mesh scale (no underflow of |n|^2 at 1e-8, no overflow at 1e8).
//
// `normals` holds 4 floats per welded vertex (x, y, z, 0), to which each dirty
// face adds its product at its three corners (normal_sums.hpp).
void deformed_normals(const Asset* a, const float* positions, float* normals) {
  const uint32_t* corners = a->dirty_corners;  // the loader's corner slots of each dirty face
  // The rest normals, and on the dirty vertices the baked static sums: one table.
  std::memcpy(normals, a->finish.start_normals, 16 * size_t(a->counts->vertex_count));
  const uint32_t nd = a->counts->dirty_vertex_count;
  const uint32_t nf = a->counts->dirty_face_count;
  for (uint32_t d = 0; d < nf; ++d) {
    const uint32_t* face = corners + 3 * size_t(d);
    const float* p0 = positions + 3 * size_t(face[0]);
    const float* p1 = positions + 3 * size_t(face[1]);
    const float* p2 = positions + 3 * size_t(face[2]);
    detail::add_face_product4(p0, p1, p2, normals + 4 * size_t(face[0]), normals + 4 * size_t(face[1]),
                              normals + 4 * size_t(face[2]));
  }
  normalize_sums4(normals, a->finish.dirty_slots, nd);
}

// Split normals (assets with a normal-group section): one area-weighted normal per
// group over the faces with a corner in it, so hard edges and flat faces stay so.
// As in deformed_normals, only the groups with a corner in a dirty face are
// recomputed: their baked static sum plus the dirty faces' products, each face
// added to the group of each of its three render corners. `groups` holds 4 floats
// per group (x, y, z, 0), so that the face loop adds a product with one vector add
// per corner and the sums are made unit four at a time (normalize_sums4), with the
// scalar form's operations in its order lane by lane: the same bits.
void deformed_group_normals(const Asset* a, const float* positions, float* groups) {
  const uint32_t* faces = a->render_faces;
  // The dirty groups are listed strictly increasing below group_count (the loader
  // checks), so as many as there are groups means all of them: a moving character
  // has no rest normal to copy first.
  if (a->dirty_group_count != a->group_count)
    for (uint32_t g = 0; g < a->group_count; ++g) {
      std::memcpy(groups + 4 * size_t(g), a->group_rest_normals + 3 * size_t(g), 12);
      groups[4 * size_t(g) + 3] = 0;
    }
  for (uint32_t k = 0; k < a->dirty_group_count; ++k) {
    float* sum = groups + 4 * size_t(a->dirty_groups[k]);
    std::memcpy(sum, a->group_static + 3 * size_t(k), 12);
    sum[3] = 0;
  }
  for (uint32_t d = 0; d < a->counts->dirty_face_count; ++d) {
    const uint32_t* f = faces + 3 * size_t(a->dirty_faces[a->finish.dirty_face_order[d]]);
    const uint32_t* w = a->dirty_corners + 3 * size_t(d);  // the slots of f's corners
    const float* p0 = positions + 3 * size_t(w[0]);
    const float* p1 = positions + 3 * size_t(w[1]);
    const float* p2 = positions + 3 * size_t(w[2]);
    detail::add_face_product4(p0, p1, p2, groups + 4 * size_t(a->normal_group[f[0]]),
                              groups + 4 * size_t(a->normal_group[f[1]]),
                              groups + 4 * size_t(a->normal_group[f[2]]));
  }
  normalize_sums4(groups, a->dirty_groups, a->dirty_group_count);
}

// Where render vertex r's normal is: normals[4 * index[r]] (x, y, z, 0 each; index:
// the normal groups, or the render vertices' slots for welded normals).
struct NormalSource {
  const float* normals;
  const uint32_t* index;
  const float* of(uint32_t r) const { return normals + 4 * size_t(index[r]); }
};

// Scatter to every render vertex (welded vertices split at seams share a position).
void scatter(const Asset* a, const float* positions, const NormalSource& n, const VertexOutput& out) {
  const uint32_t* slot_of = a->finish.render_slots;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t v = slot_of[r];
    float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(out.positions) + r * out.position_stride);
    std::memcpy(p, positions + 3 * size_t(v), 3 * sizeof(float));
    if (out.normals)
      std::memcpy(reinterpret_cast<char*>(out.normals) + r * out.normal_stride, n.of(r), 3 * sizeof(float));
  }
}

// Posed tangents: the rest tangent rotated by its welded vertex's frame rotation,
// made orthogonal to the posed normal (Gram-Schmidt) and unit; w is kept. A
// tangent parallel to the normal (possible only under extreme deformation) falls
// back to the rotated tangent unprojected.
// Render vertex r's posed tangent: x (its rest tangent turned) made orthogonal to
// the unit normal nr and unit, w kept.
void write_tangent(const VertexOutput& out, uint32_t r, float x[3], const float* nr, float w) {
  const float d = nr[0] * x[0] + nr[1] * x[1] + nr[2] * x[2];
  const float y[3] = {x[0] - d * nr[0], x[1] - d * nr[1], x[2] - d * nr[2]};
  const float len2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
  if (len2 > 1e-12f) {
    const float inv = 1.0f / std::sqrt(len2);
    for (int i = 0; i < 3; ++i) x[i] = y[i] * inv;
  }
  float* o = reinterpret_cast<float*>(reinterpret_cast<char*>(out.tangents) + r * out.tangent_stride);
  o[0] = x[0], o[1] = x[1], o[2] = x[2], o[3] = w;
}

// m v, m a row-major 3x3.
void turn(const float* m, const float* v, float out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = m[3 * i] * v[0] + m[3 * i + 1] * v[1] + m[3 * i + 2] * v[2];
}

void posed_tangents(const Asset* a, const float* frames, const NormalSource& n, const VertexOutput& out) {
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const float* t = a->rest_tangents + 4 * size_t(r);
    float x[3];
    turn(frames + 9 * size_t(a->render_map[r]), t, x);
    write_tangent(out, r, x, n.of(r), t[3]);
  }
}

// Render vertex r's rest normal n0: its group's, else its welded vertex's.
const float* rest_normal_of(const Asset* a, uint32_t r) {
  return a->group_count ? a->group_rest_normals + 3 * size_t(a->normal_group[r])
                        : a->rest_normals + 3 * size_t(a->render_map[r]);
}

bool has_authored(const float* an) { return an[0] != 0.0f || an[1] != 0.0f || an[2] != 0.0f; }

// The normals only (no tangents): the render vertices with an authored normal four
// at a time (authored_normal_kernel.hpp), the last few one by one.
void posed_authored_normals(const Asset* a, const float* frames, const NormalSource& n,
                            const VertexOutput& out) {
  detail::AuthoredLanes lanes;
  int k = 0;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const float* an = a->authored_normals + 3 * size_t(r);
    if (!has_authored(an)) continue;
    lanes.q[k] = frames + 9 * size_t(a->render_map[r]), lanes.n0[k] = rest_normal_of(a, r);
    lanes.n1[k] = n.of(r), lanes.an[k] = an;
    lanes.y[k] = reinterpret_cast<char*>(out.normals) + r * out.normal_stride;
    if (++k == 4) detail::authored_normals4(lanes), k = 0;
  }
  for (int j = 0; j < k; ++j) detail::authored_lane_scalar(lanes, j);
}

// Posed authored normals (assets with ANRM): n = c Q a (authored_normal_kernel.hpp),
// Q the welded vertex's frame rotation, c the smallest rotation taking Q n0 onto n1
// (n0, n1 the rest and posed recomputed normal of r's group or welded vertex): Q
// keeps the turn about the normal, c what the positions add to the frames (blend
// zones, the one-shot solve). Both are exact at rest and on rigid parts. Tangents
// turn by the same c Q, then are made orthogonal to n. Render vertices without an
// authored normal keep the recomputed one (scatter() wrote it) and the plain
// tangent path.
void posed_authored(const Asset* a, const float* frames, const NormalSource& n, const VertexOutput& out) {
  if (!a->rest_tangents || !out.tangents) {
    if (out.normals) posed_authored_normals(a, frames, n, out);
    return;
  }
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const float* an = a->authored_normals + 3 * size_t(r);
    const float* q = frames + 9 * size_t(a->render_map[r]);
    const float* t = a->rest_tangents + 4 * size_t(r);
    float x[3], y[3];
    if (!has_authored(an)) {
      turn(q, t, x), write_tangent(out, r, x, n.of(r), t[3]);
      continue;
    }
    detail::MinArc c;
    const bool correct = detail::authored_normal_scalar(q, rest_normal_of(a, r), n.of(r), an, y, c);
    if (out.normals) std::memcpy(reinterpret_cast<char*>(out.normals) + r * out.normal_stride, y, 12);
    turn(q, t, x);
    if (correct) c.apply(x);
    write_tangent(out, r, x, y, t[3]);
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

// What solve_roi() and finish() need of the job before they touch the workspace:
// an asset, a workspace of the asset's size, aligned, holding begin()'s mark.
Status check_frame(const PoseJob& job) {
  if (!job.asset || !job.workspace) return Status::invalid_argument;
  if (reinterpret_cast<uintptr_t>(job.workspace) % kWorkspaceAlignment) return Status::invalid_argument;
  if (job.workspace_size < layout_for(job.asset).total) return Status::workspace_too_small;
  if (job.acceleration > kMaxAcceleration) return Status::invalid_argument;
  if (job.acceleration && job.workspace_size < workspace_needed(job.asset, job.acceleration))
    return Status::workspace_too_small;
  if (frame_record(job)->mark != kFrameMark)
    return Status::invalid_argument;  // no begin() since the last finish()
  return Status::ok;
}

// PoseJob::twists: null with a count of 0, or one checked record per joint.
Status check_twists(const PoseJob& job) {
  if (!job.twists) return job.twist_count == 0 ? Status::ok : Status::invalid_argument;
  if (job.twist_count != job.asset->joint_count) return Status::invalid_argument;
  for (size_t j = 0; j < job.twist_count; ++j) {
    const Status s = detail::check_twist(job.twists[j]);
    if (s != Status::ok) return s;
  }
  return Status::ok;
}

}  // namespace

size_t pose_workspace_size(const Asset* asset) { return asset ? layout_for(asset).total : 0; }
size_t pose_workspace_size(const Asset* asset, uint32_t acceleration) {
  return asset && acceleration <= kMaxAcceleration ? workspace_needed(asset, acceleration) : 0;
}

Status PoseJob::validate() const {
  if (!asset || !workspace || !output.positions) return Status::invalid_argument;
  if (handle_count != asset->counts->handle_count || (handle_count && !handles))
    return Status::invalid_argument;
  if (blend != Blend::linear && blend != Blend::rotation) return Status::invalid_argument;
  if (normalize != Normalize::automatic && normalize != Normalize::never && normalize != Normalize::always)
    return Status::invalid_argument;
  if (iterations > kMaxIterations || !(tolerance >= 0) || !std::isfinite(tolerance) || warm_start > 1 ||
      acceleration > kMaxAcceleration)
    return Status::invalid_argument;
  if (reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment) return Status::invalid_argument;
  if (workspace_size < workspace_needed(asset, acceleration)) return Status::workspace_too_small;
  if (output.vertex_count < asset->counts->render_vertex_count) return Status::output_too_small;
  if (output.position_stride < 3 * sizeof(float) ||
      (output.normals && output.normal_stride < 3 * sizeof(float)))
    return Status::invalid_argument;
  if (output.tangents && (!asset->rest_tangents || output.tangent_stride < 4 * sizeof(float)))
    return Status::invalid_argument;
  for (size_t k = 0; k < handle_count; ++k)
    if (handles[k].has_rotation_vector > 1 || handles[k].position_only > 1) return Status::invalid_argument;
  for (size_t k = 0; k < handle_count; ++k) {
    const Status s = check_transform(handles[k]);
    if (s != Status::ok) return s;
  }
  return check_twists(*this);
}

Status PoseJob::begin() const {
  const Status s = validate();
  const bool workspace_usable = asset && workspace &&
                                reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment == 0 &&
                                workspace_size >= layout_for(asset).total;
  if (!workspace_usable) return s;
  FrameRecord* frame = frame_record(*this);
  if (s != Status::ok) {
    frame->mark = 0;  // a refused frame: solve_roi() and finish() refuse until the next begin()
    return s;
  }
  bool normalize_frames = normalize == Normalize::always;
  if (normalize == Normalize::automatic && blend == Blend::linear) {
    // The paper normalizes rigid edits only: scale and shear must survive.
    normalize_frames = true;
    for (size_t k = 0; k < handle_count; ++k) normalize_frames = normalize_frames && is_rotation(handles[k]);
  }
  frame->mark = kFrameMark;
  frame->normalize = normalize_frames ? 1 : 0;
  uint32_t* state = roi_states(*this);
  uint32_t* used = roi_iterations(*this);
  for (uint32_t r = 0; r < asset->counts->roi_count; ++r) state[r] = kRoiPending, used[r] = 0;
  if (float* frames =
          render_frames(*this, layout_for(asset)))  // identity for every vertex a solve does not move
    for (uint32_t v = 0; v < asset->counts->vertex_count; ++v)
      for (int i = 0; i < 9; ++i) frames[9 * size_t(v) + i] = i % 4 == 0 ? 1.0f : 0.0f;
  return Status::ok;
}

uint32_t PoseJob::iterations_used(uint32_t roi) const {
  const bool usable = asset && workspace &&
                      reinterpret_cast<uintptr_t>(workspace) % kWorkspaceAlignment == 0 &&
                      workspace_size >= layout_for(asset).total && roi < asset->counts->roi_count;
  return usable ? roi_iterations(*this)[roi] : 0;
}

Status PoseJob::solve_roi(uint32_t roi) const {
  const Status s = check_frame(*this);
  if (s != Status::ok) return s;
  if (roi >= asset->counts->roi_count) return Status::invalid_argument;
  const FrameRecord* frame = frame_record(*this);
  uint32_t* state = roi_states(*this);
  if (state[roi] != kRoiPending) return Status::invalid_argument;  // solved twice in one frame
  Status st = Status::ok;
  if (roi_at_rest(*this, asset->rois[roi])) {
    state[roi] = kRoiIdle;
    roi_warm(*this)[roi] = 0;  // x was not written
    return st;
  }
  const Layout layout = layout_for(asset);
  st = asset->is_double ? solve_roi_typed<double>(*this, roi, layout, frame->normalize != 0)
                        : solve_roi_typed<float>(*this, roi, layout, frame->normalize != 0);
  state[roi] = static_cast<uint32_t>(st);
  return st;
}

namespace {

// ROI `roi` of several float jobs: each job's right-hand side, then one batched
// substitution (cholesky_solve_batch.hpp: the factor read once per 8 jobs), then
// each job's guard and refinement. The same bits as solve_roi() per job.
Status solve_roi_batch_float(const PoseJob* jobs, uint32_t count, uint32_t roi) {
  constexpr uint32_t kChunk = 8;
  const Asset* a = jobs[0].asset;
  const Layout layout = layout_for(a);
  const format::RoiRecord& rec = a->rois[roi];
  Status first = Status::ok;
  for (uint32_t base = 0; base < count; base += kChunk) {
    const uint32_t end = std::min(count, base + kChunk);
    uint32_t active[kChunk], na = 0;
    float* x[kChunk];
    GuardInputs<float> g[kChunk];
    for (uint32_t i = base; i < end; ++i) {
      const PoseJob& job = jobs[i];
      uint32_t* state = roi_states(job);
      Status s = job.asset != a ? Status::invalid_argument : check_frame(job);
      if (s == Status::ok && state[roi] != kRoiPending)
        s = Status::invalid_argument;  // solved twice, or a workspace twice in the batch
      if (s != Status::ok) {
        if (first == Status::ok) first = s;
        continue;
      }
      if (roi_at_rest(job, rec)) {
        state[roi] = kRoiIdle;
        roi_warm(job)[roi] = 0;
        continue;
      }
      if (starts_warm(job, roi)) {  // no one-shot solve to batch: the job's own warm solve
        const Status ws = solve_roi_typed<float>(job, roi, layout, frame_record(job)->normalize != 0);
        state[roi] = static_cast<uint32_t>(ws);
        if (first == Status::ok) first = ws;
        continue;
      }
      roi_warm(job)[roi] = 0;
      state[roi] = kRoiBusy;
      x[na] = roi_rhs<float>(job, roi, layout, frame_record(job)->normalize != 0, g[na]).x;
      active[na++] = i;
    }
    a->solve4_many(a->factor_columns + rec.free_begin + roi, a->factor_rows + rec.factor_begin,
                   static_cast<const float*>(a->factor_values) + rec.factor_begin,
                   a->supernode_first + rec.free_begin + roi, a->supernode_count[roi], x, na);
    for (uint32_t k = 0; k < na; ++k) {
      const PoseJob& job = jobs[active[k]];
      const RoiSolve<float> s(job, roi, layout, slices_for(a, layout, roi));
      const Status st = roi_after_substitution(job, s, layout, frame_record(job)->normalize != 0, g[k]);
      roi_states(job)[roi] = static_cast<uint32_t>(st);
      if (first == Status::ok) first = st;
    }
  }
  return first;
}

}  // namespace

Status PoseJob::solve_roi_batch(const PoseJob* jobs, uint32_t count, uint32_t roi) {
  if (count == 0) return Status::ok;
  if (!jobs || !jobs[0].asset) return Status::invalid_argument;
  if (roi >= jobs[0].asset->counts->roi_count) return Status::invalid_argument;
  if (!jobs[0].asset->is_double) return solve_roi_batch_float(jobs, count, roi);
  Status first = Status::ok;  // double assets: one job after the other
  for (uint32_t i = 0; i < count; ++i) {
    const Status s = jobs[i].asset != jobs[0].asset ? Status::invalid_argument : jobs[i].solve_roi(roi);
    if (first == Status::ok) first = s;
  }
  return first;
}

Status PoseJob::finish() const {
  const Status s = check_frame(*this);
  if (s != Status::ok) return s;
  if (output.vertex_count < asset->counts->render_vertex_count) return Status::output_too_small;
  if (!output.positions || output.position_stride < 3 * sizeof(float) ||
      (output.normals && output.normal_stride < 3 * sizeof(float)))
    return Status::invalid_argument;
  if (output.tangents && (!asset->rest_tangents || output.tangent_stride < 4 * sizeof(float)))
    return Status::invalid_argument;
  const uint32_t* state = roi_states(*this);
  for (uint32_t r = 0; r < asset->counts->roi_count; ++r) {
    if (state[r] == kRoiPending) return Status::invalid_argument;  // a ROI was not solved this frame
    if (state[r] != kRoiIdle && state[r] != static_cast<uint32_t>(Status::ok))
      return static_cast<Status>(state[r]);  // a ROI's solve failed: the outputs stay untouched
  }
  const Layout layout = layout_for(asset);
  uint8_t* ws = static_cast<uint8_t*>(workspace);
  float* positions = reinterpret_cast<float*>(ws + layout.positions);
  float* normals = reinterpret_cast<float*>(ws + layout.normals);
  if (asset->is_double)
    gather_positions<double>(*this, layout, positions);
  else
    gather_positions<float>(*this, layout, positions);
  float* frames = render_frames(*this, layout);
  if (twists && asset->twist)
    detail::apply_twists(*asset, twists, reinterpret_cast<uint32_t*>(ws + layout.twist_slots), positions,
                         frames);
  NormalSource source{normals, asset->finish.render_slots};
  if (output.normals || frames) {
    if (asset->group_count) {
      source = {reinterpret_cast<float*>(ws + layout.group_normals), asset->normal_group};
      deformed_group_normals(asset, positions, reinterpret_cast<float*>(ws + layout.group_normals));
    } else {
      deformed_normals(asset, positions, normals);
    }
  }
  scatter(asset, positions, source, output);
  if (frames && asset->authored_normals)
    posed_authored(asset, frames, source, output);
  else if (frames)
    posed_tangents(asset, frames, source, output);
  frame_record(*this)->mark = 0;  // consumed: the next frame starts with begin()
  return Status::ok;
}

// The single job: the split job's three steps on one thread, in ROI order.
Status PoseJob::run() const {
  Status s = begin();
  for (uint32_t r = 0; s == Status::ok && r < asset->counts->roi_count; ++r) s = solve_roi(r);
  return s == Status::ok ? finish() : s;
}

}  // namespace lrc
