// The render attributes of glTF primitives (TEXCOORD_n, NORMAL, TANGENT): read per
// primitive, copied per instance, and applied to the render topology, where
// flat-shaded primitives get a render vertex per face corner. Every failure throws
// Error naming the file.
#pragma once

#include "gltf_accessors.hpp"
#include "gltf_scene.hpp"

#include "lrc/offline/mesh.hpp"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace lrc::offline::detail {

// One primitive's render attributes, indexed like its POSITION accessor.
struct PrimitiveAttributes {
  uint32_t primitive = 0, instance = 0;       // the glTF primitive, the instance (GltfRenderSource)
  size_t vertex_begin = 0, vertex_count = 0;  // in the concatenated render vertex list
  size_t face_begin = 0, face_end = 0;        // in RenderTopology::faces
  std::vector<std::vector<Eigen::Vector2f>> uv_sets;
  std::vector<Eigen::Vector3f> normals;   // empty: no NORMAL, flat-shaded by glTF's definition
  std::vector<Eigen::Vector4f> tangents;  // empty: no TANGENT
};

// A primitive's TEXCOORD_n sets, NORMAL and TANGENT (whose w must be +1 or -1),
// each with `count` elements, POSITION's count.
PrimitiveAttributes read_primitive_attributes(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                              size_t count, const std::string& what);

// Per render vertex (after the flat split) its authored normal (NaN x: none) and
// whether it is a flat-shaded corner (a group of its own).
struct AuthoredNormals {
  std::vector<Eigen::Vector3f> normals;
  std::vector<uint8_t> flat;
};

// Builds the render attributes of every primitive and splits the corners of
// flat-shaded primitives (no NORMAL) into render vertices of their own, so each
// face corner can carry its face's normal. Runs after the welding, so the welded
// mesh is the same as without attributes; rewrites the render topology only.
AuthoredNormals apply_primitive_attributes(const std::vector<PrimitiveAttributes>& prims,
                                           RenderTopology& render, RenderAttributes& out,
                                           std::vector<GltfRenderSource::Vertex>& sources,
                                           std::vector<std::string>& warnings, const std::string& name);

// Every instance's copy of its mesh's primitives' attributes (`prims`, each with its
// part), in render-vertex order (place_and_weld appends instance k's vertices and
// faces after instance k - 1's), tangents (w kept) and normals (by the inverse
// transpose) carried into the instance's world. A skinned instance's tangents and
// normals are skinned afterwards (skin_tangents, skin_normals), as its positions are.
std::vector<PrimitiveAttributes> instance_attributes(const std::vector<PrimitiveAttributes>& prims,
                                                     const std::vector<size_t>& prim_part,
                                                     const std::vector<MeshPart>& parts,
                                                     const std::vector<MeshInstance>& instances,
                                                     const std::vector<size_t>& instance_part);

}  // namespace lrc::offline::detail
