// A posed glTF as a copy of the glTF an asset was baked from (lrc-pose-gltf):
// the source file with the posed positions, normals and tangents written into its
// imported meshes (every mesh of a character's skin, as the bake imported them), and everything else
// (materials, textures and images, samplers, every other attribute, morph targets, skins, animations, the
// node tree, extras, extensions) carried through as the file has it (docs/skins.md "A posed glTF").
//
// The source is re-imported with the importer the bake used, which tells for every
// render vertex its node instance, primitive and file vertex (GltfRenderSource).
// Posed render vertices are in the importer's frame (world space; a skinned mesh at
// its skin's rest pose), so each is carried back into the file's frame: a node's
// local frame by the inverse of its world matrix (normals by the inverse transpose,
// tangents by the linear part, handedness kept); a skinned vertex, as SkinCopy says,
// into bind space by the inverse of its blended skinning matrix sum_j w_j W_j IB_j
// (W_j at the file's rest transforms or at the pose), or into its node's frame with
// the skin taken off. A mesh several nodes instance gets a copy per instance after
// the first (node k's "mesh" names its copy); nodes the importer did not place keep
// the unposed mesh. Flat-shaded primitives (no NORMAL) stay without NORMAL: glTF
// shades them flat, one normal per face.
#pragma once

#include "lrc/offline/import.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline {

// What a copy of a skinned source does with the skin (lrc-pose-gltf --skin). An
// unskinned source is written the same way by all three.
enum class SkinCopy {
  // The skin, its joints' transforms and the clips kept as stored; each vertex in
  // bind space such that skinning at the file's rest transforms gives the pose. A
  // viewer that shows the file unanimated shows the pose; one that plays a clip
  // skins the posed shape a second time.
  rest,
  // The skin and clips kept; the skeleton's nodes carry the pose (translation,
  // rotation, scale from PosedRender::joint_worlds), each vertex in bind space such
  // that skinning with the file's weights and inverse binds at that pose gives the
  // pose: for an engine that re-skins the character at that pose, and what hangs on
  // a joint's node follows it.
  pose,
  // No skin: the posed mesh in its node's frame; the node loses "skin" and the
  // imported primitives JOINTS_n / WEIGHTS_n (the skins, their joints and the clips
  // stay in the file, moving the joint nodes only): for a DCC tool or viewer that
  // shows the frame as a static mesh.
  none,
};

// The pose to write. Per render vertex, in the asset's render-vertex order (lrc::asset_render_* queries).
struct PosedRender {
  size_t vertex_count = 0;
  const float* rest_positions = nullptr;  // xyz: the asset's rest positions, to check the source matches
  const float* positions = nullptr;       // xyz, posed
  const float* normals = nullptr;         // xyz, posed
  // xyz: the runtime's normals at rest (every handle at rest). Given, a primitive
  // with NORMAL gets its authored normal turned by the rotation taking the rest
  // normal to the posed one (the smallest such rotation), so authored shading
  // survives and the identity pose gives the stored normals back. Null: the posed
  // normals are written as they are (area-weighted per normal group).
  const float* rest_normals = nullptr;
  const float* tangents = nullptr;  // xyzw, posed; null: the source's TANGENT is kept as stored (a warning)
  SkinCopy skin = SkinCopy::rest;
  // SkinCopy::pose: per skeleton joint (the asset's joint order, lrc::asset_joint_*),
  // its world matrix at the pose (16 floats, column-major, the importer's frame:
  // lrc::tools::Pose::joint_worlds); joint_count must be the skeleton's. Null: the
  // joints at rest (the same file as SkinCopy::rest).
  const float* joint_worlds = nullptr;
  size_t joint_count = 0;
};

struct PosedGltfCopy {
  std::vector<unsigned char> bytes;  // the file to write (the caller writes it; tools/offline_files.hpp)
  // The source file as read: its size and FNV-1a 64 digest, what an asset's INPT
  // section records of the mesh it was baked from (lrc::asset_input_info).
  uint64_t source_size = 0, source_digest = 0;
};

// The posed copy: a GLB (one BIN chunk holding every buffer, images in buffer views
// included) when `binary`, else glTF JSON with the one buffer as a data: URI; the
// source is read once. Throws Error when the source cannot be read, is not a glTF,
// or does not match the asset (another render vertex count, or a rest position
// farther than kSourceTolerance of the bounding box diagonal from the source's),
// naming the mismatch. A skinned vertex whose blended skinning matrix is singular
// (so no bind-space position skins to the pose: SkinCopy::rest and pose) throws
// Error naming it; SkinCopy::none has no such case. Warnings (e.g. external image
// URIs kept as written) are appended.
PosedGltfCopy posed_gltf_copy(const std::string& source_path, const ImportOptions& options,
                              const PosedRender& posed, bool binary, std::vector<std::string>& warnings);

// The rest-position tolerance of the match check, relative to the bounding box diagonal.
constexpr double kSourceTolerance = 1e-4;

}  // namespace lrc::offline
