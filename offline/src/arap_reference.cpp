// The double-precision ARAP oracle (arap_reference.hpp; lrc-math.md §4c).
#include "lrc/offline/arap_reference.hpp"

#include "lrc/offline/reference_solver.hpp"
#include "lrc/format.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <string>

namespace lrc::offline {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

Eigen::Matrix3d swing(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double a = from.norm(), b = to.norm();
  if (!(a > 1e-300) || !(b > 1e-300)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d u = from / a, v = to / b;
  const Eigen::Vector3d axis = u.cross(v);
  const double s = axis.norm(), c = u.dot(v);
  if (s < 1e-15) {
    if (c > 0) return Eigen::Matrix3d::Identity();
    // Opposite directions: half a turn about any axis perpendicular to u.
    Eigen::Vector3d p = u.cross(Eigen::Vector3d::UnitX());
    if (p.norm() < 0.5) p = u.cross(Eigen::Vector3d::UnitY());
    return Eigen::AngleAxisd(M_PI, p.normalized()).toRotationMatrix();
  }
  return Eigen::AngleAxisd(std::atan2(s, c), axis / s).toRotationMatrix();
}

}  // namespace

std::vector<double> arap_edge_weights(const Mesh& mesh, const Topology& topo, ArapWeights kind) {
  std::vector<double> w(topo.edges.size(), 1.0);
  if (kind == ArapWeights::uniform) return w;
  std::fill(w.begin(), w.end(), 0.0);
  for (const Face& f : mesh.faces)
    for (int c = 0; c < 3; ++c) {
      const uint32_t i = f[(c + 1) % 3], j = f[(c + 2) % 3], o = f[c];
      const Eigen::Vector3d a = mesh.positions[i] - mesh.positions[o],
                            b = mesh.positions[j] - mesh.positions[o];
      const double cross = a.cross(b).norm();
      const uint32_t entry = topo.find_entry(i, j);
      if (entry == UINT32_MAX)
        throw Error("arap_edge_weights: face edge " + std::to_string(i) + "-" + std::to_string(j) +
                    " is not in the topology");
      w[topo.ring_edge[entry]] += cross > 0 ? 0.5 * a.dot(b) / cross : 0.0;
    }
  double sum = 0;
  size_t count = 0;
  for (double v : w)
    if (v > 0) sum += v, ++count;
  const double mean = count ? sum / double(count) : 1.0;
  // Cotangents are scale-free: about 0.6 on average over well-shaped triangles, but a
  // mesh of slivers can push the mean past 1e3, where the cap would exceed the loader's
  // absolute bound (format::kMaxEdgeWeight). There the weights are divided by the mean:
  // every solve is unchanged (the Laplacian and its right-hand sides scale together)
  // and they lie in [kMinCotangentWeight, kMaxCotangentWeight].
  const double scale = kMaxCotangentWeight * mean > format::kMaxEdgeWeight ? 1.0 / mean : 1.0;
  for (double& v : w)
    v = scale * std::min(std::max(v, kMinCotangentWeight * mean), kMaxCotangentWeight * mean);
  return w;
}

struct ArapReference::Impl {
  const Mesh* mesh = nullptr;
  const Topology* topo = nullptr;
  RoiRoles roles;
  std::vector<double> weight;  // per topology edge
  std::vector<int> unknown;    // vertex -> free index or -1
  std::vector<uint32_t> free_vertices;
  bool fit_constrained = false;                // ConstrainedRotations::fitted
  std::vector<int> constrained;                // vertex -> index into constrained_vertices or -1
  std::vector<uint32_t> constrained_vertices;  // the region's fixed and handle vertices
  std::vector<std::vector<uint32_t>> handle_vertices;
  Eigen::Vector3d fixed_centroid = Eigen::Vector3d::Zero();
  Eigen::SimplicialLDLT<Sparse> solver;

  bool in_region(uint32_t v) const { return roles.role[v] != RoiRoles::outside; }
  double w(uint32_t entry) const { return weight[topo->ring_edge[entry]]; }

  // Per-vertex rotation for the energy and the right-hand side: free from `r`; fitted
  // constrained rotations from `rc`; else fixed I, handle from `h`.
  const Eigen::Matrix3d& rotation_of(uint32_t v, const std::vector<Eigen::Matrix3d>& r,
                                     const std::vector<Eigen::Matrix3d>& h,
                                     const std::vector<Eigen::Matrix3d>& rc) const {
    static const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
    if (unknown[v] >= 0) return r[size_t(unknown[v])];
    if (fit_constrained && constrained[v] >= 0) return rc[size_t(constrained[v])];
    if (roles.handle_of[v] >= 0) return h[size_t(roles.handle_of[v])];
    return identity;
  }

  Eigen::Matrix3d fan_fit(uint32_t i, const std::vector<Eigen::Vector3d>& x) const {
    const auto& rest = mesh->positions;
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (uint32_t e = topo->ring_begin[i]; e < topo->ring_begin[i + 1]; ++e) {
      const uint32_t j = topo->ring[e];
      s += w(e) * (x[j] - x[i]) * (rest[j] - rest[i]).transpose();
    }
    return nearest_rotation(s);
  }

  // Free rotations into r; with fit_constrained, the constrained ones into rc.
  void local_step(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Matrix3d>& r,
                  std::vector<Eigen::Matrix3d>& rc) const {
    for (size_t k = 0; k < free_vertices.size(); ++k) r[k] = fan_fit(free_vertices[k], x);
    rc.resize(fit_constrained ? constrained_vertices.size() : 0);
    for (size_t k = 0; k < rc.size(); ++k) rc[k] = fan_fit(constrained_vertices[k], x);
  }

  Eigen::Matrix3d ring_fit(size_t h, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& t) const {
    const auto& rest = mesh->positions;
    const Eigen::Vector3d& p = roles.pivots[h];
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (uint32_t k : free_vertices)
      for (uint32_t e = topo->ring_begin[k]; e < topo->ring_begin[k + 1]; ++e)
        if (roles.handle_of[topo->ring[e]] == int32_t(h)) c += (x[k] - p - t) * (rest[k] - p).transpose();
    return nearest_rotation(c);
  }

  double energy(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Matrix3d>& r,
                const std::vector<Eigen::Matrix3d>& h, const std::vector<Eigen::Matrix3d>& rc) const {
    const auto& rest = mesh->positions;
    double total = 0;
    for (uint32_t i = 0; i < topo->vertex_count; ++i) {
      if (!in_region(i)) continue;
      const Eigen::Matrix3d& ri = rotation_of(i, r, h, rc);
      for (uint32_t e = topo->ring_begin[i]; e < topo->ring_begin[i + 1]; ++e) {
        const uint32_t j = topo->ring[e];
        if (!fit_constrained && unknown[i] < 0 && unknown[j] < 0) continue;
        total += w(e) * ((x[j] - x[i]) - ri * (rest[j] - rest[i])).squaredNorm();
      }
    }
    return total;
  }

  void place_handles(const std::vector<ArapHandleInput>& in, const std::vector<Eigen::Matrix3d>& h,
                     std::vector<Eigen::Vector3d>& x) const {
    for (size_t k = 0; k < handle_vertices.size(); ++k) {
      const Eigen::Vector3d& p = roles.pivots[k];
      for (uint32_t v : handle_vertices[k]) x[v] = h[k] * (mesh->positions[v] - p) + p + in[k].translation;
    }
  }

  void global_step(const std::vector<Eigen::Matrix3d>& r, const std::vector<Eigen::Matrix3d>& h,
                   const std::vector<Eigen::Matrix3d>& rc, std::vector<Eigen::Vector3d>& x) const {
    const auto& rest = mesh->positions;
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(free_vertices.size()), 3);
    for (size_t k = 0; k < free_vertices.size(); ++k) {
      const uint32_t i = free_vertices[k];
      const Eigen::Matrix3d& ri = r[k];
      Eigen::Vector3d bi = Eigen::Vector3d::Zero();
      for (uint32_t e = topo->ring_begin[i]; e < topo->ring_begin[i + 1]; ++e) {
        const uint32_t j = topo->ring[e];
        bi -= 0.5 * w(e) * (ri + rotation_of(j, r, h, rc)) * (rest[j] - rest[i]);
        if (unknown[j] < 0) bi += w(e) * x[j];
      }
      b.row(Eigen::Index(k)) = bi.transpose();
    }
    const Eigen::MatrixXd sol = solver.solve(b);
    for (size_t k = 0; k < free_vertices.size(); ++k)
      x[free_vertices[k]] = sol.row(Eigen::Index(k)).transpose();
  }

  // The handles' rotations used for placement and in the energy.
  std::vector<Eigen::Matrix3d> given_rotations(const std::vector<ArapHandleInput>& in) const {
    std::vector<Eigen::Matrix3d> h(in.size());
    for (size_t k = 0; k < in.size(); ++k) h[k] = in[k].linear;
    return h;
  }
};

ArapReference::ArapReference(const Mesh& mesh, const Topology& topo, const RoiSpec& roi, ArapWeights weights,
                             ConstrainedRotations constrained)
    : impl_(new Impl) {
  Impl& s = *impl_;
  s.mesh = &mesh;
  s.topo = &topo;
  s.roles = classify_roi(roi, mesh, topo);
  s.weight = arap_edge_weights(mesh, topo, weights);
  s.unknown.assign(topo.vertex_count, -1);
  s.fit_constrained = constrained == ConstrainedRotations::fitted;
  s.constrained.assign(topo.vertex_count, -1);
  s.handle_vertices.resize(s.roles.pivots.size());
  size_t fixed = 0;
  for (uint32_t v = 0; v < topo.vertex_count; ++v) {
    if (s.roles.role[v] == RoiRoles::free)
      s.unknown[v] = int(s.free_vertices.size()), s.free_vertices.push_back(v);
    else if (s.roles.role[v] != RoiRoles::outside)
      s.constrained[v] = int(s.constrained_vertices.size()), s.constrained_vertices.push_back(v);
    if (s.roles.role[v] == RoiRoles::fixed) s.fixed_centroid += mesh.positions[v], ++fixed;
    if (s.roles.handle_of[v] >= 0) s.handle_vertices[size_t(s.roles.handle_of[v])].push_back(v);
  }
  if (fixed) s.fixed_centroid /= double(fixed);
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k < s.free_vertices.size(); ++k) {
    const uint32_t i = s.free_vertices[k];
    double diag = 0;
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      diag += s.w(e);
      const int uj = s.unknown[topo.ring[e]];
      if (uj >= 0) t.emplace_back(int(k), uj, -s.w(e));
    }
    t.emplace_back(int(k), int(k), diag);
  }
  Sparse l(Eigen::Index(s.free_vertices.size()), Eigen::Index(s.free_vertices.size()));
  l.setFromTriplets(t.begin(), t.end());
  s.solver.compute(l);
  if (s.solver.info() != Eigen::Success)
    throw Error("ArapReference: ROI \"" + roi.name + "\": the free-vertex Laplacian is singular");
}

ArapReference::~ArapReference() = default;
ArapReference::ArapReference(ArapReference&&) noexcept = default;
ArapReference& ArapReference::operator=(ArapReference&&) noexcept = default;

const RoiRoles& ArapReference::roles() const { return impl_->roles; }

Eigen::Matrix3d ArapReference::swing_rotation(size_t handle, const Eigen::Vector3d& translation) const {
  const Eigen::Vector3d& p = impl_->roles.pivots.at(handle);
  return swing(p - impl_->fixed_centroid, p + translation - impl_->fixed_centroid);
}

double ArapReference::energy(const std::vector<Eigen::Vector3d>& x,
                             const std::vector<ArapHandleInput>& in) const {
  const Impl& s = *impl_;
  if (in.size() != s.handle_vertices.size())
    throw Error("ArapReference::energy: " + std::to_string(in.size()) + " handle inputs for " +
                std::to_string(s.handle_vertices.size()) + " handles");
  std::vector<Eigen::Matrix3d> r(s.free_vertices.size()), rc;
  s.local_step(x, r, rc);
  std::vector<Eigen::Matrix3d> h = s.given_rotations(in);
  for (size_t k = 0; k < in.size(); ++k) {
    if (!in[k].position_only) continue;
    const Eigen::Vector3d& p = s.roles.pivots[k];
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (uint32_t v : s.handle_vertices[k])
      c += (x[v] - p - in[k].translation) * (s.mesh->positions[v] - p).transpose();
    h[k] = nearest_rotation(c);
  }
  return s.energy(x, r, h, rc);
}

ArapSolution ArapReference::solve(const std::vector<ArapHandleInput>& in, const ArapOptions& options,
                                  const std::vector<Eigen::Vector3d>* initial) const {
  const Impl& s = *impl_;
  if (in.size() != s.handle_vertices.size())
    throw Error("ArapReference::solve: " + std::to_string(in.size()) + " handle inputs for " +
                std::to_string(s.handle_vertices.size()) + " handles");
  if (initial && initial->size() != s.mesh->positions.size())
    throw Error("ArapReference::solve: initial positions of the wrong size");
  ArapSolution out;
  out.positions = initial ? *initial : s.mesh->positions;
  std::vector<Eigen::Matrix3d> h = s.given_rotations(in);
  for (size_t k = 0; k < in.size(); ++k)
    if (in[k].position_only)
      h[k] = options.initial_swing ? swing_rotation(k, in[k].translation) : Eigen::Matrix3d::Identity();
  s.place_handles(in, h, out.positions);
  std::vector<Eigen::Matrix3d> r(s.free_vertices.size()), rc;
  s.local_step(out.positions, r, rc);
  out.energy.push_back(s.energy(out.positions, r, h, rc));
  for (int it = 0; it < options.max_iterations; ++it) {
    // Local step (the free rotations r already fit the current positions; position-only
    // handles are refitted), then the global step.
    for (size_t k = 0; k < in.size(); ++k)
      if (in[k].position_only) h[k] = s.ring_fit(k, out.positions, in[k].translation);
    s.place_handles(in, h, out.positions);
    s.global_step(r, h, rc, out.positions);
    ++out.iterations;
    s.local_step(out.positions, r, rc);
    const double e = s.energy(out.positions, r, h, rc);
    const double before = out.energy.back();
    out.energy.push_back(e);
    if (std::fabs(before - e) <= options.tolerance * std::max(before, 1e-300)) {
      out.converged = true;
      break;
    }
  }
  out.handle_rotations = h;
  return out;
}

EdgeDistortion edge_distortion(const Topology& topo, const RoiRoles& roles,
                               const std::vector<Eigen::Vector3d>& rest,
                               const std::vector<Eigen::Vector3d>& posed) {
  EdgeDistortion d;
  double sum = 0;
  for (const auto& e : topo.edges) {
    if (roles.role[e[0]] != RoiRoles::free && roles.role[e[1]] != RoiRoles::free) continue;
    const double l0 = (rest[e[0]] - rest[e[1]]).norm();
    if (!(l0 > 0)) continue;
    const double change = std::fabs((posed[e[0]] - posed[e[1]]).norm() / l0 - 1.0);
    sum += change;
    d.max = std::max(d.max, change);
    ++d.edges;
  }
  d.mean = d.edges ? sum / double(d.edges) : 0.0;
  return d;
}

}  // namespace lrc::offline
