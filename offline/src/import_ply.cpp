// PLY parser: ASCII, binary little-endian and binary big-endian bodies.
//
// The vertex element needs x, y, z (any scalar type, any position among other
// properties; u/v and nx/ny/nz are kept, the rest ignored); the face element needs a list property named
// vertex_indices or vertex_index (any count and index types). Other elements
// (edges, materials, ...) are read past. ASCII bodies are read one element item
// per line, as every PLY writer emits them, so errors name the line; binary
// errors name the byte offset.
#include "import_common.hpp"
#include "import_formats.hpp"
#include "import_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

namespace lrc::offline::detail {
namespace {

enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<Type> type_from_name(std::string_view name) {
  if (name == "char" || name == "int8") return Type::int8;
  if (name == "uchar" || name == "uint8") return Type::uint8;
  if (name == "short" || name == "int16") return Type::int16;
  if (name == "ushort" || name == "uint16") return Type::uint16;
  if (name == "int" || name == "int32") return Type::int32;
  if (name == "uint" || name == "uint32") return Type::uint32;
  if (name == "float" || name == "float32") return Type::float32;
  if (name == "double" || name == "float64") return Type::float64;
  return std::nullopt;
}

size_t type_size(Type type) {
  switch (type) {
    case Type::int8:
    case Type::uint8:
      return 1;
    case Type::int16:
    case Type::uint16:
      return 2;
    case Type::int32:
    case Type::uint32:
    case Type::float32:
      return 4;
    case Type::float64:
      return 8;
  }
  return 0;
}

bool is_integral(Type type) { return type != Type::float32 && type != Type::float64; }

// An index as the file wrote it, for an error: an integer where it is one that an int64
// holds, else the shortest decimal that reads back to it (1e+31, nan, 2.5).
std::string describe_index(double value) {
  if (value == std::floor(value) && std::fabs(value) < 9.2e18)
    return std::to_string(static_cast<int64_t>(value));
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, value);
  return std::string(text, written.ptr);
}

struct Property {
  std::string name;
  Type type = Type::float32;  // of the value, or of the list items
  bool is_list = false;
  Type count_type = Type::uint8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { ascii, binary_little_endian, binary_big_endian };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  size_t body_offset = 0;
  size_t body_first_line = 0;         // line number of the body's first line (ASCII)
  std::vector<std::string> warnings;  // header lines read past
};

Header parse_header(std::string_view bytes, const std::string& name) {
  LineReader lines(bytes);
  std::string_view line;
  auto fail = [&](const std::string& what) -> Error {
    return Error(name + ":" + std::to_string(lines.line_number()) + ": " + what);
  };
  if (!lines.next(line) || line != "ply") throw Error(name + ": not a PLY file (first line is not 'ply')");
  Header header;
  bool has_format = false;
  while (true) {
    if (!lines.next(line)) throw fail("file ends inside the header (no end_header)");
    const std::vector<std::string_view> tokens = split_whitespace(line);
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") continue;
    if (tokens[0] == "end_header") break;
    if (tokens[0] == "format") {
      if (tokens.size() < 3) throw fail("malformed format line");
      if (tokens[1] == "ascii")
        header.encoding = Encoding::ascii;
      else if (tokens[1] == "binary_little_endian")
        header.encoding = Encoding::binary_little_endian;
      else if (tokens[1] == "binary_big_endian")
        header.encoding = Encoding::binary_big_endian;
      else
        throw fail("unknown PLY format '" + std::string(tokens[1]) + "'");
      has_format = true;
    } else if (tokens[0] == "element") {
      if (tokens.size() != 3) throw fail("malformed element line");
      const std::optional<int64_t> count = parse_int(tokens[2]);
      if (!count || *count < 0 || *count > static_cast<int64_t>(UINT32_MAX))
        throw fail("malformed element count '" + std::string(tokens[2]) + "'");
      header.elements.push_back({std::string(tokens[1]), static_cast<size_t>(*count), {}});
    } else if (tokens[0] == "property") {
      if (header.elements.empty()) throw fail("property before any element");
      Property property;
      const bool list = tokens.size() >= 2 && tokens[1] == "list";
      if (tokens.size() != (list ? 5u : 3u)) throw fail("malformed property line");
      const std::optional<Type> first = type_from_name(tokens[list ? 2 : 1]);
      const std::optional<Type> second = list ? type_from_name(tokens[3]) : first;
      if (!first || !second) throw fail("unknown property type in '" + std::string(line) + "'");
      if (list && !is_integral(*first)) throw fail("list count type must be an integer type");
      property.is_list = list;
      property.count_type = *first;
      property.type = *second;
      property.name = std::string(tokens.back());
      header.elements.back().properties.push_back(property);
    } else {
      // A line with no PLY keyword before end_header, e.g. a comment written without
      // `comment` (Wuson.ply in assimp's test models): read past with a warning, as
      // assimp does; the elements and properties still define the body.
      header.warnings.push_back("line " + std::to_string(lines.line_number()) + ": header line '" +
                                std::string(line.substr(0, 60)) + (line.size() > 60 ? "...'" : "'") +
                                " starts with no PLY keyword (a comment without 'comment'?): ignored");
    }
  }
  if (!has_format) throw Error(name + ": PLY header has no format line");
  header.body_offset = lines.offset();
  header.body_first_line = lines.line_number() + 1;
  return header;
}

// Body readers: one element item at a time; value() reads the next scalar as a
// double (exact for every PLY integer type). where() names the current position.
class AsciiBody {
 public:
  AsciiBody(std::string_view body, size_t first_line, const std::string& name)
      : lines_(body), line_offset_(first_line - 1), name_(name) {}

  void begin_item(const Element& element, size_t index) {
    std::string_view line;
    do {
      if (!lines_.next(line))
        throw Error(name_ + ": unexpected end of file in " + element.name + " " + std::to_string(index) +
                    " of " + std::to_string(element.count) + " (the header's count is larger than the data)");
      tokens_ = split_whitespace(line);
    } while (tokens_.empty());
    next_ = 0;
    element_ = &element;
    index_ = index;
  }

  double value(Type type) {
    if (next_ >= tokens_.size())
      throw Error(where() + ": " + element_->name + " " + std::to_string(index_) + " has too few values");
    const std::string_view token = tokens_[next_++];
    if (is_integral(type)) {
      const std::optional<int64_t> integer = parse_int(token);
      if (!integer) throw Error(where() + ": malformed integer '" + std::string(token) + "'");
      return static_cast<double>(*integer);
    }
    const std::optional<double> real = parse_double(token);
    if (!real) throw Error(where() + ": malformed number '" + std::string(token) + "'");
    return *real;
  }

  void end_item() {
    if (next_ != tokens_.size())
      throw Error(where() + ": " + element_->name + " " + std::to_string(index_) + " has " +
                  std::to_string(tokens_.size()) + " values, the header describes " + std::to_string(next_));
  }

  std::string where() const { return name_ + ":" + std::to_string(line_offset_ + lines_.line_number()); }

 private:
  LineReader lines_;
  size_t line_offset_;
  const std::string& name_;
  std::vector<std::string_view> tokens_;
  size_t next_ = 0;
  const Element* element_ = nullptr;
  size_t index_ = 0;
};

class BinaryBody {
 public:
  BinaryBody(std::string_view bytes, size_t offset, bool big_endian, const std::string& name)
      : bytes_(bytes), offset_(offset), big_endian_(big_endian), name_(name) {}

  void begin_item(const Element& element, size_t index) {
    element_ = &element;
    index_ = index;
  }

  double value(Type type) {
    const size_t size = type_size(type);
    if (bytes_.size() - offset_ < size)
      throw Error(name_ + ": byte " + std::to_string(offset_) + ": truncated binary " + element_->name +
                  " data (" + element_->name + " " + std::to_string(index_) + " of " +
                  std::to_string(element_->count) + ")");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + offset_, size);
    if (big_endian_)
      std::reverse(raw, raw + size);  // PLY data is converted to the host's little-endian order
    value_offset_ = offset_;
    offset_ += size;
    switch (type) {
      case Type::int8:
        return static_cast<int8_t>(raw[0]);
      case Type::uint8:
        return raw[0];
      case Type::int16:
        return load<int16_t>(raw);
      case Type::uint16:
        return load<uint16_t>(raw);
      case Type::int32:
        return load<int32_t>(raw);
      case Type::uint32:
        return load<uint32_t>(raw);
      case Type::float32:
        return load<float>(raw);
      case Type::float64:
        return load<double>(raw);
    }
    return 0;
  }

  void end_item() {}

  std::string where() const { return name_ + ": byte " + std::to_string(value_offset_); }

 private:
  template <class T>
  static double load(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof value);
    return static_cast<double>(value);
  }

  std::string_view bytes_;
  size_t offset_;
  size_t value_offset_ = 0;
  bool big_endian_;
  const std::string& name_;
  const Element* element_ = nullptr;
  size_t index_ = 0;
};

struct Layout {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int x = -1, y = -1, z = -1;     // property positions within the vertex element
  int u = -1, v = -1;             // texture coordinate (u/v, s/t or texture_u/texture_v), when present
  int nx = -1, ny = -1, nz = -1;  // the authored normal, when all three are present
  int indices = -1;               // the face element's index list
};

Layout find_layout(const Header& header, const std::string& name) {
  Layout layout;
  for (const Element& element : header.elements) {
    if (element.name == "vertex" && !layout.vertex) layout.vertex = &element;
    if (element.name == "face" && !layout.face) layout.face = &element;
  }
  if (!layout.vertex) throw Error(name + ": PLY header has no vertex element");
  if (!layout.face) throw Error(name + ": PLY header has no face element (point clouds are not meshes)");
  for (size_t p = 0; p < layout.vertex->properties.size(); ++p) {
    const Property& property = layout.vertex->properties[p];
    int* slot = property.name == "x"    ? &layout.x
                : property.name == "y"  ? &layout.y
                : property.name == "z"  ? &layout.z
                : property.name == "nx" ? &layout.nx
                : property.name == "ny" ? &layout.ny
                : property.name == "nz" ? &layout.nz
                                        : nullptr;
    if (slot && !property.is_list) *slot = static_cast<int>(p);
    const std::string& n = property.name;
    int* uv = n == "u" || n == "s" || n == "texture_u" || n == "texture_s"   ? &layout.u
              : n == "v" || n == "t" || n == "texture_v" || n == "texture_t" ? &layout.v
                                                                             : nullptr;
    if (uv && !property.is_list && *uv < 0) *uv = static_cast<int>(p);
  }
  if ((layout.u < 0) != (layout.v < 0)) layout.u = layout.v = -1;  // half a coordinate pair: not a UV
  if (layout.nx < 0 || layout.ny < 0 || layout.nz < 0) layout.nx = layout.ny = layout.nz = -1;
  if (layout.x < 0 || layout.y < 0 || layout.z < 0)
    throw Error(name + ": PLY vertex element lacks an x, y or z property");
  for (size_t p = 0; p < layout.face->properties.size(); ++p) {
    const Property& property = layout.face->properties[p];
    if (property.is_list && (property.name == "vertex_indices" || property.name == "vertex_index"))
      layout.indices = static_cast<int>(p);
  }
  if (layout.indices < 0)
    throw Error(name + ": PLY face element has no vertex_indices (or vertex_index) list");
  if (layout.face->count == 0) throw Error(name + ": no faces (the header's face count is 0)");
  return layout;
}

template <class Body>
ImportedMesh read_body(Body& body, const Header& header, const Layout& layout, size_t body_size) {
  ImportedMesh result;
  // A lying count must not make us reserve gigabytes: a vertex takes at least 3 bytes.
  result.mesh.positions.reserve(std::min(layout.vertex->count, body_size / 3));
  const size_t vertex_count = layout.vertex->count;
  size_t triangulated = 0;
  std::vector<uint32_t> polygon;
  double xyz[3] = {0, 0, 0}, uv[2] = {0, 0}, normal[3] = {0, 0, 0};
  const bool has_uv = layout.u >= 0;
  if (has_uv) result.attributes.uv_sets.emplace_back();
  for (const Element& element : header.elements) {
    const bool is_vertex = &element == layout.vertex;
    const bool is_face = &element == layout.face;
    // An element without properties holds no data (binary: zero bytes per item; ASCII:
    // nothing on its lines, which are blank and skipped). Walking its count would
    // only spin, for seconds at a count of 4 billion.
    if (element.properties.empty()) continue;
    for (size_t item = 0; item < element.count; ++item) {
      body.begin_item(element, item);
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        const int position = static_cast<int>(p);
        if (!property.is_list) {
          const double value = body.value(property.type);
          if (is_vertex && position == layout.x) xyz[0] = value;
          if (is_vertex && position == layout.y) xyz[1] = value;
          if (is_vertex && position == layout.z) xyz[2] = value;
          if (is_vertex && position == layout.u) uv[0] = value;
          if (is_vertex && position == layout.v) uv[1] = value;
          if (is_vertex && position == layout.nx) normal[0] = value;
          if (is_vertex && position == layout.ny) normal[1] = value;
          if (is_vertex && position == layout.nz) normal[2] = value;
          continue;
        }
        const double count = body.value(property.count_type);
        if (count < 0)
          throw Error(body.where() + ": negative list length in " + element.name + " " +
                      std::to_string(item));
        const bool indices = is_face && position == layout.indices;
        if (indices) polygon.clear();
        for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
          const double value = body.value(property.type);
          if (!indices) continue;
          // A float-typed index list may hold any double (1e31, NaN): test the range as a
          // double before converting, since converting an out-of-range double is undefined
          // (fuzz_import_ply in CI); !(a && b) also rejects NaN.
          if (!(value >= 0 && value < static_cast<double>(vertex_count) && value == std::floor(value)))
            throw Error(body.where() + ": face " + std::to_string(item) + " index " + describe_index(value) +
                        " out of range (file has " + std::to_string(vertex_count) + " vertices)");
          polygon.push_back(static_cast<uint32_t>(value));
        }
        if (indices && polygon.size() < 3)
          throw Error(body.where() + ": face " + std::to_string(item) + " has " +
                      std::to_string(polygon.size()) + " vertices (at least 3 needed)");
      }
      body.end_item();
      if (is_vertex) {
        const Eigen::Vector3d point(xyz[0], xyz[1], xyz[2]);
        if (!is_finite(point))
          throw Error(body.where() + ": vertex " + std::to_string(item) + " has a non-finite coordinate");
        result.mesh.positions.push_back(point);
        if (layout.nx >= 0)  // any values: the bake keeps the finite, nonzero ones (ANRM)
          result.attributes.normals.emplace_back(float(normal[0]), float(normal[1]), float(normal[2]));
        if (has_uv) {
          const Eigen::Vector2f t{float(uv[0]), float(uv[1])};
          if (!t.allFinite())
            throw Error(body.where() + ": vertex " + std::to_string(item) +
                        " has a non-finite texture coordinate");
          result.attributes.uv_sets[0].push_back(t);
        }
      }
      if (is_face) {
        if (polygon.size() > 3) ++triangulated;
        fan_triangulate(polygon, result.mesh.faces);
      }
    }
  }
  if (triangulated) result.warnings.push_back(triangulation_warning(triangulated));
  return result;
}

}  // namespace

ImportedMesh import_ply(std::string_view bytes, const std::string& name) {
  const Header header = parse_header(bytes, name);
  const Layout layout = find_layout(header, name);
  const std::string_view body_bytes = bytes.substr(header.body_offset);
  ImportedMesh result;
  if (header.encoding == Encoding::ascii) {
    AsciiBody body(body_bytes, header.body_first_line, name);
    result = read_body(body, header, layout, body_bytes.size());
  } else {
    BinaryBody body(bytes, header.body_offset, header.encoding == Encoding::binary_big_endian, name);
    result = read_body(body, header, layout, body_bytes.size());
  }
  result.warnings.insert(result.warnings.begin(), header.warnings.begin(), header.warnings.end());
  for (std::string& warning : result.warnings) warning = name + ": " + warning;
  result.render = identity_render(result.mesh);
  return result;
}

}  // namespace lrc::offline::detail
