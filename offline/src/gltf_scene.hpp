// The glTF scene as the import places meshes in it (docs/skins.md): node
// transforms, the node hierarchy and the scene's traversal, which nodes instance a
// mesh, and the meshes' names and skins. Every failure throws Error naming the file.
#pragma once

#include "gltf_accessors.hpp"

#include "lrc/offline/mesh.hpp"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace lrc::offline::detail {

// A node's local transform: its matrix, or T * R * S; node_trs decomposes a matrix
// into T * R * S (refusing shears), for joints.
Eigen::Matrix4d node_matrix(const tinygltf::Node& node, size_t index, const GltfReader& reader);
JointTransform node_trs(const tinygltf::Node& node, size_t index, const GltfReader& reader);

// Every node's parent and world matrix (nodes outside the scene included), and the
// scene's nodes in depth-first order.
struct NodeGraph {
  std::vector<int> parent;  // -1: a root
  std::vector<Eigen::Matrix4d> world;
  std::vector<int> scene_order;  // the scene's nodes, depth first, children in file order
};

NodeGraph node_graph(const tinygltf::Model& model, const GltfReader& reader);

// Where the chosen mesh is placed: every scene node instancing it, in scene order.
// A skinned instance is imported alone (the first one); a mesh no node instances is
// imported as stored.
struct MeshInstance {
  int node = -1;
  int skin = -1;
  int mesh = 0;  // the glTF mesh it places
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

std::vector<MeshInstance> mesh_instances(const tinygltf::Model& model, const NodeGraph& graph, int mesh_index,
                                         const std::string& name, std::vector<std::string>& warnings);

// One imported glTF mesh's file vertices and faces within the concatenation over
// the imported meshes (each mesh read once, however many nodes instance it).
struct MeshPart {
  size_t file_begin = 0, file_count = 0, face_begin = 0, face_end = 0;
};

// `--mesh NAME`: the one mesh of that name; an error lists the names when none or several have it.
int mesh_by_name(const tinygltf::Model& model, const std::string& wanted, const std::string& name);

// Per glTF mesh its name, primitive count, the scene nodes instancing it and its first skin.
std::vector<GltfRenderSource::MeshInfo> mesh_infos(const tinygltf::Model& model, const NodeGraph& graph);

// Only one mesh is imported: a character split over several meshes on one skin
// (body, eyes, clothes) loses the others, so they are named.
void warn_other_meshes_on_skin(const std::vector<GltfRenderSource::MeshInfo>& meshes, int imported, int skin,
                               const std::string& name, std::vector<std::string>& warnings);

// A node's name, or "jointN" for an unnamed node N.
std::string node_name(const tinygltf::Model& model, int node);

}  // namespace lrc::offline::detail
