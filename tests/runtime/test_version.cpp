// lrc::version() / lrc_version(): the CMake project version, packed
// and as text, the same through both APIs.
#include "lrc/lrc.h"
#include "lrc/lrc.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <string>

TEST_CASE("version: lrc::version() and version_string() report the project version") {
  REQUIRE(lrc::version_string() != nullptr);
  CHECK(std::string(lrc::version_string()) == LRC_PROJECT_VERSION);
  unsigned major = 0, minor = 0, patch = 0;
  REQUIRE(std::sscanf(LRC_PROJECT_VERSION, "%u.%u.%u", &major, &minor, &patch) == 3);
  CHECK(lrc::version() == major * 10000u + minor * 100u + patch);
}

TEST_CASE("version: the C API agrees with the C++ API") {
  CHECK(lrc_version() == lrc::version());
  REQUIRE(lrc_version_string() != nullptr);
  CHECK(std::strcmp(lrc_version_string(), lrc::version_string()) == 0);
}
