#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>

namespace lrc::test {

std::string shared_meshes_dir() {
  const char* env = std::getenv("LRC_MESHES");
  std::string dir = env && *env ? env : LRC_SHARED_MESHES;
  std::ifstream probe(dir + "/README.md");
  return probe ? dir : std::string();
}

std::string shared_mesh(const std::string& file_name) {
  const std::string dir = shared_meshes_dir();
  if (dir.empty()) {
    MESSAGE("skipped: shared meshes folder (../shared/meshes or $LRC_MESHES) is absent; " << file_name << " not tested");
    return {};
  }
  const std::string path = dir + "/" + file_name;
  std::ifstream probe(path);
  if (!probe) {
    MESSAGE("skipped: " << path << " is absent");
    return {};
  }
  return path;
}

}  // namespace lrc::test
