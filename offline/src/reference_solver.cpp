#include "lrc/offline/reference_solver.hpp"

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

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
    throw Error(std::string(what) + ": the reduced system is singular (a free component has no constrained neighbour)");
}

}  // namespace

void solve_reference(const Topology& topo, const std::vector<Eigen::Vector3d>& coords,
                     const std::vector<Eigen::Matrix3d>& transitions, ReferenceProblem& p) {
  const size_t n = topo.vertex_count;
  std::vector<int> unknown(n, -1);
  int count = 0;
  for (size_t i = 0; i < n; ++i)
    if (p.is_free[i] && topo.referenced(i)) unknown[i] = count++;
  if (count == 0) return;

  // Step 1 (Eq. 1): E_F = sum_edges ||F_j - F_i R_ij||^2. Each spatial row of F is an
  // independent right-hand side; unknown block u_i = F_i^T (3x3, one column per row).
  std::vector<Triplet> kf;
  Eigen::MatrixXd bf = Eigen::MatrixXd::Zero(3 * count, 3);
  auto add_block = [&](int r, int c, const Eigen::Matrix3d& b) {
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 3; ++d)
        if (b(a, d) != 0) kf.emplace_back(3 * r + a, 3 * c + d, b(a, d));
  };
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const uint32_t i = topo.edges[e][0], j = topo.edges[e][1];
    const int ui = unknown[i], uj = unknown[j];
    if (ui < 0 && uj < 0) continue;
    const Eigen::Matrix3d& r = transitions[e];
    // Residual u_j - R^T u_i: gradient (R R^T u_i - R u_j) for i, (u_j - R^T u_i) for j.
    if (ui >= 0) {
      add_block(ui, ui, r * r.transpose());
      if (uj >= 0) add_block(ui, uj, -r);
      else bf.block<3, 3>(3 * ui, 0) += r * p.frames[j].transpose();
    }
    if (uj >= 0) {
      add_block(uj, uj, Eigen::Matrix3d::Identity());
      if (ui >= 0) add_block(uj, ui, -r.transpose());
      else bf.block<3, 3>(3 * uj, 0) += r.transpose() * p.frames[i].transpose();
    }
  }
  Sparse kmat(3 * count, 3 * count);
  kmat.setFromTriplets(kf.begin(), kf.end());
  Eigen::SimplicialLDLT<Sparse> frame_solver;
  factor_or_throw(frame_solver, kmat, "frame system K_F");
  const Eigen::MatrixXd uf = frame_solver.solve(bf);
  for (size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0) {
      p.frames[i] = uf.block<3, 3>(3 * unknown[i], 0).transpose();
      if (p.normalize_frames) p.frames[i] = nearest_rotation(p.frames[i]);
    }

  // Step 2 (Eq. 5): sum over directed edges ||x_j - x_i - F_i c_ij||^2, matrix 2L.
  std::vector<Triplet> lx;
  Eigen::MatrixXd bx = Eigen::MatrixXd::Zero(count, 3);
  for (size_t i = 0; i < n; ++i) {
    if (unknown[i] < 0) continue;
    const int ui = unknown[i];
    lx.emplace_back(ui, ui, 2.0 * topo.degree(i));
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const uint32_t j = topo.ring[e];
      const uint32_t back = topo.find_entry(j, static_cast<uint32_t>(i));
      const Eigen::Vector3d t_ij = p.frames[i] * coords[e];
      const Eigen::Vector3d t_ji = p.frames[j] * coords[back];
      bx.row(ui) += (t_ji - t_ij).transpose();
      if (unknown[j] >= 0) lx.emplace_back(ui, unknown[j], -2.0);
      else bx.row(ui) += 2.0 * p.positions[j].transpose();
    }
  }
  Sparse lmat(count, count);
  lmat.setFromTriplets(lx.begin(), lx.end());
  Eigen::SimplicialLDLT<Sparse> position_solver;
  factor_or_throw(position_solver, lmat, "position system");
  const Eigen::MatrixXd xs = position_solver.solve(bx);
  for (size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0) p.positions[i] = xs.row(unknown[i]).transpose();
}

std::vector<Eigen::Vector3d> reconstruct_from_anchor(const Mesh& mesh, const Encoding& enc, uint32_t anchor) {
  const Topology& topo = enc.topology;
  if (anchor >= topo.vertex_count || !topo.referenced(anchor)) throw Error("anchor vertex " + std::to_string(anchor) + " is not on the mesh");
  // The anchor's connected component is free; everything else is left alone.
  ReferenceProblem p;
  p.is_free.assign(topo.vertex_count, 0);
  std::vector<uint32_t> stack = {anchor};
  std::vector<uint8_t> seen(topo.vertex_count, 0);
  seen[anchor] = 1;
  while (!stack.empty()) {
    const uint32_t v = stack.back();
    stack.pop_back();
    p.is_free[v] = 1;
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
      if (!seen[topo.ring[e]]) seen[topo.ring[e]] = 1, stack.push_back(topo.ring[e]);
  }
  p.is_free[anchor] = 0;
  p.frames.assign(topo.vertex_count, Eigen::Matrix3d::Identity());
  p.positions = mesh.positions;
  for (size_t i = 0; i < topo.vertex_count; ++i)
    if (p.is_free[i]) p.positions[i].setZero();  // nothing of the original leaks into the unknowns
  p.frames[anchor] = enc.frames[anchor];
  solve_reference(topo, enc.coords, enc.transitions, p);
  return p.positions;
}

}  // namespace lrc::offline
