// The per-frame job (lrc-math.md §4 and §4b). On a baked mesh the paper's frame
// system (Eq. 1) is the scalar Laplacian problem for a per-vertex transform M_i
// with F_i = M_i F_i_rest, solved once at bake time as one harmonic weight field
// per handle: M_i = I + sum_k s_ik (A_k - I). So per frame and ROI:
//   1. M_i from the weights (blend mode), nearest-rotation normalization;
//   2. the position right-hand side of 2 L x = b (Eq. 5 with t_ij = M_i e_ij),
//      b_i = -sum_j (M_i + M_j) e_ij + 2 sum_{j constrained} x_j, solved for the
//      displacement from the rest pose (see the right-hand side below);
//   3. forward and back substitution with the ROI's Cholesky factor L L^T = L_ff;
// then area-weighted normals and the scatter to every render vertex.
// Nothing here allocates; the workspace layout is fixed by pose_workspace_size().
#include "arap_refine.hpp"
#include "asset_impl.hpp"
#include "cholesky_solve.hpp"
#include "mat3.hpp"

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
  size_t positions, normals, transforms, local_positions, handles, refine, total;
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
  l.total = l.refine + align64(nh * refine_bytes);
  return l;
}

bool finite(float v) { return std::isfinite(v); }

// Rejects NaN/Inf and absurd or singular maps before anything is written.
Status check_transform(const HandleTransform& h) {
  for (float v : h.translation)
    if (!finite(v) || std::fabs(v) > 1e7f) return Status::bad_transform;
  if (h.position_only) return Status::ok;  // its A is inferred (PoseJob::iterations)
  for (float v : h.linear)
    if (!finite(v) || std::fabs(v) > 1e4f) return Status::bad_transform;
  for (float v : h.translation)
    if (!finite(v) || std::fabs(v) > 1e7f) return Status::bad_transform;
  if (h.has_rotation_vector) {
    for (float v : h.rotation_vector)
      if (!finite(v) || std::fabs(v) > 1e3f) return Status::bad_transform;
    if (!finite(h.scale) || !(h.scale > 1e-4f) || h.scale > 1e4f) return Status::bad_transform;
  }
  Mat3<double> m;
  for (int k = 0; k < 9; ++k) m.m[k] = h.linear[k];
  const double det = detail::determinant(m);
  double norm2 = 0;
  for (double v : m.m) norm2 += v * v;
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

template <class T>
detail::RoiView<T> roi_view(const Asset* a, uint32_t roi_index) {
  const format::RoiRecord& roi = a->rois[roi_index];
  return {roi.free_count, roi.vertex_count, roi.handle_begin, roi.handle_count, a->region_map + roi.region_begin,
          a->constraint_source + roi.constraint_begin, a->adjacency_begin + roi.free_begin + roi_index,
          a->adjacency + roi.adjacency_begin, a->factor_columns + roi.free_begin + roi_index, a->factor_rows + roi.factor_begin,
          static_cast<const T*>(a->factor_values) + roi.factor_begin, static_cast<const T*>(a->rest_positions)};
}

// A position-only handle's transform for the LRC solve: its linear part is the
// swing of the fixed boundary's centroid-to-pivot direction onto the target's
// (arap_refine.hpp), a rotation, so the one-shot result bends towards the target.
template <class T>
Mat3<double> swing_of(const Asset* a, const format::HandleRecord& rec, const HandleTransform& h) {
  T c[3];
  if (!detail::fixed_centroid(roi_view<T>(a, rec.roi), c)) return Mat3<double>::identity();
  const double centroid[3] = {c[0], c[1], c[2]}, t[3] = {h.translation[0], h.translation[1], h.translation[2]};
  return detail::initial_swing(centroid, rec.pivot, t);
}

HandleTransform position_only_transform(const Asset* a, uint32_t k, const HandleTransform& h) {
  HandleTransform out = h;
  out.has_rotation_vector = false;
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

template <class T>
void solve_roi(const PoseJob& job, uint32_t roi_index, const Layout& layout, bool normalize, float* positions) {
  const Asset* a = job.asset;
  const format::RoiRecord& roi = a->rois[roi_index];
  uint8_t* ws = static_cast<uint8_t*>(job.workspace);
  Mat3<T>* m = reinterpret_cast<Mat3<T>*>(ws + layout.transforms);
  T* x = reinterpret_cast<T*>(ws + layout.local_positions);
  const HandleFrame<T>* hf = reinterpret_cast<const HandleFrame<T>*>(ws + layout.handles) + roi.handle_begin;
  const uint32_t* map = a->region_map + roi.region_begin;
  const uint32_t* source = a->constraint_source + roi.constraint_begin;
  const T* rest = static_cast<const T*>(a->rest_positions);
  const T* weights = static_cast<const T*>(a->weights) + roi.weight_begin;
  const uint32_t nf = roi.free_count, nv = roi.vertex_count, nh = roi.handle_count;

  // Constrained vertices: the fixed boundary keeps its rest frame and position,
  // handle vertices follow x = A (x_rest - p) + p + t with frames A F_rest.
  for (uint32_t k = nf; k < nv; ++k) {
    const T* xr = rest + 3 * size_t(map[k]);
    const uint32_t s = source[k - nf];
    if (s == format::kNoHandle) {
      m[k] = Mat3<T>::identity();
      for (int i = 0; i < kLanes<T>; ++i) x[kLanes<T> * k + i] = 0;
      continue;
    }
    const HandleFrame<T>& h = hf[s - roi.handle_begin];
    const Mat3<T>& A = h.a;  // in rotation mode too: exp(w) S equals A for the handle itself
    m[k] = A;
    const T d[3] = {xr[0] - h.pivot[0], xr[1] - h.pivot[1], xr[2] - h.pivot[2]};
    for (int i = 0; i < 3; ++i)  // displacement of A (x_rest - p) + p + t from x_rest
      x[kLanes<T> * k + i] = A(i, 0) * d[0] + A(i, 1) * d[1] + A(i, 2) * d[2] - d[i] + h.translation[i];
    if (kLanes<T> == 4) x[kLanes<T> * k + 3] = 0;
  }

  // One rigid handle in linear mode (the common case): M = (1 - s) I + s R commutes
  // with R, so its nearest rotation is closed-form (lrc-math.md §4b.4): the axis part
  // n n^T stays, the rest is divided by rho = |(1 - s) + s e^{i theta}|, which is
  // rotation by atan2(s sin theta, 1 - s + s cos theta). Newton's polar is the general path.
  if (job.blend == Blend::linear && normalize && nh == 1 && hf[0].has_axis) {
    const HandleFrame<T>& h = hf[0];
    const T c = std::cos(h.angle), sn = std::sin(h.angle);
    for (uint32_t k = 0; k < nf; ++k) {
      const T s = weights[k];
      const T re = 1 - s + s * c, im = s * sn;
      const T rho = std::sqrt(re * re + im * im);
      Mat3<T> mk;
      for (int i = 0; i < 9; ++i) mk.m[i] = (i % 4 == 0 ? T(1) : T(0)) + s * h.delta.m[i];
      if (rho > T(1e-6)) {
        const T inv = T(1) / rho;
        for (int i = 0; i < 9; ++i) mk.m[i] = h.axis_outer.m[i] + (mk.m[i] - h.axis_outer.m[i]) * inv;
      }
      m[k] = mk;
    }
  } else
  // Free vertices: blend the handle transforms with the harmonic weights (§4b.1).
  for (uint32_t k = 0; k < nf; ++k) {
    const T* s = weights + size_t(k) * nh;
    Mat3<T> mk;
    if (job.blend == Blend::linear) {
      mk = Mat3<T>::identity();
      for (uint32_t j = 0; j < nh; ++j)
        for (int i = 0; i < 9; ++i) mk.m[i] += s[j] * hf[j].delta.m[i];
    } else {
      T w[3] = {0, 0, 0};
      Mat3<T> stretch = Mat3<T>::identity();
      for (uint32_t j = 0; j < nh; ++j) {
        for (int i = 0; i < 3; ++i) w[i] += s[j] * hf[j].w[i];
        for (int i = 0; i < 9; ++i) stretch.m[i] += s[j] * hf[j].delta.m[i];
      }
      mk = detail::mul(detail::rotation_from_vector(w), stretch);
    }
    if (normalize) detail::polar_rotation(mk);  // commutes with F_rest (§4b.2)
    m[k] = mk;
  }

  // Right-hand side of L_ff x_f = b / 2 (the factor is of L, the matrix of Eq. 5 is 2L),
  // written for the displacement x - x_rest: the rest pose satisfies the system with
  // M = I, so subtracting it leaves b_i = -sum_j (M_i + M_j - 2I) e_ij + 2 sum_c d_c.
  // Float round-off then scales with the deformation, not with the coordinates, and
  // the identity edit is exact.
  const uint32_t* adj_begin = a->adjacency_begin + roi.free_begin + roi_index;
  const uint32_t* adj = a->adjacency + roi.adjacency_begin;
  // Split -(M_k + M_j - 2I) e_kj into -(M_k - I) sum_j e_kj - sum_j (M_j - I) e_kj:
  // one 3x3 product per vertex instead of one per edge.
  for (uint32_t k = 0; k < nf; ++k) {
    const T* xi = rest + 3 * size_t(map[k]);
    T b[3] = {0, 0, 0}, sum[3] = {0, 0, 0};
    for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e) {
      const uint32_t j = adj[e];
      const T* xj = rest + 3 * size_t(map[j]);
      const T d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
      const Mat3<T>& mj = m[j];
      b[0] -= (mj.m[0] - 1) * d[0] + mj.m[1] * d[1] + mj.m[2] * d[2];
      b[1] -= mj.m[3] * d[0] + (mj.m[4] - 1) * d[1] + mj.m[5] * d[2];
      b[2] -= mj.m[6] * d[0] + mj.m[7] * d[1] + (mj.m[8] - 1) * d[2];
      for (int i = 0; i < 3; ++i) sum[i] += d[i];
      if (j >= nf)
        for (int i = 0; i < 3; ++i) b[i] += 2 * x[kLanes<T> * j + i];
    }
    const Mat3<T>& mk = m[k];
    b[0] -= (mk.m[0] - 1) * sum[0] + mk.m[1] * sum[1] + mk.m[2] * sum[2];
    b[1] -= mk.m[3] * sum[0] + (mk.m[4] - 1) * sum[1] + mk.m[5] * sum[2];
    b[2] -= mk.m[6] * sum[0] + mk.m[7] * sum[1] + (mk.m[8] - 1) * sum[2];
    for (int i = 0; i < 3; ++i) x[kLanes<T> * k + i] = T(0.5) * b[i];
    if (kLanes<T> == 4) x[kLanes<T> * k + 3] = 0;
  }

  const uint32_t* col = a->factor_columns + roi.free_begin + roi_index;
  const uint32_t* row = a->factor_rows + roi.factor_begin;
  const T* val = static_cast<const T*>(a->factor_values) + roi.factor_begin;
  if constexpr (kLanes<T> == 4)
    detail::cholesky_solve4(col, row, val, nf, x);
  else
    detail::cholesky_solve3(col, row, val, nf, x);

  // As-rigid-as-possible refinement from the LRC solution (lrc-math.md §4c).
  if (job.iterations > 0) {
    detail::RefineHandle<T>* rh = reinterpret_cast<detail::RefineHandle<T>*>(ws + layout.refine);
    for (uint32_t j = 0; j < nh; ++j) {
      rh[j].a = hf[j].a;
      for (int i = 0; i < 3; ++i) rh[j].pivot[i] = hf[j].pivot[i], rh[j].translation[i] = hf[j].translation[i];
      rh[j].position_only = job.handles[roi.handle_begin + j].position_only;
    }
    detail::refine<T, kLanes<T>>(roi_view<T>(a, roi_index), rh, int(job.iterations), normalize, m, x);
  }

  for (uint32_t k = 0; k < nv; ++k) {
    const T* xr = rest + 3 * size_t(map[k]);
    for (int i = 0; i < 3; ++i) positions[3 * size_t(map[k]) + i] = static_cast<float>(xr[i] + x[kLanes<T> * k + i]);
  }
}

template <class T>
void run_typed(const PoseJob& job, const Layout& layout, bool normalize) {
  const Asset* a = job.asset;
  uint8_t* ws = static_cast<uint8_t*>(job.workspace);
  float* positions = reinterpret_cast<float*>(ws + layout.positions);
  float* normals = reinterpret_cast<float*>(ws + layout.normals);
  const size_t n = a->counts->vertex_count;
  std::memcpy(positions, a->rest_positions_f32, 3 * n * sizeof(float));
  prepare_handles<T>(job, reinterpret_cast<HandleFrame<T>*>(ws + layout.handles));
  for (uint32_t r = 0; r < a->counts->roi_count; ++r) solve_roi<T>(job, r, layout, normalize, positions);

  // Area-weighted normals of the deformed welded mesh (lrc-math.md §1), recomputed
  // only where a vertex can move: rest normals elsewhere, and for the corners of the
  // dirty faces the baked sum of their static faces plus the dirty faces' products.
  const uint32_t* to_vertex = a->render_map;
  if (job.output.normals) {
    const uint32_t* faces = a->render_faces;
    std::memcpy(normals, a->rest_normals, 3 * n * sizeof(float));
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
    for (uint32_t k = 0; k < nd; ++k) {
      float* s = normals + 3 * size_t(a->dirty_vertices[k]);
      const float len2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
      const float inv = len2 > 0 ? 1.0f / std::sqrt(len2) : 0.0f;
      s[0] *= inv, s[1] *= inv, s[2] *= inv;
    }
  }

  // Scatter to every render vertex (welded vertices split at seams share a value).
  const VertexOutput& out = job.output;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t v = to_vertex[r];
    float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(out.positions) + r * out.position_stride);
    std::memcpy(p, positions + 3 * size_t(v), 3 * sizeof(float));
    if (out.normals)
      std::memcpy(reinterpret_cast<char*>(out.normals) + r * out.normal_stride, normals + 3 * size_t(v), 3 * sizeof(float));
  }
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
  if (asset->is_double)
    run_typed<double>(*this, layout, normalize_frames);
  else
    run_typed<float>(*this, layout, normalize_frames);
  return Status::ok;
}

}  // namespace lrc
