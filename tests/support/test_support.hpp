// Helpers shared by the tests: where the real meshes are.
#pragma once

#include <string>

namespace lrc::test {

// ../shared/meshes (or $LRC_MESHES); empty string when the folder is absent.
std::string shared_meshes_dir();
// Full path of a shared mesh, or empty (with a doctest MESSAGE saying it is skipped) when absent.
std::string shared_mesh(const std::string& file_name);

}  // namespace lrc::test
