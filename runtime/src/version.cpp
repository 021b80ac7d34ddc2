// lrc::version(): the CMake project version, passed to this file alone as compile
// definitions (runtime/CMakeLists.txt), so a version bump rebuilds one file.
#include "lrc/lrc.hpp"

#if !defined(LRC_VERSION_MAJOR) || !defined(LRC_VERSION_MINOR) || !defined(LRC_VERSION_PATCH)
#error "LRC_VERSION_MAJOR/MINOR/PATCH come from runtime/CMakeLists.txt"
#endif

#define LRC_STRINGIFY_(x) #x
#define LRC_STRINGIFY(x) LRC_STRINGIFY_(x)

namespace lrc {

static_assert(LRC_VERSION_MINOR < 100 && LRC_VERSION_PATCH < 100,
              "the packed version has two decimal digits for minor and patch");

uint32_t version() {
  return uint32_t(LRC_VERSION_MAJOR) * 10000u + uint32_t(LRC_VERSION_MINOR) * 100u +
         uint32_t(LRC_VERSION_PATCH);
}

const char* version_string() {
  return LRC_STRINGIFY(LRC_VERSION_MAJOR) "." LRC_STRINGIFY(LRC_VERSION_MINOR) "." LRC_STRINGIFY(
      LRC_VERSION_PATCH);
}

}  // namespace lrc
