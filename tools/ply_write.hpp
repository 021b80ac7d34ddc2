// The PLY that lrc-pose and lrc-morph write for `-o NAME.ply`: binary little-endian
// (whatever the host), one vertex element with float x, y, z and, when normals are
// given, float nx, ny, nz; one face element with a `uchar uint vertex_indices` list
// of 3 per triangle. lrc-bake's PLY importer (and any PLY reader) reads it back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace lrc::tools {

// The file's bytes: `vertex_count` positions (3 floats each) and, unless `normals`
// is null, as many normals; `face_count` triangles of `indices` (3 each, < vertex_count).
// `uvs` (2 floats per vertex; null: none) adds float u, v properties after the normals.
std::string ply_bytes(const float* positions, const float* normals, size_t vertex_count,
                      const uint32_t* indices, size_t face_count, const float* uvs = nullptr);

// ply_bytes() written atomically to `path`. Returns "" or the error (naming the path).
std::string write_ply_file(const std::string& path, const float* positions, const float* normals,
                           size_t vertex_count, const uint32_t* indices, size_t face_count,
                           const float* uvs = nullptr);

}  // namespace lrc::tools
