// The per-format parsers behind import_mesh_file / import_mesh_memory (import.cpp).
// Each takes the whole file's bytes; `name` prefixes every error message.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <string>
#include <string_view>

namespace lrc::offline::detail {

ImportedMesh import_obj(std::string_view text, const std::string& name);
ImportedMesh import_off(std::string_view text, const std::string& name);
ImportedMesh import_ply(std::string_view bytes, const std::string& name);

// `base_dir`: the folder external buffer URIs are relative to; `root`: the folder
// they must stay inside. Both empty means the data came from memory and only data:
// URIs (or the GLB binary chunk) are allowed.
ImportedMesh import_gltf(std::string_view bytes, bool binary, const std::string& name,
                         const std::string& base_dir, const std::string& root, int mesh_index,
                         const std::string& mesh_name = {});

}  // namespace lrc::offline::detail
