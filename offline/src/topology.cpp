#include "lrc/offline/topology.hpp"

#include <algorithm>
#include <string>

namespace lrc::offline {

uint32_t Topology::find_entry(size_t i, uint32_t neighbour) const {
  for (uint32_t e = ring_begin[i]; e < ring_begin[i + 1]; ++e)
    if (ring[e] == neighbour) return e;
  return UINT32_MAX;
}

Topology build_topology(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  Topology topo;
  topo.vertex_count = n;

  // Vertex -> incident faces (CSR), to walk each fan locally.
  std::vector<uint32_t> face_begin(n + 1, 0);
  for (const Face& f : mesh.faces)
    for (uint32_t v : f) {
      if (v >= n)
        throw Error("face references vertex " + std::to_string(v) + " but the mesh has " + std::to_string(n));
      ++face_begin[v + 1];
    }
  for (size_t i = 0; i < n; ++i) face_begin[i + 1] += face_begin[i];
  std::vector<uint32_t> incident(face_begin[n]);
  {
    std::vector<uint32_t> fill(face_begin.begin(), face_begin.end() - 1);
    for (uint32_t f = 0; f < mesh.faces.size(); ++f)
      for (uint32_t v : mesh.faces[f]) incident[fill[v]++] = f;
  }

  topo.ring_begin.assign(n + 1, 0);
  topo.boundary.assign(n, 0);
  std::vector<std::array<uint32_t, 2>> wedges;  // (a, b): b follows a CCW around i
  for (size_t i = 0; i < n; ++i) {
    wedges.clear();
    for (uint32_t k = face_begin[i]; k < face_begin[i + 1]; ++k) {
      const Face& f = mesh.faces[incident[k]];
      const int c = f[0] == i ? 0 : f[1] == i ? 1 : 2;
      wedges.push_back({f[(c + 1) % 3], f[(c + 2) % 3]});
    }
    if (wedges.empty()) {
      topo.ring_begin[i + 1] = static_cast<uint32_t>(topo.ring.size());
      continue;
    }
    // An open fan starts at the neighbour that no wedge ends at.
    uint32_t start = wedges[0][0];
    bool open = false;
    for (const auto& w : wedges) {
      const bool is_end =
          std::any_of(wedges.begin(), wedges.end(), [&](const auto& o) { return o[1] == w[0]; });
      if (!is_end) {
        start = w[0];
        open = true;
        break;
      }
    }
    const size_t first = topo.ring.size();
    uint32_t current = start;
    for (size_t steps = 0;; ++steps) {
      topo.ring.push_back(current);
      if (steps > wedges.size())
        throw Error("vertex " + std::to_string(i) + " is non-manifold: its faces do not form one fan");
      auto next = std::find_if(wedges.begin(), wedges.end(), [&](const auto& w) { return w[0] == current; });
      if (next == wedges.end()) break;  // end of an open fan
      current = (*next)[1];
      if (!open && current == start) break;
    }
    const size_t count = topo.ring.size() - first;
    if (count != wedges.size() + (open ? 1 : 0))
      throw Error("vertex " + std::to_string(i) + " is non-manifold: its " + std::to_string(wedges.size()) +
                  " faces do not form one fan");
    topo.boundary[i] = open ? 1 : 0;
    topo.ring_begin[i + 1] = static_cast<uint32_t>(topo.ring.size());
  }

  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e)
      if (i < topo.ring[e]) topo.edges.push_back({static_cast<uint32_t>(i), topo.ring[e]});
  std::sort(topo.edges.begin(), topo.edges.end());
  topo.ring_edge.resize(topo.ring.size());
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const uint32_t j = topo.ring[e];
      const std::array<uint32_t, 2> key = {std::min<uint32_t>(i, j), std::max<uint32_t>(i, j)};
      auto it = std::lower_bound(topo.edges.begin(), topo.edges.end(), key);
      if (it == topo.edges.end() || *it != key)
        throw Error("edge " + std::to_string(i) + "-" + std::to_string(j) +
                    " is seen from one side only (inconsistent orientation)");
      topo.ring_edge[e] = static_cast<uint32_t>(it - topo.edges.begin());
    }
  return topo;
}

bool same_connectivity(const Mesh& a, const Mesh& b) {
  return a.positions.size() == b.positions.size() && a.faces == b.faces;
}

std::string connectivity_difference(size_t a_vertices, const std::vector<Face>& a_faces, size_t b_vertices,
                                    const std::vector<Face>& b_faces, const std::string& a_name,
                                    const std::string& b_name) {
  if (a_vertices != b_vertices)
    return a_name + " has " + std::to_string(a_vertices) + " vertices, " + b_name + " has " +
           std::to_string(b_vertices);
  if (a_faces.size() != b_faces.size())
    return a_name + " has " + std::to_string(a_faces.size()) + " faces, " + b_name + " has " +
           std::to_string(b_faces.size());
  for (size_t f = 0; f < a_faces.size(); ++f)
    if (a_faces[f] != b_faces[f])
      return "face " + std::to_string(f) + " is (" + face_string(a_faces[f]) + ") in " + a_name + " but (" +
             face_string(b_faces[f]) + ") in " + b_name;
  return "";
}

}  // namespace lrc::offline
