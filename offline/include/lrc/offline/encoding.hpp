// Rotation-invariant encoding of a mesh (lrc-math.md §1; paper Sec. 2-3):
// area-weighted normals, frames from a reference edge, local edge coordinates
// (a, b, L) per directed edge and frame transitions R_ij per undirected edge.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/topology.hpp"

#include <Eigen/Core>

#include <vector>

namespace lrc::offline {

struct Encoding {
  // Rings as in Topology, with every interior ring rotated to start at its
  // reference neighbour. Baked data: re-encodings of the same connectivity reuse it.
  Topology topology;
  std::vector<uint32_t>
      reference;  // per vertex: the neighbour whose edge defines b1 (UINT32_MAX if unreferenced)
  std::vector<Eigen::Vector3d> normals;      // N_i
  std::vector<Eigen::Matrix3d> frames;       // F_i = [b1 b2 N] (columns)
  std::vector<Eigen::Vector3d> coords;       // per ring entry: c_ik = F_i^T e_ik = (a, b, L)
  std::vector<Eigen::Matrix3d> transitions;  // per topology.edges[e] = {i, j}: R_ij = F_i^T F_j
};

// Encodes `mesh`, choosing each reference neighbour by the tie rule of §1 (longest
// tangential part; within 1e-9 relative of it, the smallest neighbour index).
// Throws Error naming the vertex when its normal or every tangential edge vanishes.
Encoding encode(const Mesh& mesh, const Topology& topology);

// Re-encodes another pose of the same connectivity with the rings and reference
// neighbours of `baked` (never chooses again: interpolation inputs must agree).
Encoding encode_like(const Mesh& mesh, const Encoding& baked);

// Area-weighted vertex normals (unit; zero for unreferenced vertices).
std::vector<Eigen::Vector3d> area_weighted_normals(const std::vector<Eigen::Vector3d>& positions,
                                                   const std::vector<Face>& faces);

}  // namespace lrc::offline
