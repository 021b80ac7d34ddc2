#include "gltf_skin.hpp"

#include "lrc/offline/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lrc::offline::detail {
namespace {

// Marks per node: 0 not in the skeleton, 1 a joint of the skin, 2 a node added to it.
enum : uint8_t { kNotMember = 0, kSkinJoint = 1, kAdded = 2 };

// The skin's joints marked kSkinJoint; each must name an existing node, once.
std::vector<uint8_t> skin_joint_marks(const tinygltf::Skin& skin, size_t node_count, const std::string& what,
                                      const GltfReader& reader) {
  if (skin.joints.empty()) reader.fail(what + " has no joints");
  std::vector<uint8_t> member(node_count, kNotMember);
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    if (node < 0 || size_t(node) >= node_count)
      reader.fail(what + ": joint " + std::to_string(k) + " names node " + std::to_string(node) +
                  ", which does not exist");
    if (member[size_t(node)])
      reader.fail(what + ": node " + std::to_string(node) + " is listed twice in joints");
    member[size_t(node)] = kSkinJoint;
  }
  return member;
}

// Marks the nodes between two joints kAdded. Each walk up from a joint stops at a
// member or at a node an earlier walk found to have no member above it
// (no_member_above), so every node is walked once: linear in the node count, where
// a walk to the root per joint is quadratic.
void add_nodes_between_joints(const tinygltf::Skin& skin, const NodeGraph& graph,
                              std::vector<uint8_t>& member) {
  std::vector<uint8_t> no_member_above(member.size(), 0);
  std::vector<int> path;
  for (int node : skin.joints) {
    path.clear();
    int a = graph.parent[size_t(node)];
    while (a >= 0 && !member[size_t(a)] && !no_member_above[size_t(a)]) {
      path.push_back(a);
      a = graph.parent[size_t(a)];
    }
    const bool joins = a >= 0 && member[size_t(a)];
    for (int p : path) (joins ? member : no_member_above)[size_t(p)] = uint8_t(joins ? kAdded : 1);
  }
}

// The transform above the skeleton's roots. When the roots sit under different
// transforms, every ancestor of the roots is marked kAdded and the skeleton hangs
// from the identity.
Eigen::Matrix4d place_skeleton_roots(const NodeGraph& graph, std::vector<uint8_t>& member) {
  const size_t n = member.size();
  const auto above = [&](int root) -> Eigen::Matrix4d {
    return graph.parent[size_t(root)] < 0 ? Eigen::Matrix4d::Identity()
                                          : graph.world[size_t(graph.parent[size_t(root)])];
  };
  std::vector<int> roots;
  for (size_t v = 0; v < n; ++v)
    if (member[v] && (graph.parent[v] < 0 || !member[size_t(graph.parent[v])])) roots.push_back(int(v));
  const Eigen::Matrix4d above_roots = above(roots[0]);
  const bool shared = std::all_of(roots.begin(), roots.end(), [&](int r) {
    return (above(r) - above_roots).cwiseAbs().maxCoeff() <=
           1e-12 * std::max(1.0, above_roots.cwiseAbs().maxCoeff());
  });
  if (shared) return above_roots;
  // A root's ancestors are no members; one marked by an earlier root has its own ancestors marked.
  for (int r : roots)
    for (int a = graph.parent[size_t(r)]; a >= 0 && member[size_t(a)] != kAdded; a = graph.parent[size_t(a)])
      member[size_t(a)] = kAdded;
  return Eigen::Matrix4d::Identity();
}

// The skeleton's nodes in emission order: the skin's joints in order, each after
// its not yet emitted ancestors (every member is some joint's ancestor, so none is
// left). Fills node_to_joint.
std::vector<int> emission_order(const tinygltf::Skin& skin, const NodeGraph& graph,
                                const std::vector<uint8_t>& member, std::vector<int>& node_to_joint) {
  node_to_joint.assign(member.size(), -1);
  std::vector<int> order;
  for (int node : skin.joints) {
    std::vector<int> chain;
    for (int a = node; a >= 0 && member[size_t(a)] && node_to_joint[size_t(a)] < 0;
         a = graph.parent[size_t(a)])
      chain.push_back(a);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      node_to_joint[size_t(*it)] = int(order.size());
      order.push_back(*it);
    }
  }
  return order;
}

// Inverse bind matrices: MAT4 of FLOAT, one per skin joint; identity when absent.
std::vector<Eigen::Matrix4d> inverse_bind_matrices(const tinygltf::Model& model, const tinygltf::Skin& skin,
                                                   const std::string& what, const GltfReader& reader) {
  std::vector<Eigen::Matrix4d> inverse_bind(skin.joints.size(), Eigen::Matrix4d::Identity());
  if (skin.inverseBindMatrices < 0) return inverse_bind;
  const std::string ibm = what + " inverseBindMatrices";
  const tinygltf::Accessor& accessor = reader.accessor(skin.inverseBindMatrices, ibm);
  if (accessor.type != TINYGLTF_TYPE_MAT4 || accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    reader.fail(ibm + ": must be MAT4 of FLOAT");
  const AccessorData data = reader.view(skin.inverseBindMatrices, 16 * sizeof(float), ibm);
  if (data.count < skin.joints.size())
    reader.fail(ibm + ": " + std::to_string(data.count) + " matrices for " +
                std::to_string(skin.joints.size()) + " joints");
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    float m[16];
    std::memcpy(m, data.data + k * data.stride, sizeof m);
    for (int i = 0; i < 16; ++i) inverse_bind[k](i % 4, i / 4) = double(m[i]);
    if (!inverse_bind[k].allFinite())
      reader.fail(ibm + ": matrix " + std::to_string(k) + " has a non-finite value");
    // As the asset loader checks it: a singular or mirrored inverse bind cannot skin.
    const Eigen::Matrix3d linear = inverse_bind[k].topLeftCorner<3, 3>();
    const double norm = linear.norm();
    if (!(norm > 1e-6 && linear.determinant() > 1e-9 * norm * norm * norm &&
          inverse_bind[k].cwiseAbs().maxCoeff() <= 1e7))
      reader.fail(ibm + ": matrix " + std::to_string(k) + " (joint '" + node_name(model, skin.joints[k]) +
                  "', node " + std::to_string(skin.joints[k]) +
                  ") is singular, mirrored or beyond 1e7 (determinant " +
                  std::to_string(linear.determinant()) + ")");
  }
  return inverse_bind;
}

// The joint of skeleton node `node`: its name, parent and rest transform, whose
// scales must lie in the asset's range (a zero scale collapses the joint).
Joint skeleton_joint(const tinygltf::Model& model, const NodeGraph& graph, int node,
                     const std::vector<int>& node_to_joint, const std::string& what,
                     const GltfReader& reader) {
  Joint joint;
  joint.name = node_name(model, node);
  const int p = graph.parent[size_t(node)];
  joint.parent = p >= 0 ? node_to_joint[size_t(p)] : -1;
  joint.rest = node_trs(model.nodes[size_t(node)], size_t(node), reader);
  for (int c = 0; c < 3; ++c)
    if (!(joint.rest.scale[c] > 1e-6 && joint.rest.scale[c] <= 1e4))
      reader.fail(what + ": joint '" + joint.name + "' (node " + std::to_string(node) + ") has scale " +
                  std::to_string(joint.rest.scale[c]) + " (a joint's scale must lie in (1e-6, 1e4])");
  return joint;
}

// Per vertex of a primitive, its (skeleton joint, weight) influences as read.
using Influences = std::vector<std::vector<std::pair<uint32_t, double>>>;

// Vertices whose weights do not sum to 1: how many, and the first one.
struct OffSum {
  size_t count = 0;
  std::string first;
};

// The byte size of a JOINTS_n component (UNSIGNED_BYTE or UNSIGNED_SHORT), of a
// WEIGHTS_n component (FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT); 0: not allowed.
size_t joint_component_size(const tinygltf::Accessor& a) {
  return a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
         : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                                                                     : 0;
}

size_t weight_component_size(const tinygltf::Accessor& a) {
  return a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT                            ? 4
         : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.normalized  ? 1
         : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && a.normalized ? 2
                                                                                     : 0;
}

double load_weight(const unsigned char* p, size_t size, int component_type) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, 4);
    return double(f);
  }
  return double(load_index(p, component_type)) / (size == 1 ? 255.0 : 65535.0);
}

// Adds the nonzero influences of accessors JOINTS_`set` and WEIGHTS_`set` (`js`,
// `ws` name them) to the range's vertices, in skeleton joints.
void add_influence_set(const GltfReader& reader, int joints_index, int weights_index, int set,
                       const PrimitiveRange& range, const SkinSkeleton& skin, const std::string& what,
                       Influences& influences) {
  const std::string js = what + " JOINTS_" + std::to_string(set),
                    ws = what + " WEIGHTS_" + std::to_string(set);
  const tinygltf::Accessor& ja = reader.accessor(joints_index, js);
  const tinygltf::Accessor& wa = reader.accessor(weights_index, ws);
  const size_t jsize = joint_component_size(ja);
  if (ja.type != TINYGLTF_TYPE_VEC4 || jsize == 0)
    reader.fail(js + ": must be VEC4 of UNSIGNED_BYTE or UNSIGNED_SHORT");
  const size_t wsize = weight_component_size(wa);
  if (wa.type != TINYGLTF_TYPE_VEC4 || wsize == 0)
    reader.fail(ws + ": must be VEC4 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT");
  const AccessorData jd = reader.view(joints_index, 4 * jsize, js);
  const AccessorData wd = reader.view(weights_index, 4 * wsize, ws);
  if (jd.count != range.count || wd.count != range.count)
    reader.fail(what + ": JOINTS_" + std::to_string(set) + "/WEIGHTS_" + std::to_string(set) + " have " +
                std::to_string(jd.count) + "/" + std::to_string(wd.count) + " elements for " +
                std::to_string(range.count) + " vertices");
  for (size_t v = 0; v < range.count; ++v)
    for (size_t c = 0; c < 4; ++c) {
      const uint32_t joint = load_index(jd.data + v * jd.stride + c * jsize, ja.componentType);
      const double w = load_weight(wd.data + v * wd.stride + c * wsize, wsize, wa.componentType);
      if (!std::isfinite(w) || w < 0)
        reader.fail(ws + ": vertex " + std::to_string(v) + " has weight " + std::to_string(w) +
                    " (weights must be finite and >= 0)");
      if (w == 0) continue;
      if (joint >= skin.skin_to_joint.size())
        reader.fail(js + ": vertex " + std::to_string(v) + " names joint " + std::to_string(joint) +
                    " (the skin has " + std::to_string(skin.skin_to_joint.size()) + " joints)");
      influences[v].emplace_back(skin.skin_to_joint[joint], w);
    }
}

// The primitive's influences from every JOINTS_n/WEIGHTS_n pair (n = 0, 1, ... while either exists).
Influences primitive_influences(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                const PrimitiveRange& range, const SkinSkeleton& skin,
                                const std::string& what) {
  Influences influences(range.count);
  for (int set = 0;; ++set) {
    const auto joints = primitive.attributes.find("JOINTS_" + std::to_string(set));
    const auto weights = primitive.attributes.find("WEIGHTS_" + std::to_string(set));
    if (joints == primitive.attributes.end() && weights == primitive.attributes.end()) {
      if (set == 0) reader.fail(what + ": the mesh is skinned but the primitive has no JOINTS_0/WEIGHTS_0");
      break;
    }
    if (joints == primitive.attributes.end())
      reader.fail(what + " WEIGHTS_" + std::to_string(set) + " has no matching JOINTS_" +
                  std::to_string(set));
    if (weights == primitive.attributes.end())
      reader.fail(what + " JOINTS_" + std::to_string(set) + " has no matching WEIGHTS_" +
                  std::to_string(set));
    add_influence_set(reader, joints->second, weights->second, set, range, skin, what, influences);
  }
  return influences;
}

// Appends each vertex's influences to `out`: sorted by joint, one per joint, divided by their sum.
void append_normalized(Influences& influences, const GltfReader& reader, const std::string& what,
                       SkinWeights& out, OffSum& off_sum) {
  for (size_t v = 0; v < influences.size(); ++v) {
    auto& list = influences[v];
    std::sort(list.begin(), list.end());
    double sum = 0;
    size_t kept = 0;
    for (size_t i = 0; i < list.size(); ++i) {
      sum += list[i].second;
      if (kept && list[kept - 1].first == list[i].first)
        list[kept - 1].second += list[i].second;
      else
        list[kept++] = list[i];
    }
    list.resize(kept);
    if (!(sum > 0))
      reader.fail(what + ": vertex " + std::to_string(v) +
                  " has all-zero skin weights (it follows no joint)");
    if (std::abs(sum - 1) > 1e-3 && off_sum.count++ == 0)
      off_sum.first = what + " vertex " + std::to_string(v) + ": " + std::to_string(sum);
    for (const auto& [joint, w] : list) {
      out.joint.push_back(joint);
      out.weight.push_back(w / sum);
    }
    out.begin.push_back(uint32_t(out.joint.size()));
  }
}

}  // namespace

SkinSkeleton read_skeleton(const tinygltf::Model& model, const NodeGraph& graph, int skin_index,
                           const GltfReader& reader) {
  const tinygltf::Skin& skin = model.skins[size_t(skin_index)];
  const std::string what = "skin " + std::to_string(skin_index);
  std::vector<uint8_t> member = skin_joint_marks(skin, model.nodes.size(), what, reader);
  add_nodes_between_joints(skin, graph, member);
  SkinSkeleton out;
  out.skeleton.above_roots = place_skeleton_roots(graph, member);
  const std::vector<int> order = emission_order(skin, graph, member, out.node_to_joint);
  const std::vector<Eigen::Matrix4d> inverse_bind = inverse_bind_matrices(model, skin, what, reader);
  out.skin_to_joint.resize(skin.joints.size());
  for (size_t k = 0; k < skin.joints.size(); ++k)
    out.skin_to_joint[k] = uint32_t(out.node_to_joint[size_t(skin.joints[k])]);
  for (int node : order)
    out.skeleton.joints.push_back(skeleton_joint(model, graph, node, out.node_to_joint, what, reader));
  for (size_t k = 0; k < skin.joints.size(); ++k)
    out.skeleton.joints[out.skin_to_joint[k]].inverse_bind = inverse_bind[k];
  return out;
}

SkinWeights read_influences(const tinygltf::Model& model, const GltfReader& reader,
                            const std::vector<PrimitiveRange>& ranges, const SkinSkeleton& skin,
                            const std::string& name, std::vector<std::string>& warnings) {
  SkinWeights out;
  out.begin.push_back(0);
  OffSum off_sum;
  for (const PrimitiveRange& range : ranges) {
    const tinygltf::Primitive& primitive = model.meshes[size_t(range.mesh)].primitives[range.primitive];
    const std::string what =
        "mesh " + std::to_string(range.mesh) + " primitive " + std::to_string(range.primitive);
    Influences influences = primitive_influences(reader, primitive, range, skin, what);
    append_normalized(influences, reader, what, out, off_sum);
  }
  if (off_sum.count)
    warnings.push_back(name + ": " + std::to_string(off_sum.count) +
                       " vertices' skin weights do not sum to 1 (first: " + off_sum.first +
                       "); renormalized");
  return out;
}

namespace {

// Welded vertex v's blended rest skinning matrix (its linear part).
Eigen::Matrix3d blended_linear(const Rig& rig, const std::vector<Eigen::Matrix4d>& skinning, uint32_t v) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i)
    m += rig.weights.weight[i] * skinning[rig.weights.joint[i]].topLeftCorner<3, 3>();
  return m;
}

}  // namespace

void skin_tangents(const Rig& rig, const RenderTopology& render, RenderAttributes& attributes) {
  if (rig.empty() || attributes.tangents.empty()) return;
  const std::vector<Eigen::Matrix4d> skinning = skinning_matrices(rig.skeleton, rig.skeleton.rest_world());
  for (size_t r = 0; r < attributes.tangents.size(); ++r) {
    const Eigen::Matrix3d m = blended_linear(rig, skinning, render.render_to_vertex[r]);
    const Eigen::Vector3d d = m * attributes.tangents[r].head<3>().cast<double>();
    if (d.norm() > 0) attributes.tangents[r].head<3>() = d.normalized().cast<float>();
  }
}

void skin_normals(const Rig& rig, const RenderTopology& render, RenderAttributes& attributes) {
  if (rig.empty() || attributes.normals.empty()) return;
  const std::vector<Eigen::Matrix4d> skinning = skinning_matrices(rig.skeleton, rig.skeleton.rest_world());
  for (size_t r = 0; r < attributes.normals.size(); ++r) {
    Eigen::Vector3f& n = attributes.normals[r];
    if (std::isnan(n.x())) continue;  // none authored
    const Eigen::Matrix3d m = blended_linear(rig, skinning, render.render_to_vertex[r]);
    if (!(std::fabs(m.determinant()) > 0)) continue;
    const Eigen::Vector3d d = m.inverse().transpose() * n.cast<double>();
    if (d.norm() > 0) n = d.normalized().cast<float>();
  }
}

}  // namespace lrc::offline::detail
