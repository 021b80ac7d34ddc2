// Where a bench reads the shared meshes: `--meshes DIR` (or --meshes=DIR) on its
// command line, else $LRC_MESHES, else ../shared/meshes from the working directory
// (the repository root, where the benches run as build/bench/lrc-bench-NAME), the
// same folder the tests read. Header-only.
#pragma once

#include <cstdlib>
#include <cstring>
#include <string>

namespace lrc::bench {

// Takes `--meshes DIR` out of argv (argc shrinks by two) and returns the folder.
inline std::string take_meshes_dir(int& argc, char** argv) {
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--meshes") != 0 || i + 1 >= argc) continue;
    dir = argv[i + 1];
    for (int k = i; k + 2 <= argc; ++k) argv[k] = argv[k + 2];  // argv[argc] (null) moves down too
    argc -= 2;
    --i;
  }
  if (!dir.empty()) return dir;
  const char* env = std::getenv("LRC_MESHES");
  return env && *env ? env : "../shared/meshes";
}

}  // namespace lrc::bench
