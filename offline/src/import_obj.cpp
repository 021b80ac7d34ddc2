// Wavefront OBJ parser, hand-written rather than tinyobjloader: errors must name
// the line, and Mesh vertex i must be exactly the file's i-th `v` (tinyobjloader
// reports neither line numbers for bad indices nor keeps the v/vt/vn triples we
// need to build the render map without re-deriving them).
//
// Reads v, vt, vn and f (v, v/vt, v//vn, v/vt/vn, negative = relative to the
// vertices defined so far). Everything else (o, g, s, usemtl, mtllib, l, p, ...)
// is skipped; geometry it cannot use (l, p, curves) earns a warning.
#include "import_common.hpp"
#include "import_formats.hpp"
#include "import_text.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace lrc::offline::detail {
namespace {

struct Corner {
  int64_t v = -1, vt = -1, vn = -1;  // 0-based; -1 when the corner has no vt / vn
  bool operator==(const Corner& o) const { return v == o.v && vt == o.vt && vn == o.vn; }
};

struct Polygon {
  size_t first_corner;
  size_t corner_count;
  size_t line;
};

class ObjParser {
 public:
  ObjParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  ImportedMesh parse() {
    size_t line_number = 0;
    size_t pos = 0;
    std::string logical;  // a line joined with its '\'-continuations
    while (pos < text_.size()) {
      const size_t start_line = line_number + 1;
      logical.clear();
      // Join continuation lines: a trailing backslash means the statement goes on.
      while (pos < text_.size()) {
        size_t end = text_.find('\n', pos);
        if (end == std::string_view::npos) end = text_.size();
        std::string_view piece = text_.substr(pos, end - pos);
        pos = end + 1;
        ++line_number;
        if (!piece.empty() && piece.back() == '\r') piece.remove_suffix(1);
        if (!piece.empty() && piece.back() == '\\') {
          logical.append(piece.substr(0, piece.size() - 1)).push_back(' ');
          continue;
        }
        logical.append(piece);
        break;
      }
      parse_statement(logical, start_line);
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(size_t line, const std::string& what) const {
    throw Error(name_ + ":" + std::to_string(line) + ": " + what);
  }

  void parse_statement(std::string_view line, size_t line_number) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const std::vector<std::string_view> tokens = split_whitespace(line);
    if (tokens.empty()) return;
    const std::string_view keyword = tokens[0];
    if (keyword == "v") {
      parse_vertex(tokens, line_number);
    } else if (keyword == "vt") {
      check_numbers(tokens, 1, "texture coordinate", line_number);
      const float u = float(*parse_double(tokens[1])),
                  v = tokens.size() > 2 ? float(*parse_double(tokens[2])) : 0.0f;
      if (!std::isfinite(u) || !std::isfinite(v))
        fail(line_number, "texture coordinate " + std::to_string(texcoord_count_ + 1) + " is not finite");
      texcoords_.emplace_back(u, v);
      ++texcoord_count_;
    } else if (keyword == "vn") {
      check_numbers(tokens, 3, "normal", line_number);
      const Eigen::Vector3f n(float(*parse_double(tokens[1])), float(*parse_double(tokens[2])),
                              float(*parse_double(tokens[3])));
      if (!n.allFinite()) fail(line_number, "normal " + std::to_string(normal_count_ + 1) + " is not finite");
      normals_.push_back(n);
      ++normal_count_;
    } else if (keyword == "f") {
      parse_face(tokens, line_number);
    } else if (keyword == "o" || keyword == "g" || keyword == "s" || keyword == "usemtl" ||
               keyword == "mtllib" || keyword == "vp") {
      // Grouping, smoothing and material statements do not change the geometry.
    } else {
      ++ignored_[std::string(keyword)];
    }
  }

  void check_numbers(const std::vector<std::string_view>& tokens, size_t minimum, const char* what,
                     size_t line) const {
    if (tokens.size() - 1 < minimum)
      fail(line, std::string(what) + " needs " + std::to_string(minimum) + " numbers, found " +
                     std::to_string(tokens.size() - 1));
    for (size_t i = 1; i < tokens.size(); ++i)
      if (!parse_double(tokens[i])) fail(line, "malformed number '" + std::string(tokens[i]) + "'");
  }

  void parse_vertex(const std::vector<std::string_view>& tokens, size_t line) {
    // "v x y z", optionally followed by w or r g b (ignored).
    check_numbers(tokens, 3, "vertex", line);
    const Eigen::Vector3d p(*parse_double(tokens[1]), *parse_double(tokens[2]), *parse_double(tokens[3]));
    if (!is_finite(p))
      fail(line, "vertex " + std::to_string(positions_.size()) + " has a non-finite coordinate");
    positions_.push_back(p);
  }

  // Resolves one index of a corner: 1-based, or negative relative to what was
  // defined before this line. Positive indices are range-checked at the end,
  // once the file's counts are known (finish()).
  int64_t resolve(std::string_view token, size_t defined, const char* what, size_t line) const {
    const std::optional<int64_t> index = parse_int(token);
    if (!index) fail(line, std::string("malformed ") + what + " index '" + std::string(token) + "'");
    if (*index == 0) fail(line, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    if (*index > 0) return *index - 1;
    // Compared as index < -defined, not -index > defined: negating INT64_MIN is undefined.
    if (*index < -static_cast<int64_t>(defined))
      fail(line, std::string(what) + " index " + std::to_string(*index) + " out of range (only " +
                     std::to_string(defined) + " defined before this line)");
    return static_cast<int64_t>(defined) + *index;
  }

  void parse_face(const std::vector<std::string_view>& tokens, size_t line) {
    if (tokens.size() < 4)
      fail(line, "face has " + std::to_string(tokens.size() - 1) + " vertices (at least 3 needed)");
    polygons_.push_back({corners_.size(), tokens.size() - 1, line});
    for (size_t i = 1; i < tokens.size(); ++i) {
      const std::string_view token = tokens[i];
      const size_t slash1 = token.find('/');
      const size_t slash2 = slash1 == std::string_view::npos ? slash1 : token.find('/', slash1 + 1);
      if (slash2 != std::string_view::npos && token.find('/', slash2 + 1) != std::string_view::npos)
        fail(line, "malformed face corner '" + std::string(token) + "'");
      Corner corner;
      corner.v = resolve(token.substr(0, slash1), positions_.size(), "face", line);
      if (slash1 != std::string_view::npos) {
        const std::string_view vt =
            token.substr(slash1 + 1, slash2 == std::string_view::npos ? slash2 : slash2 - slash1 - 1);
        if (!vt.empty())
          corner.vt = resolve(vt, texcoord_count_, "texture coordinate", line);
        else if (slash2 == std::string_view::npos)
          fail(line, "malformed face corner '" + std::string(token) + "'");
      }
      if (slash2 != std::string_view::npos)
        corner.vn = resolve(token.substr(slash2 + 1), normal_count_, "normal", line);
      corners_.push_back(corner);
    }
  }

  void check_range(int64_t index, size_t count, const char* what, const char* plural, size_t line) const {
    if (index >= static_cast<int64_t>(count))
      fail(line, std::string(what) + " index " + std::to_string(index + 1) + " out of range (file has " +
                     std::to_string(count) + " " + plural + ")");
  }

  ImportedMesh finish() {
    if (polygons_.empty())
      throw Error(name_ + ": no faces (" + std::to_string(positions_.size()) + " vertices)");
    if (positions_.size() > UINT32_MAX) throw Error(name_ + ": too many vertices");
    for (const Polygon& polygon : polygons_)
      for (size_t c = polygon.first_corner; c < polygon.first_corner + polygon.corner_count; ++c) {
        check_range(corners_[c].v, positions_.size(), "face", "vertices", polygon.line);
        if (corners_[c].vt >= 0)
          check_range(corners_[c].vt, texcoord_count_, "texture coordinate", "texture coordinates",
                      polygon.line);
        if (corners_[c].vn >= 0)
          check_range(corners_[c].vn, normal_count_, "normal", "normals", polygon.line);
      }

    ImportedMesh result;
    result.mesh.positions = std::move(positions_);

    // Render vertices: the distinct (v, vt, vn) corners, numbered in first-appearance order.
    std::vector<std::vector<std::pair<Corner, uint32_t>>> keys_of_vertex(result.mesh.positions.size());
    std::vector<uint32_t> corner_render(corners_.size());
    bool seams = false;
    for (size_t c = 0; c < corners_.size(); ++c) {
      auto& keys = keys_of_vertex[corners_[c].v];
      auto found =
          std::find_if(keys.begin(), keys.end(), [&](const auto& key) { return key.first == corners_[c]; });
      if (found == keys.end()) {
        seams = seams || !keys.empty();
        keys.emplace_back(corners_[c], static_cast<uint32_t>(result.render.render_to_vertex.size()));
        result.render.render_to_vertex.push_back(static_cast<uint32_t>(corners_[c].v));
        corner_render[c] = keys.back().second;
      } else {
        corner_render[c] = found->second;
      }
    }

    size_t triangulated = 0;
    std::vector<uint32_t> vertex_polygon, render_polygon;
    for (const Polygon& polygon : polygons_) {
      vertex_polygon.clear();
      render_polygon.clear();
      for (size_t c = polygon.first_corner; c < polygon.first_corner + polygon.corner_count; ++c) {
        vertex_polygon.push_back(static_cast<uint32_t>(corners_[c].v));
        render_polygon.push_back(corner_render[c]);
      }
      if (polygon.corner_count > 3) ++triangulated;
      fan_triangulate(vertex_polygon, result.mesh.faces);
      fan_triangulate(render_polygon, result.render.faces);
    }
    // Without seams every vertex has one render vertex: keep the file's numbering.
    if (!seams) result.render = identity_render(result.mesh);
    result.attributes = render_attributes(keys_of_vertex, result.render, seams);

    if (triangulated) result.warnings.push_back(name_ + ": " + triangulation_warning(triangulated));
    for (const auto& [keyword, count] : ignored_)
      result.warnings.push_back(name_ + ": ignored " + std::to_string(count) + " '" + keyword +
                                "' statement" + (count == 1 ? "" : "s"));
    return result;
  }

  // vt and vn of every render vertex: UVs when any corner has a vt, normal groups
  // and authored normals when any corner has a vn (a corner without one is smooth
  // over its vertex, its normal recomputed).
  RenderAttributes render_attributes(
      const std::vector<std::vector<std::pair<Corner, uint32_t>>>& keys_of_vertex,
      const RenderTopology& render, bool seams) const {
    RenderAttributes out;
    const size_t count = render.render_to_vertex.size();
    std::vector<Corner> corner_of(count);
    for (uint32_t v = 0; v < keys_of_vertex.size(); ++v)
      for (const auto& [corner, r] : keys_of_vertex[v]) corner_of[seams ? r : v] = corner;
    bool any_vt = false, any_vn = false;
    for (const Corner& c : corner_of) any_vt = any_vt || c.vt >= 0, any_vn = any_vn || c.vn >= 0;
    if (any_vt) {
      out.uv_sets.emplace_back(count, Eigen::Vector2f::Zero());
      for (size_t r = 0; r < count; ++r)
        if (corner_of[r].vt >= 0) out.uv_sets[0][r] = texcoords_[size_t(corner_of[r].vt)];
    }
    if (any_vn) {
      std::vector<Eigen::Vector3f> normals(count, Eigen::Vector3f::Constant(std::nanf("")));
      for (size_t r = 0; r < count; ++r)
        if (corner_of[r].vn >= 0) normals[r] = normals_[size_t(corner_of[r].vn)];
      out.normal_groups = normal_groups_from(render.render_to_vertex, normals, {});
      out.normals = std::move(normals);
    }
    return out;
  }

  std::string_view text_;
  const std::string& name_;
  std::vector<Eigen::Vector2f> texcoords_;
  std::vector<Eigen::Vector3f> normals_;
  std::vector<Eigen::Vector3d> positions_;
  size_t texcoord_count_ = 0;
  size_t normal_count_ = 0;
  std::vector<Corner> corners_;
  std::vector<Polygon> polygons_;
  std::map<std::string, size_t> ignored_;  // sorted, so the warnings come out in a stable order
};

}  // namespace

ImportedMesh import_obj(std::string_view text, const std::string& name) {
  return ObjParser(text, name).parse();
}

}  // namespace lrc::offline::detail
