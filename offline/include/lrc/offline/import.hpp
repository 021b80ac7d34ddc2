// Mesh import: OBJ, OFF, PLY (ASCII, binary little-endian), glTF 2.0 (.gltf, .glb).
//
// Importers only parse; they throw Error on anything they cannot read (truncated
// files, counts that lie, out-of-range or zero indices, NaN/Inf coordinates), with
// the line or byte offset in the message. Topological checks (manifoldness,
// orientation, zero-area faces) are validate_mesh()'s job (validate.hpp).
// Polygons with more than 3 corners are fan-triangulated (a warning says so).
#pragma once

#include "lrc/offline/mesh.hpp"

#include <cstddef>
#include <string>

namespace lrc::offline {

enum class MeshFormat { obj, off, ply, gltf, glb };

struct ImportOptions {
  // Which glTF mesh (every triangle primitive of it is imported). -1: mesh 0, and
  // where it is skinned every other mesh bound to its skin too (docs/skins.md).
  int gltf_mesh = -1;
  // Non-empty: the glTF mesh of this name instead (an error names the file's meshes
  // when none or several have it). set_gltf_mesh() reads lrc-bake's --mesh NAME|INDEX.
  std::string gltf_mesh_name;
  // glTF external buffer URIs resolve relative to the .gltf's folder and must name a
  // regular file inside this folder (after following symbolic links); absolute
  // paths, `..` escapes and links leading out are refused, so are FIFOs, directories
  // and devices. Empty: the .gltf file's own folder (import_mesh_memory: no file is
  // read at all). Image URIs are never read (images are unused).
  std::string resource_root;
};

// `--mesh NAME|INDEX`: digits only set options.gltf_mesh, anything else gltf_mesh_name.
void set_gltf_mesh(ImportOptions& options, const std::string& name_or_index);

// Format from the extension (case-insensitive); throws Error for unknown ones.
MeshFormat mesh_format_from_path(const std::string& path);

ImportedMesh import_mesh_file(const std::string& path, const ImportOptions& options = {});
// `name` is used in messages only. A .gltf read from memory cannot reference
// external buffers (data: URIs only) unless options.resource_root is set: then its
// URIs resolve inside that folder; import_mesh_file resolves them beside the file.
ImportedMesh import_mesh_memory(const void* data, size_t size, MeshFormat format,
                                const std::string& name = "<memory>", const ImportOptions& options = {});

// An OBJ's text: v lines (%.17g, exact for doubles), then f lines (1-based). Throws
// Error, `name` first, for a non-finite coordinate or a face index out of range (a
// file that could not be read back). The tools write it atomically (tools/offline_files.hpp).
std::string obj_text(const std::vector<Eigen::Vector3d>& positions, const std::vector<Face>& faces,
                     const std::string& name = "<obj>");

}  // namespace lrc::offline
