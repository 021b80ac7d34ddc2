#include "lrc/offline/mesh.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

namespace lrc::offline {

double bounding_box_diagonal(const std::vector<Eigen::Vector3d>& positions) {
  if (positions.empty()) return 0.0;
  Eigen::Vector3d lo = positions[0], hi = positions[0];
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

std::string face_string(const Face& f) {
  return std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]);
}

std::vector<uint32_t> normal_groups_from(const std::vector<uint32_t>& render_to_vertex,
                                         const std::vector<Eigen::Vector3f>& normals,
                                         const std::vector<uint8_t>& own_group) {
  // Key: welded vertex, the normal's bits (-0 folded into +0; "none" is one key),
  // and a per-render-vertex tag for own groups.
  std::map<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t, uint64_t>, uint32_t> groups;
  std::vector<uint32_t> out(render_to_vertex.size());
  for (size_t r = 0; r < render_to_vertex.size(); ++r) {
    uint32_t bits[3] = {0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu};
    if (r < normals.size() && !std::isnan(normals[r].x()))
      for (int k = 0; k < 3; ++k) {
        const float v = normals[r][k] + 0.0f;
        std::memcpy(&bits[k], &v, 4);
      }
    const uint64_t own = r < own_group.size() && own_group[r] ? uint64_t(r) + 1 : 0;
    const auto [it, added] = groups.emplace(
        std::make_tuple(render_to_vertex[r], bits[0], bits[1], bits[2], own), uint32_t(groups.size()));
    out[r] = it->second;
  }
  return out;
}

}  // namespace lrc::offline
