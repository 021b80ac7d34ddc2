// glTF animations as the import reads them (docs/skins.md): the channels that
// target the skin's skeleton, as Animation clips. Every failure throws Error
// naming the file.
#pragma once

#include "gltf_accessors.hpp"

#include "lrc/offline/animation.hpp"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace lrc::offline::detail {

// Every animation with a channel on the skeleton (`node_to_joint`: per node its
// joint, -1 for none), in file order. Channels on other nodes and morph-weight
// channels are skipped with a warning; a clip left without channels is dropped.
std::vector<Animation> read_animations(const tinygltf::Model& model, const GltfReader& reader,
                                       const std::vector<int>& node_to_joint, const std::string& name,
                                       std::vector<std::string>& warnings);

}  // namespace lrc::offline::detail
