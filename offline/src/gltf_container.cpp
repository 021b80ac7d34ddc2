#include "gltf_container.hpp"

#include "lrc/offline/mesh.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace lrc::offline::detail {
namespace {

void append_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
}

}  // namespace

std::vector<uint8_t> glb_container(std::string json, const std::vector<uint8_t>& bin,
                                   const std::string& too_big) {
  while (json.size() % 4) json.push_back(' ');
  const uint64_t total = 12 + 8 + uint64_t(json.size()) + 8 + uint64_t(bin.size());
  if (total > std::numeric_limits<uint32_t>::max()) throw Error(too_big);
  std::vector<uint8_t> out;
  out.reserve(size_t(total));
  append_u32(out, 0x46546C67);  // "glTF"
  append_u32(out, 2);
  append_u32(out, uint32_t(total));
  append_u32(out, uint32_t(json.size()));
  append_u32(out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), json.begin(), json.end());
  append_u32(out, uint32_t(bin.size()));
  append_u32(out, 0x004E4942);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

std::string base64(const uint8_t* data, size_t size) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t chunk = uint32_t(data[i]) << 16 | (i + 1 < size ? uint32_t(data[i + 1]) << 8 : 0u) |
                           (i + 2 < size ? uint32_t(data[i + 2]) : 0u);
    out.push_back(kDigits[chunk >> 18 & 63]);
    out.push_back(kDigits[chunk >> 12 & 63]);
    out.push_back(i + 1 < size ? kDigits[chunk >> 6 & 63] : '=');
    out.push_back(i + 2 < size ? kDigits[chunk & 63] : '=');
  }
  return out;
}

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": read error");
  return bytes;
}

}  // namespace lrc::offline::detail
