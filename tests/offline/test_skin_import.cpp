// glTF characters (docs/skins.md): node transforms, skins (joints, inverse bind
// matrices, every JOINTS_n/WEIGHTS_n set), animations, the offline sampler and
// linear-blend-skinning reference, checked by hand on files built here with
// tinygltf's writer, and on CesiumMan and the fox against an independent skinning.
#include "test_import_helpers.hpp"

#include "lrc/offline/animation.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

using lrc::offline::Animation;
using lrc::offline::AnimationChannel;
using lrc::offline::ChannelPath;
using lrc::offline::ImportedMesh;
using lrc::offline::Interpolation;
using lrc::offline::MeshFormat;
using lrc::test::contains;

namespace {

// A tinygltf model with one buffer; written as GLB by tinygltf itself.
struct ModelBuilder {
  tinygltf::Model model;
  ModelBuilder() {
    model.asset.version = "2.0";
    model.buffers.emplace_back();
  }
  template <class T>
  int accessor(const std::vector<T>& values, int component_type, int type, size_t count,
               bool normalized = false) {
    std::vector<unsigned char>& data = model.buffers[0].data;
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = values.size() * sizeof(T);
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    data.insert(data.end(), bytes, bytes + view.byteLength);
    model.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = int(model.bufferViews.size()) - 1;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.normalized = normalized;
    model.accessors.push_back(a);
    return int(model.accessors.size()) - 1;
  }
  int floats(const std::vector<float>& v, int type, size_t width) {
    return accessor(v, TINYGLTF_COMPONENT_TYPE_FLOAT, type, v.size() / width);
  }
  int node(const std::string& name, std::vector<int> children = {}) {
    tinygltf::Node n;
    n.name = name;
    n.children = std::move(children);
    model.nodes.push_back(n);
    return int(model.nodes.size()) - 1;
  }
  std::string glb() {
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    REQUIRE(writer.WriteGltfSceneToStream(&model, out, false, true));
    return out.str();
  }
};

// A strip of two quads along +x: x = 0, 1, 2; y = 0, 1 (6 vertices, 4 triangles).
const std::vector<float> kStrip = {0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0, 2, 1, 0};
const std::vector<uint16_t> kStripFaces = {0, 2, 1, 1, 2, 3, 2, 4, 3, 3, 4, 5};

int strip_mesh(ModelBuilder& b, std::map<std::string, int> extra = {}) {
  tinygltf::Primitive p;
  p.attributes["POSITION"] = b.floats(kStrip, TINYGLTF_TYPE_VEC3, 3);
  for (const auto& [k, v] : extra) p.attributes[k] = v;
  p.indices = b.accessor(kStripFaces, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR,
                         kStripFaces.size());
  p.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh m;
  m.primitives.push_back(p);
  b.model.meshes.push_back(m);
  return int(b.model.meshes.size()) - 1;
}

ImportedMesh import_glb(const std::string& glb, const std::string& name = "t.glb") {
  return lrc::test::import_string(glb, MeshFormat::glb, name);
}

Eigen::Quaterniond axis_angle(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()));
}

std::vector<double> quat_xyzw(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

bool has_warning(const ImportedMesh& m, const std::string& part) {
  for (const std::string& w : m.warnings)
    if (contains(w, part)) return true;
  return false;
}

// The two-joint skinned strip: joint "root" at x = 0 under a non-joint node
// "offset" (translation (0, 0, 5)); joint "tip" at x = 1, its child, rotated
// 90 degrees about z in the rest pose. The bind pose is the strip as stored:
// inverse bind = inverse of each joint's bind world (translations (0,0,0), (1,0,0)).
// The skin lists "tip" before "root" (the importer must reorder). Weights: x = 0 on
// root, x = 1 half/half (normalized bytes, set 0), x = 2 on tip (float, set 1, set 0 zero).
struct TwoJoint {
  ModelBuilder b;
  int offset = 0, root = 0, tip = 0, mesh_node = 0;
  TwoJoint() {
    tip = b.node("tip");
    root = b.node("root", {tip});
    offset = b.node("offset", {root});
    b.model.nodes[size_t(offset)].translation = {0, 0, 5};
    b.model.nodes[size_t(tip)].translation = {1, 0, 0};
    b.model.nodes[size_t(tip)].rotation = quat_xyzw(axis_angle(90, Eigen::Vector3d::UnitZ()));
    // skin joint 0 = tip, 1 = root
    const std::vector<uint8_t> joints0 = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0,
                                          1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const std::vector<uint8_t> weights0 = {255, 0,   0, 0, 255, 0, 0, 0, 128, 127, 0, 0,
                                           128, 127, 0, 0, 0,   0, 0, 0, 0,   0,   0, 0};
    const std::vector<uint16_t> joints1 = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const std::vector<float> weights1 = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                         0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const int m = strip_mesh(
        b, {{"JOINTS_0", b.accessor(joints0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 6)},
            {"WEIGHTS_0",
             b.accessor(weights0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 6, true)},
            {"JOINTS_1", b.accessor(joints1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, 6)},
            {"WEIGHTS_1", b.floats(weights1, TINYGLTF_TYPE_VEC4, 4)}});
    // Inverse bind matrices, column-major: tip's is a translation by -1 in x.
    std::vector<float> ibm(32, 0);
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 4; ++i) ibm[size_t(16 * k + 5 * i)] = 1;
    ibm[12] = -1;
    tinygltf::Skin skin;
    skin.joints = {tip, root};
    skin.inverseBindMatrices = b.floats(ibm, TINYGLTF_TYPE_MAT4, 16);
    b.model.skins.push_back(skin);
    mesh_node = b.node("strip");
    b.model.nodes[size_t(mesh_node)].mesh = m;
    b.model.nodes[size_t(mesh_node)].skin = 0;
    b.model.nodes[size_t(mesh_node)].translation = {100, 0, 0};  // ignored: the skin places a skinned mesh
    tinygltf::Scene scene;
    scene.nodes = {offset, mesh_node};
    b.model.scenes.push_back(scene);
    b.model.defaultScene = 0;
  }
  // The bytes of the strip's attribute (e.g. "WEIGHTS_1"), to edit before writing.
  unsigned char* attribute(const std::string& name) {
    const tinygltf::Accessor& a =
        b.model.accessors[size_t(b.model.meshes[0].primitives[0].attributes.at(name))];
    return b.model.buffers[0].data.data() + b.model.bufferViews[size_t(a.bufferView)].byteOffset;
  }
  void set_weight(const std::string& name, size_t index, float value) {
    std::memcpy(attribute(name) + 4 * index, &value, 4);
  }
};

}  // namespace

TEST_CASE("glTF nodes: an unskinned mesh is imported in the world transform of every node instancing it") {
  ModelBuilder b;
  // With NORMAL (smooth shading), so the render vertices are the file's (a primitive
  // without NORMAL is flat: one render vertex per face corner).
  const std::vector<float> up = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const int mesh = strip_mesh(b, {{"NORMAL", b.floats(up, TINYGLTF_TYPE_VEC3, 3)}});
  const int child = b.node("child");
  b.model.nodes[size_t(child)].mesh = mesh;
  b.model.nodes[size_t(child)].translation = {0, 0, 3};
  b.model.nodes[size_t(child)].rotation = quat_xyzw(axis_angle(90, Eigen::Vector3d::UnitZ()));
  const int parent = b.node("parent", {child});
  b.model.nodes[size_t(parent)].scale = {2, 2, 2};
  const int other = b.node("other");  // a second instance, by matrix: translation (10, 0, 0)
  b.model.nodes[size_t(other)].mesh = mesh;
  b.model.nodes[size_t(other)].matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1};
  tinygltf::Scene scene;
  scene.nodes = {parent, other};
  b.model.scenes.push_back(scene);
  const ImportedMesh m = import_glb(b.glb());
  REQUIRE(m.mesh.positions.size() == 12);
  REQUIRE(m.render.render_to_vertex.size() == 12);
  CHECK(m.render.faces.size() == 8);
  CHECK(m.rig.empty());
  // Instance 0 (scene order: parent's child first): world = S(2) * T(0,0,3) * Rz(90): (x, y, 0) -> (-2y, 2x,
  // 6).
  for (size_t v = 0; v < 6; ++v) {
    const Eigen::Vector3d p(kStrip[3 * v], kStrip[3 * v + 1], kStrip[3 * v + 2]);
    CAPTURE(v);
    CHECK(
        (m.mesh.positions[m.render.render_to_vertex[v]] - Eigen::Vector3d(-2 * p.y(), 2 * p.x(), 6)).norm() <
        1e-12);
    CHECK((m.mesh.positions[m.render.render_to_vertex[6 + v]] - (p + Eigen::Vector3d(10, 0, 0))).norm() <
          1e-12);
  }
  // The second instance's faces follow the first's, in its own render vertices.
  CHECK(m.render.faces[4] == lrc::offline::Face{6 + 0, 6 + 2, 6 + 1});
  CHECK(!has_warning(m, "skin"));
}

TEST_CASE(
    "glTF nodes: hierarchy errors name the node; a mesh no node places is imported as stored, with a "
    "warning") {
  {
    ModelBuilder b;
    strip_mesh(b);
    const int a = b.node("a");
    const int c = b.node("c", {a});
    b.model.nodes[size_t(a)].children = {c};
    b.node("root");
    CHECK(contains(lrc::test::import_error(b.glb(), MeshFormat::glb, "c.glb"),
                   "c.glb: the node hierarchy has a cycle through node 0"));
  }
  {
    ModelBuilder b;
    strip_mesh(b);
    const int a = b.node("a");
    b.node("p", {a});
    b.node("q", {a});
    CHECK(contains(lrc::test::import_error(b.glb(), MeshFormat::glb, "c.glb"),
                   "c.glb: node 0 has two parents (nodes 1 and 2)"));
  }
  {
    ModelBuilder b;
    strip_mesh(b);
    b.node("empty");
    const ImportedMesh m = import_glb(b.glb());
    CHECK(m.mesh.positions[1] == Eigen::Vector3d(0, 1, 0));
    CHECK(has_warning(m, "no node of the scene instances mesh 0: imported as stored"));
  }
}

TEST_CASE(
    "glTF skin: rest pose = skin at the rest transforms; joints reordered parents first; every weight set "
    "read") {
  TwoJoint t;
  const ImportedMesh m = import_glb(t.b.glb());
  REQUIRE(!m.rig.empty());
  const auto& joints = m.rig.skeleton.joints;
  REQUIRE(joints.size() == 2);
  CHECK(joints[0].name == "root");
  CHECK(joints[0].parent == -1);
  CHECK(joints[1].name == "tip");
  CHECK(joints[1].parent == 0);
  CHECK((joints[1].inverse_bind.topRightCorner<3, 1>() - Eigen::Vector3d(-1, 0, 0)).norm() == 0);
  CHECK((m.rig.skeleton.above_roots.topRightCorner<3, 1>() - Eigen::Vector3d(0, 0, 5)).norm() == 0);
  CHECK(joints[1].rest.rotation.isApprox(axis_angle(90, Eigen::Vector3d::UnitZ())));
  // Weights: x = 0 on root (skeleton joint 0 = skin joint 1); x = 1: 128/255 on root,
  // 127/255 on tip; x = 2 on tip only (set 1).
  const auto& w = m.rig.weights;
  REQUIRE(w.begin.size() == 7);
  for (size_t v : {0, 1}) {
    CHECK(w.begin[v + 1] - w.begin[v] == 1);
    CHECK(w.joint[w.begin[v]] == 0);
    CHECK(w.weight[w.begin[v]] == 1.0);
  }
  for (size_t v : {2, 3}) {
    REQUIRE(w.begin[v + 1] - w.begin[v] == 2);
    CHECK(w.joint[w.begin[v]] == 0);
    CHECK(w.weight[w.begin[v]] == doctest::Approx(128.0 / 255));
    CHECK(w.joint[w.begin[v] + 1] == 1);
    CHECK(w.weight[w.begin[v] + 1] == doctest::Approx(127.0 / 255));
  }
  for (size_t v : {4, 5}) {
    CHECK(w.begin[v + 1] - w.begin[v] == 1);
    CHECK(w.joint[w.begin[v]] == 1);
  }
  // By hand: root's world = T(0,0,5); tip's = T(0,0,5) T(1,0,0) Rz(90). Skinning
  // matrices: root T(0,0,5), tip T(1,0,5) Rz(90) T(-1,0,0): (x, y) -> (1 - y, x - 1) + (0,0,5).
  const auto tip = [](double x, double y) { return Eigen::Vector3d(1 - y, x - 1, 5); };
  const auto root = [](double x, double y) { return Eigen::Vector3d(x, y, 5); };
  const double a = 127.0 / 255, c = 128.0 / 255;
  const std::vector<Eigen::Vector3d> expected = {
      root(0, 0), root(0, 1), c * root(1, 0) + a * tip(1, 0), c * root(1, 1) + a * tip(1, 1),
      tip(2, 0),  tip(2, 1)};
  REQUIRE(m.mesh.positions.size() == 6);
  for (size_t v = 0; v < 6; ++v) {
    CAPTURE(v);
    CHECK((m.mesh.positions[v] - expected[v]).norm() < 1e-12);
    CHECK(m.rig.bind_positions[v] == Eigen::Vector3d(kStrip[3 * v], kStrip[3 * v + 1], kStrip[3 * v + 2]));
  }
  CHECK(!has_warning(m, "skin ignored"));
}

TEST_CASE(
    "glTF skin: weights that do not sum to 1 warn and are renormalized; all-zero weights and bad joints are "
    "errors naming the vertex") {
  {
    TwoJoint t;  // vertex 0: 255/255 on root plus 0.5 more from set 1 -> sum 1.5
    t.set_weight("WEIGHTS_1", 0, 0.5f);
    const ImportedMesh m = import_glb(t.b.glb());
    CHECK(
        has_warning(m, "1 vertices' skin weights do not sum to 1 (first: mesh 0 primitive 0 vertex 0: 1.5"));
    const auto& w = m.rig.weights;
    REQUIRE(w.begin[1] - w.begin[0] == 2);  // root 1/1.5 and tip 0.5/1.5 (set 1's joint 0 = tip)
    CHECK(w.weight[0] == doctest::Approx(2.0 / 3));
    CHECK(w.joint[1] == 1);
    CHECK(w.weight[1] == doctest::Approx(1.0 / 3));
  }
  {
    TwoJoint t;  // vertex 4 loses its only weight
    t.set_weight("WEIGHTS_1", 16, 0);
    CHECK(contains(lrc::test::import_error(t.b.glb(), MeshFormat::glb, "z.glb"),
                   "z.glb: mesh 0 primitive 0: vertex 4 has all-zero skin weights"));
  }
  {
    TwoJoint t;  // vertex 0 names skin joint 7
    t.attribute("JOINTS_0")[0] = 7;
    CHECK(contains(lrc::test::import_error(t.b.glb(), MeshFormat::glb, "z.glb"),
                   "z.glb: mesh 0 primitive 0 JOINTS_0: vertex 0 names joint 7 (the skin has 2 joints)"));
  }
}

TEST_CASE(
    "glTF skin: a non-joint node between two joints joins the skeleton; a second instance of a skinned mesh "
    "is dropped") {
  TwoJoint t;
  tinygltf::Model& model = t.b.model;
  const int mid = t.b.node("mid", {t.tip});
  model.nodes[size_t(mid)].translation = {0, 0, 1};
  model.nodes[size_t(t.root)].children = {mid};
  const int copy = t.b.node("copy");
  model.nodes[size_t(copy)].mesh = 0;
  model.nodes[size_t(copy)].skin = 0;
  model.scenes[0].nodes.push_back(copy);
  const ImportedMesh m = import_glb(t.b.glb());
  const auto& joints = m.rig.skeleton.joints;
  REQUIRE(joints.size() == 3);
  CHECK(joints[0].name == "root");
  CHECK(joints[1].name == "mid");
  CHECK(joints[1].parent == 0);
  CHECK(joints[1].inverse_bind == Eigen::Matrix4d::Identity());
  CHECK(joints[2].name == "tip");
  CHECK(joints[2].parent == 1);
  CHECK(m.mesh.positions.size() == 6);
  CHECK(has_warning(m, "mesh 0 is instanced by 2 nodes; only the skinned node " +
                           std::to_string(t.mesh_node) + " is imported"));
  // The tip's rest world moved up by 1 in z: a vertex fully on tip follows.
  CHECK((m.mesh.positions[4] - Eigen::Vector3d(1, 1, 6)).norm() < 1e-12);
}

TEST_CASE(
    "glTF skin: render vertices welded by position with other weights warn; the first one's weights are "
    "used") {
  TwoJoint t;
  tinygltf::Model& model = t.b.model;
  // Vertex 6: a copy of vertex 2 (x = 1, y = 0), weighted on root only, used by face 2.
  std::vector<float> positions = kStrip;
  positions.insert(positions.end(), {1, 0, 0});
  std::vector<uint16_t> faces = kStripFaces;
  faces[6] = 6;
  tinygltf::Primitive& p = model.meshes[0].primitives[0];
  p.attributes["POSITION"] = t.b.floats(positions, TINYGLTF_TYPE_VEC3, 3);
  p.indices = t.b.accessor(faces, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, faces.size());
  std::vector<uint8_t> joints0(28, 0), weights0(28, 0);
  std::memcpy(joints0.data(), t.attribute("JOINTS_0"), 24);
  std::memcpy(weights0.data(), t.attribute("WEIGHTS_0"), 24);
  joints0[24] = 1;  // skin joint 1 = root
  weights0[24] = 255;
  std::vector<uint16_t> joints1(28, 0);
  std::vector<float> weights1(28, 0);
  std::memcpy(weights1.data(), t.attribute("WEIGHTS_1"), 24 * sizeof(float));
  p.attributes["JOINTS_0"] =
      t.b.accessor(joints0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 7);
  p.attributes["WEIGHTS_0"] =
      t.b.accessor(weights0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 7, true);
  p.attributes["JOINTS_1"] =
      t.b.accessor(joints1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, 7);
  p.attributes["WEIGHTS_1"] = t.b.floats(weights1, TINYGLTF_TYPE_VEC4, 4);
  const ImportedMesh m = import_glb(t.b.glb());
  REQUIRE(m.mesh.positions.size() == 6);
  CHECK(m.render.render_to_vertex[6] == 2);
  CHECK(has_warning(m,
                    "1 render vertices welded by position have other skin weights than the first render "
                    "vertex at that position "
                    "(first: render vertices 2 and 6 (welded vertex 2))"));
  CHECK(m.rig.weights.begin[3] - m.rig.weights.begin[2] == 2);  // vertex 2's own two influences
}

TEST_CASE("glTF skin: animations on joints are read as stored; other channels warn and are skipped") {
  TwoJoint t;
  tinygltf::Model& model = t.b.model;
  tinygltf::Animation anim;
  anim.name = "wave";
  const int times = t.b.floats({0, 1, 2}, TINYGLTF_TYPE_SCALAR, 1);
  const int two_times = t.b.floats({0, 4}, TINYGLTF_TYPE_SCALAR, 1);
  const Eigen::Quaterniond q = axis_angle(30, Eigen::Vector3d::UnitX());
  const int rotations =
      t.b.floats({0, 0, 0, 1, float(q.x()), float(q.y()), float(q.z()), float(q.w()), 0, 0, 0, 1},
                 TINYGLTF_TYPE_VEC4, 4);
  const int steps = t.b.floats({1, 1, 1, 2, 2, 2, 3, 3, 3}, TINYGLTF_TYPE_VEC3, 3);
  const int cubic =
      t.b.floats({0, 0, 0, 1, 2, 3, 0, 0, 1, /**/ 0, 0, 1, 4, 5, 6, 0, 0, 0}, TINYGLTF_TYPE_VEC3, 3);
  const auto sampler = [&](int input, int output, const char* interpolation) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = output;
    s.interpolation = interpolation;
    anim.samplers.push_back(s);
    return int(anim.samplers.size()) - 1;
  };
  const auto channel = [&](int s, int node, const char* path) {
    tinygltf::AnimationChannel c;
    c.sampler = s;
    c.target_node = node;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  channel(sampler(times, rotations, "LINEAR"), t.tip, "rotation");
  channel(sampler(times, steps, "STEP"), t.root, "scale");
  channel(sampler(two_times, cubic, "CUBICSPLINE"), t.root, "translation");
  channel(sampler(times, steps, "LINEAR"), t.offset, "translation");  // not a joint
  channel(sampler(times, steps, "LINEAR"), t.mesh_node, "weights");   // morph
  model.animations.push_back(anim);
  const ImportedMesh m = import_glb(t.b.glb());
  REQUIRE(m.rig.animations.size() == 1);
  const Animation& a = m.rig.animations[0];
  CHECK(a.name == "wave");
  CHECK(a.duration == 4);
  REQUIRE(a.channels.size() == 3);
  CHECK(a.channels[0].joint == 1);
  CHECK(a.channels[0].path == ChannelPath::rotation);
  CHECK(a.channels[0].values.size() == 12);
  CHECK(a.channels[1].joint == 0);
  CHECK(a.channels[1].interpolation == Interpolation::step);
  CHECK(a.channels[2].interpolation == Interpolation::cubic_spline);
  CHECK(a.channels[2].values.size() == 18);
  CHECK(has_warning(m, "animation \"wave\": 1 channel(s) on nodes outside the skin's skeleton skipped"));
  CHECK(has_warning(m, "animation \"wave\": 1 morph-weight channel(s) skipped"));

  // Sampled by hand: tip at t = 0.5 is rotated 15 degrees about x; root's scale steps;
  // root's translation at t = 2 (u = 1/2, dt = 4): Hermite of (1,2,3) -> (4,5,6) with
  // out-tangent (0,0,1) and in-tangent (0,0,1): v = (v0 + v1)/2 + dt/8 (b0 - a1).
  const auto locals = lrc::offline::sample_animation(m.rig.skeleton, a, 0.5);
  CHECK(locals[1].rotation.isApprox(axis_angle(15, Eigen::Vector3d::UnitX()), 1e-6));
  CHECK(locals[0].scale == Eigen::Vector3d(1, 1, 1));
  CHECK(lrc::offline::sample_animation(m.rig.skeleton, a, 1.5)[0].scale == Eigen::Vector3d(2, 2, 2));
  const auto at2 = lrc::offline::sample_animation(m.rig.skeleton, a, 2.0);
  CHECK((at2[0].translation - Eigen::Vector3d(2.5, 3.5, 4.5)).norm() < 1e-6);
}

TEST_CASE("animation sampling by hand: LINEAR (lerp, shortest-path slerp), STEP, CUBICSPLINE, clamped") {
  AnimationChannel c;
  c.path = ChannelPath::translation;
  c.times = {1, 3};
  c.values = {0, 0, 0, 4, -2, 8};
  CHECK(lrc::offline::sample_channel(c, 2.5) == std::vector<double>{3, -1.5, 6});
  CHECK(lrc::offline::sample_channel(c, 0) == std::vector<double>{0, 0, 0});   // before the first key
  CHECK(lrc::offline::sample_channel(c, 9) == std::vector<double>{4, -2, 8});  // after the last
  c.interpolation = Interpolation::step;
  CHECK(lrc::offline::sample_channel(c, 2.9) == std::vector<double>{0, 0, 0});
  CHECK(lrc::offline::sample_channel(c, 3) == std::vector<double>{4, -2, 8});

  // Rotation: 0 -> 120 degrees about z, the second key stored negated (-q is q): the
  // shortest path goes through 60 degrees at u = 1/2, never the long way (-120).
  AnimationChannel r;
  r.path = ChannelPath::rotation;
  r.times = {0, 1};
  const Eigen::Quaterniond q120 = axis_angle(120, Eigen::Vector3d::UnitZ());
  r.values = {0, 0, 0, 1, -q120.x(), -q120.y(), -q120.z(), -q120.w()};
  std::vector<double> mid = lrc::offline::sample_channel(r, 0.5);
  Eigen::Quaterniond got(mid[3], mid[0], mid[1], mid[2]);
  CHECK(got.angularDistance(axis_angle(60, Eigen::Vector3d::UnitZ())) < 1e-12);
  mid = lrc::offline::sample_channel(r, 0.25);
  got = Eigen::Quaterniond(mid[3], mid[0], mid[1], mid[2]);
  CHECK(got.angularDistance(axis_angle(30, Eigen::Vector3d::UnitZ())) < 1e-12);
  CHECK(std::abs(got.norm() - 1) < 1e-14);

  // CUBICSPLINE, keys at t = 0 and 2 (dt = 2), scalar-like in x: v0 = 0, b0 = 1
  // (out), a1 = -1 (in), v1 = 1. At u = 1/4: h00 = 27/32, h10 = 9/64, h01 = 5/32,
  // h11 = -3/64: p = 0 + 9/64 * 2 * 1 + 5/32 * 1 + (-3/64) * 2 * (-1) = 9/32 + 5/32 + 3/32 = 17/32.
  AnimationChannel s;
  s.path = ChannelPath::translation;
  s.interpolation = Interpolation::cubic_spline;
  s.times = {0, 2};
  s.values = {7, 7, 7, 0, 0, 0, 1, 0, 0, /**/ -1, 0, 0, 1, 0, 0, 7, 7, 7};
  CHECK(lrc::offline::sample_channel(s, 0.5)[0] == doctest::Approx(17.0 / 32).epsilon(1e-14));
  CHECK(lrc::offline::sample_channel(s, 0.5)[1] == doctest::Approx(0));
  CHECK(lrc::offline::sample_channel(s, -1) == std::vector<double>{0, 0, 0});  // the value, not a tangent
  CHECK(lrc::offline::sample_channel(s, 5) == std::vector<double>{1, 0, 0});
  // A cubic rotation comes back normalized.
  AnimationChannel sr;
  sr.path = ChannelPath::rotation;
  sr.interpolation = Interpolation::cubic_spline;
  sr.times = {0, 1};
  sr.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
  const std::vector<double> qs = lrc::offline::sample_channel(sr, 0.5);
  CHECK(std::sqrt(qs[0] * qs[0] + qs[1] * qs[1] + qs[2] * qs[2] + qs[3] * qs[3]) ==
        doctest::Approx(1).epsilon(1e-14));
  CHECK(qs[2] == doctest::Approx(std::sqrt(0.5)));
}

TEST_CASE("linear blend skinning reference by hand: two joints, a vertex half on each") {
  lrc::offline::Skeleton skeleton;
  skeleton.joints.resize(2);
  skeleton.joints[0].name = "a";
  skeleton.joints[1].name = "b";
  skeleton.joints[1].parent = 0;
  skeleton.joints[1].rest.translation = Eigen::Vector3d(2, 0, 0);
  skeleton.joints[1].inverse_bind(0, 3) = -2;  // bind: b at x = 2
  // Pose: a translated by (0, 1, 0); b rotated 90 degrees about z.
  std::vector<lrc::offline::JointTransform> locals(2);
  locals[0].translation = Eigen::Vector3d(0, 1, 0);
  locals[1].translation = Eigen::Vector3d(2, 0, 0);
  locals[1].rotation = axis_angle(90, Eigen::Vector3d::UnitZ());
  const auto world = lrc::offline::joint_world_matrices(skeleton, locals);
  CHECK((world[1].topRightCorner<3, 1>() - Eigen::Vector3d(2, 1, 0)).norm() < 1e-15);
  lrc::offline::SkinWeights w;
  w.begin = {0, 1, 3, 4};
  w.joint = {0, 0, 1, 1};
  w.weight = {1, 0.5, 0.5, 1};
  const std::vector<Eigen::Vector3d> bind = {{1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  const auto x =
      lrc::offline::linear_blend_skinning(bind, w, lrc::offline::skinning_matrices(skeleton, world));
  // Vertex 0 on a: (1, 1, 0). Vertex 2 on b: 1 along b's x, rotated to +y: (2, 2, 0).
  // Vertex 1 half/half: a gives (2, 1, 0), b gives (2, 1, 0) (it sits on b's origin).
  CHECK((x[0] - Eigen::Vector3d(1, 1, 0)).norm() < 1e-15);
  CHECK((x[1] - Eigen::Vector3d(2, 1, 0)).norm() < 1e-15);
  CHECK((x[2] - Eigen::Vector3d(2, 2, 0)).norm() < 1e-15);
  // A vertex half/half away from the joint: the linear blend's shrink: bind (3, 0, 0)
  // half on a -> (3, 1, 0), half on b -> (2, 2, 0): the midpoint (2.5, 1.5, 0).
  w.begin = {0, 2};
  w.joint = {0, 1};
  w.weight = {0.5, 0.5};
  const auto y =
      lrc::offline::linear_blend_skinning({{3, 0, 0}}, w, lrc::offline::skinning_matrices(skeleton, world));
  CHECK((y[0] - Eigen::Vector3d(2.5, 1.5, 0)).norm() < 1e-15);
}

namespace {

// The two-joint strip as two meshes on its skin: "body" (mesh 0, node "strip") and
// "balls" (mesh 1, node "balls"), the same strip, weights and all.
struct TwoMeshes {
  TwoJoint t;
  int balls_node = 0;
  TwoMeshes() {
    t.b.model.meshes[0].name = "body";
    tinygltf::Mesh balls = t.b.model.meshes[0];
    balls.name = "balls";
    t.b.model.meshes.push_back(balls);
    balls_node = t.b.node("balls");
    t.b.model.nodes[size_t(balls_node)].mesh = 1;
    t.b.model.nodes[size_t(balls_node)].skin = 0;
    t.b.model.scenes[0].nodes.push_back(balls_node);
  }
};

}  // namespace

TEST_CASE(
    "glTF skin: a character split over two meshes on one skin imports both; --mesh NAME|INDEX picks one and "
    "warns") {
  TwoMeshes two;
  TwoJoint& t = two.t;
  const int balls_node = two.balls_node;
  const std::string glb = t.b.glb();

  // No mesh picked: both, as one character, render vertices mesh after mesh.
  const ImportedMesh first = import_glb(glb, "two.glb");
  CHECK(first.gltf_source.mesh == 0);
  CHECK(!has_warning(first, "other mesh(es)"));
  REQUIRE(first.gltf_source.instances.size() == 2);
  CHECK(first.gltf_source.instances[0].mesh == 0);
  CHECK(first.gltf_source.instances[0].node == t.mesh_node);
  CHECK(first.gltf_source.instances[1].mesh == 1);
  CHECK(first.gltf_source.instances[1].node == balls_node);
  // 6 welded vertices a mesh; flat-shaded (no NORMAL): 12 render vertices, one per corner.
  REQUIRE(first.render.render_to_vertex.size() == 24);
  REQUIRE(first.mesh.positions.size() == 12);
  REQUIRE(first.render.faces.size() == 8);
  for (size_t r = 0; r < 12; ++r) {
    CHECK(first.gltf_source.vertices[r].instance == 0);
    CHECK(first.gltf_source.vertices[r + 12].instance == 1);
    CHECK(first.gltf_source.vertices[r + 12].vertex == first.gltf_source.vertices[r].vertex);
    CHECK(first.render.render_to_vertex[r + 12] == first.render.render_to_vertex[r] + 6);
    // The same strip and weights: the same skinned rest position and influences.
    const uint32_t v = first.render.render_to_vertex[r];
    CHECK(first.mesh.positions[v + 6] == first.mesh.positions[v]);
    const auto& w = first.rig.weights;
    REQUIRE(w.begin[v + 7] - w.begin[v + 6] == w.begin[v + 1] - w.begin[v]);
    for (uint32_t i = 0; i < w.begin[v + 1] - w.begin[v]; ++i) {
      CHECK(w.joint[w.begin[v + 6] + i] == w.joint[w.begin[v] + i]);
      CHECK(w.weight[w.begin[v + 6] + i] == w.weight[w.begin[v] + i]);
    }
  }
  for (size_t f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) CHECK(first.render.faces[f + 4][c] == first.render.faces[f][c] + 12);
  CHECK(first.rig.weights.begin.size() == 13);
  CHECK(first.rig.bind_positions.size() == 12);
  REQUIRE(first.gltf_source.meshes.size() == 2);
  CHECK(first.gltf_source.meshes[0].imported);
  CHECK(first.gltf_source.meshes[1].imported);
  CHECK(first.gltf_source.meshes[1].name == "balls");
  CHECK(first.gltf_source.meshes[1].skin == 0);
  CHECK(first.gltf_source.meshes[1].nodes == 1);
  CHECK(first.gltf_source.meshes[0].primitives == 1);

  for (const char* pick : {"balls", "1"}) {
    CAPTURE(pick);
    lrc::offline::ImportOptions options;
    lrc::offline::set_gltf_mesh(options, pick);
    const ImportedMesh m =
        lrc::offline::import_mesh_memory(glb.data(), glb.size(), MeshFormat::glb, "two.glb", options);
    CHECK(m.gltf_source.mesh == 1);
    CHECK(m.gltf_source.instances.at(0).node == balls_node);
    CHECK(has_warning(
        m,
        "two.glb: 1 other mesh(es) bound to skin 0 are not imported (0 \"body\"): only mesh 1 \"balls\" is; "
        "lrc-bake --mesh NAME|INDEX picks another"));
    CHECK(2 * m.mesh.positions.size() == first.mesh.positions.size());
    CHECK(!m.gltf_source.meshes[0].imported);
  }
  lrc::offline::ImportOptions zero;
  lrc::offline::set_gltf_mesh(zero, "0");
  const ImportedMesh body_only =
      lrc::offline::import_mesh_memory(glb.data(), glb.size(), MeshFormat::glb, "two.glb", zero);
  CHECK(body_only.gltf_source.instances.size() == 1);
  CHECK(has_warning(body_only, "(1 \"balls\"): only mesh 0 \"body\" is"));
  {
    // A mesh on no skin (a prop in the scene) is not part of the character.
    TwoMeshes props;
    tinygltf::Mesh prop = props.t.b.model.meshes[0];
    prop.name = "prop";
    props.t.b.model.meshes.push_back(prop);
    const int prop_node = props.t.b.node("prop");
    props.t.b.model.nodes[size_t(prop_node)].mesh = 2;
    props.t.b.model.scenes[0].nodes.push_back(prop_node);
    const ImportedMesh character = import_glb(props.t.b.glb(), "props.glb");
    REQUIRE(character.gltf_source.instances.size() == 2);
    CHECK(character.gltf_source.instances[1].mesh == 1);
    CHECK(!character.gltf_source.meshes.at(2).imported);
    CHECK(character.mesh.positions.size() == 12);
  }
  lrc::offline::ImportOptions missing;
  lrc::offline::set_gltf_mesh(missing, "eyes");
  CHECK_THROWS_WITH_AS(
      lrc::offline::import_mesh_memory(glb.data(), glb.size(), MeshFormat::glb, "two.glb", missing),
      doctest::Contains("two.glb: no glTF mesh is named \"eyes\" (meshes: 0 \"body\", 1 \"balls\")"),
      lrc::offline::Error);
  t.b.model.meshes[1].name = "body";
  const std::string same = t.b.glb();
  lrc::offline::ImportOptions body;
  lrc::offline::set_gltf_mesh(body, "body");
  CHECK_THROWS_WITH_AS(
      lrc::offline::import_mesh_memory(same.data(), same.size(), MeshFormat::glb, "two.glb", body),
      doctest::Contains("two.glb: glTF meshes 0 and 1 are both named \"body\": choose one by index"),
      lrc::offline::Error);

  // lrc-bake --inspect lists the meshes and marks the one --mesh picks.
  lrc::test::TempDir dir;
  lrc::test::write_file(dir / "two.glb", glb);
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  const auto run =
      lrc::test::run_tool(bake, dir, "--inspect " + lrc::test::quote(dir / "two.glb") + " --mesh balls");
  CHECK(contains(run.out,
                 "glTF meshes (lrc-bake --mesh NAME|INDEX): 0 \"body\" (1 primitive(s), 1 node(s), skin 0), "
                 "1 \"balls\" (1 primitive(s), 1 node(s), skin 0, imported)"));
  CHECK(contains(run.out, "skin: 2 joints"));
  const auto bad =
      lrc::test::run_tool(bake, dir, "--inspect " + lrc::test::quote(dir / "two.glb") + " --mesh eyes");
  CHECK(bad.code == 1);
  CHECK(contains(bad.err, "no glTF mesh is named \"eyes\""));
}

namespace {

// `v x y z` lines of an OBJ, in order.
std::vector<Eigen::Vector3d> obj_vertices(const std::string& text) {
  std::vector<Eigen::Vector3d> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::istringstream l(line.substr(2));
      Eigen::Vector3d v;
      l >> v.x() >> v.y() >> v.z();
      out.push_back(v);
    }
  return out;
}

}  // namespace

TEST_CASE(
    "lrc-bake / lrc-pose-gltf on two meshes on one skin: both baked, both posed in the glTF copy (read "
    "back by tinygltf)") {
  TwoMeshes two;
  lrc::test::TempDir dir;
  const std::string src = dir / "two.glb", asset = dir / "two.lrc";
  lrc::test::write_file(src, two.t.b.glb());
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake", pose = LRC_BINARY_DIR "/runtime/lrc-pose",
                    pose_gltf = LRC_BINARY_DIR "/offline/lrc-pose-gltf";
  const auto q = [](const std::string& s) { return lrc::test::quote(s); };
  const auto baked = lrc::test::run_tool(bake, dir, q(src) + " --rig skin -o " + q(asset));
  REQUIRE_MESSAGE(baked.code == 0, baked.err);
  CHECK(!contains(baked.err, "other mesh(es)"));
  const auto inspect = lrc::test::run_tool(bake, dir, "--inspect " + q(src));
  CHECK(contains(inspect.out,
                 "0 \"body\" (1 primitive(s), 1 node(s), skin 0, imported), 1 \"balls\" (1 primitive(s), 1 "
                 "node(s), skin 0, imported)"));

  const std::string bend = q(asset) + " --joint tip --rotate 0,0,1,60";
  const auto posed_run =
      lrc::test::run_tool(pose_gltf, dir, bend + " --source " + q(src) + " -o " + q(dir / "posed.glb"));
  REQUIRE_MESSAGE(posed_run.code == 0, posed_run.err);
  const auto obj_run = lrc::test::run_tool(pose, dir, bend + " -o " + q(dir / "posed.obj"));
  REQUIRE_MESSAGE(obj_run.code == 0, obj_run.err);
  const std::vector<Eigen::Vector3d> runtime_pose = obj_vertices(lrc::test::read_file(dir / "posed.obj"));

  // tinygltf reads the copy: both meshes' POSITION replaced, the tip's end (x = 2 in
  // the bind pose) moved in each, and the two equal (the same strip, weights and pose).
  tinygltf::Model copy;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE_MESSAGE(loader.LoadBinaryFromFile(&copy, &err, &warn, dir / "posed.glb"), err);
  REQUIRE(copy.meshes.size() == 2);
  std::vector<std::vector<float>> stored(2);
  for (size_t m = 0; m < 2; ++m) {
    const int index = copy.meshes[m].primitives.at(0).attributes.at("POSITION");
    REQUIRE(index != two.t.b.model.meshes[m].primitives[0].attributes.at("POSITION"));
    const tinygltf::Accessor& a = copy.accessors.at(size_t(index));
    REQUIRE(a.count == 6);
    REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::BufferView& view = copy.bufferViews.at(size_t(a.bufferView));
    stored[m].resize(18);
    std::memcpy(stored[m].data(),
                copy.buffers.at(size_t(view.buffer)).data.data() + view.byteOffset + a.byteOffset,
                18 * sizeof(float));
  }
  double tip_moved = 0, between = 0;
  for (size_t i = 0; i < 18; ++i) between = std::max(between, double(std::fabs(stored[0][i] - stored[1][i])));
  for (size_t m = 0; m < 2; ++m)
    for (size_t v : {4, 5})
      tip_moved =
          std::max(tip_moved, (Eigen::Vector3d(stored[m][3 * v], stored[m][3 * v + 1], stored[m][3 * v + 2]) -
                               Eigen::Vector3d(kStrip[3 * v], kStrip[3 * v + 1], kStrip[3 * v + 2]))
                                  .norm());
  MESSAGE("two meshes, --joint tip --rotate 0,0,1,60: the tip's end moved "
          << tip_moved << " in the copy's bind frame; meshes differ by " << between);
  CHECK(tip_moved > 0.1);
  CHECK(between <= 1e-5);

  // Our importer reads the copy back as the runtime posed it, both meshes.
  const ImportedMesh source = lrc::offline::import_mesh_file(src);
  const ImportedMesh back = lrc::offline::import_mesh_file(dir / "posed.glb");
  REQUIRE(back.mesh.positions.size() == 12);
  REQUIRE(runtime_pose.size() == 12);
  double error = 0, body_moved = 0;
  for (size_t v = 0; v < 12; ++v) {
    error = std::max(error, (back.mesh.positions[v] - runtime_pose[v]).norm());
    if (v < 6) body_moved = std::max(body_moved, (back.mesh.positions[v] - source.mesh.positions[v]).norm());
  }
  MESSAGE("re-imported within " << error << " of the runtime's pose; the body moved up to " << body_moved);
  CHECK(error <= 1e-5);
  CHECK(body_moved > 0.1);
}
