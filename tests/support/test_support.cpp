#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>

namespace lrc::test {

namespace {

std::mutex skipped_mutex;
std::set<std::string> skipped_cases;
std::string current_case;  // set by the listener in test_main.cpp

}  // namespace

void set_current_test_case(const std::string& name) {
  std::lock_guard<std::mutex> lock(skipped_mutex);
  current_case = name;
}

void skip(const std::string& why) {
  MESSAGE("skipped: " << why);
  std::lock_guard<std::mutex> lock(skipped_mutex);
  skipped_cases.insert(current_case);
}

int skipped_count() {
  std::lock_guard<std::mutex> lock(skipped_mutex);
  return int(skipped_cases.size());
}

std::string skipped_names() {
  std::lock_guard<std::mutex> lock(skipped_mutex);
  std::string out;
  for (const std::string& name : skipped_cases) out += "  skipped: " + name + "\n";
  return out;
}

std::string shared_meshes_dir() {
  const char* env = std::getenv("LRC_MESHES");
  std::string dir = env && *env ? env : LRC_SHARED_MESHES;
  std::ifstream probe(dir + "/README.md");
  return probe ? dir : std::string();
}

std::string shared_mesh(const std::string& file_name) {
  const std::string dir = shared_meshes_dir();
  if (dir.empty()) {
    skip("shared meshes folder (../shared/meshes or $LRC_MESHES) is absent; " + file_name + " not tested");
    return {};
  }
  const std::string path = dir + "/" + file_name;
  std::ifstream probe(path);
  if (!probe) {
    skip(path + " is absent");
    return {};
  }
  return path;
}

}  // namespace lrc::test
