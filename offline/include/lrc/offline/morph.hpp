// Shape interpolation between two poses of one connectivity (paper Sec. 4.1;
// lrc-math.md §5): the in-between at t interpolates the rotation-invariant forms,
// not the positions, so rotating parts rotate instead of shrinking.
//
//   Morph morph(a, b);              // encodes both, factors what does not depend on t
//   auto x = morph.at(0.5);         // one frame factorization + two solves per call
//
// Per directed edge (ring entry) the projected length sqrt(a^2+b^2) and L are
// interpolated linearly, and so are the angles between consecutive projected edges
// (unwrapped, so an interior vertex keeps its 2*pi); (a, b) are rebuilt from the
// accumulated angle relative to the reference edge (B's frames spun about their
// normals to best match A's: a gauge choice, exact at both ends). The transitions R_ij(t)
// are the geodesic R_A exp(t log(R_A^T R_B)) on SO(3); the two least-squares systems
// weight each equation by how coherent its transition's change is with its
// neighbours' (MorphOptions::coherence_angle). docs/morph.md has the why.
#pragma once

#include "lrc/offline/encoding.hpp"
#include "lrc/offline/mesh.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace lrc::offline {

// x -> rotation * x + translation.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return rotation * x + translation; }
};

// Least-squares rigid motion (Kabsch / orthogonal Procrustes, det +1) taking
// `from[i]` onto `to[i]` over the vertices with mask[i] != 0 (all when mask is
// empty). Throws Error when the sizes differ or no vertex is selected.
RigidTransform rigid_align(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                           const std::vector<uint8_t>& mask = {});

struct MorphOptions {
  // Solved frames are replaced by their nearest rotation before the position step.
  // Geodesically interpolated transitions are not exactly consistent around a face,
  // so the least-squares frames shrink slightly away from the anchor; this undoes it.
  bool normalize_frames = true;
  // Robust weights (radians): the frame equation of an edge whose transition changes
  // by theta between the poses is weighted exp(-(theta / coherence_angle)^2), a
  // vertex's position equations by the same of its ring's mean theta (plus a floor
  // of 1e-3). Smooth deformations change transitions by a few degrees per edge and
  // keep weights near 1; crumpled regions of a pose (deformation-transfer output,
  // scans) do not bend the rest of the in-between as they do with uniform weights. Exact at t = 0 and 1
  // whatever the value. 0 (or not finite): uniform weights, the paper's systems as written.
  double coherence_angle = 0.3;
  // Anchor vertex per connected component: its frame and position are prescribed
  // (interpolated between the rigidly aligned inputs). Empty: for each component the
  // vertex nearest that component's centroid in A (ties: smallest index).
  std::vector<uint32_t> anchors;
};

class Morph {
 public:
  // Encodes A with encode() and B with encode_like(B, encoding of A), rigidly aligns
  // B to A and factors the position system. Throws Error("different connectivity:
  // ...") unless same_connectivity(a, b), and Error for meshes that cannot be
  // encoded (run validate_mesh() first for a full report).
  Morph(const Mesh& a, const Mesh& b, const MorphOptions& options = {});
  ~Morph();
  Morph(Morph&&) noexcept;
  Morph& operator=(Morph&&) noexcept;

  // The in-between at t (t = 0: A, t = 1: B rigidly aligned to A; other t
  // extrapolate). Placed rigidly onto the linear blend (1-t) A + t B_aligned, per
  // connected component, so a sequence does not jump. Unreferenced vertices follow
  // the linear blend. Not thread-safe (reuses the factorization's workspace).
  std::vector<Eigen::Vector3d> at(double t);

  // The baseline the paper compares against: (1-t) A + t B_aligned.
  std::vector<Eigen::Vector3d> linear(double t) const;

  // The interpolated forms at t, per ring entry of encoding_a().topology / per
  // topology.edges entry (exposed for tests and tools).
  std::vector<Eigen::Vector3d> coords_at(double t) const;
  std::vector<Eigen::Matrix3d> transitions_at(double t) const;

  const std::vector<Face>& faces() const;
  const Encoding& encoding_a() const;
  const Encoding& encoding_b() const;       // of B as given (the encoding is rotation invariant)
  const RigidTransform& alignment() const;  // B -> A
  const std::vector<uint32_t>& anchors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One in-between as a mesh (prepares a Morph: use the class for sequences).
Mesh morph(const Mesh& a, const Mesh& b, double t, const MorphOptions& options = {});

}  // namespace lrc::offline
