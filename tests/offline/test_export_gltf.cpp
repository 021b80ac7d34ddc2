// glTF morph-target export (export_gltf.hpp), read back with tinygltf (an
// independent reader) and with lrc's own importer: the base mesh is pose 0, each
// target's deltas give its pose back, the animation keys walk through the poses.
#include "lrc/offline/export_gltf.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/procedural.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <string>
#include <vector>

using namespace lrc::offline;

namespace {

// The float values of a tightly packed accessor.
std::vector<float> read_floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors.at(accessor);
  const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const size_t components = a.type == TINYGLTF_TYPE_VEC3 ? 3 : 1;
  std::vector<float> out(a.count * components);
  REQUIRE(v.byteOffset + a.byteOffset + out.size() * sizeof(float) <= m.buffers.at(v.buffer).data.size());
  std::memcpy(out.data(), m.buffers.at(v.buffer).data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(float));
  return out;
}

double max_difference(const std::vector<float>& x, const std::vector<Eigen::Vector3d>& p) {
  double d = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(double(x[3 * i + k]) - p[i][k]));
  return d;
}

tinygltf::Model load(const std::vector<uint8_t>& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok =
      loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()));
  INFO(err << warn);
  REQUIRE(ok);
  CHECK(err.empty());
  CHECK(warn.empty());
  return model;
}

// In-betweens at `ts` of `a` and `a` twisted about z by `angle` per unit of z.
std::vector<std::vector<Eigen::Vector3d>> twisted_in_betweens(const Mesh& a, double angle,
                                                              std::initializer_list<double> ts) {
  Mesh b = a;
  for (auto& p : b.positions) p = Eigen::AngleAxisd(angle * p.z(), Eigen::Vector3d::UnitZ()) * p;
  Morph morph(a, b);
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (double t : ts) poses.push_back(morph.at(t));
  return poses;
}

}  // namespace

TEST_CASE("glTF export: in-betweens become morph targets with an animation that plays them") {
  const Mesh a = make_bar(8, 16, 0.1, 1.0);
  const std::vector<std::vector<Eigen::Vector3d>> poses = twisted_in_betweens(a, 2.0, {0.0, 0.5, 1.0});
  GltfMorphOptions options;
  options.seconds = 2.0;
  options.names = {"t=0", "t=0.5", "t=1"};
  const std::vector<uint8_t> bytes = gltf_morph_bytes(poses, a.faces, options);
  CHECK(bytes == gltf_morph_bytes(poses, a.faces, options));  // deterministic

  const tinygltf::Model m = load(bytes);
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.meshes[0].primitives.size() == 1);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  CHECK(prim.mode == TINYGLTF_MODE_TRIANGLES);
  const std::vector<float> base = read_floats(m, prim.attributes.at("POSITION"));
  const double scale = bounding_box_diagonal(poses[0]);
  CHECK(max_difference(base, poses[0]) <= 1e-6 * scale);  // float32
  // POSITION min/max (required by the spec) bound the data exactly.
  const tinygltf::Accessor& pa = m.accessors[prim.attributes.at("POSITION")];
  REQUIRE(pa.minValues.size() == 3);
  for (size_t i = 0; i < base.size(); ++i) {
    CHECK(base[i] >= pa.minValues[i % 3]);
    CHECK(base[i] <= pa.maxValues[i % 3]);
  }
  // Indices are the faces.
  const tinygltf::Accessor& ia = m.accessors[prim.indices];
  REQUIRE(ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  REQUIRE(ia.count == 3 * a.faces.size());
  const tinygltf::BufferView& iv = m.bufferViews[ia.bufferView];
  std::vector<uint32_t> idx(ia.count);
  std::memcpy(idx.data(), m.buffers[0].data.data() + iv.byteOffset, idx.size() * 4);
  for (size_t f = 0; f < a.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) CHECK(idx[3 * f + k] == a.faces[f][k]);

  // Target k - 1: pose k minus pose 0, positions and unit normals.
  REQUIRE(prim.targets.size() == 2);
  const std::vector<Eigen::Vector3d> n0 = area_weighted_normals(poses[0], a.faces);
  for (size_t k = 1; k < poses.size(); ++k) {
    const std::vector<float> delta = read_floats(m, prim.targets[k - 1].at("POSITION"));
    std::vector<float> pose(delta.size());
    for (size_t i = 0; i < delta.size(); ++i) pose[i] = base[i] + delta[i];
    CHECK(max_difference(pose, poses[k]) <= 1e-6 * scale);
    const std::vector<float> normal = read_floats(m, prim.attributes.at("NORMAL"));
    const std::vector<float> normal_delta = read_floats(m, prim.targets[k - 1].at("NORMAL"));
    std::vector<float> nk(normal.size());
    for (size_t i = 0; i < normal.size(); ++i) nk[i] = normal[i] + normal_delta[i];
    CHECK(max_difference(nk, area_weighted_normals(poses[k], a.faces)) <= 1e-6);
    CHECK(max_difference(normal, n0) <= 1e-6);
  }
  CHECK(m.meshes[0].weights == std::vector<double>{0, 0});

  // The animation: keys at 0, 1, 2 s; key k is one-hot on target k - 1.
  REQUIRE(m.animations.size() == 1);
  const tinygltf::Animation& anim = m.animations[0];
  CHECK(anim.name == "morph");
  REQUIRE(anim.channels.size() == 1);
  CHECK(anim.channels[0].target_path == "weights");
  CHECK(anim.channels[0].target_node == 0);
  const tinygltf::AnimationSampler& sampler = anim.samplers.at(anim.channels[0].sampler);
  CHECK(sampler.interpolation == "LINEAR");
  CHECK(read_floats(m, sampler.input) == std::vector<float>{0, 1, 2});
  CHECK(read_floats(m, sampler.output) == std::vector<float>{0, 0, 1, 0, 0, 1});

  // lrc's own importer reads the base mesh back.
  const ImportedMesh back = import_mesh_memory(bytes.data(), bytes.size(), MeshFormat::glb, "morph.glb");
  CHECK(back.mesh.faces == a.faces);
  std::vector<float> back_positions;
  for (const auto& p : back.mesh.positions)
    back_positions.insert(back_positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  CHECK(max_difference(back_positions, poses[0]) <= 1e-6 * scale);
}

TEST_CASE("glTF export: one pose is a plain mesh; bad input is an Error that names it") {
  const Mesh bar = make_bar(6, 5, 0.1, 1.0);
  const tinygltf::Model m = load(gltf_morph_bytes({bar.positions}, bar.faces));
  CHECK(m.meshes.at(0).primitives.at(0).targets.empty());
  CHECK(m.animations.empty());

  auto message_of = [&](const std::vector<std::vector<Eigen::Vector3d>>& poses,
                        const std::vector<Face>& faces, double seconds) -> std::string {
    try {
      GltfMorphOptions o;
      o.seconds = seconds;
      (void)gltf_morph_bytes(poses, faces, o);
    } catch (const Error& e) {
      return e.what();
    }
    return {};
  };
  std::vector<Eigen::Vector3d> shorter(bar.positions.begin(), bar.positions.end() - 1);
  std::vector<Eigen::Vector3d> nan = bar.positions;
  nan[3].y() = std::nan("");
  std::vector<Face> out_of_range = bar.faces;
  out_of_range[7][2] = 999;
  CHECK(message_of({}, bar.faces, 1).find("no pose") != std::string::npos);
  CHECK(message_of({bar.positions, shorter}, bar.faces, 1).find("pose 1 has") != std::string::npos);
  CHECK(message_of({bar.positions, nan}, bar.faces, 1).find("pose 1 vertex 3") != std::string::npos);
  CHECK(message_of({bar.positions}, out_of_range, 1).find("face 7 index 999") != std::string::npos);
  CHECK(message_of({bar.positions, bar.positions}, bar.faces, 0).find("seconds") != std::string::npos);
  CHECK(message_of({bar.positions, bar.positions}, bar.faces, 1).empty());
}

TEST_CASE("glTF export: the .gltf text variant is the GLB's JSON with the buffer embedded as base64") {
  const Mesh a = make_bar(4, 6, 0.1, 1.0);
  // 4 poses: the buffer size exercises base64 padding
  const std::vector<std::vector<Eigen::Vector3d>> poses =
      twisted_in_betweens(a, 1.0, {0.0, 1.0 / 3, 2.0 / 3, 1.0});
  const std::vector<uint8_t> glb = gltf_morph_bytes(poses, a.faces);
  const std::string text = gltf_morph_text(poses, a.faces);
  CHECK(text == gltf_morph_text(poses, a.faces));  // deterministic
  REQUIRE(text.find("\"uri\": \"data:application/octet-stream;base64,") != std::string::npos);
  tinygltf::TinyGLTF loader;
  tinygltf::Model from_text;
  std::string err, warn;
  const bool ok = loader.LoadASCIIFromString(&from_text, &err, &warn, text.data(),
                                             static_cast<unsigned>(text.size()), "");
  INFO(err << warn);
  REQUIRE(ok);
  const tinygltf::Model from_glb = load(glb);
  REQUIRE(from_text.buffers.size() == 1);
  CHECK(from_text.buffers[0].data == from_glb.buffers[0].data);  // the same bytes, decoded
  CHECK(from_text.accessors.size() == from_glb.accessors.size());
  CHECK(from_text.meshes[0].primitives[0].targets.size() == 3);
  CHECK(from_text.animations.size() == 1);
  // lrc's own importer reads it too (data: URIs need no file): the base mesh is pose 0.
  const ImportedMesh imported = import_mesh_memory(text.data(), text.size(), MeshFormat::gltf, "morph.gltf");
  REQUIRE(imported.mesh.positions.size() == a.positions.size());
  double d = 0;
  for (size_t v = 0; v < a.positions.size(); ++v)
    d = std::max(d, (imported.mesh.positions[v] - poses[0][v]).norm());
  CHECK(d < 1e-6);
}
