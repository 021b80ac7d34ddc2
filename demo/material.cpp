// The demo's material load (material.h). With lrc::offline the glTF is read by its
// hardened loader (detail::load_gltf_model) and the base-colour image decoded here
// with stb_image (Debian's libstb); without it --source is refused.
#include "material.h"

#if LRC_DEMO_HAVE_OFFLINE
#include "gltf_model.hpp"
#include "lrc/offline/gltf_copy.hpp"
#include "lrc/offline/import.hpp"

#include <nlohmann/json.hpp>
#include <stb/stb_image.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>

namespace {

bool ends_with(const std::string& s, const char* suffix) {
  const std::string t = suffix;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

bool repeats(int wrap) { return wrap != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE; }

// A URI or name for a message: at most 120 bytes, control bytes as '?'.
std::string shown(const std::string& s) {
  std::string out = s.substr(0, 120);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s.size() > 120 ? out + "..." : out;
}

// The document's images[index].uri as written (tinygltf keeps no data: URI).
std::string image_uri(std::string_view bytes, bool binary, size_t index) {
  std::string_view text = bytes;
  if (binary) {  // load_gltf_model has checked the GLB's header and JSON chunk
    uint32_t length = 0;
    if (bytes.size() < 20) return std::string();
    std::memcpy(&length, bytes.data() + 12, 4);
    if (length > bytes.size() - 20) return std::string();
    text = bytes.substr(20, length);
  }
  const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (!doc.is_object() || !doc.contains("images") || !doc["images"].is_array() ||
      index >= doc["images"].size())
    return std::string();
  const nlohmann::json& image = doc["images"][index];
  if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) return std::string();
  return image["uri"].get<std::string>();
}

// Standard base64 (RFC 4648, '=' padding optional); false on any other byte.
bool decode_base64(std::string_view in, std::vector<unsigned char>& out) {
  out.clear();
  out.reserve(in.size() / 4 * 3 + 3);
  uint32_t bits = 0;
  int count = 0;
  size_t end = in.size();
  while (end > 0 && in[end - 1] == '=') --end;
  if (in.size() - end > 2) return false;
  for (size_t i = 0; i < end; ++i) {
    const char c = in[i];
    int v = -1;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    if (v < 0) return false;
    bits = (bits << 6) | uint32_t(v);
    if (++count == 4) {
      out.push_back(uint8_t(bits >> 16));
      out.push_back(uint8_t(bits >> 8));
      out.push_back(uint8_t(bits));
      bits = 0, count = 0;
    }
  }
  if (count == 1) return false;
  if (count == 2) out.push_back(uint8_t(bits >> 4));
  if (count == 3) out.push_back(uint8_t(bits >> 10)), out.push_back(uint8_t(bits >> 2));
  return true;
}

// The encoded bytes of image `index`: its bufferView (bounds-checked) or its data:
// URI. An external image file is never read. Empty with `why` set when refused.
std::vector<unsigned char> encoded_image(const tinygltf::Model& model, std::string_view bytes, bool binary,
                                         size_t index, std::string& why) {
  const tinygltf::Image& image = model.images[index];
  if (image.bufferView >= 0) {
    const std::string view_name = "its bufferView " + std::to_string(image.bufferView);
    if (size_t(image.bufferView) >= model.bufferViews.size())
      return why = view_name + " does not exist", std::vector<unsigned char>();
    const tinygltf::BufferView& view = model.bufferViews[size_t(image.bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
      return why = view_name + "'s buffer " + std::to_string(view.buffer) + " does not exist",
             std::vector<unsigned char>();
    const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      return why = view_name + " (offset " + std::to_string(view.byteOffset) + ", length " +
                   std::to_string(view.byteLength) + ") overruns its buffer's " +
                   std::to_string(data.size()) + " bytes",
             std::vector<unsigned char>();
    return std::vector<unsigned char>(data.begin() + std::ptrdiff_t(view.byteOffset),
                                      data.begin() + std::ptrdiff_t(view.byteOffset + view.byteLength));
  }
  const std::string uri = image_uri(bytes, binary, index);
  if (uri.empty()) return why = "it has neither a bufferView nor a URI", std::vector<unsigned char>();
  if (uri.rfind("data:", 0) != 0)
    return why = "URI '" + shown(uri) +
                 "' names an external file, which the demo never reads (embed the image in the GLB or as a "
                 "data: URI)",
           std::vector<unsigned char>();
  const size_t comma = uri.find(',');
  if (comma == std::string::npos || comma < 12 || uri.compare(comma - 7, 7, ";base64") != 0)
    return why = "its data: URI is not base64", std::vector<unsigned char>();
  std::vector<unsigned char> out;
  if (!decode_base64(std::string_view(uri).substr(comma + 1), out))
    return why = "its data: URI is not valid base64", std::vector<unsigned char>();
  return out;
}

// Decodes a PNG or JPEG (by signature, whatever the MIME type says) of at most
// kMaxTextureSide on a side into RGBA8; false with `why` otherwise.
bool decode_image(const std::vector<unsigned char>& encoded, BaseColor& out, std::string& why) {
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char jpeg[3] = {0xff, 0xd8, 0xff};
  const bool is_png = encoded.size() >= 8 && std::memcmp(encoded.data(), png, 8) == 0;
  const bool is_jpeg = encoded.size() >= 3 && std::memcmp(encoded.data(), jpeg, 3) == 0;
  if (!is_png && !is_jpeg)
    return why = "it is neither PNG nor JPEG (by its first bytes; only those are decoded)", false;
  if (encoded.size() > size_t(INT_MAX)) return why = "it is over 2 GB", false;
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(encoded.data(), int(encoded.size()), &w, &h, &channels))
    return why = std::string("its ") + (is_png ? "PNG" : "JPEG") + " header cannot be read (" +
                 stbi_failure_reason() + ")",
           false;
  if (w <= 0 || h <= 0 || uint32_t(w) > kMaxTextureSide || uint32_t(h) > kMaxTextureSide)
    return why = "it is " + std::to_string(w) + "x" + std::to_string(h) + ", over the " +
                 std::to_string(kMaxTextureSide) + "x" + std::to_string(kMaxTextureSide) +
                 " texture limit: not decoded",
           false;
  int dw = 0, dh = 0;
  unsigned char* pixels = stbi_load_from_memory(encoded.data(), int(encoded.size()), &dw, &dh, &channels, 4);
  if (!pixels) return why = std::string("it cannot be decoded (") + stbi_failure_reason() + ")", false;
  if (dw != w || dh != h) {
    stbi_image_free(pixels);
    return why = "its header and its decoded size differ", false;
  }
  try {
    out.rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
  } catch (...) {
    stbi_image_free(pixels);
    throw;
  }
  stbi_image_free(pixels);
  out.width = uint32_t(w);
  out.height = uint32_t(h);
  return true;
}

// The base-colour texture of `material` into `out`, or a warning (drawn untextured).
void load_texture(const tinygltf::Model& model, std::string_view bytes, bool binary,
                  const tinygltf::Material& material, BaseColor& out) {
  const tinygltf::TextureInfo& info = material.pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0) {
    out.description += ", baseColorFactor only";
    return;
  }
  const std::string what = "baseColorTexture " + std::to_string(info.index);
  if (size_t(info.index) >= model.textures.size()) {
    out.warnings.push_back(what + " does not exist: drawn untextured");
    return;
  }
  const tinygltf::Texture& texture = model.textures[size_t(info.index)];
  if (texture.source < 0 || size_t(texture.source) >= model.images.size()) {
    out.warnings.push_back(what + " has no image (source " + std::to_string(texture.source) +
                           "): drawn untextured");
    return;
  }
  const size_t image_index = size_t(texture.source);
  const std::string image_name = "image " + std::to_string(image_index);
  std::string why;
  try {
    const std::vector<unsigned char> encoded = encoded_image(model, bytes, binary, image_index, why);
    if (why.empty() && decode_image(encoded, out, why)) {
      out.tex_coord = info.texCoord;
      if (texture.sampler >= 0 && size_t(texture.sampler) < model.samplers.size()) {
        out.repeat_u = repeats(model.samplers[size_t(texture.sampler)].wrapS);
        out.repeat_v = repeats(model.samplers[size_t(texture.sampler)].wrapT);
      }
      out.description += ", baseColorTexture " + image_name + " (" + std::to_string(out.width) + "x" +
                         std::to_string(out.height) + ", TEXCOORD_" + std::to_string(info.texCoord) + ")";
      return;
    }
  } catch (const std::bad_alloc&) {
    why = "out of memory while decoding it";
  } catch (const std::exception& e) {
    why = std::string("decoding it failed (") + e.what() + ")";
  }
  out.width = out.height = 0;
  out.rgba.clear();
  out.rgba.shrink_to_fit();
  out.warnings.push_back(what + " " + image_name + ": " + why + ": drawn untextured");
}

// The image and UV set `material`'s baseColorTexture samples ({-1, 0}: none, or not usable).
std::pair<int, int> base_color_image(const tinygltf::Model& model, int material) {
  if (material < 0 || size_t(material) >= model.materials.size()) return {-1, 0};
  const tinygltf::TextureInfo& info = model.materials[size_t(material)].pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0 || size_t(info.index) >= model.textures.size()) return {-1, 0};
  return {model.textures[size_t(info.index)].source, info.texCoord};
}

std::string material_name(const tinygltf::Model& model, int material) {
  if (material < 0 || size_t(material) >= model.materials.size()) return "the default material";
  return "material '" + shown(model.materials[size_t(material)].name) + "'";
}

// One way lrc-bake may have imported the file: `mesh` -1 for its default (mesh 0 and,
// where it is skinned, every other mesh bound to its skin), else that mesh alone
// (lrc-bake --mesh N). False when the importer refuses it (no asset can come from it).
bool import_choice(std::string_view bytes, bool binary, const std::string& name, const std::string& base_dir,
                   int32_t mesh, lrc::offline::ImportedMesh& out) {
  try {
    lrc::offline::ImportOptions options;
    options.resource_root = base_dir;
    options.gltf_mesh = mesh;
    out = lrc::offline::import_mesh_memory(
        bytes.data(), bytes.size(), binary ? lrc::offline::MeshFormat::glb : lrc::offline::MeshFormat::gltf,
        name, options);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Whether `imported` has the asset's render vertices: as many, each at its rest
// position (within lrc-pose-gltf's tolerance, gltf_copy.hpp).
bool same_render_vertices(const lrc::offline::ImportedMesh& imported, const std::vector<float>& asset_rest) {
  const std::vector<uint32_t>& map = imported.render.render_to_vertex;
  if (map.size() * 3 != asset_rest.size()) return false;
  const double tolerance =
      lrc::offline::kSourceTolerance * lrc::offline::bounding_box_diagonal(imported.mesh.positions);
  for (size_t r = 0; r < map.size(); ++r) {
    const Eigen::Vector3d rest(asset_rest[3 * r], asset_rest[3 * r + 1], asset_rest[3 * r + 2]);
    if (!((rest - imported.mesh.positions[map[r]]).norm() <= tolerance)) return false;
  }
  return true;
}

std::string mesh_label(const tinygltf::Model& model, int32_t mesh) {
  return "mesh " + std::to_string(mesh) + " '" + shown(model.meshes[size_t(mesh)].name) + "'";
}

// Per render vertex of `imported`, the material of its primitive.
std::vector<int> render_materials(const tinygltf::Model& model, const lrc::offline::ImportedMesh& imported) {
  const lrc::offline::GltfRenderSource& source = imported.gltf_source;
  std::vector<int> out;
  out.reserve(source.vertices.size());
  for (const lrc::offline::GltfRenderSource::Vertex& v : source.vertices)
    out.push_back(model.meshes[size_t(source.instances[v.instance].mesh)].primitives[v.primitive].material);
  return out;
}

// The import the asset was baked from (material.h, load_base_color_from_memory):
// lrc-bake's default when it matches `asset_rest` (or when `asset_rest` is empty),
// else the one mesh alone that does. Writes `mesh` (-1: the default; -2: none
// matched, the file may still match as mesh 0 per instance) and `character`. False
// with `error` when several meshes match with different materials (per render
// vertex), since the asset does not say which one it was baked from.
bool find_baked_import(std::string_view bytes, bool binary, const std::string& name,
                       const std::string& base_dir, const tinygltf::Model& model,
                       const std::vector<float>& asset_rest, int32_t& mesh,
                       lrc::offline::ImportedMesh& character, std::string& error) {
  mesh = -1;
  if (import_choice(bytes, binary, name, base_dir, -1, character) &&
      (asset_rest.empty() || same_render_vertices(character, asset_rest)))
    return true;
  mesh = -2;
  character = lrc::offline::ImportedMesh{};
  if (asset_rest.empty()) return true;
  for (int32_t m = 0; m < int32_t(model.meshes.size()); ++m) {
    lrc::offline::ImportedMesh alone;
    if (!import_choice(bytes, binary, name, base_dir, m, alone) || !same_render_vertices(alone, asset_rest))
      continue;
    if (mesh < 0) {
      mesh = m, character = std::move(alone);
      continue;
    }
    if (render_materials(model, alone) != render_materials(model, character)) {
      error = "--source " + name + ": " + mesh_label(model, mesh) + " and " + mesh_label(model, m) +
              " both have the asset's render vertices, in different materials: the asset does not say "
              "which it was baked from";
      return false;
    }
  }
  return true;
}

// Per render vertex of `character` (the import the asset was baked from) whether
// the drawn material `drawn` applies there (the same material, or one sampling the
// same image with the same UV set), and a warning per primitive drawn untextured in
// that material's factor instead.
void map_character(const tinygltf::Model& model, const lrc::offline::ImportedMesh& character, int drawn,
                   BaseColor& out) {
  const lrc::offline::GltfRenderSource& source = character.gltf_source;
  const std::pair<int, int> drawn_image = base_color_image(model, drawn);
  std::vector<std::pair<int32_t, uint32_t>> warned;  // (mesh, primitive)
  out.character_textured.assign(source.vertices.size(), 0);
  for (size_t r = 0; r < source.vertices.size(); ++r) {
    const lrc::offline::GltfRenderSource::Vertex& v = source.vertices[r];
    const int32_t mesh = source.instances[v.instance].mesh;
    const int material = model.meshes[size_t(mesh)].primitives[v.primitive].material;
    const bool maps =
        material == drawn || (drawn_image.first >= 0 && base_color_image(model, material) == drawn_image);
    out.character_textured[r] = maps ? 1 : 0;
    if (maps || std::find(warned.begin(), warned.end(), std::make_pair(mesh, v.primitive)) != warned.end())
      continue;
    warned.emplace_back(mesh, v.primitive);
    out.warnings.push_back(mesh_label(model, mesh) + " primitive " + std::to_string(v.primitive) + ": " +
                           material_name(model, material) + " is drawn untextured in " +
                           material_name(model, drawn) + "'s base colour");
  }
}

// The drawn mesh's POSITION count over its primitives; false with `error` when a
// primitive has no POSITION accessor.
bool count_source_vertices(const tinygltf::Model& model, int32_t mesh, const std::string& prefix,
                           BaseColor& out, std::string& error) {
  for (const tinygltf::Primitive& p : model.meshes[size_t(mesh)].primitives) {
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end() || position->second < 0 ||
        size_t(position->second) >= model.accessors.size()) {
      error = prefix + "a primitive of mesh " + std::to_string(mesh) + " has no POSITION accessor";
      return false;
    }
    out.source_vertex_count += uint32_t(model.accessors[size_t(position->second)].count);
  }
  return true;
}

bool load(std::string_view bytes, bool binary, const std::string& name, const std::string& base_dir,
          const std::vector<float>& asset_rest, BaseColor& out, std::string& error) {
  out = BaseColor{};
  const std::string prefix = "--source " + name + ": ";
  tinygltf::Model model;
  try {
    std::string warn;
    model = lrc::offline::detail::load_gltf_model(bytes, binary, name, base_dir, base_dir, warn);
  } catch (const std::bad_alloc&) {
    error = prefix + "out of memory reading the glTF";
    return false;
  } catch (const std::exception& e) {
    error = "--source " + std::string(e.what());  // the importer's message names the file
    return false;
  }
  if (model.meshes.empty() || model.meshes[0].primitives.empty()) {
    error = prefix + "mesh 0 has no primitive";
    return false;
  }
  lrc::offline::ImportedMesh character;
  if (!find_baked_import(bytes, binary, name, base_dir, model, asset_rest, out.mesh, character, error))
    return false;
  const int32_t drawn_mesh = std::max(out.mesh, 0);  // an importable mesh has a primitive
  if (!count_source_vertices(model, drawn_mesh, prefix, out, error)) return false;
  const int material_index = model.meshes[size_t(drawn_mesh)].primitives[0].material;
  if (material_index < 0 || size_t(material_index) >= model.materials.size()) {
    out.description = "no material (glTF default: white)";
  } else {
    const tinygltf::Material& material = model.materials[size_t(material_index)];
    const std::vector<double>& f = material.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4 && std::all_of(f.begin(), f.end(), [](double x) { return x >= 0.0 && x <= 1.0; }))
      out.factor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
    else if (f.size() != 4 || f != std::vector<double>{1.0, 1.0, 1.0, 1.0})
      out.warnings.push_back("baseColorFactor is not 4 numbers in [0, 1]: white is used");
    out.description = "material '" + shown(material.name) + "'";
    load_texture(model, bytes, binary, material, out);
  }
  if (out.mesh >= 0) out.description = mesh_label(model, out.mesh) + " alone, " + out.description;
  if (out.mesh != -2) map_character(model, character, material_index, out);
  return true;
}

}  // namespace

bool load_base_color_from_memory(std::string_view bytes, bool binary, const std::string& name, BaseColor& out,
                                 std::string& error, const std::vector<float>& asset_rest) {
  return load(bytes, binary, name, std::string(), asset_rest, out, error);
}

bool load_base_color(const std::string& path, BaseColor& out, std::string& error,
                     const std::vector<float>& asset_rest) {
  out = BaseColor{};
  const bool binary = ends_with(path, ".glb") || ends_with(path, ".GLB");
  if (!binary && !ends_with(path, ".gltf") && !ends_with(path, ".GLTF")) {
    error = "--source " + path + ": not a .glb or .gltf file";
    return false;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = "--source " + path + ": cannot open (not found, or not a regular file)";
    return false;
  }
  std::string bytes;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      error = "--source " + path + ": cannot open";
      return false;
    }
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
      error = "--source " + path + ": read error";
      return false;
    }
  } catch (const std::exception&) {
    error = "--source " + path + ": read error";
    return false;
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return load(bytes, binary, path, parent.empty() ? std::string(".") : parent.string(), asset_rest, out,
              error);
}

#else  // built without lrc::offline (LRC_BUILD_OFFLINE=OFF)

namespace {
const char* const kNoOffline =
    ": lrc-demo was built without lrc::offline (LRC_BUILD_OFFLINE=OFF), which reads glTF materials";
}

bool load_base_color_from_memory(std::string_view, bool, const std::string& name, BaseColor& out,
                                 std::string& error, const std::vector<float>&) {
  out = BaseColor{};
  error = "--source " + name + kNoOffline;
  return false;
}

bool load_base_color(const std::string& path, BaseColor& out, std::string& error,
                     const std::vector<float>& asset_rest) {
  return load_base_color_from_memory(std::string_view(), false, path, out, error, asset_rest);
}

#endif
