#include "lrc/offline/inspect.hpp"

#include "lrc/format.hpp"

#include "lrc/offline/encoding.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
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
    // solved at once (a solve per component would be quadratic in the component count).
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

Inspection inspect_mesh(const ImportedMesh& imported, const SkinRigOptions& rig) {
  Inspection out = inspect_mesh(imported.mesh);
  out.report.warnings.insert(out.report.warnings.begin(), imported.warnings.begin(), imported.warnings.end());
  out.gltf_meshes = imported.gltf_source.meshes;
  out.gltf_mesh = imported.gltf_source.mesh;
  if (imported.rig.empty()) return out;
  out.skinned = true;
  for (const Joint& j : imported.rig.skeleton.joints) out.joint_parents.push_back(j.parent);
  for (const Animation& a : imported.rig.animations)
    out.clips.push_back({a.name, a.duration, a.channels.size()});
  if (!out.report.ok()) {
    out.rig_error = "the mesh cannot be baked";
    return out;
  }
  try {
    rig_from_skin(imported.mesh, build_topology(imported.mesh), imported.rig, rig, &out.rig);
  } catch (const Error& e) {
    out.rig = SkinRigReport{};
    out.rig_error = e.what();
  }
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
  if (!in.gltf_meshes.empty()) {
    nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
    for (size_t m = 0; m < in.gltf_meshes.size(); ++m)
      meshes.push_back({{"index", m},
                        {"name", in.gltf_meshes[m].name},
                        {"primitives", in.gltf_meshes[m].primitives},
                        {"nodes", in.gltf_meshes[m].nodes},
                        {"skin", in.gltf_meshes[m].skin},
                        {"imported", in.gltf_meshes[m].imported}});
    j["gltf_meshes"] = meshes;
  }
  if (in.skinned) {
    nlohmann::ordered_json skin, joints = nlohmann::ordered_json::array(),
                                 clips = nlohmann::ordered_json::array();
    for (size_t k = 0; k < in.joint_parents.size(); ++k) {
      nlohmann::ordered_json joint;
      joint["parent"] = in.joint_parents[k];
      if (k < in.rig.per_joint.size()) {
        const JointRigReport& r = in.rig.per_joint[k];
        joint["name"] = r.name;
        joint["max_weight"] = r.max_weight;
        joint["weighted_vertices"] = r.weighted_vertices;
        joint["drive"] = joint_drive_name(r.drive);
        joint["handle_vertices"] = r.handle_vertices;
        joint["min_handle_weight"] = r.min_handle_weight;
      }
      joints.push_back(joint);
    }
    for (const Inspection::Clip& c : in.clips)
      clips.push_back({{"name", c.name}, {"duration", c.duration}, {"channels", c.channels}});
    skin["joints"] = joints;
    skin["clips"] = clips;
    skin["handles"] = in.rig.handles;
    skin["peak_handles"] = in.rig.peak_handles;
    skin["rig_warnings"] = in.rig.warnings;
    if (!in.rig_error.empty()) skin["rig_error"] = in.rig_error;
    j["skin"] = skin;
  }
  // File names (and the messages quoting them) are bytes, not necessarily UTF-8:
  // invalid sequences become U+FFFD instead of making the JSON library throw.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string inspection_text(const Inspection& in, const std::string& path) {
  std::ostringstream s;
  const MeshReport& r = in.report;
  s << path << ": " << r.vertices << " vertices (" << r.referenced_vertices << " used), " << r.faces
    << " faces, " << r.edges << " edges\n  boundary: " << r.boundary_edges << " edges in " << r.boundary_loops
    << " loops; components: " << r.components << "; manifold: " << (r.manifold ? "yes" : "no") << "\n";
  if (in.reconstruction_error >= 0)
    s << "  one-frame reconstruction error: " << in.reconstruction_error << " x bbox diagonal\n";
  for (const auto& w : r.warnings) s << "  warning: " << w << "\n";
  for (const auto& p : r.problems) s << "  problem: " << p << "\n";
  if (!in.gltf_meshes.empty()) {
    s << "  glTF meshes (lrc-bake --mesh NAME|INDEX):";
    for (size_t m = 0; m < in.gltf_meshes.size(); ++m) {
      const GltfRenderSource::MeshInfo& info = in.gltf_meshes[m];
      s << (m ? ", " : " ") << m << " \"" << info.name << "\" (" << info.primitives << " primitive(s), "
        << info.nodes << " node(s)";
      if (info.skin >= 0) s << ", skin " << info.skin;
      s << (info.imported ? ", imported)" : ")");
    }
    s << "\n";
  }
  if (in.skinned) {
    s << "  skin: " << in.joint_parents.size() << " joints, " << in.clips.size() << " clip(s)";
    for (size_t c = 0; c < in.clips.size(); ++c)
      s << (c ? ", " : ": ") << in.clips[c].name << " (" << in.clips[c].duration << " s, "
        << in.clips[c].channels << " channels)";
    s << "\n";
    if (!in.rig_error.empty())
      s << "  --rig skin: not possible: " << in.rig_error << "\n";
    else {
      s << "  --rig skin: " << in.rig.handles << " handles (" << in.rig.peak_handles
        << " of them peaks); what drives each joint's vertices:\n"
        << joint_rig_lines(in.rig);
      for (const auto& w : in.rig.warnings) s << "  rig warning: " << w << "\n";
    }
  }
  s << (in.bakeable() ? "  OK: the mesh can be baked\n" : "  NOT BAKEABLE\n");
  return s.str();
}

TwistSummary asset_twist_summary(const std::vector<uint8_t>& bytes) {
  TwistSummary out;
  format::Header h;
  if (bytes.size() < sizeof h) return out;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (uint64_t(h.section_count) * sizeof(format::SectionEntry) > bytes.size() - sizeof h) return out;
  uint64_t at = 0, size = 0, counts_at = 0;
  for (uint32_t s = 0; s < h.section_count; ++s) {
    format::SectionEntry e;
    std::memcpy(&e, bytes.data() + sizeof h + s * sizeof e, sizeof e);
    if (e.offset > bytes.size() || e.size > bytes.size() - e.offset) return out;
    if (e.tag == format::kTwist) at = e.offset, size = e.size;
    if (e.tag == format::kCounts && e.size == sizeof(format::Counts)) counts_at = e.offset;
  }
  if (!size || !counts_at || size < sizeof(format::TwistHeader)) return out;
  format::Counts c;
  format::TwistHeader th;
  std::memcpy(&c, bytes.data() + counts_at, sizeof c);
  std::memcpy(&th, bytes.data() + at, sizeof th);
  const uint64_t n = c.vertex_count, j = th.joint_count;
  if (size != sizeof th + 4 * (j + 2 * n + 1) + 8 * uint64_t(th.entry_total)) return out;
  std::vector<uint32_t> words(size_t(j + 2 * n + 1));
  std::memcpy(words.data(), bytes.data() + at + sizeof th, 4 * words.size());
  const uint32_t* begin = words.data() + j + n;
  out.present = true;
  out.child.assign(words.begin(), words.begin() + std::ptrdiff_t(j));
  out.entries = th.entry_total;
  for (uint64_t v = 0; v < n; ++v)
    if (begin[v + 1] > begin[v]) ++out.blended_vertices;
  return out;
}

}  // namespace lrc::offline
