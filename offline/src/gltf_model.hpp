// The glTF loader behind import_gltf (tinygltf with the importer's URI policy:
// external buffers only from regular files inside the resource root, image files
// never read), for the offline code that needs the file's model itself
// (gltf_copy.cpp). Throws Error as import_gltf does.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <tiny_gltf.h>

#include <string>
#include <string_view>

namespace lrc::offline::detail {

// `warn`: tinygltf's warnings (image-file notices dropped), trimmed. `read`, when
// set, gets every external buffer file read (role buffer, its size and digest).
tinygltf::Model load_gltf_model(std::string_view bytes, bool binary, const std::string& name,
                                const std::string& base_dir, const std::string& root, std::string& warn,
                                std::vector<InputFile>* read = nullptr);

}  // namespace lrc::offline::detail
