#include "lrc/offline/encoding.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lrc::offline {

std::vector<Eigen::Vector3d> area_weighted_normals(const std::vector<Eigen::Vector3d>& positions,
                                                   const std::vector<Face>& faces) {
  std::vector<Eigen::Vector3d> normals(positions.size(), Eigen::Vector3d::Zero());
  for (const Face& f : faces) {
    // The unnormalized cross product is twice the face area times its unit normal.
    const Eigen::Vector3d c = (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]);
    for (uint32_t v : f) normals[v] += c;
  }
  for (auto& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

namespace {

constexpr uint32_t kNone = UINT32_MAX;

// Tie rule of lrc-math.md §1: a choice made by rounding would differ after a
// rigid motion, so near-ties are decided by connectivity (smallest index).
uint32_t choose_reference(const Topology& topo, size_t i, const std::vector<Eigen::Vector3d>& x,
                          const Eigen::Vector3d& n) {
  double longest = 0;
  for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
    const Eigen::Vector3d d = x[topo.ring[e]] - x[i];
    longest = std::max(longest, (d - d.dot(n) * n).norm());
  }
  uint32_t best = kNone;
  for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
    const Eigen::Vector3d d = x[topo.ring[e]] - x[i];
    if ((d - d.dot(n) * n).norm() >= longest * (1 - 1e-9) && topo.ring[e] < best) best = topo.ring[e];
  }
  return best;
}

Encoding encode_with(const Mesh& mesh, Topology topo, std::vector<uint32_t> reference, bool choose) {
  const size_t n = mesh.positions.size();
  const auto& x = mesh.positions;
  Encoding enc;
  enc.normals = area_weighted_normals(x, mesh.faces);
  enc.frames.assign(n, Eigen::Matrix3d::Identity());
  if (choose) reference.assign(n, kNone);

  for (size_t i = 0; i < n; ++i) {
    if (!topo.referenced(i)) continue;
    const Eigen::Vector3d& normal = enc.normals[i];
    if (normal.squaredNorm() == 0)
      throw Error("vertex " + std::to_string(i) + ": its face normals cancel (zero area-weighted normal)");
    if (choose) reference[i] = choose_reference(topo, i, x, normal);
    const Eigen::Vector3d d = x[reference[i]] - x[i];
    Eigen::Vector3d b1 = d - d.dot(normal) * normal;
    if (b1.norm() == 0)
      throw Error("vertex " + std::to_string(i) +
                  ": every edge is parallel to its normal (no tangent direction)");
    b1.normalize();
    enc.frames[i].col(0) = b1;
    enc.frames[i].col(1) = normal.cross(b1);
    enc.frames[i].col(2) = normal;
    if (choose && !topo.boundary[i]) {
      // Interior rings start at the reference neighbour (a fixed, rotation-invariant start).
      auto first = topo.ring.begin() + topo.ring_begin[i], last = topo.ring.begin() + topo.ring_begin[i + 1];
      std::rotate(first, std::find(first, last, reference[i]), last);
    }
  }
  if (choose) {
    // Rotating rings moved entries: recompute the entry -> edge map.
    for (size_t i = 0; i < n; ++i)
      for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
        const uint32_t j = topo.ring[e];
        const std::array<uint32_t, 2> key = {std::min<uint32_t>(i, j), std::max<uint32_t>(i, j)};
        topo.ring_edge[e] = static_cast<uint32_t>(
            std::lower_bound(topo.edges.begin(), topo.edges.end(), key) - topo.edges.begin());
      }
  }

  enc.coords.resize(topo.ring.size());
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e)
      enc.coords[e] = enc.frames[i].transpose() * (x[topo.ring[e]] - x[i]);
  enc.transitions.resize(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e)
    enc.transitions[e] = enc.frames[topo.edges[e][0]].transpose() * enc.frames[topo.edges[e][1]];

  enc.topology = std::move(topo);
  enc.reference = std::move(reference);
  return enc;
}

}  // namespace

Encoding encode(const Mesh& mesh, const Topology& topology) {
  if (topology.vertex_count != mesh.positions.size())
    throw Error("topology and mesh have different vertex counts");
  return encode_with(mesh, topology, {}, true);
}

Encoding encode_like(const Mesh& mesh, const Encoding& baked) {
  if (baked.topology.vertex_count != mesh.positions.size())
    throw Error("different connectivity: " + std::to_string(mesh.positions.size()) +
                " vertices, the encoding has " + std::to_string(baked.topology.vertex_count));
  return encode_with(mesh, baked.topology, baked.reference, false);
}

}  // namespace lrc::offline
