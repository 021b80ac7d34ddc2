// Shape interpolation (paper Sec. 4.1; lrc-math.md §5). See morph.hpp and docs/morph.md.
//
// The two reconstruction systems are the paper's (Eq. 1 for the frames, Eq. 5 for
// the positions) exactly as solve_reference() assembles them, but split so that a
// sequence of in-betweens pays only for what changes with t:
//   - the position matrix 2L depends only on the connectivity and the anchors:
//     factored once in the constructor;
//   - the frame matrix K_F holds the transitions R_ij(t), so its values change with
//     t but its sparsity pattern does not: the symbolic analysis (AMD ordering,
//     elimination tree) is done once, each at() refills the values in place and
//     runs only the numeric factorization.
// The test suite checks that this gives what solve_reference() gives.
#include "lrc/offline/morph.hpp"

#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lrc::offline {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kNone = UINT32_MAX;

// A rotation's logarithm as axis and angle (angle in [0, pi]). Eigen goes through
// the quaternion, 2 atan2(|v|, w), which stays accurate for the small relative
// rotations between neighbouring frames.
struct AxisAngle {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double angle = 0;
};

AxisAngle rotation_log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(r).normalized());
  return {aa.axis(), aa.angle()};
}

// R0 exp(t log(R0^T R1)), with `log` = rotation_log(R0^T R1): the geodesic on SO(3),
// R0 at t = 0 and R1 at t = 1 (to rounding).
Eigen::Matrix3d geodesic(const Eigen::Matrix3d& r0, const AxisAngle& log, double t) {
  if (log.angle == 0) return r0;
  return r0 * Eigen::AngleAxisd(t * log.angle, log.axis).toRotationMatrix();
}

void require_same_connectivity(const Mesh& a, const Mesh& b) {
  const std::string why =
      connectivity_difference(a.positions.size(), a.faces, b.positions.size(), b.faces, "A", "B");
  if (!why.empty())
    throw Error("different connectivity: " + why +
                " (shape interpolation needs identical vertex counts and face lists)");
}

// Per ring entry of one pose: the first discrete form as (projected length, angle
// from the reference edge), and the second form L. The angle accumulates the signed
// angles between consecutive projected edges, each in (-pi, pi], starting from the
// reference edge (angle atan2(b, a) ~ 0: b1 is that edge's tangential direction).
// Interpolating these accumulated angles linearly is the same as interpolating the
// consecutive angles linearly (paper Sec. 4.1: "we interpolate the angles
// themselves, rather than their cosines"), so an interior fan keeps its 2*pi.
struct PolarForms {
  std::vector<double> length, angle, normal_part;
};

PolarForms polar_forms(const Encoding& enc) {
  const Topology& topo = enc.topology;
  PolarForms f;
  const size_t m = topo.ring.size();
  f.length.resize(m);
  f.angle.resize(m);
  f.normal_part.resize(m);
  std::vector<double> raw(m);  // atan2(b, a) in (-pi, pi]
  for (size_t e = 0; e < m; ++e) {
    const Eigen::Vector3d& c = enc.coords[e];
    f.length[e] = std::hypot(c.x(), c.y());
    f.normal_part[e] = c.z();
    raw[e] = std::atan2(c.y(), c.x());
  }
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    const uint32_t begin = topo.ring_begin[i], d = topo.degree(i);
    if (d == 0) continue;
    uint32_t p = 0;  // position of the reference neighbour in the ring
    while (p < d && topo.ring[begin + p] != enc.reference[i]) ++p;
    if (p == d) p = 0;
    // Walk away from the reference edge; a projected edge of (near) zero length has
    // no direction, so the next angle is measured from the last one that has.
    auto walk = [&](int step, uint32_t count) {
      uint32_t k = p, last = p;
      for (uint32_t s = 0; s < count; ++s) {
        const uint32_t next = static_cast<uint32_t>((k + d + step) % d);
        f.angle[begin + next] =
            f.angle[begin + last] + std::remainder(raw[begin + next] - raw[begin + last], 2 * kPi);
        if (f.length[begin + next] > 1e-12 * (f.length[begin + last] + 1e-300)) last = next;
        k = next;
      }
    };
    f.angle[begin + p] = raw[begin + p];
    if (topo.boundary[i]) {
      walk(+1, d - 1 - p);  // open fan: both directions up to its boundary edges
      walk(-1, p);
    } else {
      walk(+1, d - 1);  // closed fan: the last gap closes the 2*pi
    }
  }
  return f;
}

// Rotation about the frame's normal (third axis) by `angle`.
Eigen::Matrix3d spin_z(double angle) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 0) = r(1, 1) = std::cos(angle);
  r(1, 0) = std::sin(angle);
  r(0, 1) = -r(1, 0);
  return r;
}

// A frame's b1 is the tangential part of one edge (the reference). Between two poses
// that edge can swing about the normal far more than the surface turns (an edge that
// becomes nearly normal-aligned: its tangential part is short and points anywhere),
// and then R_A^T R_B holds a large spurious spin: the geodesic transitions of
// neighbouring edges disagree (measured on the cat: face holonomy above 11 degrees
// for 1% of the faces at t = 0.5) and the least-squares frames collapse.
// Any orthonormal tangent frame reconstructs a pose exactly (Theorems 3.2/3.3 only
// need R_ij = F_i^T F_j and c = F^T e of the same frames), so B's frames are used
// as F_B Rz(beta_i), with beta_i the 2D Procrustes angle that best turns A's
// projected ring (a, b) onto B's. Rotation invariant and per vertex; beta = 0 when
// the reference edge keeps its place in the fan.
std::vector<double> spin_gauge(const Encoding& a, const Encoding& b) {
  const Topology& topo = a.topology;
  std::vector<double> beta(topo.vertex_count, 0.0);
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    double s = 0, c = 0;
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const Eigen::Vector3d &ca = a.coords[e], &cb = b.coords[e];
      s += ca.x() * cb.y() - ca.y() * cb.x();
      c += ca.x() * cb.x() + ca.y() * cb.y();
    }
    if (s != 0 || c != 0) beta[i] = std::atan2(s, c);
  }
  return beta;
}

// Robust weights for the two least-squares systems (MorphOptions::coherence_angle).
// theta_e, the angle of R_A^T R'_B, is how much edge e's frame transition changes
// between the poses. A smooth deformation turns neighbouring frames alike, so it
// changes each transition a little (the bar twisted by 180 degrees over 40 rings: 4.5
// degrees per edge); where a pose is crumpled (cat-pose-01: 13% of its vertices have
// an edge whose transition changes by more than 34 degrees, up to 170) the geodesic
// R_ij(t) of neighbouring edges disagree, and in the unweighted solve that
// disagreement spreads over the whole frame field and bends the smooth parts (the
// cat's in-between grew by 8% in volume). The frame equation of edge e gets
// exp(-(theta_e / angle)^2) and the position equations of vertex i (which use F_i)
// the same function of the mean theta over i's ring, both plus a floor that keeps
// the systems well conditioned. At t = 0 and t = 1 the forms are those of a mesh, both
// systems are consistent and any positive weights give the same exact solution.
ReferenceWeights coherence_weights(const Topology& topo, const std::vector<AxisAngle>& transition_log,
                                   double angle) {
  ReferenceWeights w;
  if (!(angle > 0) || !std::isfinite(angle)) return w;  // uniform: the paper's systems
  constexpr double kFloor = 1e-3;
  auto weight = [&](double theta) { return std::exp(-(theta / angle) * (theta / angle)) + kFloor; };
  w.edge.resize(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e) w.edge[e] = weight(transition_log[e].angle);
  w.entry.resize(topo.ring.size());
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    const uint32_t begin = topo.ring_begin[i], end = topo.ring_begin[i + 1];
    if (begin == end) continue;
    double sum = 0;
    for (uint32_t e = begin; e < end; ++e) sum += transition_log[topo.ring_edge[e]].angle;
    std::fill(w.entry.begin() + begin, w.entry.begin() + end, weight(sum / double(end - begin)));
  }
  return w;
}

// Connected components over referenced vertices (through ring edges); -1 elsewhere.
std::vector<int> components(const Topology& topo, int& count) {
  std::vector<int> comp(topo.vertex_count, -1);
  count = 0;
  std::vector<uint32_t> stack;
  for (size_t s = 0; s < topo.vertex_count; ++s) {
    if (comp[s] >= 0 || !topo.referenced(s)) continue;
    comp[s] = count;
    stack.assign(1, static_cast<uint32_t>(s));
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
        if (comp[topo.ring[e]] < 0) comp[topo.ring[e]] = count, stack.push_back(topo.ring[e]);
    }
    ++count;
  }
  return comp;
}

}  // namespace

RigidTransform rigid_align(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                           const std::vector<uint8_t>& mask) {
  if (from.size() != to.size()) throw Error("rigid_align: point sets of different sizes");
  if (!mask.empty() && mask.size() != from.size())
    throw Error("rigid_align: mask size differs from the point count");
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (size_t i = 0; i < from.size(); ++i)
    if (mask.empty() || mask[i]) cf += from[i], ct += to[i], ++count;
  if (count == 0) throw Error("rigid_align: no points selected");
  cf /= double(count);
  ct /= double(count);
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();  // cross-covariance sum (p - cf)(q - ct)^T
  for (size_t i = 0; i < from.size(); ++i)
    if (mask.empty() || mask[i]) h += (from[i] - cf) * (to[i] - ct).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d v = svd.matrixV();
  if ((v * svd.matrixU().transpose()).determinant() < 0)
    v.col(2) = -v.col(2);  // a rotation, never a reflection
  RigidTransform r;
  r.rotation = v * svd.matrixU().transpose();
  r.translation = ct - r.rotation * cf;
  return r;
}

struct Morph::Impl {
  std::vector<Eigen::Vector3d> a;          // A's positions
  std::vector<Eigen::Vector3d> b_aligned;  // align(B)
  std::vector<Face> faces;
  Encoding enc_a, enc_b;
  RigidTransform align;  // B -> A
  bool normalize_frames = true;

  std::vector<double> spin;  // per vertex: beta_i, B's frame is used as F_B Rz(beta_i)
  PolarForms forms_a, forms_b;
  std::vector<AxisAngle> transition_log;  // per edge: log(R_A^T R_B)

  int component_count = 0;
  std::vector<int> component;  // per vertex, -1 when unreferenced
  std::vector<uint32_t> anchors;
  std::vector<AxisAngle> anchor_log;  // log(F_A^T R_align F_B) per anchor

  // The paper's two systems on everything but the anchors; K_F is refactored per t.
  std::unique_ptr<ReferenceSolver> solver;

  Impl(const Mesh& mesh_a, const Mesh& mesh_b, const MorphOptions& options);
  std::vector<Eigen::Vector3d> coords_at(double t) const;
  std::vector<Eigen::Matrix3d> transitions_at(double t) const;
  std::vector<Eigen::Vector3d> linear(double t) const;
  std::vector<Eigen::Vector3d> at(double t);
};

Morph::Impl::Impl(const Mesh& mesh_a, const Mesh& mesh_b, const MorphOptions& options)
    : a(mesh_a.positions), faces(mesh_a.faces), normalize_frames(options.normalize_frames) {
  require_same_connectivity(mesh_a, mesh_b);
  // B reuses A's rings and reference neighbours (lrc-math.md §1: never choose again),
  // so ring entry e and edge e mean the same directed/undirected edge in both.
  enc_a = encode(mesh_a, build_topology(mesh_a));
  enc_b = encode_like(mesh_b, enc_a);
  const Topology& topo = enc_a.topology;
  const size_t n = topo.vertex_count;

  std::vector<uint8_t> referenced(n);
  for (size_t i = 0; i < n; ++i) referenced[i] = topo.referenced(i) ? 1 : 0;
  align = rigid_align(mesh_b.positions, mesh_a.positions, referenced);
  b_aligned.resize(n);
  for (size_t i = 0; i < n; ++i) b_aligned[i] = align(mesh_b.positions[i]);

  // Gauge: B's frames spun about their normals to best match A's (see spin_gauge()).
  spin = spin_gauge(enc_a, enc_b);
  forms_a = polar_forms(enc_a);
  forms_b = polar_forms(enc_b);
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      // In the spun frame every tangential angle is smaller by beta_i. Then take the
      // 2*pi branch nearest A's angle: a no-op wherever A's and B's fans both wind
      // once and no edge turns by pi, and it keeps a folded fan (winding 0 in one
      // pose: happens on real scans) from sweeping its edges through a full turn.
      double& phi = forms_b.angle[e];
      phi -= spin[i];
      phi += 2 * kPi * std::round((forms_a.angle[e] - phi) / (2 * kPi));
    }
  transition_log.resize(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const uint32_t i = topo.edges[e][0], j = topo.edges[e][1];
    // R'_ij = F'_i^T F'_j with F' = F_B Rz(beta).
    const Eigen::Matrix3d rb = spin_z(spin[i]).transpose() * enc_b.transitions[e] * spin_z(spin[j]);
    transition_log[e] = rotation_log(enc_a.transitions[e].transpose() * rb);
  }

  // One anchor per connected component (one fixed frame makes each component's K_F
  // definite: Theorem 3.2), by default the vertex nearest the component's centroid.
  component = components(topo, component_count);
  if (options.anchors.empty()) {
    std::vector<Eigen::Vector3d> centroid(component_count, Eigen::Vector3d::Zero());
    std::vector<size_t> size(component_count, 0);
    for (size_t i = 0; i < n; ++i)
      if (component[i] >= 0) centroid[component[i]] += a[i], ++size[component[i]];
    anchors.assign(component_count, kNone);
    std::vector<double> best(component_count, std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < n; ++i) {
      const int c = component[i];
      if (c < 0) continue;
      const double d = (a[i] - centroid[c] / double(size[c])).squaredNorm();
      if (d < best[c]) best[c] = d, anchors[c] = static_cast<uint32_t>(i);
    }
  } else {
    anchors.assign(component_count, kNone);
    for (uint32_t v : options.anchors) {
      if (v >= n || component[v] < 0)
        throw Error("anchor vertex " + std::to_string(v) + " is not on the mesh");
      if (anchors[component[v]] != kNone)
        throw Error("anchor vertices " + std::to_string(anchors[component[v]]) + " and " + std::to_string(v) +
                    " are in the same connected component (give one per component)");
      anchors[component[v]] = v;
    }
    for (int c = 0; c < component_count; ++c)
      if (anchors[c] == kNone)
        throw Error("connected component " + std::to_string(c) + " has no anchor vertex");
  }
  for (uint32_t v : anchors)
    anchor_log.push_back(
        rotation_log(enc_a.frames[v].transpose() * align.rotation * enc_b.frames[v] * spin_z(spin[v])));

  std::vector<uint8_t> is_free = referenced;
  for (uint32_t v : anchors) is_free[v] = 0;
  solver = std::make_unique<ReferenceSolver>(
      topo, is_free, coherence_weights(topo, transition_log, options.coherence_angle));
}

std::vector<Eigen::Vector3d> Morph::Impl::coords_at(double t) const {
  const size_t m = forms_a.length.size();
  std::vector<Eigen::Vector3d> c(m);
  for (size_t e = 0; e < m; ++e) {
    const double r = (1 - t) * forms_a.length[e] + t * forms_b.length[e];
    const double phi = (1 - t) * forms_a.angle[e] + t * forms_b.angle[e];
    const double l = (1 - t) * forms_a.normal_part[e] + t * forms_b.normal_part[e];
    c[e] = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), l);
  }
  return c;
}

std::vector<Eigen::Matrix3d> Morph::Impl::transitions_at(double t) const {
  std::vector<Eigen::Matrix3d> r(transition_log.size());
  for (size_t e = 0; e < r.size(); ++e) r[e] = geodesic(enc_a.transitions[e], transition_log[e], t);
  return r;
}

std::vector<Eigen::Vector3d> Morph::Impl::linear(double t) const {
  std::vector<Eigen::Vector3d> x(a.size());
  for (size_t i = 0; i < a.size(); ++i) x[i] = (1 - t) * a[i] + t * b_aligned[i];
  return x;
}

std::vector<Eigen::Vector3d> Morph::Impl::at(double t) {
  if (!std::isfinite(t)) throw Error("morph: t must be a finite number");
  const Topology& topo = enc_a.topology;
  const size_t n = topo.vertex_count;
  const std::vector<Eigen::Vector3d> blend = linear(t);
  if (solver->unknown_count() == 0) return blend;

  // Constraints: each anchor's frame on the SO(3) geodesic between A's and aligned
  // B's, its position on the straight line (placement below fixes the rest). Then
  // the paper's two systems with the interpolated transitions and local coordinates.
  std::vector<Eigen::Matrix3d> frames(n, Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> positions = blend;
  for (size_t k = 0; k < anchors.size(); ++k)
    frames[anchors[k]] = geodesic(enc_a.frames[anchors[k]], anchor_log[k], t);
  solver->set_transitions(transitions_at(t));
  solver->solve(coords_at(t), frames, positions, normalize_frames);

  // Placement: each component rigidly onto the linear blend, which moves
  // continuously with t, so consecutive in-betweens do not jump. At t = 0 and 1 the
  // solve is exact (Theorems 3.2/3.3) and this is the identity up to rounding.
  std::vector<uint8_t> mask(n);
  for (int c = 0; c < component_count; ++c) {
    for (size_t i = 0; i < n; ++i) mask[i] = component[i] == c;
    const RigidTransform place = rigid_align(positions, blend, mask);
    for (size_t i = 0; i < n; ++i)
      if (mask[i]) positions[i] = place(positions[i]);
  }
  return positions;
}

Morph::Morph(const Mesh& a, const Mesh& b, const MorphOptions& options)
    : impl_(std::make_unique<Impl>(a, b, options)) {}
Morph::~Morph() = default;
Morph::Morph(Morph&&) noexcept = default;
Morph& Morph::operator=(Morph&&) noexcept = default;

std::vector<Eigen::Vector3d> Morph::at(double t) { return impl_->at(t); }
std::vector<Eigen::Vector3d> Morph::linear(double t) const { return impl_->linear(t); }
std::vector<Eigen::Vector3d> Morph::coords_at(double t) const { return impl_->coords_at(t); }
std::vector<Eigen::Matrix3d> Morph::transitions_at(double t) const { return impl_->transitions_at(t); }
const std::vector<Face>& Morph::faces() const { return impl_->faces; }
const Encoding& Morph::encoding_a() const { return impl_->enc_a; }
const Encoding& Morph::encoding_b() const { return impl_->enc_b; }
const RigidTransform& Morph::alignment() const { return impl_->align; }
const std::vector<uint32_t>& Morph::anchors() const { return impl_->anchors; }

Mesh morph(const Mesh& a, const Mesh& b, double t, const MorphOptions& options) {
  Morph m(a, b, options);
  return Mesh{m.at(t), a.faces};
}

}  // namespace lrc::offline
