// OFF parser (ASCII; COFF/NOFF/STOFF variants: the extra per-vertex and per-face
// values are ignored). Read line by line, one vertex or face per line, as every
// OFF writer emits it, so errors can name the line.
#include "import_common.hpp"
#include "import_formats.hpp"
#include "import_text.hpp"

#include <algorithm>

namespace lrc::offline::detail {
namespace {

class OffParser {
 public:
  OffParser(std::string_view text, const std::string& name)
      : lines_(text), text_size_(text.size()), name_(name) {}

  ImportedMesh parse() {
    std::vector<std::string_view> tokens;
    if (!lines_.next_tokens(tokens)) throw Error(name_ + ": empty file");
    size_t first_count = 0;  // index of the first count token on the header line
    const std::string_view keyword = tokens[0];
    if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF") {
      const std::string_view prefix = keyword.substr(0, keyword.size() - 3);
      if (prefix.find_first_of("4n") != std::string_view::npos)
        fail("'" + std::string(keyword) + "' (not 3-dimensional) is not supported");
      if (tokens.size() > 1 && tokens[1] == "BINARY") fail("binary OFF is not supported");
      if (tokens.size() > 1) {
        first_count = 1;  // "OFF 8 6 0": the counts share the keyword's line
      } else if (!lines_.next_tokens(tokens)) {
        fail("file ends before the vertex and face counts");
      }
    }
    // Some writers omit the "OFF" line; the counts line is then the first one.
    if (tokens.size() < first_count + 2) fail("expected the vertex and face counts");
    const size_t counts_line = lines_.line_number();
    const size_t vertex_count = count(tokens[first_count], "vertex");
    const size_t face_count = count(tokens[first_count + 1], "face");
    if (face_count == 0) fail("no faces (header says 0)");

    ImportedMesh result;
    result.mesh.positions.reserve(
        std::min(vertex_count, text_size_ / 6));  // a lying count must not reserve gigabytes
    for (size_t v = 0; v < vertex_count; ++v) {
      if (!lines_.next_tokens(tokens)) truncated(counts_line, vertex_count, "vertices", v);
      if (tokens.size() < 3)
        fail("vertex " + std::to_string(v) + " needs 3 coordinates, found " + std::to_string(tokens.size()));
      for (std::string_view token : tokens) number(token);
      const Eigen::Vector3d p(number(tokens[0]), number(tokens[1]), number(tokens[2]));
      if (!is_finite(p)) fail("vertex " + std::to_string(v) + " has a non-finite coordinate");
      result.mesh.positions.push_back(p);
    }

    size_t triangulated = 0;
    std::vector<uint32_t> polygon;
    for (size_t f = 0; f < face_count; ++f) {
      if (!lines_.next_tokens(tokens)) truncated(counts_line, face_count, "faces", f);
      const size_t corners = count(tokens[0], "corner");
      if (corners < 3)
        fail("face " + std::to_string(f) + " has " + std::to_string(corners) +
             " vertices (at least 3 needed)");
      if (tokens.size() < corners + 1)
        fail("face " + std::to_string(f) + " lists " + std::to_string(tokens.size() - 1) + " of its " +
             std::to_string(corners) + " vertex indices");
      polygon.clear();
      for (size_t c = 1; c <= corners; ++c) {
        const std::optional<int64_t> index = parse_int(tokens[c]);
        if (!index) fail("malformed face index '" + std::string(tokens[c]) + "'");
        if (*index < 0 || *index >= static_cast<int64_t>(vertex_count))
          fail("face index " + std::to_string(*index) + " out of range (file has " +
               std::to_string(vertex_count) + " vertices)");
        polygon.push_back(static_cast<uint32_t>(*index));
      }
      for (size_t c = corners + 1; c < tokens.size(); ++c) number(tokens[c]);  // a face colour
      if (corners > 3) ++triangulated;
      fan_triangulate(polygon, result.mesh.faces);
    }

    result.render = identity_render(result.mesh);
    if (triangulated) result.warnings.push_back(name_ + ": " + triangulation_warning(triangulated));
    return result;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(name_ + ":" + std::to_string(lines_.line_number()) + ": " + what);
  }

  [[noreturn]] void truncated(size_t counts_line, size_t expected, const char* what, size_t found) const {
    throw Error(name_ + ": unexpected end of file: the header (line " + std::to_string(counts_line) +
                ") says " + std::to_string(expected) + " " + what + ", the file has " +
                std::to_string(found));
  }

  size_t count(std::string_view token, const char* what) const {
    const std::optional<int64_t> value = parse_int(token);
    if (!value || *value < 0 || *value > static_cast<int64_t>(UINT32_MAX))
      fail("malformed " + std::string(what) + " count '" + std::string(token) + "'");
    return static_cast<size_t>(*value);
  }

  double number(std::string_view token) const {
    const std::optional<double> value = parse_double(token);
    if (!value) fail("malformed number '" + std::string(token) + "'");
    return *value;
  }

  LineReader lines_;
  size_t text_size_;
  const std::string& name_;
};

}  // namespace

ImportedMesh import_off(std::string_view text, const std::string& name) {
  return OffParser(text, name).parse();
}

}  // namespace lrc::offline::detail
