// Private helpers shared by the format parsers (import_*.cpp): number parsing
// that rejects partial matches, fan triangulation, identity render topology.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lrc::offline::detail {

// The whole token must be a number: "1.5x" or "" is malformed, not 1.5 or 0.
// from_chars is locale-independent (strtod would read "1,5" under a German locale)
// but refuses a leading '+', which some exporters write, so that is skipped here.
inline std::optional<double> parse_double(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  double value = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

inline std::optional<int64_t> parse_int(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  int64_t value = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

inline bool is_finite(const Eigen::Vector3d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

// Polygon (c0 c1 ... ck) becomes triangles (c0 ci ci+1): keeps the winding and,
// for the convex polygons exporters write, gives valid triangles.
template <class Index>
void fan_triangulate(const std::vector<Index>& polygon, std::vector<Face>& out) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i)
    out.push_back({static_cast<uint32_t>(polygon[0]), static_cast<uint32_t>(polygon[i]),
                   static_cast<uint32_t>(polygon[i + 1])});
}

inline std::string triangulation_warning(size_t polygons) {
  return std::to_string(polygons) + " polygon" + (polygons == 1 ? "" : "s") +
         " with more than 3 corners fan-triangulated";
}

// OFF, PLY and seam-free OBJ: render vertex i is vertex i.
inline RenderTopology identity_render(const Mesh& mesh) {
  RenderTopology render;
  render.render_to_vertex.resize(mesh.positions.size());
  for (size_t i = 0; i < render.render_to_vertex.size(); ++i)
    render.render_to_vertex[i] = static_cast<uint32_t>(i);
  render.faces = mesh.faces;
  return render;
}

}  // namespace lrc::offline::detail
