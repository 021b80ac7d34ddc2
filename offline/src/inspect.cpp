#include "lrc/offline/inspect.hpp"

#include "lrc/offline/encoding.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"

#include <nlohmann/json.hpp>

#include <sstream>

namespace lrc::offline {

Inspection inspect_mesh(const Mesh& mesh) {
  Inspection out;
  out.report = validate_mesh(mesh);
  if (!out.report.ok()) return out;
  try {
    const Topology topo = build_topology(mesh);
    const Encoding enc = encode(mesh, topo);
    // One anchor per component (the smallest vertex index not reached yet), all
    // solved at once: a solve per component was quadratic in the component count.
    std::vector<uint8_t> done(topo.vertex_count, 0);
    std::vector<uint32_t> anchors, stack;
    for (uint32_t v = 0; v < topo.vertex_count; ++v) {
      if (done[v] || !topo.referenced(v)) continue;
      anchors.push_back(v);
      stack = {v};
      done[v] = 1;
      while (!stack.empty()) {
        const uint32_t u = stack.back();
        stack.pop_back();
        for (uint32_t e = topo.ring_begin[u]; e < topo.ring_begin[u + 1]; ++e)
          if (!done[topo.ring[e]]) done[topo.ring[e]] = 1, stack.push_back(topo.ring[e]);
      }
    }
    const std::vector<Eigen::Vector3d> x = reconstruct_from_anchors(mesh, enc, anchors);
    double err = 0;
    for (size_t i = 0; i < x.size(); ++i) err = std::max(err, (x[i] - mesh.positions[i]).norm());
    out.reconstruction_error = err / bounding_box_diagonal(mesh.positions);
  } catch (const Error& e) {
    out.report.problems.push_back(e.what());
  }
  return out;
}

Inspection inspect_mesh(const ImportedMesh& imported) {
  Inspection out = inspect_mesh(imported.mesh);
  out.report.warnings.insert(out.report.warnings.begin(), imported.warnings.begin(), imported.warnings.end());
  return out;
}

std::string inspection_json(const Inspection& in, const std::string& path) {
  nlohmann::ordered_json j;
  j["file"] = path;
  j["vertices"] = in.report.vertices;
  j["referenced_vertices"] = in.report.referenced_vertices;
  j["faces"] = in.report.faces;
  j["edges"] = in.report.edges;
  j["boundary_edges"] = in.report.boundary_edges;
  j["boundary_loops"] = in.report.boundary_loops;
  j["components"] = in.report.components;
  j["manifold"] = in.report.manifold;
  j["problems"] = in.report.problems;
  j["warnings"] = in.report.warnings;
  if (in.reconstruction_error >= 0)
    j["reconstruction_error"] = in.reconstruction_error;
  else
    j["reconstruction_error"] = nullptr;
  j["bakeable"] = in.bakeable();
  // File names (and the messages quoting them) are bytes, not necessarily UTF-8:
  // invalid sequences become U+FFFD instead of making the JSON library throw.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string inspection_text(const Inspection& in, const std::string& path) {
  std::ostringstream s;
  const MeshReport& r = in.report;
  s << path << ": " << r.vertices << " vertices (" << r.referenced_vertices << " used), " << r.faces << " faces, " << r.edges
    << " edges\n  boundary: " << r.boundary_edges << " edges in " << r.boundary_loops << " loops; components: " << r.components
    << "; manifold: " << (r.manifold ? "yes" : "no") << "\n";
  if (in.reconstruction_error >= 0)
    s << "  one-frame reconstruction error: " << in.reconstruction_error << " x bbox diagonal\n";
  for (const auto& w : r.warnings) s << "  warning: " << w << "\n";
  for (const auto& p : r.problems) s << "  problem: " << p << "\n";
  s << (in.bakeable() ? "  OK: the mesh can be baked\n" : "  NOT BAKEABLE\n");
  return s.str();
}

}  // namespace lrc::offline
