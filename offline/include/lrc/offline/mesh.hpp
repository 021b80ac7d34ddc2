// The mesh types every offline stage shares.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "lrc/offline/skin.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace lrc::offline {

// Offline stages report bad input by throwing this, with a message that names the
// element (file, line or byte, face, vertex). Tools print what() and exit non-zero.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Face = std::array<uint32_t, 3>;

// The topological (welded) mesh used for deformation. Vertex i here is vertex i
// of an OBJ/OFF/PLY file; glTF vertices split at seams are welded by position.
struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Face> faces;  // CCW seen from outside
};

// The render mesh as the file stores it: vertices split at UV/normal seams.
// faces[f] is Mesh::faces[f] in render-vertex indices; every render vertex maps
// to one welded vertex, so the runtime can write every render vertex.
struct RenderTopology {
  std::vector<uint32_t> render_to_vertex;
  std::vector<Face> faces;
};

struct ImportedMesh {
  Mesh mesh;
  RenderTopology render;
  Rig rig;  // a skinned glTF mesh's skeleton, weights and clips; empty otherwise
  std::vector<std::string> warnings;  // e.g. polygons triangulated, attributes ignored
};

double bounding_box_diagonal(const std::vector<Eigen::Vector3d>& positions);

// "a b c": a face's vertex indices, for messages.
std::string face_string(const Face& f);

}  // namespace lrc::offline
