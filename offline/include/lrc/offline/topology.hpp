// Ordered one-rings and the undirected edge list of a validated manifold mesh.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace lrc::offline {

struct Topology {
  size_t vertex_count = 0;
  // Ordered 1-rings (lrc-math.md §1) in CSR form: the neighbours of vertex i are
  // ring[ring_begin[i] .. ring_begin[i + 1]), counter-clockwise about the outward
  // normal. An open fan (boundary vertex) runs from one boundary edge to the other.
  std::vector<uint32_t> ring_begin;
  std::vector<uint32_t> ring;
  std::vector<uint32_t> ring_edge;  // ring entry -> index into `edges`
  std::vector<uint8_t> boundary;    // 1: open fan
  // Undirected edges {i, j} with i < j, sorted.
  std::vector<std::array<uint32_t, 2>> edges;

  uint32_t degree(size_t i) const { return ring_begin[i + 1] - ring_begin[i]; }
  bool referenced(size_t i) const { return degree(i) > 0; }
  // Index of `neighbour` in i's ring (absolute ring entry), or UINT32_MAX.
  uint32_t find_entry(size_t i, uint32_t neighbour) const;
};

// Builds the rings from the faces' orientation: a face (i, a, b) says b follows a
// counter-clockwise around i. Throws Error naming the vertex when its faces do not
// form one fan (run validate_mesh() first for the full report).
Topology build_topology(const Mesh& mesh);

// Same connectivity? (equal vertex counts and identical face lists)
bool same_connectivity(const Mesh& a, const Mesh& b);

// The first difference between two connectivities, for messages, or "" when they are
// the same: "A has 10 vertices, B has 12", "A has 8 faces, B has 9" or
// "face 3 is (0 1 2) in A but (0 2 1) in B", with `a_name` / `b_name` for A and B.
// Both morph (pose A vs pose B) and repair (the plan vs a pose) report through it.
std::string connectivity_difference(size_t a_vertices, const std::vector<Face>& a_faces, size_t b_vertices,
                                    const std::vector<Face>& b_faces, const std::string& a_name,
                                    const std::string& b_name);

}  // namespace lrc::offline
