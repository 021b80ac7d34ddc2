// The engine side of a character's look: an lrc asset keeps what deformation and
// rendering need per render vertex (UV sets, normal groups) but no materials or
// images, so an engine loads its materials itself. The demo reads the base colour
// of the glTF the asset was baked from (--source CHAR.glb): mesh 0's first
// primitive's material, pbrMetallicRoughness.baseColorFactor and, when present,
// baseColorTexture decoded by tinygltf's image loader (stb_image, Debian's libstb).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

struct BaseColor {
  glm::vec4 factor = glm::vec4(1.0f);  // linear RGBA (glTF default: white)
  uint32_t width = 0, height = 0;      // 0: no texture
  std::vector<uint8_t> rgba;           // width * height RGBA8, sRGB-encoded, row 0 = v 0
  int tex_coord = 0;                   // the UV set the texture uses (TEXCOORD_n)
  bool repeat_u = true, repeat_v = true;  // sampler wrap: REPEAT (also MIRRORED_REPEAT), else clamp
  uint32_t source_vertex_count = 0;    // POSITION count over mesh 0's primitives (one instance)
  std::string description;             // for the log: "material 'fox_material', texture image 0 (1024x1024)"
  std::vector<std::string> warnings;   // what the demo does not draw as authored
};

// Reads `path` (.glb or .gltf). False with `error` naming the file and the problem.
bool load_base_color(const std::string& path, BaseColor& out, std::string& error);
