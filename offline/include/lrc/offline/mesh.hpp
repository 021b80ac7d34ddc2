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

// What rendering needs per render vertex, beyond the position (all optional; an
// empty vector means the file has none). Indexed like RenderTopology::render_to_vertex.
struct RenderAttributes {
  // Texture coordinates, every set the file has (glTF TEXCOORD_0, _1, ...; OBJ vt;
  // PLY u/v or s/t), as stored: no V flip.
  std::vector<std::vector<Eigen::Vector2f>> uv_sets;
  // Normal group of each render vertex: render vertices of one welded vertex with
  // the same authored normal share a group (UV seams stay smooth); a different
  // authored normal is a hard edge; a flat-shaded face's corners (glTF primitive
  // without NORMAL) are groups of their own. Per frame the runtime writes one
  // area-weighted normal per group over the faces with a corner in it. Empty:
  // one group per welded vertex (smooth everywhere).
  std::vector<uint32_t> normal_groups;
  // Rest tangents (glTF TANGENT): xyz and w = handedness (+1 or -1).
  std::vector<Eigen::Vector4f> tangents;
  // Authored normals (glTF NORMAL, OBJ vn, PLY nx/ny/nz) in the rest pose's space
  // (a glTF instance's world, a skinned mesh's rest skin): NaN in x where none was
  // authored (a flat primitive's corners, OBJ corners without vn). Not necessarily
  // unit; the bake normalizes them (ANRM section).
  std::vector<Eigen::Vector3f> normals;

  bool empty() const {
    return uv_sets.empty() && normal_groups.empty() && tangents.empty() && normals.empty();
  }
};

// Groups render vertices by (welded vertex, authored normal): `normals` holds per
// render vertex its authored normal, or NaN in x for "none" (smooth), and
// `own_group` (may be empty) marks render vertices that get a group of their own
// (flat-shaded corners). Groups are numbered in first-appearance order.
std::vector<uint32_t> normal_groups_from(const std::vector<uint32_t>& render_to_vertex,
                                         const std::vector<Eigen::Vector3f>& normals,
                                         const std::vector<uint8_t>& own_group);

// Where a glTF import's render vertices come from (empty for other formats), so a
// tool can write posed geometry back into a copy of the file (gltf_copy.hpp): the
// node instances the importer placed (instance k's render vertices follow k - 1's)
// (each of its own glTF mesh: several meshes bound to one skin are imported
// together, docs/skins.md) and, per render vertex, its instance, primitive (index
// in that instance's mesh's primitives) and vertex (index in that primitive's attribute accessors). A flat
// primitive's corners (no NORMAL) are render vertices of their own, so several
// render vertices may name one file vertex.
struct GltfRenderSource {
  struct Instance {
    int32_t node = -1;  // -1: no node instances the mesh (imported as stored)
    int32_t skin = -1;  // the node's skin: the rest pose is that skin at the rest transforms
    int32_t mesh = 0;   // the glTF mesh it places
    Eigen::Matrix4d world = Eigen::Matrix4d::Identity();  // the node's world matrix (unused when skinned)
  };
  struct Vertex {
    uint32_t instance = 0, primitive = 0, vertex = 0;
  };
  int32_t mesh = -1;  // the imported glTF mesh (the first one where several are)
  // Every mesh of the file (`lrc-bake --inspect` lists them): its name, the scene
  // nodes instancing it, and the skin of the first of them that has one (-1: none).
  struct MeshInfo {
    std::string name;
    uint32_t primitives = 0, nodes = 0;
    int32_t skin = -1;
    bool imported = false;  // an instance of it is among `instances`
  };
  std::vector<MeshInfo> meshes;
  std::vector<Instance> instances;
  std::vector<Vertex> vertices;  // per render vertex
};

// A file an import or a bake read, for the asset's INPT section (docs/format.md
// "Inputs"): its path as given, its role (lrc::format::InputRole: 1 mesh, 2 buffer,
// 3 spec, 4 selection), and the size and FNV-1a 64 digest of the bytes read.
struct InputFile {
  std::string path;
  uint32_t role = 0;
  uint64_t size = 0;
  uint64_t digest = 0;
};

struct ImportedMesh {
  Mesh mesh;
  RenderTopology render;
  RenderAttributes attributes;        // UVs, normal split, tangents of the render vertices
  Rig rig;                            // a skinned glTF mesh's skeleton, weights and clips; empty otherwise
  std::vector<std::string> warnings;  // e.g. polygons triangulated, attributes ignored
  GltfRenderSource gltf_source;       // glTF only: each render vertex's instance, primitive, vertex
  // import_mesh_file() only: the files read, the mesh first, then a glTF's external buffers.
  std::vector<InputFile> inputs;
};

double bounding_box_diagonal(const std::vector<Eigen::Vector3d>& positions);

// "a b c": a face's vertex indices, for messages.
std::string face_string(const Face& f);

}  // namespace lrc::offline
