// The paper's full two-system reconstruction in double precision (lrc-math.md
// §2-3; paper Eq. 1 and Eq. 5): first the 3n x 3n frame system K_F, then the
// position system 2L x = b. This is the reference that the runtime's one-factor
// path (§4b) must match, and the solver behind exact reconstruction and shape
// interpolation (where transitions do not come from one rest frame field).
#pragma once

#include "lrc/offline/encoding.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lrc::offline {

struct ReferenceProblem {
  // Per vertex: 1 = unknown. Every other vertex adjacent to an unknown one is a
  // constraint whose frame and position are read from `frames` / `positions`.
  std::vector<uint8_t> is_free;
  std::vector<Eigen::Matrix3d> frames;  // in: constrained frames; out: solved frames of free vertices
  std::vector<Eigen::Vector3d>
      positions;  // in: constrained positions; out: solved positions of free vertices
  // Replace each solved frame by its nearest rotation before the position step
  // (paper Sec. 4: needed for rotations beyond a few tens of degrees).
  bool normalize_frames = false;
};

// Optional least-squares weights (empty: all 1). Any positive weights leave an exact
// encoding's solution unchanged (both systems are then consistent); they decide how
// disagreeing forms (shape interpolation) are traded off.
struct ReferenceWeights {
  std::vector<double> edge;   // per topology.edges entry: the frame equation F_j = F_i R_ij
  std::vector<double> entry;  // per ring entry i->j: the position equation x_j - x_i = F_i c_ij
};

// The two systems on a fixed set of unknowns. The sparsity of K_F and the factor
// of 2L depend only on the topology and the free set, so they are analysed and
// factored once; set_transitions() refactors K_F numerically (shape interpolation
// changes R_ij with t, an edit with fixed R_ij sets them once), solve() is two
// right-hand sides and two substitutions. Free vertices used by no face are skipped.
class ReferenceSolver {
 public:
  // Throws Error when a free component has no constrained neighbour (singular).
  // Throws Error for weights of the wrong count or not positive and finite.
  ReferenceSolver(const Topology& topology, const std::vector<uint8_t>& is_free,
                  const ReferenceWeights& weights = {});
  ~ReferenceSolver();
  ReferenceSolver(ReferenceSolver&&) noexcept;
  ReferenceSolver& operator=(ReferenceSolver&&) noexcept;

  // `transitions` per topology.edges entry (R_ij for i < j). Must precede solve().
  void set_transitions(const std::vector<Eigen::Matrix3d>& transitions);
  // frames / positions: in, the constrained vertices' values; out, the free ones'.
  // `coords` per ring entry. normalize_frames: nearest rotation before step 2.
  void solve(const std::vector<Eigen::Vector3d>& coords, std::vector<Eigen::Matrix3d>& frames,
             std::vector<Eigen::Vector3d>& positions, bool normalize_frames) const;
  int unknown_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Solves both systems on the free vertices (a ReferenceSolver used once). `coords` are per ring entry of
// `topology` and `transitions` per topology.edges entry (R_ij for i < j).
// Throws Error when a free component has no constrained neighbour (singular).
void solve_reference(const Topology& topology, const std::vector<Eigen::Vector3d>& coords,
                     const std::vector<Eigen::Matrix3d>& transitions, ReferenceProblem& problem);

// Nearest rotation (polar factor with det +1) of a 3x3 matrix, via SVD.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// Exact reconstruction (paper Theorems 3.2/3.3): fixes vertex `anchor`'s frame and
// position and solves for everything else in its connected component. Returns
// positions (unreferenced vertices and other components keep `mesh`'s positions).
std::vector<Eigen::Vector3d> reconstruct_from_anchor(const Mesh& mesh, const Encoding& encoding,
                                                     uint32_t anchor);
// The same for several components in one solve: one anchor per component (an
// anchor sharing a component with an earlier one is an Error). The systems are
// block diagonal over components, so this is reconstruct_from_anchor per component
// at the cost of one factorization (lrc-bake --inspect on 20,000 components).
std::vector<Eigen::Vector3d> reconstruct_from_anchors(const Mesh& mesh, const Encoding& encoding,
                                                      const std::vector<uint32_t>& anchors);

}  // namespace lrc::offline
