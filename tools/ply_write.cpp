#include "ply_write.hpp"

#include "atomic_file.hpp"
#include "little_endian.hpp"

namespace lrc::tools {

std::string ply_bytes(const float* positions, const float* normals, size_t vertex_count,
                      const uint32_t* indices, size_t face_count, const float* uvs) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by lrc\nelement vertex " +
                    std::to_string(vertex_count) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (uvs) out += "property float u\nproperty float v\n";
  out += "element face " + std::to_string(face_count) +
         "\nproperty list uchar uint vertex_indices\nend_header\n";
  out.reserve(out.size() + vertex_count * (normals ? 24 : 12) + face_count * 13);
  for (size_t v = 0; v < vertex_count; ++v) {
    for (int c = 0; c < 3; ++c) put_f32(out, positions[3 * v + size_t(c)]);
    if (normals)
      for (int c = 0; c < 3; ++c) put_f32(out, normals[3 * v + size_t(c)]);
    if (uvs)
      for (int c = 0; c < 2; ++c) put_f32(out, uvs[2 * v + size_t(c)]);
  }
  for (size_t f = 0; f < face_count; ++f) {
    out.push_back(char(3));
    for (int c = 0; c < 3; ++c) put_u32(out, indices[3 * f + size_t(c)]);
  }
  return out;
}

std::string write_ply_file(const std::string& path, const float* positions, const float* normals,
                           size_t vertex_count, const uint32_t* indices, size_t face_count,
                           const float* uvs) {
  const std::string bytes = ply_bytes(positions, normals, vertex_count, indices, face_count, uvs);
  return write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace lrc::tools
