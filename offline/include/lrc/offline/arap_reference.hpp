// An independent double-precision as-rigid-as-possible solver (Sorkine & Alexa
// 2007; lrc-math.md §4c) on one ROI with the baked asset's constraints: the
// fixed boundary at rest, each handle placed rigidly by x = R (x_rest - p) + p + t.
// It is the oracle of the runtime's refinement (PoseJob::iterations): same energy,
// same weights, same constraints, solved with Eigen and SVD polar factors, and
// iterated to convergence. It is also a reference for the cotangent weights.
//
// Energy, summed over the directed edges i -> j of the region with at least one
// free endpoint (terms with both ends constrained are constant):
//     E = sum w_ij || (x_j - x_i) - R_i e_ij ||^2,   e_ij = x_j_rest - x_i_rest,
// R_i: free vertices' rotations (local step), identity on the fixed set, the
// handle's rotation on its vertices. For fixed R the minimizer over the free x is
// the position system 2 L x = b of §4b.3 with M_i := R_i.
//
// With ConstrainedRotations::fitted (CGAL's Surface_mesh_deformation, and the
// runtime's refinement of bakes with CFAN) the constrained vertices get rotations of
// their own too, fitted in the local step to their whole rest fan (every mesh edge,
// to free, constrained and outside vertices) and used in the energy and the global
// step; their positions stay placed as above. Their terms are then counted over
// all their edges.
//
// Position-only handles (their rotation is not given): each iteration their
// rotation is the polar factor of the covariance, about the pivot, of the handle's
// one-ring (the free vertices adjacent to a handle vertex, counted once per such
// edge): sum (x_k - p - t) (x_k_rest - p)^T. With `initial_swing` the first
// placement uses the swing rotation that carries the direction from the fixed
// boundary's rest centroid to the pivot onto the direction to the target p + t.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lrc::offline {

enum class ArapWeights {
  uniform,    // w_ij = 1: the paper's Laplacian, the factor the runtime bakes
  cotangent,  // w_ij = (cot a + cot b) / 2 of the angles opposite the edge, clamped to [kMin,
              // kMax]CotangentWeight
};
// Clamp of the cotangent weights (times the mean positive weight): obtuse angles
// make them negative or zero, which would break the energy's convexity and the
// Laplacian's positive definiteness (the baked factor must stay SPD, an M-matrix);
// sliver triangles make them huge (cot of a ~0 angle), which would wreck its
// conditioning. The spread max/min <= 1e6 stays inside the loader's bound
// (format::kMaxEdgeWeightSpread). Where the mean exceeds 1e3 (a mesh of slivers:
// over well-shaped triangles it is about 0.6) the clamped weights are divided by the
// mean, so the largest stays within format::kMaxEdgeWeight too; a common factor on
// every weight changes no solve (the Laplacian and its right-hand sides scale together).
constexpr double kMinCotangentWeight = 1e-3;
constexpr double kMaxCotangentWeight = 1e3;

// Per-edge weights (per topology.edges entry) of the chosen kind.
std::vector<double> arap_edge_weights(const Mesh& mesh, const Topology& topology, ArapWeights weights);

enum class ConstrainedRotations {
  held,    // identity on the fixed set, the handle's rotation on its vertices (lrc-math.md §4c)
  fitted,  // fitted per constrained vertex to its rest fan, as CGAL does for control vertices
};

struct ArapHandleInput {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();  // A (its polar rotation is used as R)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  bool position_only = false;  // R inferred (see above); `linear` ignored
};

struct ArapOptions {
  int max_iterations = 2000;
  double tolerance = 1e-12;   // stop when the relative energy decrease of an iteration is below this
  bool initial_swing = true;  // position-only handles start at the swing rotation (else at identity)
};

struct ArapSolution {
  std::vector<Eigen::Vector3d> positions;  // whole mesh
  std::vector<double> energy;              // energy[k]: after k iterations (energy[0]: the initial positions)
  std::vector<Eigen::Matrix3d> handle_rotations;  // per handle of the ROI, at the end
  int iterations = 0;
  bool converged = false;
};

class ArapReference {
 public:
  // Same ROI classification as the baker (classify_roi). Throws Error as it does.
  ArapReference(const Mesh& mesh, const Topology& topology, const RoiSpec& roi,
                ArapWeights weights = ArapWeights::uniform,
                ConstrainedRotations constrained = ConstrainedRotations::held);
  ~ArapReference();
  ArapReference(ArapReference&&) noexcept;
  ArapReference& operator=(ArapReference&&) noexcept;

  // Iterates local/global steps from `initial` (whole mesh; null: the rest pose with
  // the handles placed) until converged or max_iterations. One input per handle of the ROI.
  ArapSolution solve(const std::vector<ArapHandleInput>& handles, const ArapOptions& options = {},
                     const std::vector<Eigen::Vector3d>* initial = nullptr) const;

  // The energy of given positions with every free rotation optimal (SVD), the fixed
  // set at identity and each handle's rotation as given (for a position-only handle,
  // the fit of its ring in `positions`); with ConstrainedRotations::fitted every
  // constrained vertex's rotation optimal too.
  double energy(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<ArapHandleInput>& handles) const;

  // The k = 0 rotation of a position-only handle: swing of (p - c_fixed) onto (p + t - c_fixed).
  Eigen::Matrix3d swing_rotation(size_t handle, const Eigen::Vector3d& translation) const;

  const RoiRoles& roles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Relative edge-length change |(|x_i - x_j| / |x_i_rest - x_j_rest|) - 1| over the
// edges with at least one free endpoint of the ROI: mean and max.
struct EdgeDistortion {
  double mean = 0, max = 0;
  size_t edges = 0;
};
EdgeDistortion edge_distortion(const Topology& topology, const RoiRoles& roles,
                               const std::vector<Eigen::Vector3d>& rest,
                               const std::vector<Eigen::Vector3d>& posed);

}  // namespace lrc::offline
