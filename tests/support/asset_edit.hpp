// A mutable copy of an asset for corruption tests: its header, its section table
// by tag, and the reseal (checksum recomputed) that leaves only the structural
// checks to catch an edit.
#pragma once

#include "lrc/format.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

namespace lrc::test {

struct AssetEdit {
  std::vector<uint8_t> b;
  explicit AssetEdit(const std::vector<uint8_t>& bytes) : b(bytes) {}
  format::Header& header() { return *reinterpret_cast<format::Header*>(b.data()); }
  format::SectionEntry& entry(uint32_t tag) {
    auto* t = reinterpret_cast<format::SectionEntry*>(b.data() + sizeof(format::Header));
    for (uint32_t s = 0; s < header().section_count; ++s)
      if (t[s].tag == tag) return t[s];
    FAIL("section not found");
    return t[0];
  }
  std::vector<uint8_t>& seal() {
    header().checksum = format::crc32(b.data() + sizeof(format::Header), b.size() - sizeof(format::Header));
    return b;
  }
};

}  // namespace lrc::test
