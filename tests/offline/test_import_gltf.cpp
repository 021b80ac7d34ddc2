// glTF import: .gltf with a data: URI buffer and .glb, both built byte by byte here;
// indexed and non-indexed primitives, every index type, welding, errors.
#include "test_import_helpers.hpp"

#include "support/cli_run.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <optional>
#include <set>

#include <fcntl.h>
#include <sys/stat.h>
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
    doc_["accessors"].push_back({{"bufferView", view_index},
                                 {"componentType", component_type},
                                 {"count", count},
                                 {"type", type},
                                 {"byteOffset", byte_offset}});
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
  // Overwrites one value of the document, e.g. set("/bufferViews/0/byteOffset", ...).
  void set(const std::string& pointer, json value) { doc_[json::json_pointer(pointer)] = std::move(value); }
  const std::string& bin() const { return bin_; }

  std::string gltf() {
    json doc = doc_;
    doc["buffers"] = json::array(
        {{{"byteLength", bin_.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin_)}}});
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
  json doc_ = {{"asset", {{"version", "2.0"}}},
               {"bufferViews", json::array()},
               {"accessors", json::array()},
               {"meshes", json::array()}};
  std::string bin_;
};

// import_error with options: the Error's message, or "<no error>".
std::string import_error_with(const std::string& bytes, MeshFormat format, const std::string& name,
                              const lrc::offline::ImportOptions& options) {
  try {
    lrc::offline::import_mesh_memory(bytes.data(), bytes.size(), format, name, options);
  } catch (const lrc::offline::Error& e) {
    return e.what();
  }
  return "<no error>";
}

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
  // No NORMAL: flat-shaded by glTF's definition, so every face corner is a render
  // vertex of its own (the welded mesh is unchanged).
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 2, 3, 4});
  REQUIRE(imported.render.faces.size() == 3);
  CHECK(imported.render.faces[0] == Face{0, 1, 2});
  CHECK(imported.render.faces[1] == Face{3, 4, 5});
  CHECK(imported.render.faces[2] == Face{6, 7, 8});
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
  const int positions = builder.positions(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0f, 0, 0}, {1, 0, 0}, {0, std::nextafter(1.0f, 2.0f), 0}});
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
  CHECK(imported.render.faces ==
        std::vector<Face>{{0, 1, 2}, {3, 4, 5}});  // no NORMAL: one render vertex per corner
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
  CHECK(contains(import_error_with(glb, MeshFormat::glb, "s.glb", options),
                 "s.glb: glTF mesh 2 does not exist (file has 2 meshes)"));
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
    CHECK(contains(import_error(b.glb(), MeshFormat::glb, "e.glb"),
                   "e.glb: mesh 0 primitive 0: vertex 1 has a non-finite coordinate"));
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
    CHECK(contains(import_error(glb.substr(0, glb.size() - 10), MeshFormat::glb, "e.glb"),
                   "e.glb: cannot read glTF"));
    CHECK(contains(import_error("{ not json", MeshFormat::gltf, "e.gltf"), "e.gltf: cannot read glTF"));
  }
  {
    // tinygltf 2.7 throws std::out_of_range on a GLB buffer of byteLength 0 (spec:
    // at least 1) rather than reporting it; found by fuzz_import_gltf.
    GltfBuilder b = two_primitives();
    CHECK(contains(import_error(b.glb(0), MeshFormat::glb, "e.glb"),
                   "e.glb: cannot read glTF: malformed file"));
  }
  {
    // tinygltf 2.7 forgets the BIN chunk's 8-byte header when it checks the chunk
    // against the file length and reads up to 8 bytes past the input (ASan, found by
    // fuzz_import_gltf's number mutator): a GLB whose last 4 bytes are cut, with the
    // total length in its header fixed up.
    GltfBuilder b = two_primitives();
    std::string glb = b.glb();
    glb.resize(glb.size() - 4);
    const uint32_t total = static_cast<uint32_t>(glb.size());
    std::memcpy(&glb[8], &total, 4);
    uint32_t json_length;
    std::memcpy(&json_length, &glb[12], 4);
    CHECK(import_error(glb, MeshFormat::glb, "e.glb") ==
          "e.glb: cannot read glTF: the GLB binary chunk (" + std::to_string(b.bin().size()) +
              " bytes at byte " + std::to_string(28 + json_length) + ") runs past the end of the file (" +
              std::to_string(total) + " bytes)");
  }
}

TEST_CASE(
    "glTF import: extreme bufferView and accessor offsets, counts and strides are errors, never reads out of "
    "bounds") {
  // Bounds computed as sums and products (offset + length, stride * (count - 1),
  // accessor offset + needed) wrap, and these would read heap memory before or after
  // the buffer.
  constexpr uint64_t max = std::numeric_limits<uint64_t>::max();
  struct Case {
    const char* what;
    std::vector<std::pair<std::string, json>> edits;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"view byteOffset 2^64-4096, byteLength 4096+48: the sum wraps to 48",
       {{"/bufferViews/0/byteOffset", max - 4095}, {"/bufferViews/0/byteLength", 4096 + 48}},
       "mesh 0 primitive 0 POSITION: buffer view 0 (byteOffset 18446744073709547520, byteLength 4144) runs "
       "past the end of buffer 0"},
      {"view byteOffset 2^64-1, byteLength 1",
       {{"/bufferViews/0/byteOffset", max}, {"/bufferViews/0/byteLength", 1}},
       "buffer view 0 (byteOffset 18446744073709551615, byteLength 1) runs past the end of buffer 0"},
      {"view byteLength 2^64-1",
       {{"/bufferViews/0/byteLength", max}},
       "buffer view 0 (byteOffset 0, byteLength 18446744073709551615) runs past"},
      {"count 2^60+1 with byteStride 16: 16 * 2^60 wraps to 0",
       {{"/bufferViews/0/byteStride", 16}, {"/accessors/0/count", (uint64_t(1) << 60) + 1}},
       "mesh 0 primitive 0 POSITION: accessor 0 (1152921504606846977 elements, byteOffset 0, stride 16) runs "
       "past the end of its buffer view 0 (byteLength 48"},
      {"count 2^64-1",
       {{"/accessors/0/count", max}},
       "accessor 0 (18446744073709551615 elements, byteOffset 0, stride 12) runs past"},
      {"accessor byteOffset 2^64-48: offset + 48 wraps to 0",
       {{"/accessors/0/byteOffset", max - 47}},
       "accessor 0 (4 elements, byteOffset 18446744073709551568, stride 12) runs past the end of its buffer "
       "view 0"},
      {"accessor byteOffset 2^64-1",
       {{"/accessors/0/byteOffset", max}},
       "accessor 0 (4 elements, byteOffset 18446744073709551615"},
      {"accessor byteOffset 4: one float short",
       {{"/accessors/0/byteOffset", 4}},
       "accessor 0 (4 elements, byteOffset 4, stride 12) runs past"},
      {"index accessor count 2^63 + byteOffset",
       {{"/accessors/1/count", uint64_t(1) << 63}, {"/accessors/1/byteOffset", max - 1}},
       "mesh 0 primitive 0 indices: accessor 1 (9223372036854775808 elements, byteOffset "
       "18446744073709551614"},
      {"index view byteOffset 2^64-8",
       {{"/bufferViews/1/byteOffset", max - 7}, {"/bufferViews/1/byteLength", 20}},
       "mesh 0 primitive 0 indices: buffer view 1 (byteOffset 18446744073709551608, byteLength 20) runs past "
       "the end of buffer 0"},
      {"byteStride 4, smaller than a VEC3 of FLOAT",
       {{"/bufferViews/0/byteStride", 4}},
       "buffer view 0 byteStride 4 is smaller than the 12-byte elements of accessor 0"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    GltfBuilder b;
    const int positions = b.positions(square);
    const int indices = b.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3});
    b.mesh(json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}}));
    for (const auto& [pointer, value] : c.edits) b.set(pointer, value);
    const std::string message = import_error(b.glb(), MeshFormat::glb, "x.glb");
    CHECK_MESSAGE(message.rfind("x.glb: mesh 0 primitive 0 ", 0) == 0, message);
    CHECK_MESSAGE(contains(message, c.message), message);
    // The .gltf (data: URI) path goes through the same checks.
    CHECK_MESSAGE(contains(import_error(b.gltf(), MeshFormat::gltf, "x.gltf"), c.message), c.what);
  }
  // The largest accessor that fits exactly is still read.
  GltfBuilder b;
  const std::string padded = std::string(4, '\0') + bytes_of(square);
  const int positions = b.accessor(b.view(padded), 5126, 4, "VEC3", 4);
  b.mesh(json::array(
      {{{"attributes", {{"POSITION", positions}}}, {"indices", b.indices(std::vector<uint16_t>{0, 1, 2})}}}));
  const auto imported = import_string(b.glb(), MeshFormat::glb);
  REQUIRE(imported.mesh.positions.size() == 4);
  CHECK(imported.mesh.positions[2] == Eigen::Vector3d(1, 1, 0));
}

namespace {

namespace fs = std::filesystem;

// The URI tests' folder tree (removed at the end):
//   ROOT/models/m.gltf        the glTF, its buffer URI as the case wants
//   ROOT/models/square.bin    the true buffer
//   ROOT/secret.bin           a valid buffer too, but outside the glTF's folder
//   ROOT/buffers/square.bin   for --resource-root
struct UriTree {
  fs::path root, models;
  GltfBuilder builder = two_primitives();

  UriTree() {
    std::string tmpl = (fs::temp_directory_path() / "lrc-gltf-uri-XXXXXX").string();
    REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
    root = fs::canonical(tmpl);
    models = root / "models";
    fs::create_directories(models);
    fs::create_directories(root / "buffers");
    for (const fs::path& p : {models / "square.bin", root / "secret.bin", root / "buffers" / "square.bin"})
      std::ofstream(p, std::ios::binary) << builder.bin();
  }
  ~UriTree() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  UriTree(const UriTree&) = delete;
  UriTree& operator=(const UriTree&) = delete;

  // models/m.gltf with buffer 0 named by `uri` (and `images`, when given).
  std::string document(const std::string& uri, const json& images = nullptr) const {
    json doc = json::parse(GltfBuilder(builder).gltf());
    doc["buffers"][0]["uri"] = uri;
    if (!images.is_null()) doc["images"] = images;
    return doc.dump();
  }
  std::string write(const std::string& uri, const json& images = nullptr) const {
    const std::string path = (models / "m.gltf").string();
    std::ofstream(path) << document(uri, images);
    return path;
  }
};

// The import's Error message ("<no error>" on success) and its warnings, on a worker
// thread: a reader blocked in open() on one of `fifos` would hang the test, so after
// 20 s the case fails and the FIFOs are opened for writing and closed (which releases
// such a reader) until the import returns.
struct Outcome {
  std::string error = "<no error>";
  std::vector<std::string> warnings;
  size_t faces = 0;
};

Outcome import_guarded(const std::string& path, const lrc::offline::ImportOptions& options = {},
                       const std::vector<fs::path>& fifos = {}) {
  auto future = std::async(std::launch::async, [&] {
    Outcome out;
    try {
      const auto imported = lrc::offline::import_mesh_file(path, options);
      out.warnings = imported.warnings;
      out.faces = imported.mesh.faces.size();
    } catch (const lrc::offline::Error& e) {
      out.error = e.what();
    }
    return out;
  });
  if (future.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
    FAIL_CHECK("the import blocked (on a FIFO?) for 20 s");
    do {  // release every blocked open, as often as it takes
      for (const fs::path& fifo : fifos) {
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
      }
    } while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready);
  }
  return future.get();
}

std::string refused(const UriTree& tree, const std::string& uri, const std::string& why) {
  return (tree.models / "m.gltf").string() + ": cannot read glTF: buffer 0 URI '" + uri + "': " + why;
}

}  // namespace

TEST_CASE(
    "glTF URIs: buffers resolve only inside the glTF's folder; the message names the URI, never a size") {
  UriTree tree;
  const std::string outside = "leads outside the resource root '" + tree.models.string() + "'";
  const std::string link = "is a symbolic link that does not lead to a file inside the resource root";
  const std::string not_regular = "is not a regular file (a folder, FIFO, socket or device is never read)";
  fs::create_symlink(tree.root / "secret.bin", tree.models / "link.bin");  // to an existing file outside
  fs::create_symlink("../missing.bin", tree.models / "dangling.bin");      // to nothing, outside
  fs::create_symlink(tree.root, tree.models / "up");                       // a folder link leading out
  fs::create_symlink("square.bin", tree.models / "alias.bin");             // inside: followed
  fs::create_directories(tree.models / "sub");
  fs::create_directories(tree.models / "folder.bin");
  REQUIRE(::mkfifo((tree.models / "fifo.bin").c_str(), 0600) == 0);
  std::ofstream(tree.models / "long.bin", std::ios::binary) << tree.builder.bin() << std::string(600, 'x');

  struct Case {
    std::string uri, why;  // why empty: the import succeeds
  };
  const std::vector<Case> cases = {
      {"square.bin", ""},
      {"./square.bin", ""},
      {"sub/../square.bin", ""},
      {"alias.bin", ""},
      {"square%2Ebin", ""},  // percent-decoded as tinygltf does
      {"../secret.bin", outside},
      {"../missing.bin", outside},  // same message: nothing says whether it exists
      {"../../../../../../../../etc/passwd", outside},
      {"%2e%2e/secret.bin", outside},
      {"sub/../../secret.bin", outside},
      {(tree.root / "secret.bin").string(),
       "absolute paths are refused (name the file relative to the glTF file)"},
      {"/etc/passwd", "absolute paths are refused (name the file relative to the glTF file)"},
      {"file:///etc/passwd", "is not a relative file path (only files inside the resource root are read)"},
      {"link.bin", link},
      {"dangling.bin", link},  // same message as an existing target
      {"up/secret.bin", link},
      {"fifo.bin", not_regular},
      {"folder.bin", not_regular},
      {"sub/", not_regular},
      {"nothere.bin", "not found (or not accessible) in the resource root"},
      {"square.bin/x", "not found (or not accessible) in the resource root"},
      {"long.bin", "the file's size does not match the buffer's byteLength"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.uri);
    const Outcome out = import_guarded(tree.write(c.uri), {}, {tree.models / "fifo.bin"});
    if (c.why.empty()) {
      CHECK(out.error == "<no error>");
      CHECK(out.faces == 3);
    } else {
      CHECK(out.error == refused(tree, c.uri, c.why));
      CHECK(!contains(out.error, "requestedBytes"));
      CHECK(!contains(out.error, std::to_string(tree.builder.bin().size() + 600)));
    }
  }
  // Nobody holds the FIFO open: opening it for writing without a reader fails.
  const int fd = ::open((tree.models / "fifo.bin").c_str(), O_WRONLY | O_NONBLOCK);
  CHECK(fd < 0);
  if (fd >= 0) ::close(fd);
}

TEST_CASE("glTF URIs: image URIs are never read (a FIFO, a folder, a missing file, a path outside)") {
  UriTree tree;
  REQUIRE(::mkfifo((tree.models / "fifo.png").c_str(), 0600) == 0);
  fs::create_directories(tree.models / "folder.png");
  const json images = json::array({{{"uri", "fifo.png"}},
                                   {{"uri", "folder.png"}},
                                   {{"uri", "missing.png"}},
                                   {{"uri", "../../../../etc/passwd"}},
                                   {{"uri", "/dev/zero"}}});
  const Outcome out = import_guarded(tree.write("square.bin", images), {}, {tree.models / "fifo.png"});
  CHECK(out.error == "<no error>");
  CHECK(out.faces == 3);
  for (const std::string& w : out.warnings) {
    CAPTURE(w);
    CHECK(!contains(w, "File not found"));
    CHECK(!contains(w, "image"));
  }
  const int fd = ::open((tree.models / "fifo.png").c_str(), O_WRONLY | O_NONBLOCK);
  CHECK(fd < 0);  // ENXIO: the importer never opened it
  if (fd >= 0) ::close(fd);
}

TEST_CASE("glTF URIs: ImportOptions::resource_root widens the folder; from memory it is where URIs resolve") {
  UriTree tree;
  const std::string path = tree.write("../buffers/square.bin");
  CHECK(import_guarded(path).error ==
        refused(tree, "../buffers/square.bin",
                "leads outside the resource root '" + tree.models.string() + "'"));
  lrc::offline::ImportOptions options;
  options.resource_root = tree.root.string();
  CHECK(import_guarded(path, options).error == "<no error>");
  CHECK(import_guarded(path, options).faces == 3);
  // Still no way out of the wider root.
  CHECK(contains(
      import_guarded(tree.write("../../etc/passwd"), options).error,
      "buffer 0 URI '../../etc/passwd': leads outside the resource root '" + tree.root.string() + "'"));
  options.resource_root = (tree.root / "nothere").string();
  CHECK(contains(import_guarded(path, options).error,
                 "resource root '" + options.resource_root + "' is not an existing folder"));

  // From memory, with a resource root: URIs resolve inside it, and stay inside it.
  options.resource_root = tree.models.string();
  const std::string doc = tree.document("square.bin");
  CHECK(lrc::offline::import_mesh_memory(doc.data(), doc.size(), MeshFormat::gltf, "mem.gltf", options)
            .mesh.faces.size() == 3);
  CHECK(
      contains(import_error_with(tree.document("../secret.bin"), MeshFormat::gltf, "mem.gltf", options),
               "mem.gltf: cannot read glTF: buffer 0 URI '../secret.bin': leads outside the resource root"));
}

TEST_CASE("glTF URIs: lrc-bake --resource-root") {
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  REQUIRE(lrc::test::file_exists(bake));
  UriTree tree;
  lrc::test::TempDir scratch;
  const std::string path = tree.write("../buffers/square.bin");
  auto run = lrc::test::run_tool(bake, scratch, "--inspect " + lrc::test::quote(path));
  CHECK(run.code == 1);
  CHECK(contains(run.err, "buffer 0 URI '../buffers/square.bin': leads outside the resource root"));
  run = lrc::test::run_tool(
      bake, scratch,
      "--inspect " + lrc::test::quote(path) + " --resource-root " + lrc::test::quote(tree.root.string()));
  CHECK_MESSAGE(contains(run.out, ": 5 vertices (5 used), 3 faces"), run.out << run.err);
  run = lrc::test::run_tool(bake, scratch, "--help");
  CHECK(contains(run.out, "--resource-root DIR"));
}

TEST_CASE(
    "glTF import: NORMAL, TEXCOORD_0/1 and TANGENT per render vertex; a split normal is its own group") {
  GltfBuilder b;
  // A square as two triangles; vertices 2 and 4 share a position but not a normal (a hard edge).
  const int positions = b.positions({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 1, 0}});
  const int normals = b.positions({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}});
  const std::vector<float> uv0 = {0, 0, 1, 0, 1, 1, 0, 1, 0.5f, 0.5f}, uv1 = {0, 0, 2, 0, 2, 2, 0, 2, 1, 1};
  const std::vector<float> tangents = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, -1, 1, 0, 0, 1, 1, 0, 0, 1};
  const auto bytes = [](const std::vector<float>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4);
  };
  const int t0 = b.accessor(b.view(bytes(uv0)), 5126, 5, "VEC2");
  const int t1 = b.accessor(b.view(bytes(uv1)), 5126, 5, "VEC2");
  const int tan = b.accessor(b.view(bytes(tangents)), 5126, 5, "VEC4");
  const int indices = b.indices(std::vector<uint16_t>{0, 1, 2, 0, 4, 3});
  b.mesh(json::array({{{"attributes",
                        {{"POSITION", positions},
                         {"NORMAL", normals},
                         {"TEXCOORD_0", t0},
                         {"TEXCOORD_1", t1},
                         {"TANGENT", tan}}},
                       {"indices", indices}}}));
  const auto imported = import_string(b.gltf(), MeshFormat::gltf, "t.gltf");
  CHECK(imported.render.render_to_vertex ==
        std::vector<uint32_t>{0, 1, 2, 3, 2});  // indexed as stored: NORMAL present
  REQUIRE(imported.attributes.uv_sets.size() == 2);
  CHECK(imported.attributes.uv_sets[0][4] == Eigen::Vector2f(0.5f, 0.5f));
  CHECK(imported.attributes.uv_sets[1][2] == Eigen::Vector2f(2, 2));
  REQUIRE(imported.attributes.tangents.size() == 5);
  CHECK(imported.attributes.tangents[2].w() == -1.0f);
  const auto& g = imported.attributes.normal_groups;
  REQUIRE(g.size() == 5);
  CHECK(g[2] != g[4]);  // one welded vertex, two authored normals
  CHECK(std::set<uint32_t>(g.begin(), g.end()).size() == 5);
}
