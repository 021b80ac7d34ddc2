#include "lrc/format.hpp"

namespace lrc::format {

namespace {
struct Crc32Table {
  uint32_t entries[256];
  constexpr Crc32Table() : entries() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      entries[i] = c;
    }
  }
};
constexpr Crc32Table kCrcTable;
}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = kCrcTable.entries[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

uint64_t fnv1a64(const void* data, size_t size, uint64_t h) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

uint64_t inputs_digest(uint64_t settings_digest, const InputRecord* records, uint32_t count) {
  // Byte by byte in little-endian order, so the digest is the same on every host.
  const auto mix = [](uint64_t h, uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) h = (h ^ ((v >> (8 * b)) & 0xFF)) * 1099511628211ull;
    return h;
  };
  uint64_t h = mix(kFnvOffset, settings_digest, 8);
  for (uint32_t k = 0; k < count; ++k)
    h = mix(mix(mix(h, records[k].role, 4), records[k].size, 8), records[k].digest, 8);
  return h;
}

uint64_t settings_fingerprint(uint32_t scalar_size, uint32_t index_size) {
  uint64_t h = 1469598103934665603ull;
  const uint32_t values[3] = {kVersion, scalar_size, index_size};
  for (uint32_t v : values)
    for (int b = 0; b < 4; ++b) {
      h ^= (v >> (8 * b)) & 0xFF;
      h *= 1099511628211ull;
    }
  return h;
}

}  // namespace lrc::format
