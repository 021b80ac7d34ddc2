// Debian's libtinygltf ships the implementation (and links libstb for images), so
// only the header is included here, as offline/src/import_gltf.cpp does.
#include "material.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>

namespace {

bool ends_with(const std::string& s, const char* suffix) {
  const std::string t = suffix;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

bool repeats(int wrap) { return wrap != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE; }

}  // namespace

bool load_base_color(const std::string& path, BaseColor& out, std::string& error) {
  out = BaseColor{};
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = ends_with(path, ".glb") || ends_with(path, ".GLB");
  if (!binary && !ends_with(path, ".gltf") && !ends_with(path, ".GLTF")) {
    error = "--source " + path + ": not a .glb or .gltf file";
    return false;
  }
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path) : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  if (!ok) {
    error = "--source " + path + ": " + (err.empty() ? "cannot read the glTF" : err);
    return false;
  }
  if (model.meshes.empty() || model.meshes[0].primitives.empty()) {
    error = "--source " + path + ": mesh 0 has no primitive";
    return false;
  }
  const tinygltf::Mesh& mesh = model.meshes[0];
  for (const tinygltf::Primitive& p : mesh.primitives) {
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end() || position->second < 0 || size_t(position->second) >= model.accessors.size()) {
      error = "--source " + path + ": a primitive of mesh 0 has no POSITION accessor";
      return false;
    }
    out.source_vertex_count += uint32_t(model.accessors[size_t(position->second)].count);
    if (p.material != mesh.primitives[0].material)
      out.warnings.push_back("mesh 0's primitives use several materials: the demo draws primitive 0's on all of them");
  }
  const int material_index = mesh.primitives[0].material;
  if (material_index < 0 || size_t(material_index) >= model.materials.size()) {
    out.description = "no material (glTF default: white)";
    return true;
  }
  const tinygltf::Material& material = model.materials[size_t(material_index)];
  const std::vector<double>& f = material.pbrMetallicRoughness.baseColorFactor;
  if (f.size() == 4) out.factor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
  out.description = "material '" + material.name + "'";
  const tinygltf::TextureInfo& info = material.pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0) {
    out.description += ", baseColorFactor only";
    return true;
  }
  if (size_t(info.index) >= model.textures.size()) {
    error = "--source " + path + ": " + out.description + ": baseColorTexture " + std::to_string(info.index) + " does not exist";
    return false;
  }
  const tinygltf::Texture& texture = model.textures[size_t(info.index)];
  if (texture.source < 0 || size_t(texture.source) >= model.images.size()) {
    error = "--source " + path + ": texture " + std::to_string(info.index) + " has no image";
    return false;
  }
  const tinygltf::Image& image = model.images[size_t(texture.source)];
  const size_t pixels = size_t(image.width) * size_t(image.height);
  // tinygltf's loader asks stb_image for 4 channels; 16-bit images keep 2 bytes a channel.
  if (image.width <= 0 || image.height <= 0 || image.component != 4 || (image.bits != 8 && image.bits != 16) ||
      image.image.size() != pixels * 4 * size_t(image.bits / 8)) {
    error = "--source " + path + ": image " + std::to_string(texture.source) + " (" + image.uri + ") was not decoded" +
            (warn.empty() ? std::string() : ": " + warn);
    return false;
  }
  out.width = uint32_t(image.width);
  out.height = uint32_t(image.height);
  out.rgba.resize(pixels * 4);
  if (image.bits == 8) {
    std::copy(image.image.begin(), image.image.end(), out.rgba.begin());
  } else {
    for (size_t k = 0; k < pixels * 4; ++k) out.rgba[k] = image.image[2 * k + 1];  // the high byte (little-endian)
  }
  out.tex_coord = info.texCoord;
  if (texture.sampler >= 0 && size_t(texture.sampler) < model.samplers.size()) {
    out.repeat_u = repeats(model.samplers[size_t(texture.sampler)].wrapS);
    out.repeat_v = repeats(model.samplers[size_t(texture.sampler)].wrapT);
  }
  out.description += ", baseColorTexture image " + std::to_string(texture.source) + " (" +
                     (image.uri.empty() ? image.mimeType : image.uri) + ", " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + ", TEXCOORD_" + std::to_string(info.texCoord) + ")";
  return true;
}
