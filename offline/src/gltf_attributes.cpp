#include "gltf_attributes.hpp"

#include <algorithm>
#include <cmath>

namespace lrc::offline::detail {

PrimitiveAttributes read_primitive_attributes(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                              size_t count, const std::string& what) {
  PrimitiveAttributes out;
  out.vertex_count = count;
  for (int set = 0;; ++set) {
    const auto found = primitive.attributes.find("TEXCOORD_" + std::to_string(set));
    if (found == primitive.attributes.end()) break;
    const std::vector<float> f = read_floats(reader, found->second, TINYGLTF_TYPE_VEC2, 2, true, count,
                                             what + " TEXCOORD_" + std::to_string(set));
    std::vector<Eigen::Vector2f>& uv = out.uv_sets.emplace_back(count);
    for (size_t v = 0; v < count; ++v) uv[v] = {f[2 * v], f[2 * v + 1]};
  }
  const auto normal = primitive.attributes.find("NORMAL");
  if (normal != primitive.attributes.end()) {
    const std::vector<float> f =
        read_floats(reader, normal->second, TINYGLTF_TYPE_VEC3, 3, false, count, what + " NORMAL");
    out.normals.resize(count);
    for (size_t v = 0; v < count; ++v) out.normals[v] = {f[3 * v], f[3 * v + 1], f[3 * v + 2]};
  }
  const auto tangent = primitive.attributes.find("TANGENT");
  if (tangent != primitive.attributes.end()) {
    const std::vector<float> f =
        read_floats(reader, tangent->second, TINYGLTF_TYPE_VEC4, 4, false, count, what + " TANGENT");
    out.tangents.resize(count);
    for (size_t v = 0; v < count; ++v) {
      out.tangents[v] = {f[4 * v], f[4 * v + 1], f[4 * v + 2], f[4 * v + 3]};
      if (std::fabs(std::fabs(f[4 * v + 3]) - 1.0f) > 1e-3f)
        reader.fail(what + " TANGENT: vertex " + std::to_string(v) +
                    " has handedness w = " + std::to_string(f[4 * v + 3]) + " (glTF requires +1 or -1)");
    }
  }
  return out;
}

AuthoredNormals apply_primitive_attributes(const std::vector<PrimitiveAttributes>& prims,
                                           RenderTopology& render, RenderAttributes& out,
                                           std::vector<GltfRenderSource::Vertex>& sources,
                                           std::vector<std::string>& warnings, const std::string& name) {
  size_t sets = 0;
  bool all_tangents = !prims.empty(), any_tangents = false, any_uv_missing = false;
  for (const PrimitiveAttributes& p : prims) {
    sets = std::max(sets, p.uv_sets.size());
    all_tangents = all_tangents && !p.tangents.empty();
    any_tangents = any_tangents || !p.tangents.empty();
  }
  for (const PrimitiveAttributes& p : prims) any_uv_missing = any_uv_missing || p.uv_sets.size() < sets;
  if (any_uv_missing)
    warnings.push_back(name +
                       ": some primitives lack TEXCOORD sets others have: their texture coordinates are 0");
  if (any_tangents && !all_tangents)
    warnings.push_back(name + ": TANGENT ignored (not every primitive has it)");
  std::vector<uint32_t> new_map;
  std::vector<Face> new_faces;
  AuthoredNormals authored;
  out.uv_sets.assign(sets, {});
  const auto push = [&](const PrimitiveAttributes& p, size_t v, bool flat) {
    new_map.push_back(render.render_to_vertex[p.vertex_begin + v]);
    for (size_t s = 0; s < sets; ++s)
      out.uv_sets[s].push_back(s < p.uv_sets.size() ? p.uv_sets[s][v] : Eigen::Vector2f::Zero());
    if (all_tangents) out.tangents.push_back(p.tangents[v]);
    authored.normals.push_back(flat ? Eigen::Vector3f::Constant(std::nanf("")) : p.normals[v]);
    authored.flat.push_back(flat);
    sources.push_back({p.instance, p.primitive, uint32_t(v)});
    return uint32_t(new_map.size() - 1);
  };
  for (const PrimitiveAttributes& p : prims) {
    if (!p.normals.empty()) {
      const uint32_t begin = uint32_t(new_map.size());
      for (size_t v = 0; v < p.vertex_count; ++v) push(p, v, false);
      for (size_t f = p.face_begin; f < p.face_end; ++f) {
        Face face = render.faces[f];
        for (uint32_t& c : face) c = c - uint32_t(p.vertex_begin) + begin;
        new_faces.push_back(face);
      }
      continue;
    }
    for (size_t f = p.face_begin; f < p.face_end; ++f) {  // flat: one render vertex per corner
      Face face;
      for (int c = 0; c < 3; ++c) face[c] = push(p, render.faces[f][c] - p.vertex_begin, true);
      new_faces.push_back(face);
    }
  }
  render.render_to_vertex = std::move(new_map);
  render.faces = std::move(new_faces);
  return authored;
}

namespace {

// Normals carried by a linear map: by its inverse transpose, normalized. The
// identity keeps their bits (the normal groups compare them exactly).
void world_normals(const Eigen::Matrix3f& linear, std::vector<Eigen::Vector3f>& normals) {
  if (linear == Eigen::Matrix3f::Identity()) return;
  const Eigen::Matrix3d cof = linear.cast<double>().inverse().transpose();
  for (Eigen::Vector3f& n : normals) {
    const Eigen::Vector3d d = cof * n.cast<double>();
    if (d.norm() > 0) n = d.normalized().cast<float>();
  }
}

}  // namespace

std::vector<PrimitiveAttributes> instance_attributes(const std::vector<PrimitiveAttributes>& prims,
                                                     const std::vector<size_t>& prim_part,
                                                     const std::vector<MeshPart>& parts,
                                                     const std::vector<MeshInstance>& instances,
                                                     const std::vector<size_t>& instance_part) {
  std::vector<PrimitiveAttributes> all;
  size_t render_begin = 0, face_begin = 0;
  for (size_t k = 0; k < instances.size(); ++k) {
    const MeshPart& part = parts[instance_part[k]];
    const Eigen::Matrix3f linear =
        instances[k].skin >= 0 ? Eigen::Matrix3f::Identity()
                               : Eigen::Matrix3f(instances[k].world.topLeftCorner<3, 3>().cast<float>());
    for (size_t i = 0; i < prims.size(); ++i) {
      if (prim_part[i] != instance_part[k]) continue;
      PrimitiveAttributes copy = prims[i];
      copy.instance = uint32_t(k);
      copy.vertex_begin = copy.vertex_begin - part.file_begin + render_begin;
      copy.face_begin = copy.face_begin - part.face_begin + face_begin;
      copy.face_end = copy.face_end - part.face_begin + face_begin;
      for (Eigen::Vector4f& t : copy.tangents) {
        const Eigen::Vector3f d = linear * t.head<3>();
        if (d.norm() > 0) t.head<3>() = d.normalized();
      }
      world_normals(linear, copy.normals);
      all.push_back(std::move(copy));
    }
    render_begin += part.file_count;
    face_begin += part.face_end - part.face_begin;
  }
  return all;
}

}  // namespace lrc::offline::detail
