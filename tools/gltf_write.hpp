// The glTF 2.0 that lrc-pose writes for `-o NAME.glb|NAME.gltf` without --source: one
// mesh of the posed render vertices (POSITION, NORMAL, TANGENT when given, TEXCOORD_n
// for each UV set, uint32 indices), in one node of one scene, nothing else. .glb: the
// binary container; .gltf: the same JSON with its buffer embedded as a
// base64 data: URI, so the file stands alone. Deterministic: the same input gives the
// same bytes. Runtime-only (no JSON library): lrc-pose writes it without lrc::offline.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace lrc::tools {

struct GltfMeshView {
  size_t vertex_count = 0;
  const float* positions = nullptr;       // 3 floats a vertex
  const float* normals = nullptr;         // 3 floats a vertex, unit length
  const float* tangents = nullptr;        // 4 floats a vertex (xyz unit, w = +-1), or null: no TANGENT
  const float* const* uv_sets = nullptr;  // uv_set_count pointers, 2 floats a vertex each, written as given
  uint32_t uv_set_count = 0;
  size_t face_count = 0;
  const uint32_t* indices = nullptr;  // 3 a face, each < vertex_count
  std::string generator = "lrc";      // asset.generator
  std::string name = "lrc";           // the node's and the mesh's name
};

// The GLB bytes, or "" with *error set (an index out of range, a non-finite value, a
// file over GLB's 4 GiB).
std::string gltf_glb_bytes(const GltfMeshView& mesh, std::string* error);
// The .gltf text (same checks).
std::string gltf_text(const GltfMeshView& mesh, std::string* error);
// One of the two, by `binary`, written atomically to `path`. Returns "" or the error.
std::string write_gltf_file(const std::string& path, const GltfMeshView& mesh, bool binary);

// RFC 4648 base64 with '=' padding (the data: URIs of .gltf files).
std::string base64(const uint8_t* data, size_t size);

}  // namespace lrc::tools
