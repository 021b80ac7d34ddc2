// Files for the offline tools and the tests: lrc::offline returns bytes and never
// writes a file itself; these write them through the one atomic writer
// (atomic_file.hpp) and report a failure as lrc::offline::Error, as the offline tools
// do. Header-only, so lrc_tool_support itself does not link lrc::offline: include it
// only where lrc::offline is linked.
#pragma once

#include "atomic_file.hpp"
#include "lrc/offline/import.hpp"

#include <string>
#include <vector>

namespace lrc::tools {

// `bytes` (anything with data() and size(), e.g. an asset's std::vector<uint8_t> or a
// std::string) written atomically to `path`; throws offline::Error naming the path.
template <class Bytes>
void write_file_or_throw(const std::string& path, const Bytes& bytes) {
  const std::string problem = write_file_atomically(path, bytes.data(), bytes.size());
  if (!problem.empty()) throw offline::Error(problem);
}

// offline::obj_text() written atomically to `path` (its checks name the path).
inline void write_obj_file(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                           const std::vector<offline::Face>& faces) {
  write_file_or_throw(path, offline::obj_text(positions, faces, path));
}

}  // namespace lrc::tools
