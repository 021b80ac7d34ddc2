// glTF import: .gltf with a data: URI buffer and .glb, both built byte by byte here;
// indexed and non-indexed primitives, every index type, welding, errors.
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <unistd.h>

using lrc::offline::Face;
using lrc::offline::MeshFormat;
using lrc::test::contains;
using lrc::test::import_error;
using lrc::test::import_string;
using nlohmann::json;

namespace {

using Float3 = std::array<float, 3>;

std::string base64(const std::string& bytes) {
  static const char* const alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 2]);
    out += alphabet[(chunk >> 18) & 63];
    out += alphabet[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return out;
}

template <class T>
std::string bytes_of(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// Builds a one-buffer glTF document; primitives are added as JSON.
class GltfBuilder {
 public:
  int view(const std::string& bytes, int stride = 0) {
    while (bin_.size() % 4) bin_.push_back('\0');
    json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    bin_ += bytes;
    doc_["bufferViews"].push_back(v);
    return static_cast<int>(doc_["bufferViews"].size()) - 1;
  }

  int accessor(int view_index, int component_type, size_t count, const char* type, size_t byte_offset = 0) {
    doc_["accessors"].push_back(
        {{"bufferView", view_index}, {"componentType", component_type}, {"count", count}, {"type", type}, {"byteOffset", byte_offset}});
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  int positions(const std::vector<Float3>& points) {
    return accessor(view(bytes_of(points)), 5126, points.size(), "VEC3");
  }

  template <class T>
  int indices(const std::vector<T>& values) {
    const int type = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
    return accessor(view(bytes_of(values)), type, values.size(), "SCALAR");
  }

  void mesh(json primitives) { doc_["meshes"].push_back({{"primitives", std::move(primitives)}}); }
  const std::string& bin() const { return bin_; }

  std::string gltf() {
    json doc = doc_;
    doc["buffers"] = json::array({{{"byteLength", bin_.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin_)}}});
    return doc.dump();
  }

  // declared_length: the buffer's byteLength as written (default: the true size).
  std::string glb(std::optional<size_t> declared_length = std::nullopt) {
    json doc = doc_;
    doc["buffers"] = json::array({{{"byteLength", declared_length.value_or(bin_.size())}}});
    std::string text = doc.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string bin = bin_;
    while (bin.size() % 4) bin.push_back('\0');
    std::string out = "glTF";
    const auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    u32(static_cast<uint32_t>(text.size()));
    u32(0x4E4F534A);  // "JSON"
    out += text;
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out += bin;
    return out;
  }

 private:
  json doc_ = {{"asset", {{"version", "2.0"}}}, {"bufferViews", json::array()}, {"accessors", json::array()}, {"meshes", json::array()}};
  std::string bin_;
};

const std::vector<Float3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

// Two primitives: an indexed square, and a non-indexed triangle that repeats two
// of the square's corners bitwise (so they weld) plus a new apex.
GltfBuilder two_primitives() {
  GltfBuilder b;
  const int square_positions = b.positions(square);
  const int square_indices = b.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3});
  const int apex_positions = b.positions({{1, 1, 0}, {0, 1, 0}, {0.5f, 2, 0}});
  b.mesh(json::array({{{"attributes", {{"POSITION", square_positions}}}, {"indices", square_indices}},
                      {{"attributes", {{"POSITION", apex_positions}}}, {"mode", 4}}}));
  return b;
}

}  // namespace

TEST_CASE("glTF import: .gltf with a data: URI, indexed and non-indexed primitives, welded by position") {
  GltfBuilder b = two_primitives();
  const auto imported = import_string(b.gltf(), MeshFormat::gltf, "t.gltf");
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 3, 2, 3, 4});
  REQUIRE(imported.render.faces.size() == 3);
  CHECK(imported.render.faces[0] == Face{0, 1, 2});
  CHECK(imported.render.faces[1] == Face{0, 2, 3});
  CHECK(imported.render.faces[2] == Face{4, 5, 6});
  REQUIRE(imported.mesh.positions.size() == 5);
  CHECK(imported.mesh.positions[4] == Eigen::Vector3d(0.5, 2, 0));
  REQUIRE(imported.mesh.faces.size() == 3);
  CHECK(imported.mesh.faces[2] == Face{2, 3, 4});
}

TEST_CASE("glTF import: .glb built in memory gives the same mesh as .gltf") {
  GltfBuilder b = two_primitives();
  const auto from_gltf = import_string(b.gltf(), MeshFormat::gltf);
  const auto from_glb = import_string(b.glb(), MeshFormat::glb);
  CHECK(from_glb.mesh.positions == from_gltf.mesh.positions);
  CHECK(from_glb.mesh.faces == from_gltf.mesh.faces);
  CHECK(from_glb.render.render_to_vertex == from_gltf.render.render_to_vertex);
}

TEST_CASE("glTF import: non-indexed tetrahedron (3 vertices per triangle) welds to 4 vertices") {
  const Float3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  GltfBuilder builder;
  const int positions = builder.positions({a, c, b, a, b, d, a, d, c, b, c, d});
  builder.mesh(json::array({{{"attributes", {{"POSITION", positions}}}}}));
  const auto imported = import_string(builder.glb(), MeshFormat::glb);
  CHECK(imported.render.render_to_vertex.size() == 12);
  REQUIRE(imported.mesh.positions.size() == 4);
  CHECK(imported.mesh.faces == std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}});
}

TEST_CASE("glTF import: bitwise welding keeps 0.0 and -0.0 and nearly equal positions apart") {
  GltfBuilder builder;
  const int positions = builder.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0f, 0, 0}, {1, 0, 0}, {0, std::nextafter(1.0f, 2.0f), 0}});
  builder.mesh(json::array({{{"attributes", {{"POSITION", positions}}}}}));
  const auto imported = import_string(builder.glb(), MeshFormat::glb);
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 3, 1, 4});
}

TEST_CASE("glTF import: uint8 and uint32 indices, interleaved stride, strips and fans, mesh choice") {
  GltfBuilder b;
  // Interleaved: position + a 4-byte pad per vertex (stride 16).
  std::string interleaved;
  for (const Float3& p : square) {
    interleaved.append(reinterpret_cast<const char*>(p.data()), 12);
    interleaved.append(4, '\x7f');
  }
  const int positions = b.accessor(b.view(interleaved, 16), 5126, 4, "VEC3");
  const int u8 = b.indices(std::vector<uint8_t>{0, 1, 2});
  const int u32 = b.indices(std::vector<uint32_t>{0, 2, 3});
  const int strip = b.indices(std::vector<uint16_t>{0, 1, 3, 2});
  b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", u8}},
                      {{"attributes", {{"POSITION", positions}}}, {"indices", u32}}}));
  b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", strip}, {"mode", 5}},
                      {{"attributes", {{"POSITION", positions}}}, {"indices", u32}, {"mode", 6}},
                      {{"attributes", {{"POSITION", positions}}}, {"mode", 0}}}));
  const std::string glb = b.glb();

  auto imported = import_string(glb, MeshFormat::glb);
  CHECK(imported.render.faces == std::vector<Face>{{0, 1, 2}, {4, 6, 7}});
  CHECK(imported.mesh.faces == std::vector<Face>{{0, 1, 2}, {0, 2, 3}});
  CHECK(imported.mesh.positions.size() == 4);

  lrc::offline::ImportOptions options;
  options.gltf_mesh = 1;
  imported = lrc::offline::import_mesh_memory(glb.data(), glb.size(), MeshFormat::glb, "s.glb", options);
  // Strip 0 1 3 2: (0 1 3), then (3 1 2) with the winding flipped back; fan 0 2 3: (0 2 3).
  CHECK(imported.mesh.faces == std::vector<Face>{{0, 1, 3}, {3, 1, 2}, {0, 2, 3}});
  REQUIRE(!imported.warnings.empty());
  CHECK(contains(imported.warnings[0], "1 point/line primitive(s) skipped"));

  options.gltf_mesh = 2;
  try {
    lrc::offline::import_mesh_memory(glb.data(), glb.size(), MeshFormat::glb, "s.glb", options);
    FAIL("expected an error");
  } catch (const lrc::offline::Error& e) {
    CHECK(contains(e.what(), "s.glb: glTF mesh 2 does not exist (file has 2 meshes)"));
  }
}

TEST_CASE("glTF import: a .gltf file's external buffer is read beside it") {
  GltfBuilder b = two_primitives();
  json doc = json::parse(b.gltf());
  const auto dir = std::filesystem::temp_directory_path() / ("lrc-import-gltf-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  doc["buffers"][0]["uri"] = "square.bin";
  std::ofstream(dir / "square.gltf") << doc.dump();
  std::ofstream(dir / "square.bin", std::ios::binary) << b.bin();

  const auto imported = lrc::offline::import_mesh_file((dir / "square.gltf").string());
  CHECK(imported.mesh.faces.size() == 3);

  // From memory the same document cannot reach the file.
  const std::string msg = import_error(doc.dump(), MeshFormat::gltf, "mem.gltf");
  CHECK(contains(msg, "mem.gltf: cannot read glTF"));
  CHECK(contains(msg, "square.bin"));
  CHECK(contains(msg, "only data: URIs"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("glTF import errors name the primitive, the vertex or the index") {
  {
    GltfBuilder b;
    const int positions = b.positions(square);
    const int indices = b.indices(std::vector<uint16_t>{0, 1, 7});
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}}));
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"),
                   "e.glb: mesh 0 primitive 0: index 7 (element 2) out of range (primitive has 4 vertices)"));
  }
  {
    GltfBuilder b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int positions = b.positions({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}});
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}}}));
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"), "e.glb: mesh 0 primitive 0: vertex 1 has a non-finite coordinate"));
  }
  {
    GltfBuilder b;
    const int positions = b.positions(square);
    const int indices = b.indices(std::vector<uint16_t>{0, 1, 2, 3});
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}}));
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"), "4 indices is not a multiple of 3"));
  }
  {
    GltfBuilder b;  // count claims more vertices than the buffer view holds
    const int positions = b.accessor(b.view(bytes_of(square)), 5126, 5, "VEC3");
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}}}));
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"), "runs past the end of its buffer"));
  }
  {
    GltfBuilder b;
    const int positions = b.positions(square);
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"mode", 1}}}));
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"), "e.glb: no faces"));
  }
  {
    GltfBuilder b;
    b.positions(square);
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"), "e.glb: glTF file has no meshes"));
  }
  {
    GltfBuilder b = two_primitives();
    const std::string glb = b.glb();
    CHECK(contains(import_error(glb.substr(0, glb.size() - 10), MeshFormat::glb, "e.glb"), "e.glb: cannot read glTF"));
    CHECK(contains(import_error("{ not json", MeshFormat::gltf, "e.gltf"), "e.gltf: cannot read glTF"));
  }
  {
    // tinygltf 2.7 throws std::out_of_range on a GLB buffer of byteLength 0 (spec:
    // at least 1) rather than reporting it; found by fuzz_import_gltf.
    GltfBuilder b = two_primitives();
    CHECK(contains(import_error(b.glb(0), MeshFormat::glb, "e.glb"), "e.glb: cannot read glTF: malformed file"));
  }
}
