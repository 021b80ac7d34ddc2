// libFuzzer target: the demo's material loader (demo/material.cpp: lrc-demo
// --source) on arbitrary bytes, a .glb when they start with the binary glTF magic,
// else a .gltf, with fuzz_import_gltf's structure-aware JSON mutator (fuzz_import.cpp
// built with LRC_FUZZ_MATERIAL). Its contract: it never throws and never crashes; a
// refusal has a message and no texture; a texture is at most kMaxTextureSide on a
// side with exactly width * height RGBA pixels.
#include "material.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<char> copy(data, data + size);  // exact-size heap copy for ASan
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  BaseColor material;
  std::string error;
  const bool ok = load_base_color_from_memory(std::string_view(copy.data(), copy.size()), binary, "fuzz",
                                              material, error);
  if (!ok && (error.empty() || material.width != 0)) __builtin_trap();
  if ((material.width == 0) != (material.height == 0)) __builtin_trap();
  if (material.width > kMaxTextureSide || material.height > kMaxTextureSide) __builtin_trap();
  if (material.rgba.size() != size_t(material.width) * material.height * 4) __builtin_trap();
  return 0;
}
