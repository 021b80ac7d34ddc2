// glTF 2.0 (.gltf, .glb) mesh import, on the loader of gltf_model.hpp.
//
// Every triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of the chosen
// mesh is imported, placed as a viewer displays it (docs/skins.md): once per scene
// node instancing it, in that node's world transform; a skinned mesh once, as its
// skin evaluated at the joints' rest transforms (and its skeleton, weights and
// clips fill ImportedMesh::rig), and with no mesh picked every other mesh bound to
// its skin likewise, as one character. Morph targets are not applied. Render
// vertices are the glTF vertices concatenated over the primitives, instance after
// instance, mesh after mesh.
// The welded Mesh merges render vertices of one instance whose float POSITION
// values (as stored) are bitwise equal (so 0.0 and -0.0 stay apart; exporters split
// seams by copying the vertex, which keeps the bits), numbered in the order they
// first appear in the render vertex list.
#include "gltf_accessors.hpp"
#include "gltf_animation.hpp"
#include "gltf_attributes.hpp"
#include "gltf_model.hpp"
#include "gltf_scene.hpp"
#include "gltf_skin.hpp"
#include "import_common.hpp"
#include "import_formats.hpp"
#include "lrc/offline/animation.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace lrc::offline::detail {
namespace {

// Corner list of a primitive's triangles in primitive-local vertex indices.
std::vector<uint32_t> primitive_indices(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                        size_t vertex_count, const std::string& what) {
  std::vector<uint32_t> indices;
  if (primitive.indices < 0) {  // non-indexed: vertex i is the i-th corner
    indices.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<uint32_t>(i);
    return indices;
  }
  const tinygltf::Accessor& accessor = reader.accessor(primitive.indices, what + " indices");
  size_t size = 0;
  switch (accessor.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      size = 1;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      size = 2;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      size = 4;
      break;
    default:
      reader.fail(what + ": index component type " + std::to_string(accessor.componentType) +
                  " is not an unsigned integer type");
  }
  if (accessor.type != TINYGLTF_TYPE_SCALAR) reader.fail(what + ": index accessor is not SCALAR");
  const AccessorData data = reader.view(primitive.indices, size, what + " indices");
  indices.resize(data.count);
  for (size_t i = 0; i < data.count; ++i) {
    indices[i] = load_index(data.data + i * data.stride, accessor.componentType);
    if (indices[i] >= vertex_count)
      reader.fail(what + ": index " + std::to_string(indices[i]) + " (element " + std::to_string(i) +
                  ") out of range (primitive has " + std::to_string(vertex_count) + " vertices)");
  }
  return indices;
}

// Triangles from the corner list, by primitive mode. Strip and fan triangles that
// repeat a vertex are the usual strip-restart padding and are dropped.
std::vector<Face> primitive_triangles(const std::vector<uint32_t>& corners, int mode,
                                      const GltfReader& reader, const std::string& what) {
  std::vector<Face> triangles;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (corners.size() % 3 != 0)
      reader.fail(what + ": " + std::to_string(corners.size()) +
                  " indices is not a multiple of 3 (truncated triangle list)");
    for (size_t i = 0; i + 2 < corners.size(); i += 3)
      triangles.push_back({corners[i], corners[i + 1], corners[i + 2]});
    return triangles;
  }
  for (size_t i = 0; i + 2 < corners.size(); ++i) {
    Face face = mode == TINYGLTF_MODE_TRIANGLE_FAN ? Face{corners[0], corners[i + 1], corners[i + 2]}
                : i % 2 == 0                       ? Face{corners[i], corners[i + 1], corners[i + 2]}
                             : Face{corners[i + 1], corners[i], corners[i + 2]};  // keep the strip's winding
    if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2]) triangles.push_back(face);
  }
  return triangles;
}

// A render vertex's POSITION bits and its instance (bits[3]): the welding key.
struct PositionBits {
  uint32_t bits[4];
  bool operator==(const PositionBits& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};

struct PositionBitsHash {
  size_t operator()(const PositionBits& p) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : p.bits) h = (h ^ b) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

// Per welded vertex: its first render vertex, that one's file vertex and its instance.
struct Welding {
  std::vector<uint32_t> first, first_file;
  std::vector<size_t> first_instance;
};

// The render vertices of every instance together, which must stay below 2^32.
size_t render_vertex_count(const GltfReader& reader, const std::vector<MeshPart>& parts,
                           const std::vector<MeshInstance>& instances,
                           const std::vector<size_t>& instance_part) {
  size_t render_count = 0;
  for (size_t k = 0; k < instances.size(); ++k) {
    const size_t count = parts[instance_part[k]].file_count;
    if (count > UINT32_MAX - 1 - render_count)
      reader.fail("mesh " + std::to_string(instances[k].mesh) + ": more than 2^32 vertices over the " +
                  std::to_string(instances.size()) + " instances imported");
    render_count += count;
  }
  return render_count;
}

// The render vertices and faces of every instance, instance after instance (each a
// copy of its mesh's part), welded per instance by POSITION bits into `render`.
Welding weld_instances(const std::vector<Eigen::Vector3f>& file_positions,
                       const std::vector<Face>& file_faces, const std::vector<MeshPart>& parts,
                       const std::vector<size_t>& instance_part, RenderTopology& render) {
  std::unordered_map<PositionBits, uint32_t, PositionBitsHash> welded;
  Welding w;
  for (size_t k = 0; k < instance_part.size(); ++k) {
    const MeshPart& part = parts[instance_part[k]];
    const uint32_t render_begin = uint32_t(render.render_to_vertex.size());
    const uint32_t shift = render_begin - uint32_t(part.file_begin);
    for (size_t f = part.face_begin; f < part.face_end; ++f) {
      Face face = file_faces[f];
      for (uint32_t& index : face) index += shift;
      render.faces.push_back(face);
    }
    for (size_t r = part.file_begin; r < part.file_begin + part.file_count; ++r) {
      PositionBits key;
      std::memcpy(key.bits, file_positions[r].data(), 3 * sizeof(uint32_t));
      key.bits[3] = uint32_t(k);
      const auto [it, added] = welded.emplace(key, static_cast<uint32_t>(w.first.size()));
      if (added) {
        w.first.push_back(uint32_t(render.render_to_vertex.size()));
        w.first_file.push_back(uint32_t(r));
        w.first_instance.push_back(k);
      }
      render.render_to_vertex.push_back(it->second);
    }
  }
  return w;
}

// Welded positions of unskinned instances: each placed by its node's world matrix.
std::vector<Eigen::Vector3d> placed_positions(const GltfReader& reader,
                                              const std::vector<Eigen::Vector3f>& file_positions,
                                              const std::vector<MeshPart>& parts,
                                              const std::vector<MeshInstance>& instances,
                                              const std::vector<size_t>& instance_part, const Welding& w) {
  std::vector<Eigen::Vector3d> positions(w.first.size());
  for (size_t v = 0; v < w.first.size(); ++v) {
    const MeshInstance& instance = instances[w.first_instance[v]];
    positions[v] = (instance.world * file_positions[w.first_file[v]].cast<double>().homogeneous()).head<3>();
    if (!positions[v].allFinite())
      reader.fail("node " + std::to_string(instance.node) + ": its world transform makes vertex " +
                  std::to_string(w.first_file[v] - parts[instance_part[w.first_instance[v]]].file_begin) +
                  " non-finite");
  }
  return positions;
}

// The rig's weights and bind positions per welded vertex: its first file vertex's.
void rig_welded_vertices(const SkinWeights& file_weights, const std::vector<Eigen::Vector3f>& file_positions,
                         const Welding& w, Rig& rig) {
  rig.weights.begin.push_back(0);
  for (uint32_t r : w.first_file) {
    for (uint32_t i = file_weights.begin[r]; i < file_weights.begin[r + 1]; ++i) {
      rig.weights.joint.push_back(file_weights.joint[i]);
      rig.weights.weight.push_back(file_weights.weight[i]);
    }
    rig.weights.begin.push_back(uint32_t(rig.weights.joint.size()));
    rig.bind_positions.push_back(file_positions[r].cast<double>());
  }
}

// Welded file vertices should agree on their weights; the first one's are used,
// with a warning naming the first disagreement.
void warn_disagreeing_weights(const SkinWeights& file_weights, const RenderTopology& render, const Welding& w,
                              size_t file_count, const std::string& name,
                              std::vector<std::string>& warnings) {
  size_t disagree = 0;
  std::string example;
  for (size_t r = 0; r < file_count; ++r) {
    const uint32_t v = render.render_to_vertex[r], f = w.first[v];
    if (f == r) continue;
    bool same = file_weights.begin[r + 1] - file_weights.begin[r] ==
                file_weights.begin[f + 1] - file_weights.begin[f];
    for (uint32_t i = 0; same && i < file_weights.begin[r + 1] - file_weights.begin[r]; ++i)
      same = file_weights.joint[file_weights.begin[r] + i] == file_weights.joint[file_weights.begin[f] + i] &&
             std::abs(file_weights.weight[file_weights.begin[r] + i] -
                      file_weights.weight[file_weights.begin[f] + i]) <= 1e-4;
    if (!same && disagree++ == 0)
      example = "render vertices " + std::to_string(f) + " and " + std::to_string(r) + " (welded vertex " +
                std::to_string(v) + ")";
  }
  if (disagree)
    warnings.push_back(name + ": " + std::to_string(disagree) +
                       " render vertices welded by position have other skin weights than " +
                       "the first render vertex at that position (first: " + example +
                       "); the first one's weights are used");
}

// A skinned instance's rig (skeleton, welded weights, bind pose, clips) and its
// welded positions: the skin evaluated at the joints' rest transforms.
void skin_welded_mesh(const tinygltf::Model& model, const GltfReader& reader,
                      const std::vector<PrimitiveRange>& ranges,
                      const std::vector<Eigen::Vector3f>& file_positions, const MeshInstance& instance,
                      const NodeGraph& graph, const Welding& w, const std::string& name,
                      ImportedMesh& result) {
  const SkinSkeleton skin = read_skeleton(model, graph, instance.skin, reader);
  const SkinWeights file_weights = read_influences(model, reader, ranges, skin, name, result.warnings);
  Rig& rig = result.rig;
  rig.skeleton = skin.skeleton;
  rig_welded_vertices(file_weights, file_positions, w, rig);
  warn_disagreeing_weights(file_weights, result.render, w, file_positions.size(), name, result.warnings);
  std::vector<Eigen::Vector3d>& positions = result.mesh.positions;
  positions = linear_blend_skinning(rig.bind_positions, rig.weights,
                                    skinning_matrices(rig.skeleton, rig.skeleton.rest_world()));
  for (size_t v = 0; v < positions.size(); ++v)
    if (!positions[v].allFinite())
      reader.fail("skinned rest position of welded vertex " + std::to_string(v) + " is not finite");
  rig.animations = read_animations(model, reader, skin.node_to_joint, name, result.warnings);
  if (model.skins.size() > 1)
    result.warnings.push_back(name + ": the file has " + std::to_string(model.skins.size()) +
                              " skins; only skin " + std::to_string(instance.skin) + " (of node " +
                              std::to_string(instance.node) + ") is imported");
}

// The glTF meshes read once each (the parts), in the order first instanced: their
// primitives' file vertices, faces in file vertex indices and render attributes.
struct FileMeshes {
  std::vector<MeshPart> parts;
  std::vector<PrimitiveRange> ranges;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Face> faces;
  std::vector<PrimitiveAttributes> attributes;
  std::vector<size_t> attribute_part;    // per attributes entry, its part
  size_t skipped = 0, with_targets = 0;  // point/line primitives; primitives with morph targets
};

// Reads primitive `p` of mesh `mesh` into the part last added to `file`; point
// and line primitives are counted and skipped.
void read_primitive(const tinygltf::Model& model, const GltfReader& reader, int mesh, size_t p,
                    FileMeshes& file) {
  const tinygltf::Primitive& primitive = model.meshes[size_t(mesh)].primitives[p];
  const std::string what = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(p);
  const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;  // absent means TRIANGLES
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    ++file.skipped;
    return;
  }
  const auto position = primitive.attributes.find("POSITION");
  if (position == primitive.attributes.end()) reader.fail(what + " has no POSITION attribute");
  const tinygltf::Accessor& accessor = reader.accessor(position->second, what + " POSITION");
  if (accessor.type != TINYGLTF_TYPE_VEC3 || accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    reader.fail(what + ": POSITION must be VEC3 of FLOAT (quantized positions are not supported)");
  const AccessorData data = reader.view(position->second, 3 * sizeof(float), what + " POSITION");
  if (!primitive.targets.empty()) ++file.with_targets;

  const size_t offset = file.positions.size();
  if (data.count > UINT32_MAX - offset) reader.fail(what + ": more than 2^32 vertices in the mesh");
  file.ranges.push_back({mesh, p, offset, data.count});
  for (size_t v = 0; v < data.count; ++v) {
    Eigen::Vector3f point;
    std::memcpy(point.data(), data.data + v * data.stride, 3 * sizeof(float));
    if (!point.allFinite())
      reader.fail(what + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    file.positions.push_back(point);
  }
  PrimitiveAttributes& attributes =
      file.attributes.emplace_back(read_primitive_attributes(reader, primitive, data.count, what));
  file.attribute_part.push_back(file.parts.size() - 1);
  attributes.primitive = uint32_t(p);
  attributes.vertex_begin = offset;
  attributes.face_begin = file.faces.size();
  const std::vector<uint32_t> corners = primitive_indices(reader, primitive, data.count, what);
  for (Face face : primitive_triangles(corners, mode, reader, what)) {
    for (uint32_t& index : face) index += static_cast<uint32_t>(offset);
    file.faces.push_back(face);
  }
  attributes.face_end = file.faces.size();
}

FileMeshes read_file_meshes(const tinygltf::Model& model, const GltfReader& reader,
                            const std::vector<int>& part_mesh) {
  FileMeshes file;
  for (const int mesh : part_mesh) {
    MeshPart& part = file.parts.emplace_back();
    part.file_begin = file.positions.size();
    part.face_begin = file.faces.size();
    for (size_t p = 0; p < model.meshes[size_t(mesh)].primitives.size(); ++p)
      read_primitive(model, reader, mesh, p, file);
    part.file_count = file.positions.size() - part.file_begin;
    part.face_end = file.faces.size();
  }
  return file;
}

// The render vertices of every instance, instance after instance (each a copy of
// its mesh's part; faces likewise), welded per instance by POSITION bits; positions
// placed by the node's world matrix, or for skinned meshes by the skin at the rest
// pose, and the rig. Skinned instances are one per mesh, in part order, so there a
// render vertex's index is its file vertex's.
void place_and_weld(const tinygltf::Model& model, const GltfReader& reader, const FileMeshes& file,
                    const std::vector<MeshInstance>& instances, const std::vector<size_t>& instance_part,
                    const NodeGraph& graph, const std::string& name, ImportedMesh& result) {
  result.render.render_to_vertex.reserve(render_vertex_count(reader, file.parts, instances, instance_part));
  const Welding welding =
      weld_instances(file.positions, file.faces, file.parts, instance_part, result.render);
  if (instances[0].skin >= 0) {
    skin_welded_mesh(model, reader, file.ranges, file.positions, instances[0], graph, welding, name, result);
    return;
  }
  result.mesh.positions =
      placed_positions(reader, file.positions, file.parts, instances, instance_part, welding);
  if (!model.animations.empty())
    result.warnings.push_back(name + ": animations ignored (mesh " + std::to_string(instances[0].mesh) +
                              " is not skinned)");
}

// The glTF mesh to import: the one named `mesh_name`, else `mesh_index` (-1: mesh 0).
int chosen_mesh(const tinygltf::Model& model, int mesh_index, const std::string& mesh_name,
                const std::string& name) {
  if (model.meshes.empty()) throw Error(name + ": glTF file has no meshes");
  if (mesh_index == -1 && mesh_name.empty()) mesh_index = 0;
  if (!mesh_name.empty()) mesh_index = mesh_by_name(model, mesh_name, name);
  if (mesh_index < 0 || static_cast<size_t>(mesh_index) >= model.meshes.size())
    throw Error(name + ": glTF mesh " + std::to_string(mesh_index) + " does not exist (file has " +
                std::to_string(model.meshes.size()) + " meshes)");
  return mesh_index;
}

// The instances imported: the chosen mesh's, or, with no mesh picked and the mesh
// skinned, the character: every mesh on the skin (its first skinned node), in mesh
// order. Fills result.gltf_source.meshes.
std::vector<MeshInstance> imported_instances(const tinygltf::Model& model, const NodeGraph& graph,
                                             int mesh_index, bool whole_skin, const std::string& name,
                                             ImportedMesh& result) {
  std::vector<MeshInstance> instances = mesh_instances(model, graph, mesh_index, name, result.warnings);
  result.gltf_source.meshes = mesh_infos(model, graph);
  const int skin = instances[0].skin;
  if (skin >= 0 && whole_skin) {
    std::vector<MeshInstance> bound;
    for (size_t m = 0; m < model.meshes.size(); ++m) {
      if (int(m) == mesh_index)
        bound.push_back(instances[0]);
      else if (result.gltf_source.meshes[m].skin == skin)
        bound.push_back(mesh_instances(model, graph, int(m), name, result.warnings)[0]);
    }
    return bound;
  }
  if (skin >= 0)
    warn_other_meshes_on_skin(result.gltf_source.meshes, mesh_index, skin, name, result.warnings);
  return instances;
}

// Each glTF mesh the instances place is read once, as a part.
struct InstanceParts {
  std::vector<int> mesh;            // per part, its glTF mesh, in the order first instanced
  std::vector<size_t> of_instance;  // per instance, its part
};

InstanceParts instance_parts(const std::vector<MeshInstance>& instances) {
  InstanceParts parts;
  for (const MeshInstance& instance : instances) {
    const auto found = std::find(parts.mesh.begin(), parts.mesh.end(), instance.mesh);
    parts.of_instance.push_back(size_t(found - parts.mesh.begin()));
    if (found == parts.mesh.end()) parts.mesh.push_back(instance.mesh);
  }
  return parts;
}

}  // namespace

ImportedMesh import_gltf(std::string_view bytes, bool binary, const std::string& name,
                         const std::string& base_dir, const std::string& root, int mesh_index,
                         const std::string& mesh_name) {
  std::string warn;
  std::vector<InputFile> buffers_read;
  const tinygltf::Model model = load_gltf_model(bytes, binary, name, base_dir, root, warn, &buffers_read);
  const bool whole_skin = mesh_index == -1 && mesh_name.empty();
  mesh_index = chosen_mesh(model, mesh_index, mesh_name, name);
  const GltfReader reader(model, name);

  ImportedMesh result;
  result.inputs = std::move(buffers_read);
  const NodeGraph graph = node_graph(model, reader);
  const std::vector<MeshInstance> instances =
      imported_instances(model, graph, mesh_index, whole_skin, name, result);
  const InstanceParts parts = instance_parts(instances);
  const FileMeshes file = read_file_meshes(model, reader, parts.mesh);
  if (file.faces.empty())
    throw Error(name + ": no faces (glTF mesh " + std::to_string(mesh_index) + " has no triangles)");

  place_and_weld(model, reader, file, instances, parts.of_instance, graph, name, result);
  result.mesh.faces.reserve(result.render.faces.size());
  for (const Face& face : result.render.faces)
    result.mesh.faces.push_back({result.render.render_to_vertex[face[0]],
                                 result.render.render_to_vertex[face[1]],
                                 result.render.render_to_vertex[face[2]]});

  const AuthoredNormals authored = apply_primitive_attributes(
      instance_attributes(file.attributes, file.attribute_part, file.parts, instances, parts.of_instance),
      result.render, result.attributes, result.gltf_source.vertices, result.warnings, name);
  result.gltf_source.mesh = mesh_index;
  for (const MeshInstance& instance : instances) {
    result.gltf_source.instances.push_back({instance.node, instance.skin, instance.mesh, instance.world});
    result.gltf_source.meshes[size_t(instance.mesh)].imported = true;
  }
  skin_tangents(result.rig, result.render, result.attributes);
  result.attributes.normal_groups =
      normal_groups_from(result.render.render_to_vertex, authored.normals, authored.flat);
  result.attributes.normals = authored.normals;
  skin_normals(result.rig, result.render, result.attributes);

  if (file.skipped)
    result.warnings.push_back(name + ": " + std::to_string(file.skipped) +
                              " point/line primitive(s) skipped");
  if (file.with_targets)
    result.warnings.push_back(name + ": morph targets ignored (POSITION used as stored)");
  if (!warn.empty()) result.warnings.push_back(name + ": glTF loader: " + warn);
  return result;
}

}  // namespace lrc::offline::detail
