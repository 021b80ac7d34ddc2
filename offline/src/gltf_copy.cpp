// The posed glTF copy (gltf_copy.hpp). The source's JSON is edited, not rebuilt:
// only the imported primitives' POSITION / NORMAL / TANGENT accessors are replaced
// (new FLOAT accessors appended), every bufferView is moved into one buffer (the
// source buffers concatenated, the new data after them), and instanced meshes are
// copied per node; SkinCopy::pose rewrites the skeleton nodes' transforms and
// SkinCopy::none drops the imported nodes' skin and primitives' JOINTS_n / WEIGHTS_n;
// every other property stays as the file wrote it.
#include "lrc/offline/gltf_copy.hpp"

#include "gltf_container.hpp"
#include "gltf_model.hpp"
#include "import_formats.hpp"
#include "lrc/format.hpp"
#include "lrc/offline/animation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

namespace lrc::offline {
namespace {

using nlohmann::json;

// The JSON document of a .gltf, or of a GLB's first chunk (the loader has accepted the file).
json document_of(const std::string& bytes, bool binary, const std::string& name) {
  std::string_view text = bytes;
  if (binary) {
    uint32_t length = 0;
    if (bytes.size() < 20) throw Error(name + ": GLB too short for its JSON chunk");
    std::memcpy(&length, bytes.data() + 12, 4);
    if (length > bytes.size() - 20) throw Error(name + ": GLB JSON chunk runs past the end of the file");
    text = text.substr(20, length);
  }
  json doc = json::parse(text.begin(), text.end(), nullptr, false);
  if (!doc.is_object()) throw Error(name + ": the glTF JSON is not an object");
  return doc;
}

// The float elements of accessor `index` (the importer accepted it as FLOAT VECn).
std::vector<float> float_elements(const tinygltf::Model& model, int index, size_t components,
                                  const std::string& what) {
  const tinygltf::Accessor& a = model.accessors.at(size_t(index));
  const tinygltf::BufferView& view = model.bufferViews.at(size_t(a.bufferView));
  const std::vector<unsigned char>& buffer = model.buffers.at(size_t(view.buffer)).data;
  const size_t element = 4 * components, stride = view.byteStride ? view.byteStride : element;
  const size_t start = view.byteOffset + a.byteOffset;
  if (a.count && (start > buffer.size() || (a.count - 1) * stride + element > buffer.size() - start))
    throw Error(what + ": accessor " + std::to_string(index) + " runs past the end of its buffer");
  std::vector<float> out(a.count * components);
  for (size_t e = 0; e < a.count; ++e)
    std::memcpy(&out[e * components], buffer.data() + start + e * stride, element);
  return out;
}

// The posed values of one imported primitive of one instance, in file-vertex order.
struct PrimitiveValues {
  std::vector<float> positions, normals,
      tangents;  // 3, 3, 4 per vertex; normals/tangents empty when the primitive has none
};
using PrimitiveKey = std::pair<uint32_t, uint32_t>;  // (instance, primitive)

void pad(std::vector<unsigned char>& data, size_t alignment, unsigned char fill = 0) {
  while (data.size() % alignment) data.push_back(fill);
}

// The source as the bake read it: its bytes, the importer's view (render vertices,
// their instances and primitives), tinygltf's model (the stored accessors) and the
// JSON document the copy edits.
struct Source {
  std::string bytes;
  ImportedMesh imported;
  tinygltf::Model model;
  json doc;
};

Source read_source(const std::string& source_path, const ImportOptions& options) {
  const MeshFormat format = mesh_format_from_path(source_path);
  if (format != MeshFormat::gltf && format != MeshFormat::glb)
    throw Error(source_path + ": --source must be the .glb or .gltf the asset was baked from");
  Source s;
  s.bytes = detail::read_file(source_path);
  const bool binary = format == MeshFormat::glb;
  // As import_mesh_file resolves external buffers: beside the file, inside the resource root.
  const std::string base = detail::directory_of(source_path);
  const std::string root = options.resource_root.empty() ? base : options.resource_root;
  s.imported = detail::import_gltf(s.bytes, binary, source_path, base, root, options.gltf_mesh,
                                   options.gltf_mesh_name);
  std::string loader_warnings;
  s.model = detail::load_gltf_model(s.bytes, binary, source_path, base, root, loader_warnings);
  s.doc = document_of(s.bytes, binary, source_path);
  return s;
}

// The match: same render vertices, same rest positions (within the tolerance); posed values finite.
void check_match(const std::string& source_path, const ImportedMesh& imported, const PosedRender& posed) {
  const size_t n = imported.render.render_to_vertex.size();
  if (imported.gltf_source.vertices.size() != n)
    throw Error(source_path + ": internal error: the importer reported no source per render vertex");
  if (posed.vertex_count != n)
    throw Error(source_path + " does not match the asset: the source has " + std::to_string(n) +
                " render vertices, the asset " + std::to_string(posed.vertex_count) +
                " (pass the file the asset was baked from)");
  const double diagonal = bounding_box_diagonal(imported.mesh.positions);
  for (size_t r = 0; r < n; ++r) {
    const Eigen::Vector3d rest(posed.rest_positions[3 * r], posed.rest_positions[3 * r + 1],
                               posed.rest_positions[3 * r + 2]);
    const double d = (rest - imported.mesh.positions[imported.render.render_to_vertex[r]]).norm();
    if (!(d <= kSourceTolerance * diagonal))
      throw Error(source_path + " does not match the asset: render vertex " + std::to_string(r) +
                  "'s rest position is " + std::to_string(d) + " from the source's (" +
                  std::to_string(d / diagonal) + " of the bounding box diagonal " + std::to_string(diagonal) +
                  "; the tolerance is " + std::to_string(kSourceTolerance) +
                  "; pass the file the asset was baked from)");
  }
  for (size_t r = 0; r < n; ++r)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(posed.positions[3 * r + size_t(c)]) ||
          !std::isfinite(posed.normals[3 * r + size_t(c)]))
        throw Error("posed render vertex " + std::to_string(r) + " is not finite: no glTF written");
}

// The imported meshes (one per instance; several where a character's meshes share a skin), as stored.
std::map<int32_t, json> stored_meshes(const std::string& source_path, const GltfRenderSource& source,
                                      json& doc) {
  if (!doc.contains("meshes") || !doc["meshes"].is_array())
    throw Error(source_path + ": the JSON has no meshes");
  std::map<int32_t, json> original_meshes;
  for (const GltfRenderSource::Instance& instance : source.instances) {
    if (instance.mesh < 0 || size_t(instance.mesh) >= doc["meshes"].size())
      throw Error(source_path + ": mesh " + std::to_string(instance.mesh) + " is missing from the JSON");
    original_meshes.emplace(instance.mesh, doc["meshes"][size_t(instance.mesh)]);
  }
  return original_meshes;
}

// Per (instance, primitive) the file's stored values.
std::map<PrimitiveKey, PrimitiveValues> stored_values(const std::string& source_path,
                                                      const GltfRenderSource& source,
                                                      const tinygltf::Model& model) {
  std::map<PrimitiveKey, PrimitiveValues> values;
  for (const GltfRenderSource::Vertex& v : source.vertices) {
    const auto key = std::make_pair(v.instance, v.primitive);
    if (values.count(key)) continue;
    const int32_t mesh_index = source.instances.at(v.instance).mesh;
    const tinygltf::Primitive& primitive = model.meshes.at(size_t(mesh_index)).primitives.at(v.primitive);
    const std::string what =
        source_path + ": mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(v.primitive);
    PrimitiveValues& pv = values[key];
    pv.positions = float_elements(model, primitive.attributes.at("POSITION"), 3, what + " POSITION");
    if (primitive.attributes.count("NORMAL"))
      pv.normals = float_elements(model, primitive.attributes.at("NORMAL"), 3, what + " NORMAL");
    if (primitive.attributes.count("TANGENT"))
      pv.tangents = float_elements(model, primitive.attributes.at("TANGENT"), 4, what + " TANGENT");
  }
  return values;
}

// Render vertex r's posed normal in the file's frame (`linear`: file frame -> the
// importer's, `inverse` its inverse), written over `stored` when it has a direction.
// With rest normals, the authored normal turned by the rotation taking the rest
// normal to the posed one (gltf_copy.hpp).
void carry_normal(const PosedRender& posed, size_t r, const Eigen::Matrix3d& linear,
                  const Eigen::Matrix3d& inverse, float* stored) {
  // (A primitive with NORMAL has one render vertex per file vertex: the stored
  // normal read here is the source's.)
  Eigen::Vector3d nw(posed.normals[3 * r], posed.normals[3 * r + 1], posed.normals[3 * r + 2]);
  if (posed.rest_normals) {
    const Eigen::Vector3d rest(posed.rest_normals[3 * r], posed.rest_normals[3 * r + 1],
                               posed.rest_normals[3 * r + 2]);
    const Eigen::Vector3d authored = inverse.transpose() * Eigen::Vector3d(stored[0], stored[1], stored[2]);
    if (rest.norm() > 0 && nw.norm() > 0 && authored.norm() > 0)
      nw = Eigen::Quaterniond::FromTwoVectors(rest, nw) * authored.normalized();
  }
  const Eigen::Vector3d nl = linear.transpose() * nw;
  if (nl.norm() > 0) {
    const Eigen::Vector3f unit = nl.normalized().cast<float>();
    std::copy(unit.data(), unit.data() + 3, stored);
  }
}

// The posed render vertices carried back into the file's frame over the stored
// values (a flat primitive's unreferenced vertices keep theirs). True when a
// primitive's TANGENT stays as stored (no posed tangents).
bool carry_back(const std::string& source_path, const ImportedMesh& imported, const PosedRender& posed,
                const std::vector<Eigen::Matrix4d>& skinning,
                std::map<PrimitiveKey, PrimitiveValues>& values) {
  bool tangents_kept = false;
  const GltfRenderSource& source = imported.gltf_source;
  const Rig& rig = imported.rig;
  for (size_t r = 0; r < source.vertices.size(); ++r) {
    const GltfRenderSource::Vertex& v = source.vertices[r];
    const GltfRenderSource::Instance& instance = source.instances.at(v.instance);
    Eigen::Matrix4d to_world = instance.world;  // file frame -> the importer's frame
    const bool skinned = instance.skin >= 0 && !skinning.empty();
    if (skinned) {
      const uint32_t w = imported.render.render_to_vertex[r];
      to_world.setZero();
      for (uint32_t i = rig.weights.begin[w]; i < rig.weights.begin[w + 1]; ++i)
        to_world += rig.weights.weight[i] * skinning[rig.weights.joint[i]];
    }
    const Eigen::Matrix3d linear = to_world.topLeftCorner<3, 3>();
    const Eigen::Matrix3d inverse = linear.inverse();
    if (!inverse.allFinite())
      throw Error(source_path + ": render vertex " + std::to_string(r) + "'s " +
                  (skinned ? "blended skinning" : "node world") +
                  " matrix is singular: cannot carry it back into the file's frame" +
                  (skinned ? " (--skin none writes it without the skin)" : ""));
    PrimitiveValues& pv = values.at({v.instance, v.primitive});
    const Eigen::Vector3d p(posed.positions[3 * r], posed.positions[3 * r + 1], posed.positions[3 * r + 2]);
    const Eigen::Vector3f local = (inverse * (p - to_world.topRightCorner<3, 1>())).cast<float>();
    std::copy(local.data(), local.data() + 3, &pv.positions[3 * size_t(v.vertex)]);
    if (!pv.normals.empty()) carry_normal(posed, r, linear, inverse, &pv.normals[3 * size_t(v.vertex)]);
    if (pv.tangents.empty()) continue;
    if (!posed.tangents) {
      tangents_kept = true;
      continue;
    }
    const Eigen::Vector3d tw(posed.tangents[4 * r], posed.tangents[4 * r + 1], posed.tangents[4 * r + 2]);
    const Eigen::Vector3d tl = inverse * tw;
    if (tl.allFinite() && tl.norm() > 0) {
      const Eigen::Vector3f unit = tl.normalized().cast<float>();
      std::copy(unit.data(), unit.data() + 3, &pv.tangents[4 * size_t(v.vertex)]);
    }
  }
  return tangents_kept;
}

// A node's name as the importer names skeleton joints: "joint<N>" when unnamed.
std::string joint_name_of(const tinygltf::Model& model, size_t node) {
  const std::string& n = model.nodes[node].name;
  return n.empty() ? "joint" + std::to_string(node) : n;
}

// Per skeleton joint, its glTF node: the node of the joint's name whose parent is the
// joint's parent's node (a root's parent is no joint), parents before children as
// the skeleton lists them. Throws Error when a joint has no such node, or several.
std::vector<size_t> skeleton_nodes(const std::string& source_path, const tinygltf::Model& model,
                                   const Skeleton& skeleton) {
  const size_t n = model.nodes.size();
  std::vector<int> parent(n, -1), joint_of(n, -1);
  for (size_t p = 0; p < n; ++p)
    for (int c : model.nodes[p].children)
      if (c >= 0 && size_t(c) < n) parent[size_t(c)] = int(p);
  std::vector<size_t> node_of(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    int found = -1;
    for (size_t v = 0; v < n; ++v) {
      if (joint_of[v] >= 0 || joint_name_of(model, v) != joint.name) continue;
      const int p = parent[v];
      const bool same_parent =
          joint.parent >= 0 ? p == int(node_of[size_t(joint.parent)]) : p < 0 || joint_of[size_t(p)] < 0;
      if (!same_parent) continue;
      if (found >= 0)
        throw Error(source_path + ": skeleton joint '" + joint.name + "' matches nodes " +
                    std::to_string(found) + " and " + std::to_string(v) +
                    ": cannot write the pose to its node");
      found = int(v);
    }
    if (found < 0)
      throw Error(source_path + ": skeleton joint '" + joint.name + "' names no node of the file");
    node_of[j] = size_t(found);
    joint_of[size_t(found)] = int(j);
  }
  return node_of;
}

// A local matrix as translation, rotation and scale; false when it is none (a
// shear, a mirror, a zero scale), as glTF node TRS cannot hold those.
bool as_trs(const Eigen::Matrix4d& m, JointTransform& t) {
  t.translation = m.topRightCorner<3, 1>();
  Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  for (int c = 0; c < 3; ++c) {
    t.scale[c] = r.col(c).norm();
    if (!(t.scale[c] > 0)) return false;
    r.col(c) /= t.scale[c];
  }
  if (!(r.determinant() > 0)) return false;
  t.rotation = Eigen::Quaterniond(r).normalized();
  const double size = std::max(1.0, m.cwiseAbs().maxCoeff());
  return (t.matrix() - m).cwiseAbs().maxCoeff() <= 1e-4 * size;
}

// The skeleton's local transforms at the pose: W_parent^-1 W_j (above_roots^-1 W_j
// for a root) from the given joint worlds, as TRS.
std::vector<JointTransform> pose_locals(const std::string& source_path, const Skeleton& skeleton,
                                        const PosedRender& posed) {
  const size_t count = skeleton.joints.size();
  if (posed.joint_count != count)
    throw Error(source_path + " does not match the asset: the pose has " + std::to_string(posed.joint_count) +
                " joints, the source's skeleton " + std::to_string(count));
  std::vector<Eigen::Matrix4d> world(count);
  for (size_t j = 0; j < count; ++j)
    for (int i = 0; i < 16; ++i) world[j](i % 4, i / 4) = double(posed.joint_worlds[16 * j + size_t(i)]);
  std::vector<JointTransform> locals(count);
  for (size_t j = 0; j < count; ++j) {
    const int32_t p = skeleton.joints[j].parent;
    const Eigen::Matrix4d local = (p >= 0 ? world[size_t(p)] : skeleton.above_roots).inverse() * world[j];
    if (!local.allFinite() || !as_trs(local, locals[j]))
      throw Error("joint '" + skeleton.joints[j].name +
                  "': its posed local transform is no translation, rotation and scale (a shear, mirror or "
                  "zero scale): --skin pose cannot write it (--skin rest or none can)");
  }
  return locals;
}

// How the skinned vertices are written: the skinning matrices W_j IB_j their bind
// positions are for (empty: SkinCopy::none, or an unskinned source) and, for
// SkinCopy::pose with joint worlds, the skeleton's pose locals to write to its nodes.
struct WrittenSkin {
  std::vector<Eigen::Matrix4d> skinning;
  std::vector<JointTransform> pose_locals;
};

WrittenSkin written_skin(const std::string& source_path, const Rig& rig, const PosedRender& posed) {
  WrittenSkin w;
  if (rig.empty() || posed.skin == SkinCopy::none) return w;
  if (posed.skin == SkinCopy::pose && posed.joint_worlds) {
    w.pose_locals = pose_locals(source_path, rig.skeleton, posed);
    w.skinning = skinning_matrices(rig.skeleton, joint_world_matrices(rig.skeleton, w.pose_locals));
  } else {
    w.skinning = skinning_matrices(rig.skeleton, rig.skeleton.rest_world());
  }
  return w;
}

// SkinCopy::pose: each skeleton node's transform the pose's TRS (a "matrix" dropped).
void write_joint_pose(const std::string& source_path, const tinygltf::Model& model, const Skeleton& skeleton,
                      const std::vector<JointTransform>& locals, json& doc) {
  const std::vector<size_t> nodes = skeleton_nodes(source_path, model, skeleton);
  for (size_t j = 0; j < nodes.size(); ++j) {
    json& node = doc["nodes"][nodes[j]];
    const JointTransform& t = locals[j];
    node.erase("matrix");
    node["translation"] = {t.translation.x(), t.translation.y(), t.translation.z()};
    node["rotation"] = {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()};
    node["scale"] = {t.scale.x(), t.scale.y(), t.scale.z()};
  }
}

// SkinCopy::none: the skinned instances' nodes lose "skin", the meshes they now name
// their primitives' JOINTS_n / WEIGHTS_n (unplaced nodes keep the stored mesh and skin).
void take_skin_off(const GltfRenderSource& source, const std::vector<size_t>& instance_mesh, json& doc) {
  for (size_t k = 0; k < source.instances.size(); ++k) {
    if (source.instances[k].skin < 0) continue;
    if (source.instances[k].node >= 0) doc["nodes"][size_t(source.instances[k].node)].erase("skin");
    for (json& primitive : doc["meshes"][instance_mesh[k]]["primitives"]) {
      json& attributes = primitive["attributes"];
      std::vector<std::string> skin_sets;
      for (const auto& item : attributes.items())
        if (item.key().rfind("JOINTS_", 0) == 0 || item.key().rfind("WEIGHTS_", 0) == 0)
          skin_sets.push_back(item.key());
      for (const std::string& key : skin_sets) attributes.erase(key);
    }
  }
}

// The edited document and its one buffer: the source buffers, each 16-aligned, then
// the new accessors' data.
struct Output {
  json& doc;
  std::vector<unsigned char> bin;

  // Every buffer view moved into buffer 0, the source buffers concatenated.
  void merge_buffers(const std::string& source_path, const tinygltf::Model& model) {
    std::vector<size_t> buffer_base;
    for (const tinygltf::Buffer& b : model.buffers) {
      pad(bin, 16);
      buffer_base.push_back(bin.size());
      bin.insert(bin.end(), b.data.begin(), b.data.end());
    }
    if (doc.contains("bufferViews") && doc["bufferViews"].is_array())
      for (json& view : doc["bufferViews"]) {
        const size_t old = view.value("buffer", size_t(0));
        if (old >= buffer_base.size())
          throw Error(source_path + ": a buffer view names buffer " + std::to_string(old) +
                      ", which does not exist");
        view["buffer"] = 0;
        view["byteOffset"] = buffer_base[old] + view.value("byteOffset", size_t(0));
      }
    else
      doc["bufferViews"] = json::array();
    if (!doc.contains("accessors") || !doc["accessors"].is_array()) doc["accessors"] = json::array();
  }

  // A FLOAT VEC3/VEC4 accessor of `data` in a new buffer view; its index.
  size_t add_accessor(const std::vector<float>& data, size_t components, bool bounds) {
    pad(bin, 4);
    json view = {
        {"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size() * 4}, {"target", 34962}};
    const size_t offset = bin.size();
    bin.resize(offset + data.size() * 4);
    std::memcpy(bin.data() + offset, data.data(), data.size() * 4);
    doc["bufferViews"].push_back(view);
    json accessor = {{"bufferView", doc["bufferViews"].size() - 1},
                     {"componentType", 5126},
                     {"count", data.size() / components},
                     {"type", components == 3 ? "VEC3" : "VEC4"}};
    if (bounds && !data.empty()) {
      std::vector<double> lo(components, INFINITY), hi(components, -INFINITY);
      for (size_t e = 0; e < data.size(); ++e) {
        lo[e % components] = std::min(lo[e % components], double(data[e]));
        hi[e % components] = std::max(hi[e % components], double(data[e]));
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    doc["accessors"].push_back(accessor);
    return doc["accessors"].size() - 1;
  }
};

// The meshes: each imported mesh's first instance in place, further instances in
// copies; nodes the importer did not place (another skinned node, nodes outside the
// scene) keep the stored mesh. Per instance, the mesh it now names.
std::vector<size_t> place_meshes(const GltfRenderSource& source,
                                 const std::map<int32_t, json>& original_meshes, json& doc) {
  json& meshes = doc["meshes"];
  std::vector<size_t> instance_mesh(source.instances.size());
  for (size_t k = 0; k < source.instances.size(); ++k) {
    const int32_t mesh_index = source.instances[k].mesh;
    const bool first =
        std::none_of(source.instances.begin(), source.instances.begin() + std::ptrdiff_t(k),
                     [&](const GltfRenderSource::Instance& i) { return i.mesh == mesh_index; });
    if (first) {
      instance_mesh[k] = size_t(mesh_index);
    } else {
      meshes.push_back(original_meshes.at(mesh_index));
      instance_mesh[k] = meshes.size() - 1;
      doc["nodes"][size_t(source.instances[k].node)]["mesh"] = instance_mesh[k];
    }
  }
  if (!doc.contains("nodes") || !doc["nodes"].is_array()) return instance_mesh;
  std::map<int32_t, size_t> unplaced_mesh;  // per imported mesh, its stored copy
  for (size_t node = 0; node < doc["nodes"].size(); ++node) {
    json& j = doc["nodes"][node];
    if (!j.is_object() || !j.contains("mesh") || !j["mesh"].is_number_integer()) continue;
    const int32_t mesh_index = j["mesh"].get<int32_t>();
    if (!original_meshes.count(mesh_index)) continue;
    const bool placed =
        std::any_of(source.instances.begin(), source.instances.end(),
                    [&](const GltfRenderSource::Instance& i) { return i.node == int32_t(node); });
    if (placed) continue;
    if (!unplaced_mesh.count(mesh_index)) {
      meshes.push_back(original_meshes.at(mesh_index));
      unplaced_mesh[mesh_index] = meshes.size() - 1;
    }
    j["mesh"] = unplaced_mesh[mesh_index];
  }
  return instance_mesh;
}

void warn_external_images(const std::string& source_path, const json& doc,
                          std::vector<std::string>& warnings) {
  if (!doc.contains("images") || !doc["images"].is_array()) return;
  for (size_t i = 0; i < doc["images"].size(); ++i) {
    const json& image = doc["images"][i];
    if (image.is_object() && image.contains("uri") && image["uri"].is_string() &&
        image["uri"].get<std::string>().rfind("data:", 0) != 0)
      warnings.push_back(
          source_path + ": image " + std::to_string(i) + " URI '" + image["uri"].get<std::string>() +
          "' is an external file: kept as written (relative to the output's folder), not embedded");
  }
}

// The file: a GLB with the one buffer as its BIN chunk, or the JSON with it as a data: URI.
std::vector<unsigned char> container(json& doc, std::vector<unsigned char>& bin, bool binary) {
  pad(bin, 4);
  json buffer = {{"byteLength", bin.size()}};
  if (!binary)
    buffer["uri"] = "data:application/octet-stream;base64," + detail::base64(bin.data(), bin.size());
  doc["buffers"] = json::array({buffer});
  std::string text = doc.dump(binary ? -1 : 1, ' ', false, json::error_handler_t::replace);
  if (!binary) {
    text += '\n';
    return std::vector<unsigned char>(text.begin(), text.end());
  }
  return detail::glb_container(std::move(text), bin, "the posed GLB would be over 4 GiB");
}

}  // namespace

PosedGltfCopy posed_gltf_copy(const std::string& source_path, const ImportOptions& options,
                              const PosedRender& posed, bool binary, std::vector<std::string>& warnings) {
  Source s = read_source(source_path, options);
  const GltfRenderSource& source = s.imported.gltf_source;
  check_match(source_path, s.imported, posed);
  const std::map<int32_t, json> original_meshes = stored_meshes(source_path, source, s.doc);
  std::map<PrimitiveKey, PrimitiveValues> values = stored_values(source_path, source, s.model);
  const WrittenSkin skin = written_skin(source_path, s.imported.rig, posed);
  if (carry_back(source_path, s.imported, posed, skin.skinning, values))
    warnings.push_back(source_path + ": TANGENT kept as stored (no posed tangents: the asset has none)");

  Output out{s.doc, {}};
  out.merge_buffers(source_path, s.model);
  const std::vector<size_t> instance_mesh = place_meshes(source, original_meshes, s.doc);
  if (!skin.pose_locals.empty())
    write_joint_pose(source_path, s.model, s.imported.rig.skeleton, skin.pose_locals, s.doc);
  if (posed.skin == SkinCopy::none) take_skin_off(source, instance_mesh, s.doc);
  for (const auto& [key, pv] : values) {
    json& primitive = s.doc["meshes"][instance_mesh[key.first]]["primitives"][key.second];
    primitive["attributes"]["POSITION"] = out.add_accessor(pv.positions, 3, true);
    if (!pv.normals.empty()) primitive["attributes"]["NORMAL"] = out.add_accessor(pv.normals, 3, false);
    if (!pv.tangents.empty() && posed.tangents)
      primitive["attributes"]["TANGENT"] = out.add_accessor(pv.tangents, 4, false);
  }
  warn_external_images(source_path, s.doc, warnings);

  PosedGltfCopy copy;
  copy.bytes = container(s.doc, out.bin, binary);
  copy.source_size = s.bytes.size();
  copy.source_digest = lrc::format::fnv1a64(s.bytes.data(), s.bytes.size());
  return copy;
}

}  // namespace lrc::offline
