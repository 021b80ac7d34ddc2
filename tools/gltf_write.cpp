// gltf_write.hpp: the JSON is written by hand (the runtime tools have no JSON
// library), every accessor with exactly the fields glTF 2.0 requires (min and max on
// POSITION); buffer views are 4-byte aligned, one per attribute.
#include "gltf_write.hpp"

#include "atomic_file.hpp"
#include "little_endian.hpp"
#include "tool_cli.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace lrc::tools {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// The binary chunk and the JSON arrays that describe it, built attribute by attribute.
struct Builder {
  std::string bin, views, accessors;
  int count = 0;

  // `components` floats per element, `elements` elements (little-endian IEEE-754 bits).
  int floats(const float* data, size_t elements, int components, const char* type, bool bounds) {
    const size_t at = bin.size();
    for (size_t i = 0; i < elements * size_t(components); ++i) put_f32(bin, data[i]);
    std::string minmax;
    if (bounds) {
      std::string lo = "[", hi = "[";
      for (int c = 0; c < components; ++c) {
        float mn = std::numeric_limits<float>::max(), mx = -mn;
        for (size_t e = 0; e < elements; ++e)
          mn = std::fmin(mn, data[e * size_t(components) + size_t(c)]),
          mx = std::fmax(mx, data[e * size_t(components) + size_t(c)]);
        lo += (c ? "," : "") + number(mn);
        hi += (c ? "," : "") + number(mx);
      }
      minmax = ",\"min\":" + lo + "],\"max\":" + hi + "]";
    }
    return add(at, elements, 5126, type, 34962, minmax);
  }

  int indices(const uint32_t* data, size_t count_) {
    const size_t at = bin.size();
    for (size_t i = 0; i < count_; ++i) put_u32(bin, data[i]);
    return add(at, count_, 5125, "SCALAR", 34963, "");
  }

  int add(size_t at, size_t elements, int component_type, const char* type, int target,
          const std::string& minmax) {
    const std::string sep = count ? "," : "";
    views += sep + "{\"buffer\":0,\"byteOffset\":" + std::to_string(at) +
             ",\"byteLength\":" + std::to_string(bin.size() - at) + ",\"target\":" + std::to_string(target) +
             "}";
    accessors += sep + "{\"bufferView\":" + std::to_string(count) +
                 ",\"componentType\":" + std::to_string(component_type) +
                 ",\"count\":" + std::to_string(elements) + ",\"type\":\"" + type + "\"" + minmax + "}";
    return count++;
  }
};

std::string check(const GltfMeshView& m) {
  if (!m.positions || !m.normals || (m.face_count && !m.indices))
    return "glTF: positions, normals and indices are required";
  if (m.uv_set_count && !m.uv_sets) return "glTF: uv_set_count without uv_sets";
  for (size_t i = 0; i < 3 * m.face_count; ++i)
    if (m.indices[i] >= m.vertex_count)
      return "glTF: face " + std::to_string(i / 3) + " names vertex " + std::to_string(m.indices[i]) +
             " of " + std::to_string(m.vertex_count);
  for (size_t v = 0; v < m.vertex_count; ++v) {
    bool finite = true;
    for (int c = 0; c < 3; ++c)
      finite &= std::isfinite(m.positions[3 * v + size_t(c)]) && std::isfinite(m.normals[3 * v + size_t(c)]);
    if (m.tangents)
      for (int c = 0; c < 4; ++c) finite &= std::isfinite(m.tangents[4 * v + size_t(c)]);
    for (uint32_t s = 0; s < m.uv_set_count; ++s)
      finite &= std::isfinite(m.uv_sets[s][2 * v]) && std::isfinite(m.uv_sets[s][2 * v + 1]);
    if (!finite) return "glTF: vertex " + std::to_string(v) + " has a non-finite value";
  }
  return {};
}

// The JSON (without the buffer's uri) and the binary chunk.
void build(const GltfMeshView& m, std::string& json, std::string& bin) {
  Builder b;
  std::string attributes =
      "\"POSITION\":" + std::to_string(b.floats(m.positions, m.vertex_count, 3, "VEC3", true));
  attributes += ",\"NORMAL\":" + std::to_string(b.floats(m.normals, m.vertex_count, 3, "VEC3", false));
  if (m.tangents)
    attributes += ",\"TANGENT\":" + std::to_string(b.floats(m.tangents, m.vertex_count, 4, "VEC4", false));
  for (uint32_t s = 0; s < m.uv_set_count; ++s)
    attributes += ",\"TEXCOORD_" + std::to_string(s) +
                  "\":" + std::to_string(b.floats(m.uv_sets[s], m.vertex_count, 2, "VEC2", false));
  const int indices = b.indices(m.indices, 3 * m.face_count);
  json = "{\"asset\":{\"version\":\"2.0\",\"generator\":" + json_quoted(m.generator) +
         "},\"scene\":0,\"scenes\":[{\"nodes\":[0]}]," +
         "\"nodes\":[{\"mesh\":0,\"name\":" + json_quoted(m.name) +
         "}],\"meshes\":[{\"name\":" + json_quoted(m.name) + ",\"primitives\":[{\"attributes\":{" +
         attributes + "},\"indices\":" + std::to_string(indices) + ",\"mode\":4}]}]," +
         "\"buffers\":[{\"byteLength\":" + std::to_string(b.bin.size()) + "@URI@}],\"bufferViews\":[" +
         b.views + "],\"accessors\":[" + b.accessors + "]}";
  bin = std::move(b.bin);
}

std::string with_uri(const std::string& json, const std::string& uri) {
  const size_t at = json.find("@URI@");
  return json.substr(0, at) + uri + json.substr(at + 5);
}

}  // namespace

std::string base64(const uint8_t* data, size_t size) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t chunk = uint32_t(data[i]) << 16 | (i + 1 < size ? uint32_t(data[i + 1]) << 8 : 0u) |
                           (i + 2 < size ? uint32_t(data[i + 2]) : 0u);
    out.push_back(kDigits[chunk >> 18 & 63]);
    out.push_back(kDigits[chunk >> 12 & 63]);
    out.push_back(i + 1 < size ? kDigits[chunk >> 6 & 63] : '=');
    out.push_back(i + 2 < size ? kDigits[chunk & 63] : '=');
  }
  return out;
}

std::string gltf_glb_bytes(const GltfMeshView& mesh, std::string* error) {
  *error = check(mesh);
  if (!error->empty()) return {};
  std::string json, bin;
  build(mesh, json, bin);
  json = with_uri(json, "");
  while (json.size() % 4) json.push_back(' ');
  const uint64_t total = 12 + 8 + uint64_t(json.size()) + 8 + uint64_t(bin.size());
  if (total > std::numeric_limits<uint32_t>::max()) {
    *error = "glTF: the file would exceed 4 GiB (GLB's limit)";
    return {};
  }
  std::string out;
  out.reserve(size_t(total));
  put_u32(out, 0x46546C67);  // "glTF"
  put_u32(out, 2);
  put_u32(out, uint32_t(total));
  put_u32(out, uint32_t(json.size()));
  put_u32(out, 0x4E4F534A);  // "JSON"
  out += json;
  put_u32(out, uint32_t(bin.size()));
  put_u32(out, 0x004E4942);  // "BIN\0"
  out += bin;
  return out;
}

std::string gltf_text(const GltfMeshView& mesh, std::string* error) {
  *error = check(mesh);
  if (!error->empty()) return {};
  std::string json, bin;
  build(mesh, json, bin);
  return with_uri(json, ",\"uri\":\"data:application/octet-stream;base64," +
                            base64(reinterpret_cast<const uint8_t*>(bin.data()), bin.size()) + "\"") +
         "\n";
}

std::string write_gltf_file(const std::string& path, const GltfMeshView& mesh, bool binary) {
  std::string error;
  const std::string bytes = binary ? gltf_glb_bytes(mesh, &error) : gltf_text(mesh, &error);
  if (!error.empty()) return path + ": " + error;
  return write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace lrc::tools
