// Mesh validation: everything that makes a mesh unfit for LRC encoding, each
// problem naming the element (face index, vertex index, edge as a vertex pair).
#pragma once

#include "lrc/offline/mesh.hpp"

#include <string>
#include <vector>

namespace lrc::offline {

// The largest coordinate magnitude the runtime's loader accepts for rest positions
// and handle pivots (runtime/src/asset_loader.cpp: all_finite's default limit and the
// pivot check). The baker refuses larger values instead of writing an asset that
// fails to load with bad_mesh / bad_roi.
constexpr double kMaxCoordinate = 1e15;
// "a coordinate of magnitude 1e+16, beyond the 1e+15 the runtime loads", for messages.
std::string coordinate_limit_message(double magnitude);

struct MeshReport {
  size_t vertices = 0;             // in the file
  size_t referenced_vertices = 0;  // used by some face
  size_t faces = 0;
  size_t edges = 0;
  size_t boundary_edges = 0;
  size_t boundary_loops = 0;
  size_t components = 0;              // over referenced vertices, connected through faces
  bool manifold = false;              // no non-manifold edge or vertex and consistently oriented
  std::vector<std::string> problems;  // each makes the mesh unbakeable
  std::vector<std::string> warnings;  // e.g. unreferenced vertices (kept out of the deformation)
  bool ok() const { return problems.empty(); }
};

// Checks: empty mesh; face indices out of range or repeated within a face;
// NaN/Inf coordinates or coordinates beyond kMaxCoordinate; zero-area faces; non-manifold edges (3+ faces, or
// the same directed edge twice); inconsistent orientation between neighbouring faces; non-manifold (bowtie)
// vertices whose faces form more than one fan. Lists are capped (first 20 of each kind, then "... and N
// more"). Orientation is checked per directed edge: each directed edge used by two or more faces is one
// problem (a 4-face edge can count twice, once per direction). A face is zero-area when its area <= 1e-14 *
// bounding_box_diagonal^2. Faces with bad indices are left out of the edge, fan and component statistics.
MeshReport validate_mesh(const Mesh& mesh);

}  // namespace lrc::offline
