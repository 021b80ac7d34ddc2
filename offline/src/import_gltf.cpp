// glTF 2.0 (.gltf, .glb) import through tinygltf. Debian's libtinygltf ships the
// implementation as a shared library (TinyGLTF::TinyGLTF), so this file only
// includes the header; no TINYGLTF_IMPLEMENTATION is compiled here.
//
// Every triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of the chosen
// mesh is imported, with POSITION as stored: node transforms, skins and morph
// targets are not applied. Render vertices are the glTF vertices concatenated
// over the primitives. The welded Mesh merges render vertices whose float
// POSITION values are bitwise equal (so 0.0 and -0.0 stay apart; exporters split
// seams by copying the vertex, which keeps the bits), numbered in the order they
// first appear in the render vertex list.
#include "import_common.hpp"
#include "import_formats.hpp"

#include <tiny_gltf.h>

#include <climits>
#include <cstring>
#include <exception>
#include <new>
#include <unordered_map>

namespace lrc::offline::detail {
namespace {

// Textures are irrelevant to deformation: accept every image without decoding it.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// For memory imports: no file system, so an external buffer is an error, not a
// read of whatever happens to sit in the working directory.
bool no_file_exists(const std::string&, void*) { return false; }
std::string same_path(const std::string& path, void*) { return path; }
bool no_file_read(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err) *err += "external file '" + path + "' cannot be read when importing from memory (data: URIs only)\n";
  return false;
}
bool no_file_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

struct AccessorData {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
};

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& name) : model_(model), name_(name) {}

  // Bounds-checked view of an accessor's elements, each `element_size` bytes.
  AccessorData view(int accessor_index, size_t element_size, const std::string& what) const {
    const tinygltf::Accessor& accessor = this->accessor(accessor_index, what);
    if (accessor.sparse.isSparse) fail(what + ": sparse accessors are not supported");
    if (accessor.bufferView < 0 || static_cast<size_t>(accessor.bufferView) >= model_.bufferViews.size())
      fail(what + ": accessor " + std::to_string(accessor_index) + " has no buffer view");
    const tinygltf::BufferView& buffer_view = model_.bufferViews[accessor.bufferView];
    if (buffer_view.buffer < 0 || static_cast<size_t>(buffer_view.buffer) >= model_.buffers.size())
      fail(what + ": buffer view " + std::to_string(accessor.bufferView) + " has no buffer");
    const std::vector<unsigned char>& buffer = model_.buffers[buffer_view.buffer].data;
    AccessorData result;
    result.count = accessor.count;
    result.stride = buffer_view.byteStride ? buffer_view.byteStride : element_size;
    const size_t start = buffer_view.byteOffset + accessor.byteOffset;
    const size_t needed = accessor.count == 0 ? 0 : result.stride * (accessor.count - 1) + element_size;
    if (buffer_view.byteOffset + buffer_view.byteLength > buffer.size() ||
        accessor.byteOffset + needed > buffer_view.byteLength)
      fail(what + ": accessor " + std::to_string(accessor_index) + " (" + std::to_string(accessor.count) +
           " elements) runs past the end of its buffer (truncated file?)");
    result.data = buffer.data() + start;
    return result;
  }

  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
      fail(what + ": accessor " + std::to_string(index) + " does not exist");
    return model_.accessors[index];
  }

  [[noreturn]] void fail(const std::string& what) const { throw Error(name_ + ": " + what); }

 private:
  const tinygltf::Model& model_;
  const std::string& name_;
};

uint32_t load_index(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    default: { uint32_t v; std::memcpy(&v, p, 4); return v; }
  }
}

// Corner list of a primitive's triangles in primitive-local vertex indices.
std::vector<uint32_t> primitive_indices(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                        size_t vertex_count, const std::string& what) {
  std::vector<uint32_t> indices;
  if (primitive.indices < 0) {  // non-indexed: vertex i is the i-th corner
    indices.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<uint32_t>(i);
    return indices;
  }
  const tinygltf::Accessor& accessor = reader.accessor(primitive.indices, what + " indices");
  size_t size = 0;
  switch (accessor.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: size = 4; break;
    default: reader.fail(what + ": index component type " + std::to_string(accessor.componentType) + " is not an unsigned integer type");
  }
  if (accessor.type != TINYGLTF_TYPE_SCALAR) reader.fail(what + ": index accessor is not SCALAR");
  const AccessorData data = reader.view(primitive.indices, size, what + " indices");
  indices.resize(data.count);
  for (size_t i = 0; i < data.count; ++i) {
    indices[i] = load_index(data.data + i * data.stride, accessor.componentType);
    if (indices[i] >= vertex_count)
      reader.fail(what + ": index " + std::to_string(indices[i]) + " (element " + std::to_string(i) +
                  ") out of range (primitive has " + std::to_string(vertex_count) + " vertices)");
  }
  return indices;
}

// Triangles from the corner list, by primitive mode. Strip and fan triangles that
// repeat a vertex are the usual strip-restart padding and are dropped.
std::vector<Face> primitive_triangles(const std::vector<uint32_t>& corners, int mode, const GltfReader& reader,
                                      const std::string& what) {
  std::vector<Face> triangles;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (corners.size() % 3 != 0)
      reader.fail(what + ": " + std::to_string(corners.size()) + " indices is not a multiple of 3 (truncated triangle list)");
    for (size_t i = 0; i + 2 < corners.size(); i += 3) triangles.push_back({corners[i], corners[i + 1], corners[i + 2]});
    return triangles;
  }
  for (size_t i = 0; i + 2 < corners.size(); ++i) {
    Face face = mode == TINYGLTF_MODE_TRIANGLE_FAN ? Face{corners[0], corners[i + 1], corners[i + 2]}
                : i % 2 == 0                       ? Face{corners[i], corners[i + 1], corners[i + 2]}
                                                   : Face{corners[i + 1], corners[i], corners[i + 2]};  // keep the strip's winding
    if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2]) triangles.push_back(face);
  }
  return triangles;
}

struct PositionBits {
  uint32_t bits[3];
  bool operator==(const PositionBits& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};

struct PositionBitsHash {
  size_t operator()(const PositionBits& p) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : p.bits) h = (h ^ b) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

}  // namespace

ImportedMesh import_gltf(std::string_view bytes, bool binary, const std::string& name, const std::string& base_dir,
                         int mesh_index) {
  if (bytes.size() > UINT_MAX) throw Error(name + ": file too large for the glTF loader");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  if (base_dir.empty()) loader.SetFsCallbacks({no_file_exists, same_path, no_file_read, no_file_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  bool loaded = false;
  try {
    loaded = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                  static_cast<unsigned int>(bytes.size()), base_dir)
                    : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                                 static_cast<unsigned int>(bytes.size()), base_dir);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // tinygltf 2.7 throws on some malformed files instead of reporting them (a GLB
    // buffer with byteLength 0 reaches vector::at(0)); found by fuzz_import_gltf.
    throw Error(name + ": cannot read glTF: malformed file (the glTF loader stopped with: " + e.what() +
                ")");
  }
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  if (!loaded) {
    if (err.empty()) err = "unknown error";
    if (base_dir.empty() && err.find("not found") != std::string::npos)
      err += " (imported from memory: only data: URIs and the GLB binary chunk can be read)";
    throw Error(name + ": cannot read glTF: " + err);
  }

  if (model.meshes.empty()) throw Error(name + ": glTF file has no meshes");
  if (mesh_index < 0 || static_cast<size_t>(mesh_index) >= model.meshes.size())
    throw Error(name + ": glTF mesh " + std::to_string(mesh_index) + " does not exist (file has " +
                std::to_string(model.meshes.size()) + " meshes)");
  const tinygltf::Mesh& gltf_mesh = model.meshes[mesh_index];
  const GltfReader reader(model, name);

  ImportedMesh result;
  std::vector<Eigen::Vector3f> render_positions;
  size_t skipped = 0, with_targets = 0;
  for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& primitive = gltf_mesh.primitives[p];
    const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;  // absent means TRIANGLES
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ++skipped;
      continue;
    }
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) reader.fail(what + " has no POSITION attribute");
    const tinygltf::Accessor& accessor = reader.accessor(position->second, what + " POSITION");
    if (accessor.type != TINYGLTF_TYPE_VEC3 || accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      reader.fail(what + ": POSITION must be VEC3 of FLOAT (quantized positions are not supported)");
    const AccessorData data = reader.view(position->second, 3 * sizeof(float), what + " POSITION");
    if (!primitive.targets.empty()) ++with_targets;

    const size_t offset = render_positions.size();
    for (size_t v = 0; v < data.count; ++v) {
      Eigen::Vector3f point;
      std::memcpy(point.data(), data.data + v * data.stride, 3 * sizeof(float));
      if (!point.allFinite()) reader.fail(what + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
      render_positions.push_back(point);
    }
    const std::vector<uint32_t> corners = primitive_indices(reader, primitive, data.count, what);
    for (Face face : primitive_triangles(corners, mode, reader, what)) {
      for (uint32_t& index : face) index += static_cast<uint32_t>(offset);
      result.render.faces.push_back(face);
    }
  }
  if (result.render.faces.empty())
    throw Error(name + ": no faces (glTF mesh " + std::to_string(mesh_index) + " has no triangles)");

  std::unordered_map<PositionBits, uint32_t, PositionBitsHash> welded;
  result.render.render_to_vertex.reserve(render_positions.size());
  for (const Eigen::Vector3f& point : render_positions) {
    PositionBits key;
    std::memcpy(key.bits, point.data(), sizeof key.bits);
    const auto [it, added] = welded.emplace(key, static_cast<uint32_t>(result.mesh.positions.size()));
    if (added) result.mesh.positions.push_back(point.cast<double>());
    result.render.render_to_vertex.push_back(it->second);
  }
  result.mesh.faces.reserve(result.render.faces.size());
  for (const Face& face : result.render.faces)
    result.mesh.faces.push_back({result.render.render_to_vertex[face[0]], result.render.render_to_vertex[face[1]],
                                 result.render.render_to_vertex[face[2]]});

  if (skipped) result.warnings.push_back(name + ": " + std::to_string(skipped) + " point/line primitive(s) skipped");
  if (with_targets) result.warnings.push_back(name + ": morph targets ignored (POSITION used as stored)");
  if (!model.skins.empty()) result.warnings.push_back(name + ": skin ignored (POSITION used as stored, bind pose)");
  if (!warn.empty()) result.warnings.push_back(name + ": glTF loader: " + warn);
  return result;
}

}  // namespace lrc::offline::detail
