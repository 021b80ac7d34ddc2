#include "lrc/offline/reference_solver.hpp"

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace lrc::offline {

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) u.col(2) = -u.col(2);
  return u * v.transpose();
}

namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

template <class Solver>
void factor_or_throw(Solver& solver, const Sparse& m, const char* what) {
  solver.compute(m);
  if (solver.info() != Eigen::Success)
    throw Error(std::string(what) +
                ": the reduced system is singular (a free component has no constrained neighbour)");
}

}  // namespace

struct ReferenceSolver::Impl {
  const Topology* topo = nullptr;
  std::vector<int> unknown;    // vertex -> unknown index, -1 when constrained or unreferenced
  std::vector<uint32_t> back;  // per ring entry i->j: the entry j->i
  int count = 0;
  // K_F with a fixed pattern: value offsets of each 3x3 block, one per block column
  // (a block column's three rows are consecutive in column-major storage).
  Sparse kmat;
  std::vector<std::array<int, 3>> diag_offset;           // per unknown
  std::vector<std::array<int, 3>> ij_offset, ji_offset;  // per edge (-1: not both unknown)
  std::vector<Eigen::Matrix3d> transitions;
  std::vector<double> edge_weight, entry_weight;  // empty: 1
  Eigen::SimplicialLDLT<Sparse> frame_solver, position_solver;
  bool frames_factored = false;

  double edge_w(size_t e) const { return edge_weight.empty() ? 1.0 : edge_weight[e]; }
  double entry_w(size_t e) const { return entry_weight.empty() ? 1.0 : entry_weight[e]; }
  int offset(int row, int col) const {
    const int* inner = kmat.innerIndexPtr();
    const int begin = kmat.outerIndexPtr()[col], end = kmat.outerIndexPtr()[col + 1];
    return int(std::lower_bound(inner + begin, inner + end, row) - inner);
  }
  std::array<int, 3> block_offset(int ur, int uc) const {
    return {offset(3 * ur, 3 * uc), offset(3 * ur, 3 * uc + 1), offset(3 * ur, 3 * uc + 2)};
  }
  void add_block(const std::array<int, 3>& off, const Eigen::Matrix3d& m) {
    double* values = kmat.valuePtr();
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) values[off[c] + r] += m(r, c);
  }
};

ReferenceSolver::ReferenceSolver(const Topology& topo, const std::vector<uint8_t>& is_free,
                                 const ReferenceWeights& weights)
    : impl_(new Impl) {
  Impl& s = *impl_;
  const size_t n = topo.vertex_count;
  s.topo = &topo;
  if (!weights.edge.empty() && weights.edge.size() != topo.edges.size())
    throw Error("ReferenceSolver: " + std::to_string(weights.edge.size()) + " edge weights for " +
                std::to_string(topo.edges.size()) + " edges");
  if (!weights.entry.empty() && weights.entry.size() != topo.ring.size())
    throw Error("ReferenceSolver: " + std::to_string(weights.entry.size()) + " ring entry weights for " +
                std::to_string(topo.ring.size()) + " entries");
  auto check = [](const std::vector<double>& w, const char* what) {
    for (size_t k = 0; k < w.size(); ++k)
      if (!(w[k] > 0) || !std::isfinite(w[k]))
        throw Error("ReferenceSolver: " + std::string(what) + " weight " + std::to_string(k) + " is " +
                    std::to_string(w[k]) + " (weights must be positive and finite)");
  };
  check(weights.edge, "edge");
  check(weights.entry, "ring entry");
  s.edge_weight = weights.edge;
  s.entry_weight = weights.entry;
  s.unknown.assign(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (is_free[i] && topo.referenced(i)) s.unknown[i] = s.count++;
  s.back.resize(topo.ring.size());
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e)
      s.back[e] = topo.find_entry(topo.ring[e], uint32_t(i));
  if (s.count == 0) return;

  // K_F pattern: the diagonal block of every unknown and both blocks of every edge
  // between unknowns.
  std::vector<Triplet> pattern;
  auto block = [&](int r, int c) {
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y) pattern.emplace_back(3 * r + x, 3 * c + y, 0.0);
  };
  for (int u = 0; u < s.count; ++u) block(u, u);
  for (const auto& edge : topo.edges) {
    const int ui = s.unknown[edge[0]], uj = s.unknown[edge[1]];
    if (ui >= 0 && uj >= 0) block(ui, uj), block(uj, ui);
  }
  s.kmat.resize(3 * s.count, 3 * s.count);
  s.kmat.setFromTriplets(pattern.begin(), pattern.end());
  s.kmat.makeCompressed();
  s.diag_offset.resize(s.count);
  for (int u = 0; u < s.count; ++u) s.diag_offset[u] = s.block_offset(u, u);
  s.ij_offset.assign(topo.edges.size(), {-1, -1, -1});
  s.ji_offset.assign(topo.edges.size(), {-1, -1, -1});
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int ui = s.unknown[topo.edges[e][0]], uj = s.unknown[topo.edges[e][1]];
    if (ui >= 0 && uj >= 0) s.ij_offset[e] = s.block_offset(ui, uj), s.ji_offset[e] = s.block_offset(uj, ui);
  }
  s.frame_solver.analyzePattern(s.kmat);

  // Step 2's matrix (Eq. 5): twice the uniform Laplacian on the unknowns (with
  // weights, edge ij counts w_ij + w_ji).
  std::vector<Triplet> lx;
  for (size_t i = 0; i < n; ++i) {
    if (s.unknown[i] < 0) continue;
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const double w = s.entry_w(e) + s.entry_w(s.back[e]);
      lx.emplace_back(s.unknown[i], s.unknown[i], w);
      if (s.unknown[topo.ring[e]] >= 0) lx.emplace_back(s.unknown[i], s.unknown[topo.ring[e]], -w);
    }
  }
  Sparse lmat(s.count, s.count);
  lmat.setFromTriplets(lx.begin(), lx.end());
  factor_or_throw(s.position_solver, lmat, "position system");
}

ReferenceSolver::~ReferenceSolver() = default;
ReferenceSolver::ReferenceSolver(ReferenceSolver&&) noexcept = default;
ReferenceSolver& ReferenceSolver::operator=(ReferenceSolver&&) noexcept = default;
int ReferenceSolver::unknown_count() const { return impl_->count; }

void ReferenceSolver::set_transitions(const std::vector<Eigen::Matrix3d>& transitions) {
  Impl& s = *impl_;
  const Topology& topo = *s.topo;
  s.transitions = transitions;
  if (s.count == 0) return;
  // Step 1 (Eq. 1): E_F = sum_edges ||F_j - F_i R_ij||^2. Unknown block u_i = F_i^T;
  // the residual u_j - R^T u_i has gradient (R R^T u_i - R u_j) for i, (u_j - R^T u_i) for j.
  std::fill(s.kmat.valuePtr(), s.kmat.valuePtr() + s.kmat.nonZeros(), 0.0);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int ui = s.unknown[topo.edges[e][0]], uj = s.unknown[topo.edges[e][1]];
    const Eigen::Matrix3d r = s.edge_w(e) * transitions[e];
    if (ui >= 0) s.add_block(s.diag_offset[ui], r * transitions[e].transpose());
    if (uj >= 0) s.add_block(s.diag_offset[uj], s.edge_w(e) * Eigen::Matrix3d::Identity());
    if (ui >= 0 && uj >= 0) s.add_block(s.ij_offset[e], -r), s.add_block(s.ji_offset[e], -r.transpose());
  }
  s.frame_solver.factorize(s.kmat);
  if (s.frame_solver.info() != Eigen::Success)
    throw Error(
        "frame system K_F: the reduced system is singular (a free component has no constrained neighbour)");
  s.frames_factored = true;
}

void ReferenceSolver::solve(const std::vector<Eigen::Vector3d>& coords, std::vector<Eigen::Matrix3d>& frames,
                            std::vector<Eigen::Vector3d>& positions, bool normalize_frames) const {
  const Impl& s = *impl_;
  const Topology& topo = *s.topo;
  if (s.count == 0) return;
  if (!s.frames_factored) throw Error("ReferenceSolver::solve() before set_transitions()");
  // Step 1: constrained neighbours move to the right-hand side (three columns, one
  // per spatial row of F).
  Eigen::MatrixXd bf = Eigen::MatrixXd::Zero(3 * s.count, 3);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const uint32_t i = topo.edges[e][0], j = topo.edges[e][1];
    const int ui = s.unknown[i], uj = s.unknown[j];
    const Eigen::Matrix3d r = s.edge_w(e) * s.transitions[e];
    if (ui >= 0 && uj < 0) bf.block<3, 3>(3 * ui, 0) += r * frames[j].transpose();
    if (uj >= 0 && ui < 0) bf.block<3, 3>(3 * uj, 0) += r.transpose() * frames[i].transpose();
  }
  const Eigen::MatrixXd uf = s.frame_solver.solve(bf);
  for (size_t i = 0; i < topo.vertex_count; ++i)
    if (s.unknown[i] >= 0) {
      frames[i] = uf.block<3, 3>(3 * s.unknown[i], 0).transpose();
      if (normalize_frames) frames[i] = nearest_rotation(frames[i]);
    }

  // Step 2 (Eq. 5): sum over directed edges ||x_j - x_i - F_i c_ij||^2.
  Eigen::MatrixXd bx = Eigen::MatrixXd::Zero(s.count, 3);
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    const int ui = s.unknown[i];
    if (ui < 0) continue;
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const uint32_t j = topo.ring[e];
      const double wij = s.entry_w(e), wji = s.entry_w(s.back[e]);
      bx.row(ui) += (wji * frames[j] * coords[s.back[e]] - wij * frames[i] * coords[e]).transpose();
      if (s.unknown[j] < 0) bx.row(ui) += (wij + wji) * positions[j].transpose();
    }
  }
  const Eigen::MatrixXd xs = s.position_solver.solve(bx);
  for (size_t i = 0; i < topo.vertex_count; ++i)
    if (s.unknown[i] >= 0) positions[i] = xs.row(s.unknown[i]).transpose();
}

void solve_reference(const Topology& topo, const std::vector<Eigen::Vector3d>& coords,
                     const std::vector<Eigen::Matrix3d>& transitions, ReferenceProblem& p) {
  ReferenceSolver solver(topo, p.is_free);
  solver.set_transitions(transitions);
  solver.solve(coords, p.frames, p.positions, p.normalize_frames);
}

std::vector<Eigen::Vector3d> reconstruct_from_anchor(const Mesh& mesh, const Encoding& enc, uint32_t anchor) {
  return reconstruct_from_anchors(mesh, enc, {anchor});
}

std::vector<Eigen::Vector3d> reconstruct_from_anchors(const Mesh& mesh, const Encoding& enc,
                                                      const std::vector<uint32_t>& anchors) {
  const Topology& topo = enc.topology;
  // Each anchor's connected component is free; everything else is left alone.
  ReferenceProblem p;
  p.is_free.assign(topo.vertex_count, 0);
  std::vector<uint8_t> seen(topo.vertex_count, 0);
  std::vector<uint32_t> stack;
  for (const uint32_t anchor : anchors) {
    if (anchor >= topo.vertex_count || !topo.referenced(anchor))
      throw Error("anchor vertex " + std::to_string(anchor) + " is not on the mesh");
    if (seen[anchor])
      throw Error("anchor vertex " + std::to_string(anchor) + " shares its component with another anchor");
    stack.push_back(anchor);
    seen[anchor] = 1;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      p.is_free[v] = 1;
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
        if (!seen[topo.ring[e]]) seen[topo.ring[e]] = 1, stack.push_back(topo.ring[e]);
    }
  }
  for (const uint32_t anchor : anchors) p.is_free[anchor] = 0;
  p.frames.assign(topo.vertex_count, Eigen::Matrix3d::Identity());
  p.positions = mesh.positions;
  for (size_t i = 0; i < topo.vertex_count; ++i)
    if (p.is_free[i]) p.positions[i].setZero();  // nothing of the original leaks into the unknowns
  for (const uint32_t anchor : anchors) p.frames[anchor] = enc.frames[anchor];
  solve_reference(topo, enc.coords, enc.transitions, p);
  return p.positions;
}

}  // namespace lrc::offline
