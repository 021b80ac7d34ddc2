// A glTF skin as the import reads it (docs/skins.md): its skeleton (joints, the
// nodes between them, rest transforms and inverse binds), the vertices' joint
// influences, and the rest-pose tangents of a skinned mesh. Every failure throws
// Error naming the file.
#pragma once

#include "gltf_accessors.hpp"
#include "gltf_scene.hpp"

#include "lrc/offline/mesh.hpp"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace lrc::offline::detail {

// The skin's skeleton: its joints, plus any node on the path between two of them
// (so every joint's parent is a joint), plus, when the roots sit under different
// transforms, every ancestor of the roots. Parents before children, otherwise in
// the skin's order. skin_to_joint maps the skin's joint indices (JOINTS_n values).
struct SkinSkeleton {
  Skeleton skeleton;
  std::vector<uint32_t> skin_to_joint;
  std::vector<int> node_to_joint;  // per node, -1: not in the skeleton
};

SkinSkeleton read_skeleton(const tinygltf::Model& model, const NodeGraph& graph, int skin_index,
                           const GltfReader& reader);

// A primitive's file vertices: `count` from `offset` in the meshes' primitives concatenated.
struct PrimitiveRange {
  int mesh = 0;
  size_t primitive = 0, offset = 0, count = 0;
};

// Per file vertex (the meshes' primitives concatenated), its joint influences in
// skeleton joints, merged, sorted, zero weights dropped and renormalized.
SkinWeights read_influences(const tinygltf::Model& model, const GltfReader& reader,
                            const std::vector<PrimitiveRange>& ranges, const SkinSkeleton& skin,
                            const std::string& name, std::vector<std::string>& warnings);

// A skinned mesh's tangents in its rest pose: each carried by its welded vertex's
// blended skinning matrix (the same blend that placed the vertex), w kept.
void skin_tangents(const Rig& rig, const RenderTopology& render, RenderAttributes& attributes);
// Its authored normals in the rest pose: each by the inverse transpose of the same
// blended matrix (NaN entries, none authored, stay).
void skin_normals(const Rig& rig, const RenderTopology& render, RenderAttributes& attributes);

}  // namespace lrc::offline::detail
