// Little-endian byte output for the tools' binary writers (PLY, GLB): the bytes of a
// value in file order, whatever the host's byte order.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace lrc::tools {

inline void put_u32(std::string& out, uint32_t v) {
  const char bytes[4] = {char(v & 0xFF), char((v >> 8) & 0xFF), char((v >> 16) & 0xFF),
                         char((v >> 24) & 0xFF)};
  out.append(bytes, 4);
}

// IEEE-754 single-precision bits, little-endian.
inline void put_f32(std::string& out, float f) {
  uint32_t bits = 0;
  std::memcpy(&bits, &f, 4);
  put_u32(out, bits);
}

}  // namespace lrc::tools
