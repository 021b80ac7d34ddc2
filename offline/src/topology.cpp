#include "lrc/offline/topology.hpp"

#include <algorithm>
#include <string>

namespace lrc::offline {

uint32_t Topology::find_entry(size_t i, uint32_t neighbour) const {
  for (uint32_t e = ring_begin[i]; e < ring_begin[i + 1]; ++e)
    if (ring[e] == neighbour) return e;
  return UINT32_MAX;
}

namespace {

// Vertex -> incident faces (CSR: vertex v's faces are faces[begin[v], begin[v + 1])),
// to walk each fan locally.
struct VertexFaces {
  std::vector<uint32_t> begin, faces;
};

VertexFaces vertex_faces(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  VertexFaces out;
  out.begin.assign(n + 1, 0);
  for (const Face& f : mesh.faces)
    for (uint32_t v : f) {
      if (v >= n)
        throw Error("face references vertex " + std::to_string(v) + " but the mesh has " + std::to_string(n));
      ++out.begin[v + 1];
    }
  for (size_t i = 0; i < n; ++i) out.begin[i + 1] += out.begin[i];
  out.faces.resize(out.begin[n]);
  std::vector<uint32_t> fill(out.begin.begin(), out.begin.end() - 1);
  for (uint32_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f]) out.faces[fill[v]++] = f;
  return out;
}

// Appends vertex i's one-ring to topo.ring, walking its fan of `wedges` ((a, b):
// b follows a CCW around i) from the neighbour no wedge ends at (an open fan, on
// the boundary) or from any (a closed one). Returns whether the fan is open.
bool walk_fan(size_t i, const std::vector<std::array<uint32_t, 2>>& wedges, Topology& topo) {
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
  return open;
}

// The undirected edges (i < j, sorted) and each ring entry's edge.
void number_edges(Topology& topo) {
  const size_t n = topo.vertex_count;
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
}

}  // namespace

Topology build_topology(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  Topology topo;
  topo.vertex_count = n;
  const VertexFaces incident = vertex_faces(mesh);
  topo.ring_begin.assign(n + 1, 0);
  topo.boundary.assign(n, 0);
  std::vector<std::array<uint32_t, 2>> wedges;  // (a, b): b follows a CCW around i
  for (size_t i = 0; i < n; ++i) {
    wedges.clear();
    for (uint32_t k = incident.begin[i]; k < incident.begin[i + 1]; ++k) {
      const Face& f = mesh.faces[incident.faces[k]];
      const int c = f[0] == i ? 0 : f[1] == i ? 1 : 2;
      wedges.push_back({f[(c + 1) % 3], f[(c + 2) % 3]});
    }
    if (!wedges.empty()) topo.boundary[i] = walk_fan(i, wedges, topo) ? 1 : 0;
    topo.ring_begin[i + 1] = static_cast<uint32_t>(topo.ring.size());
  }
  number_edges(topo);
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
