// The loader's size limit on this target (asset_loader.cpp, kMaxAssetBytes). The one
// allocation reserves up to about 50 times the file for tables sized from its
// counts, so on a 32-bit target (armhf under qemu, scripts/cross-arm.sh) a file over
// SIZE_MAX / 64 would wrap that sum. Such a size is refused before a byte is read.
#include "lrc/lrc.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>

using namespace lrc;

TEST_CASE(
    "asset load: a size whose tables this target's size_t cannot hold is refused before any byte is read") {
  const uint64_t limit =
      std::min<uint64_t>(uint64_t(1) << 40, SIZE_MAX / 64);  // 64 MiB on 32-bit, 1 TiB on 64-bit
  MESSAGE("size_t is " << 8 * sizeof(size_t) << " bits: assets over " << limit << " bytes are refused");
  const uint8_t one_byte = 0;  // the claimed size is not readable: the loader must not touch it
  Asset* asset = nullptr;
  CHECK(load_asset(&one_byte, size_t(limit) + 1, &asset) == Status::bad_header);
  CHECK(asset == nullptr);
}
