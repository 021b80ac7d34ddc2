// The engine side of a character's look: an lrc asset keeps what deformation and
// rendering need per render vertex (UV sets, normal groups) but no materials or
// images, so an engine loads its materials itself. The demo reads the base colour
// of the glTF the asset was baked from (--source CHAR.glb) through lrc::offline's
// hardened glTF loader (offline/src/gltf_model.hpp: its URI policy, GLB chunk and
// JSON depth checks): the drawn mesh's first primitive's material,
// pbrMetallicRoughness.baseColorFactor and, when present, the one image its
// baseColorTexture uses, decoded only when it is PNG or JPEG (by its signature) and
// at most kMaxTextureSide on a side (docs/demo.md, docs/hardening.md). The file is
// imported as lrc-bake imported it for the asset: by default mesh 0 and every mesh
// on its skin, or the one mesh (lrc-bake --mesh N) whose render vertices lie at the
// asset's rest positions; the texture is drawn where each mesh's material samples
// that image.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

// Vulkan's guaranteed minimum of maxImageDimension2D, so every device can sample a
// texture within it: 4096 x 4096 = 16 Mpx, 64 MiB as RGBA8.
constexpr uint32_t kMaxTextureSide = 4096;

struct BaseColor {
  glm::vec4 factor = glm::vec4(1.0f);     // linear RGBA (glTF default: white)
  uint32_t width = 0, height = 0;         // 0: no texture
  std::vector<uint8_t> rgba;              // width * height RGBA8, sRGB-encoded, row 0 = v 0
  int tex_coord = 0;                      // the UV set the texture uses (TEXCOORD_n)
  bool repeat_u = true, repeat_v = true;  // sampler wrap: REPEAT (also MIRRORED_REPEAT), else clamp
  // The import the asset was baked from: -1 lrc-bake's default (mesh 0 and every
  // other mesh bound to its skin), N >= 0 mesh N alone (lrc-bake --mesh N), -2 none
  // (the file does not import, or no import has the asset's render vertices).
  int32_t mesh = -1;
  uint32_t source_vertex_count = 0;  // POSITION count over the drawn mesh's primitives (one instance)
  // Per render vertex of that import (in the asset's order): 1 where the texture
  // applies (that vertex's material samples the same image with the same UV set).
  // Empty when `mesh` is -2.
  std::vector<uint8_t> character_textured;
  std::string description;            // for the log: "material 'fox_material', texture image 0 (1024x1024)"
  std::vector<std::string> warnings;  // what the demo does not draw as authored (a refused texture included)
};

// Reads `path` (.glb or .gltf); external buffers only from regular files in its
// folder. `asset_rest`: the asset's rest position per render vertex (xyz), which
// tells which import it was baked from (lrc-bake's default, else the one mesh alone
// that has them); empty: lrc-bake's default. False with `error` naming the file and
// the problem when the glTF itself cannot be read, or when several meshes have the
// asset's render vertices in different materials (the asset does not say which it
// came from); a material or texture that cannot be used is a warning (the character
// is drawn untextured), never an error.
bool load_base_color(const std::string& path, BaseColor& out, std::string& error,
                     const std::vector<float>& asset_rest = {});
// The same on a file's bytes (`name` for messages): no file is read at all.
bool load_base_color_from_memory(std::string_view bytes, bool binary, const std::string& name, BaseColor& out,
                                 std::string& error, const std::vector<float>& asset_rest = {});
