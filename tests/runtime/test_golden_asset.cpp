// A small golden asset pins format version 1 (style.md: "small golden assets in
// tests/data pin the format"): the baker must write exactly these bytes. That
// the runtime loads them and poses them to the pinned positions
// (tests/data/golden-bar-v1-pose.txt) is tests/portable/test_golden_pose.cpp, which
// needs only the runtime, so cross builds run it too. This test only reads
// tests/data. When the format changes on purpose, bump lrc::format::kVersion and run
// the separate `build/tests/lrc_regenerate_golden`, then review the diff; when only
// the baker's choices change within the format (the vertex order, say), run it
// without the bump: existing assets stay valid.
#include "lrc/format.hpp"
#include "support/golden_bar.hpp"

#include <doctest/doctest.h>

#include <cstring>

using namespace lrc;
namespace golden = lrc::test::golden;

TEST_CASE("golden asset: the baker writes the pinned version-1 bytes") {
  const std::vector<uint8_t> golden_bytes = golden::read_file(golden::asset_path());
  REQUIRE_MESSAGE(!golden_bytes.empty(), golden::asset_path() << " is missing");
  format::Header header;
  REQUIRE(golden_bytes.size() >= sizeof header);
  std::memcpy(&header, golden_bytes.data(), sizeof header);
  CHECK(header.version == format::kVersion);
  CHECK_MESSAGE(golden::bake_bar() == golden_bytes,
                "the baker's output differs from "
                    << golden::asset_path()
                    << ": if the format changed on purpose, bump kVersion and run lrc_regenerate_golden "
                       "(without the bump if only the baker's choices changed)");
}
