#include "gltf_scene.hpp"

#include <algorithm>

namespace lrc::offline::detail {

Eigen::Matrix4d node_matrix(const tinygltf::Node& node, size_t index, const GltfReader& reader) {
  const std::string what = "node " + std::to_string(index);
  if (node.matrix.empty()) return node_trs(node, index, reader).matrix();
  if (node.matrix.size() != 16)
    reader.fail(what + ": matrix has " + std::to_string(node.matrix.size()) + " values (expected 16)");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[size_t(i)];  // column-major
  if (!m.allFinite()) reader.fail(what + ": matrix has a non-finite value");
  return m;
}

JointTransform node_trs(const tinygltf::Node& node, size_t index, const GltfReader& reader) {
  const std::string what = "node " + std::to_string(index);
  JointTransform t;
  if (!node.matrix.empty()) {
    // A TRS node written as a matrix: decomposed (scale signs folded into x when det < 0).
    const Eigen::Matrix4d m = node_matrix(node, index, reader);
    Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
    t.translation = m.topRightCorner<3, 1>();
    for (int c = 0; c < 3; ++c) t.scale[c] = linear.col(c).norm();
    if (linear.determinant() < 0) t.scale[0] = -t.scale[0];
    if (!(t.scale.cwiseAbs().minCoeff() > 0)) reader.fail(what + ": matrix is singular (a zero scale)");
    const Eigen::Matrix3d rotation = linear * t.scale.cwiseInverse().asDiagonal();
    if (!(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-5))
      reader.fail(what +
                  ": matrix is not a translation * rotation * scale (it shears); joints need TRS transforms");
    t.rotation = Eigen::Quaterniond(rotation).normalized();
    return t;
  }
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) reader.fail(what + ": translation needs 3 values");
    t.translation = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) reader.fail(what + ": rotation needs 4 values (x, y, z, w)");
    t.rotation = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (!t.rotation.coeffs().allFinite() || !(t.rotation.norm() > 0))
      reader.fail(what + ": rotation is not a unit quaternion");
    t.rotation.normalize();
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) reader.fail(what + ": scale needs 3 values");
    t.scale = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
  }
  if (!t.translation.allFinite() || !t.scale.allFinite())
    reader.fail(what + ": non-finite translation or scale");
  return t;
}

NodeGraph node_graph(const tinygltf::Model& model, const GltfReader& reader) {
  const size_t n = model.nodes.size();
  NodeGraph g;
  g.parent.assign(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || size_t(c) >= n)
        reader.fail("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist");
      if (g.parent[size_t(c)] >= 0)
        reader.fail("node " + std::to_string(c) + " has two parents (nodes " +
                    std::to_string(g.parent[size_t(c)]) + " and " + std::to_string(i) + ")");
      g.parent[size_t(c)] = int(i);
    }
  // Parents before children (a breadth-first walk from the roots); a node never
  // reached sits on a cycle.
  std::vector<int> order;
  for (size_t i = 0; i < n; ++i)
    if (g.parent[i] < 0) order.push_back(int(i));
  for (size_t k = 0; k < order.size(); ++k)
    for (int c : model.nodes[size_t(order[k])].children) order.push_back(c);
  if (order.size() != n) {
    std::vector<uint8_t> reached(n, 0);
    for (int v : order) reached[size_t(v)] = 1;
    const size_t first = size_t(std::find(reached.begin(), reached.end(), 0) - reached.begin());
    reader.fail("the node hierarchy has a cycle through node " + std::to_string(first));
  }
  g.world.assign(n, Eigen::Matrix4d::Identity());
  for (int v : order) {
    const Eigen::Matrix4d local = node_matrix(model.nodes[size_t(v)], size_t(v), reader);
    g.world[size_t(v)] =
        g.parent[size_t(v)] < 0 ? local : Eigen::Matrix4d(g.world[size_t(g.parent[size_t(v)])] * local);
  }
  // The scene: the default one, else scene 0, else every root node.
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const size_t s = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size()
                         ? size_t(model.defaultScene)
                         : 0;
    for (int r : model.scenes[s].nodes) {
      if (r < 0 || size_t(r) >= n)
        reader.fail("scene " + std::to_string(s) + ": node " + std::to_string(r) + " does not exist");
      if (g.parent[size_t(r)] >= 0)
        reader.fail("scene " + std::to_string(s) + ": node " + std::to_string(r) + " is not a root node");
      roots.push_back(r);
    }
  } else {
    for (size_t i = 0; i < n; ++i)
      if (g.parent[i] < 0) roots.push_back(int(i));
  }
  std::vector<uint8_t> seen(n, 0);
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (seen[size_t(v)]) reader.fail("scene lists node " + std::to_string(v) + " twice");
    seen[size_t(v)] = 1;
    g.scene_order.push_back(v);
    const std::vector<int>& children = model.nodes[size_t(v)].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  return g;
}

std::vector<MeshInstance> mesh_instances(const tinygltf::Model& model, const NodeGraph& graph, int mesh_index,
                                         const std::string& name, std::vector<std::string>& warnings) {
  std::vector<MeshInstance> all;
  for (int v : graph.scene_order) {
    const tinygltf::Node& node = model.nodes[size_t(v)];
    if (node.mesh != mesh_index) continue;
    MeshInstance instance{v, node.skin, mesh_index, graph.world[size_t(v)]};
    if (instance.skin >= 0 && size_t(instance.skin) >= model.skins.size())
      throw Error(name + ": node " + std::to_string(v) + ": skin " + std::to_string(instance.skin) +
                  " does not exist");
    all.push_back(instance);
  }
  if (all.empty()) {
    if (!model.nodes.empty())
      warnings.push_back(name + ": no node of the scene instances mesh " + std::to_string(mesh_index) +
                         ": imported as stored (no node transform)");
    MeshInstance stored;
    stored.mesh = mesh_index;
    return {stored};
  }
  const auto skinned =
      std::find_if(all.begin(), all.end(), [](const MeshInstance& i) { return i.skin >= 0; });
  if (skinned == all.end()) return all;
  if (all.size() > 1)
    warnings.push_back(name + ": mesh " + std::to_string(mesh_index) + " is instanced by " +
                       std::to_string(all.size()) + " nodes; only the skinned node " +
                       std::to_string(skinned->node) + " is imported");
  return {*skinned};
}

int mesh_by_name(const tinygltf::Model& model, const std::string& wanted, const std::string& name) {
  std::vector<int> found;
  std::string names;
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    if (model.meshes[m].name == wanted) found.push_back(int(m));
    if (m < 8) names += (m ? ", " : "") + std::to_string(m) + " \"" + model.meshes[m].name + "\"";
  }
  if (model.meshes.size() > 8) names += ", ...";
  if (found.size() == 1) return found[0];
  if (found.empty()) throw Error(name + ": no glTF mesh is named \"" + wanted + "\" (meshes: " + names + ")");
  throw Error(name + ": glTF meshes " + std::to_string(found[0]) + " and " + std::to_string(found[1]) +
              " are both named \"" + wanted + "\": choose one by index");
}

std::vector<GltfRenderSource::MeshInfo> mesh_infos(const tinygltf::Model& model, const NodeGraph& graph) {
  std::vector<GltfRenderSource::MeshInfo> out(model.meshes.size());
  for (size_t m = 0; m < model.meshes.size(); ++m)
    out[m].name = model.meshes[m].name, out[m].primitives = uint32_t(model.meshes[m].primitives.size());
  for (int v : graph.scene_order) {
    const tinygltf::Node& node = model.nodes[size_t(v)];
    if (node.mesh < 0 || size_t(node.mesh) >= out.size()) continue;
    GltfRenderSource::MeshInfo& info = out[size_t(node.mesh)];
    ++info.nodes;
    if (info.skin < 0 && node.skin >= 0) info.skin = node.skin;
  }
  return out;
}

void warn_other_meshes_on_skin(const std::vector<GltfRenderSource::MeshInfo>& meshes, int imported, int skin,
                               const std::string& name, std::vector<std::string>& warnings) {
  std::string others;
  size_t count = 0;
  for (size_t m = 0; m < meshes.size(); ++m)
    if (int(m) != imported && meshes[m].skin == skin && count++ < 8)
      others += (others.empty() ? "" : ", ") + std::to_string(m) + " \"" + meshes[m].name + "\"";
  if (count)
    warnings.push_back(name + ": " + std::to_string(count) + " other mesh(es) bound to skin " +
                       std::to_string(skin) + " are not imported (" + others + (count > 8 ? ", ..." : "") +
                       "): only mesh " + std::to_string(imported) + " \"" + meshes[size_t(imported)].name +
                       "\" is; lrc-bake --mesh NAME|INDEX picks another");
}

std::string node_name(const tinygltf::Model& model, int node) {
  const std::string& n = model.nodes[size_t(node)].name;
  return n.empty() ? "joint" + std::to_string(node) : n;
}

}  // namespace lrc::offline::detail
