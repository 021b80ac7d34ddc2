// A sequence of poses of one connectivity (lrc-morph's in-betweens) as one binary
// glTF 2.0 file (.glb) that engines play natively: the first pose is the mesh, every
// further pose a morph target (POSITION and NORMAL deltas), and an animation
// "morph" whose weights channel walks through the targets in order with LINEAR
// interpolation, so between two keys an engine blends two consecutive in-betweens.
// Rotations stay rotations at the keys; between keys the blend is linear, so more
// steps follow the rotating path more closely (docs/morph.md, "glTF output").
#pragma once

#include "lrc/offline/mesh.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline {

struct GltfMorphOptions {
  double seconds = 1.0;            // animation length: key k at k / (poses - 1) * seconds
  std::vector<std::string> names;  // optional per pose (mesh.extras.targetNames for poses 1..)
};

// The .glb bytes. Float32 positions and area-weighted unit normals (a vertex used
// by no face gets (0, 0, 1)); uint32 indices. One pose: a plain mesh, no targets,
// no animation. Throws Error for no pose, poses of different sizes, a face index out
// of range, a non-finite coordinate or a non-positive or non-finite `seconds`.
// Deterministic: the same input gives the same bytes.
std::vector<uint8_t> gltf_morph_bytes(const std::vector<std::vector<Eigen::Vector3d>>& poses,
                                      const std::vector<Face>& faces, const GltfMorphOptions& options = {});

// The size in bytes of gltf_morph_bytes()' headers and binary chunk for `poses` poses
// of `vertices` vertices and `faces` faces: a lower bound on the file (the JSON chunk
// comes on top), computed without overflow (saturating at UINT64_MAX). Callers check it
// against the GLB limit (UINT32_MAX) before computing the poses.
uint64_t gltf_morph_size_lower_bound(uint64_t vertices, uint64_t faces, uint64_t poses);

// The same glTF as text (.gltf): gltf_morph_bytes()' JSON with its one buffer embedded
// as a base64 data: URI ("data:application/octet-stream;base64,..."), so the file
// stands alone. Same checks and errors as gltf_morph_bytes(); deterministic.
std::string gltf_morph_text(const std::vector<std::vector<Eigen::Vector3d>>& poses,
                            const std::vector<Face>& faces, const GltfMorphOptions& options = {});

}  // namespace lrc::offline
