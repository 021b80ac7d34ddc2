// demo/material.cpp through crafted glTFs: hostile inputs (a BIN chunk overrun,
// byteLength 0, buffer URIs outside the folder, image files at /etc/shadow vs
// missing, a FIFO image, a 16384 x 16384 PNG, BMP/GIF images), the textures it does
// draw, compared with the pixels that were encoded, and a character over several
// meshes mapped mesh by mesh, and the one mesh an asset was baked from (--mesh N)
// found from its rest positions.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "lrc/offline/import.hpp"
#include "material.h"

#include <stb/stb_image_write.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using Bytes = std::vector<unsigned char>;

void append(Bytes& out, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  out.insert(out.end(), p, p + size);
}
void append_u32(Bytes& out, uint32_t v) { append(out, &v, 4); }

// One triangle (3 float positions) in buffer 0 bytes [0, 36), then `image` bytes.
Bytes triangle_positions() {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  Bytes out;
  append(out, p, sizeof p);
  return out;
}

// The glTF JSON: mesh 0 with material 0 whose baseColorTexture is texture 0 of
// image 0; `image_json` is that image's object; `buffer_json` buffer 0's.
std::string document(const std::string& image_json, const std::string& buffer_json, size_t image_length) {
  return R"({"asset":{"version":"2.0"},"buffers":[)" + buffer_json +
         R"(],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":)" +
         std::to_string(image_length) +
         R"(}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],)"
         R"("materials":[{"name":"skin","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,1],"baseColorTexture":{"index":0}}}],)"
         R"("textures":[{"source":0}],"images":[)" +
         image_json + "]}";
}

// A GLB of `json` (space-padded) and the BIN chunk `bin` (4-byte aligned).
std::string glb_container(std::string json, const Bytes& bin) {
  while (json.size() % 4) json += ' ';
  Bytes out;
  append(out, "glTF", 4);
  append_u32(out, 2);
  append_u32(out, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  append_u32(out, uint32_t(json.size()));
  append(out, "JSON", 4);
  append(out, json.data(), json.size());
  append_u32(out, uint32_t(bin.size()));
  append(out, "BIN\0", 4);
  append(out, bin.data(), bin.size());
  return std::string(out.begin(), out.end());
}

// A GLB: the JSON chunk and buffer 0 = positions + `image`.
std::string glb_with_image(const Bytes& image,
                           const std::string& image_json = R"({"bufferView":1,"mimeType":"image/png"})") {
  Bytes bin = triangle_positions();
  append(bin, image.data(), image.size());
  const size_t image_length = image.size();
  while (bin.size() % 4) bin.push_back(0);
  return glb_container(
      document(image_json, R"({"byteLength":)" + std::to_string(bin.size()) + "}", image_length), bin);
}

std::string base64(const Bytes& in) {
  static const char* const digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t n = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                       (i + 2 < in.size() ? in[i + 2] : 0);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < in.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? digits[n & 63] : '=';
  }
  return out;
}

// A .gltf whose buffer is a data: URI (positions only) and whose image is `image_json`.
std::string gltf_text(const std::string& image_json, const std::string& buffer_uri = std::string()) {
  const Bytes bin = triangle_positions();
  const std::string uri =
      buffer_uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : buffer_uri;
  return document(image_json, R"({"byteLength":36,"uri":")" + uri + R"("})", 0);
}

void write_to(void* context, void* data, int size) {
  append(*static_cast<Bytes*>(context), data, size_t(size));
}

// 3 x 2 RGBA pixels, all different, and their PNG (stb_image_write).
const unsigned char kPixels[3 * 2 * 4] = {255, 0,  0,  255, 0,  255, 0,  255, 0,  0,   255, 255,
                                          10,  20, 30, 40,  50, 60,  70, 80,  90, 100, 110, 120};
Bytes png_of_pixels() {
  Bytes out;
  REQUIRE(stbi_write_png_to_func(write_to, &out, 3, 2, 4, kPixels, 3 * 4));
  return out;
}

// A PNG signature and an IHDR declaring width x height (8-bit RGBA), no pixel data.
Bytes png_header(uint32_t width, uint32_t height) {
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(uint8_t(v >> shift));
  for (unsigned char c : {8, 6, 0, 0, 0}) out.push_back(c);
  for (int k = 0; k < 4; ++k) out.push_back(0);  // CRC (stb_image does not check it)
  out.resize(out.size() + 1000, 0);
  return out;
}

// A character split over three meshes on one skin, as lrc-bake bakes it (mesh 0 and
// every mesh bound to its skin): a strip of 5 x 2 vertices per mesh (x = 0..4, rows
// s = 1.5 m + 0, 1 for mesh m at (x, 0.3 s, -s): a ramp facing up, which the demo's
// light reaches; UVs x/4, 0 or 1) weighted to joint "root" (x <= 1),
// "tip" (x >= 3; the joint at x = 2) and half on each at x = 2, in meshes "body"
// (material "body": texture 0 of image 0), "balls" (material "balls": texture 1,
// also of image 0) and "eyes" (material "eyes": a dark factor, no texture), each
// drawn by its own node on skin 0. `eyes_on_balls`: the eyes' strip lies where the
// balls' does (mesh 2 reads mesh 1's positions).
std::string three_mesh_character(bool eyes_on_balls = false) {
  Bytes bin;
  for (int m = 0; m < 3; ++m)  // buffer view 0: positions, 120 bytes a mesh
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 5; ++x) {
        const float row = 1.5f * float(m) + float(y);
        const float p[3] = {float(x), 0.3f * row, -row};
        append(bin, p, sizeof p);
      }
  for (int y = 0; y < 2; ++y)  // 1: UVs
    for (int x = 0; x < 5; ++x) {
      const float uv[2] = {float(x) / 4.0f, float(y)};
      append(bin, uv, sizeof uv);
    }
  for (int k = 0; k < 10; ++k) {  // 2: joints
    const uint8_t joints[4] = {0, 1, 0, 0};
    append(bin, joints, sizeof joints);
  }
  for (int y = 0; y < 2; ++y)  // 3: weights
    for (int x = 0; x < 5; ++x) {
      const float tip = x <= 1 ? 0.0f : x == 2 ? 0.5f : 1.0f;
      const float w[4] = {1.0f - tip, tip, 0.0f, 0.0f};
      append(bin, w, sizeof w);
    }
  for (uint16_t i = 0; i < 4; ++i) {  // 4: 8 triangles
    const uint16_t f[6] = {i, uint16_t(i + 1), uint16_t(i + 6), i, uint16_t(i + 6), uint16_t(i + 5)};
    append(bin, f, sizeof f);
  }
  float ibm[32] = {};  // 5: inverse bind matrices, column-major
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 4; ++i) ibm[16 * k + 5 * i] = 1.0f;
  ibm[16 + 12] = -2.0f;  // tip's: the joint sits at x = 2
  append(bin, ibm, sizeof ibm);
  const size_t view_bytes[6] = {360, 80, 40, 160, 48, 128};
  const Bytes png = png_of_pixels();  // 6: the image
  const size_t image_offset = bin.size();
  append(bin, png.data(), png.size());
  while (bin.size() % 4) bin.push_back(0);

  std::string json = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":)" + std::to_string(bin.size()) +
                     R"(}],"bufferViews":[)";
  size_t offset = 0;
  for (size_t v = 0; v < 6; offset += view_bytes[v++])
    json += R"({"buffer":0,"byteOffset":)" + std::to_string(offset) + R"(,"byteLength":)" +
            std::to_string(view_bytes[v]) + "},";
  json += R"({"buffer":0,"byteOffset":)" + std::to_string(image_offset) + R"(,"byteLength":)" +
          std::to_string(png.size()) + "}],";
  json += R"("accessors":[{"bufferView":1,"componentType":5126,"count":10,"type":"VEC2"},)"
          R"({"bufferView":2,"componentType":5121,"count":10,"type":"VEC4"},)"
          R"({"bufferView":3,"componentType":5126,"count":10,"type":"VEC4"},)"
          R"({"bufferView":4,"componentType":5123,"count":24,"type":"SCALAR"},)"
          R"({"bufferView":5,"componentType":5126,"count":2,"type":"MAT4"})";
  for (int m = 0; m < 3; ++m)  // accessors 5, 6, 7: mesh m's positions
    json += R"(,{"bufferView":0,"byteOffset":)" + std::to_string(120 * m) +
            R"(,"componentType":5126,"count":10,"type":"VEC3","min":[0,)" + std::to_string(0.45 * m) + "," +
            std::to_string(-1.5 * m - 1) + R"(],"max":[4,)" + std::to_string(0.45 * m + 0.3) + "," +
            std::to_string(-1.5 * m) + "]}";
  json += R"(],"meshes":[)";
  const char* const names[3] = {"body", "balls", "eyes"};
  for (int m = 0; m < 3; ++m)
    json += std::string(m ? "," : "") + R"({"name":")" + names[m] +
            R"(","primitives":[{"attributes":{"POSITION":)" +
            std::to_string(eyes_on_balls && m == 2 ? 6 : 5 + m) +
            R"(,"TEXCOORD_0":0,"JOINTS_0":1,"WEIGHTS_0":2},"indices":3,"material":)" + std::to_string(m) +
            "}]}";
  json +=
      R"(],"nodes":[{"name":"root","children":[1]},{"name":"tip","translation":[2,0,0]},)"
      R"({"name":"body","mesh":0,"skin":0},{"name":"balls","mesh":1,"skin":0},{"name":"eyes","mesh":2,"skin":0}],)"
      R"("skins":[{"joints":[0,1],"inverseBindMatrices":4}],"scenes":[{"nodes":[0,2,3,4]}],"scene":0,)"
      R"("materials":[{"name":"body","pbrMetallicRoughness":{"baseColorTexture":{"index":0}}},)"
      R"({"name":"balls","pbrMetallicRoughness":{"baseColorTexture":{"index":1}}},)"
      R"({"name":"eyes","pbrMetallicRoughness":{"baseColorFactor":[0.1,0.1,0.1,1]}}],)"
      R"("textures":[{"source":0},{"source":0}],"images":[{"bufferView":6,"mimeType":"image/png"}]})";
  return glb_container(json, bin);
}

std::string joined(const BaseColor& m) {
  std::string out;
  for (const std::string& w : m.warnings) out += w + "\n";
  return out;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char name[] = "/tmp/lrc-material-XXXXXX";
    REQUIRE(::mkdtemp(name) != nullptr);
    path = name;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path p = path / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
};

}  // namespace

TEST_CASE("demo material: a PNG in the GLB's buffer view decodes to exactly its pixels") {
  BaseColor m;
  std::string error;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb_with_image(png_of_pixels()), true, "t.glb", m, error),
                  error);
  CHECK(m.warnings.empty());
  CHECK(m.width == 3);
  CHECK(m.height == 2);
  REQUIRE(m.rgba.size() == sizeof kPixels);
  CHECK(std::memcmp(m.rgba.data(), kPixels, sizeof kPixels) == 0);
  CHECK(m.factor == glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  CHECK(m.source_vertex_count == 3);
}

TEST_CASE("demo material: a PNG data: URI and a JPEG decode; the MIME type is not trusted") {
  BaseColor m;
  std::string error;
  const std::string image = R"({"uri":"data:image/gif;base64,)" + base64(png_of_pixels()) + R"("})";
  REQUIRE_MESSAGE(load_base_color_from_memory(gltf_text(image), false, "t.gltf", m, error), error);
  CHECK(m.warnings.empty());
  REQUIRE(m.rgba.size() == sizeof kPixels);
  CHECK(std::memcmp(m.rgba.data(), kPixels, sizeof kPixels) == 0);

  std::vector<unsigned char> grey(16 * 8 * 3, 128);
  Bytes jpeg;
  REQUIRE(stbi_write_jpg_to_func(write_to, &jpeg, 16, 8, 3, grey.data(), 90));
  REQUIRE_MESSAGE(load_base_color_from_memory(glb_with_image(jpeg), true, "t.glb", m, error), error);
  CHECK(m.warnings.empty());
  CHECK(m.width == 16);
  CHECK(m.height == 8);
  REQUIRE(m.rgba.size() == 16 * 8 * 4);
  for (size_t k = 0; k < m.rgba.size(); k += 4) CHECK(std::abs(int(m.rgba[k]) - 128) <= 2);
}

TEST_CASE("demo material: a 16384 x 16384 PNG is refused before decoding, untextured") {
  BaseColor m;
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  REQUIRE_MESSAGE(
      load_base_color_from_memory(glb_with_image(png_header(16384, 16384)), true, "big.glb", m, error),
      error);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(seconds < 1.0);
  CHECK(m.width == 0);
  CHECK(m.rgba.empty());
  CHECK(joined(m).find("16384x16384, over the 4096x4096 texture limit") != std::string::npos);
  // One over the limit on one side is refused too; the limit itself is read (and
  // fails only because this PNG has no pixel data).
  REQUIRE(load_base_color_from_memory(glb_with_image(png_header(4097, 16)), true, "wide.glb", m, error));
  CHECK(joined(m).find("4097x16, over") != std::string::npos);
  REQUIRE(load_base_color_from_memory(glb_with_image(png_header(4096, 16)), true, "edge.glb", m, error));
  CHECK(joined(m).find("over the") == std::string::npos);
  CHECK(joined(m).find("cannot be decoded") != std::string::npos);
}

TEST_CASE("demo material: BMP, GIF, TGA and HDR images are refused by signature, whatever the MIME type") {
  for (const std::string& header :
       {std::string("BM\x36\0\0\0\0\0\0\0\x36\0\0\0", 14), std::string("GIF89a\x01\0\x01\0\0\0\0", 13),
        std::string("\0\0\x02\0\0\0\0\0\0\0\0\0\x01\0\x01\0\x20\0", 18), std::string("#?RADIANCE\n")}) {
    CAPTURE(header.substr(0, 3));
    Bytes image(header.begin(), header.end());
    image.resize(64, 0);
    BaseColor m;
    std::string error;
    REQUIRE_MESSAGE(load_base_color_from_memory(glb_with_image(image), true, "t.glb", m, error), error);
    CHECK(m.width == 0);
    CHECK(joined(m).find("neither PNG nor JPEG") != std::string::npos);
  }
}

TEST_CASE(
    "demo material: external image files are never read: /etc/shadow, a missing file and a FIFO answer "
    "alike") {
  TempDir dir;
  REQUIRE(::mkfifo((dir.path / "fifo.png").c_str(), 0600) == 0);
  std::vector<std::string> answers;
  for (const std::string uri : {"/etc/shadow", "missing.png", "fifo.png", "../../../../etc/shadow"}) {
    const std::string path =
        dir.write("t.gltf", gltf_text(R"({"uri":")" + uri + R"(","mimeType":"image/png"})"));
    BaseColor m;
    std::string error;
    REQUIRE_MESSAGE(load_base_color(path, m, error), error);  // returns: the FIFO is never opened
    CHECK(m.width == 0);
    REQUIRE(m.warnings.size() == 1);
    std::string w = m.warnings[0];
    CHECK(w.find("names an external file, which the demo never reads") != std::string::npos);
    w.replace(w.find(uri), uri.size(), "URI");
    answers.push_back(w);
  }
  for (const std::string& a : answers) CHECK(a == answers[0]);
}

TEST_CASE("demo material: buffer URIs outside the glTF's folder are refused without reading them") {
  TempDir dir;
  for (const std::string uri : {"../../../../etc/passwd", "/etc/hostname"}) {
    const std::string path = dir.write(
        "t.gltf", gltf_text(R"({"uri":"data:image/png;base64,)" + base64(png_of_pixels()) + R"("})", uri));
    BaseColor m;
    std::string error;
    CHECK_FALSE(load_base_color(path, m, error));
    CAPTURE(error);
    CHECK(error.find("buffer 0 URI '" + uri + "'") != std::string::npos);
    CHECK(error.find("requestedBytes") == std::string::npos);
    CHECK(error.find("got") == std::string::npos);
  }
}

TEST_CASE("demo material: fuzz_import_gltf's malformed GLB corpus files give a clear error") {
  for (const char* name : {"regression-glb-bin-chunk-overrun.glb", "regression-glb-zero-bytelength.glb"}) {
    const std::string path = std::string(LRC_SOURCE_DIR) + "/fuzz/corpus/fuzz_import_gltf/" + name;
    BaseColor m;
    std::string error;
    CHECK_FALSE(load_base_color(path, m, error));
    CAPTURE(error);
    CHECK(error.rfind("--source " + path + ": ", 0) == 0);
    CHECK(error.find("cannot read glTF") != std::string::npos);
  }
}

TEST_CASE("demo material: a broken material or texture is a warning, drawn untextured") {
  BaseColor m;
  std::string error;
  // An image bufferView past its buffer (byteLength 4000 of a 36-byte buffer).
  const std::string doc = document(R"({"bufferView":1,"mimeType":"image/png"})",
                                   R"({"byteLength":36,"uri":"data:application/octet-stream;base64,)" +
                                       base64(triangle_positions()) + R"("})",
                                   4000);
  REQUIRE(load_base_color_from_memory(doc, false, "t.gltf", m, error));
  CHECK(m.width == 0);
  CHECK(joined(m).find("image 0: its bufferView 1 (offset 36, length 4000) overruns its buffer's 36 bytes") !=
        std::string::npos);
  // A texture index that does not exist.
  std::string missing = gltf_text(R"({"uri":"x.png"})");
  missing.replace(missing.find(R"("baseColorTexture":{"index":0})"), 30, R"("baseColorTexture":{"index":7})");
  REQUIRE_MESSAGE(load_base_color_from_memory(missing, false, "t.gltf", m, error), error);
  CHECK(joined(m).find("baseColorTexture 7 does not exist") != std::string::npos);
  CHECK(m.width == 0);
}

TEST_CASE("demo material: fuzz_gltf_material's seeds each draw their texture") {
  const std::string dir = std::string(LRC_SOURCE_DIR) + "/fuzz/corpus/fuzz_gltf_material/";
  const struct {
    const char* name;
    uint32_t width, height;
    bool repeat_u, repeat_v;
  } seeds[] = {{"material-png-rgba8.glb", 3, 2, true, true},
               {"material-png-rgb16-clamp.glb", 4, 3, false, true},
               {"material-png-grey.gltf", 5, 4, true, true},
               {"material-jpeg.glb", 16, 8, true, true},
               {"material-jpeg-data-uri.gltf", 16, 8, true, true}};
  for (const auto& seed : seeds) {
    CAPTURE(seed.name);
    BaseColor m;
    std::string error;
    REQUIRE_MESSAGE(load_base_color(dir + seed.name, m, error), error);
    CHECK(joined(m).empty());
    CHECK(m.width == seed.width);
    CHECK(m.height == seed.height);
    CHECK(m.repeat_u == seed.repeat_u);
    CHECK(m.repeat_v == seed.repeat_v);
  }
  // The 8-bit RGBA seed's pixels as written (byte (37 x + 11 y + k) mod 256).
  BaseColor m;
  std::string error;
  REQUIRE(load_base_color(dir + "material-png-rgba8.glb", m, error));
  REQUIRE(m.rgba.size() == 3 * 2 * 4);
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 3; ++x)
      for (uint32_t k = 0; k < 4; ++k) CHECK(m.rgba[(y * 3 + x) * 4 + k] == uint8_t(x * 37 + y * 11 + k));
}

TEST_CASE("demo material: a character over three meshes on one skin maps the texture mesh by mesh") {
  const std::string glb = three_mesh_character();
  BaseColor m;
  std::string error;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb, true, "three.glb", m, error), error);
  CHECK(m.width == 3);
  CHECK(m.source_vertex_count == 10);  // mesh 0 alone
  // The character as lrc-bake imports it: 3 meshes, each strip flat-shaded (no
  // NORMAL): 24 render vertices, one per corner of its 8 triangles.
  REQUIRE(m.character_textured.size() == 72);
  for (size_t r = 0; r < 72; ++r) {
    CAPTURE(r);
    CHECK(m.character_textured[r] == (r < 48 ? 1 : 0));  // body and balls sample image 0; eyes do not
  }
  CHECK(joined(m) ==
        "mesh 2 'eyes' primitive 0: material 'eyes' is drawn untextured in material 'body''s base colour\n");
  // LRC_THREE_MESH_GLB: the file for the demo's end-to-end test (bake, then --source).
  if (const char* path = std::getenv("LRC_THREE_MESH_GLB")) std::ofstream(path, std::ios::binary) << glb;
}

// The rest position per render vertex of the file imported as lrc-bake --mesh `mesh`
// imports it (-1: no --mesh): what the asset baked that way holds.
std::vector<float> baked_rest(const std::string& glb, int mesh) {
  lrc::offline::ImportOptions options;
  options.gltf_mesh = mesh;
  const lrc::offline::ImportedMesh imported = lrc::offline::import_mesh_memory(
      glb.data(), glb.size(), lrc::offline::MeshFormat::glb, "three.glb", options);
  std::vector<float> rest;
  for (uint32_t v : imported.render.render_to_vertex)
    for (int c = 0; c < 3; ++c) rest.push_back(float(imported.mesh.positions[v][c]));
  return rest;
}

TEST_CASE("demo material: the import an asset was baked from is found from its rest positions (--mesh N)") {
  const std::string glb = three_mesh_character();
  std::string error;
  BaseColor whole;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb, true, "three.glb", whole, error, baked_rest(glb, -1)),
                  error);
  CHECK(whole.mesh == -1);
  CHECK(whole.character_textured.size() == 72);
  // lrc-bake --mesh 1: the balls alone, in their own material (texture 1 of image 0).
  BaseColor balls;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb, true, "three.glb", balls, error, baked_rest(glb, 1)),
                  error);
  CHECK(balls.mesh == 1);
  CHECK(balls.width == 3);
  CHECK(balls.description.rfind("mesh 1 'balls' alone, material 'balls', baseColorTexture image 0", 0) == 0);
  REQUIRE(balls.character_textured.size() == 24);
  for (uint8_t t : balls.character_textured) CHECK(t == 1);
  CHECK(balls.warnings.empty());
  // lrc-bake --mesh 2: the eyes alone, in their dark factor, no texture.
  BaseColor eyes;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb, true, "three.glb", eyes, error, baked_rest(glb, 2)),
                  error);
  CHECK(eyes.mesh == 2);
  CHECK(eyes.width == 0);
  CHECK(eyes.factor.x == doctest::Approx(0.1));
  CHECK(eyes.character_textured == std::vector<uint8_t>(24, 1));
  // Rest positions no import has: none found (the caller's mesh 0 check decides).
  std::vector<float> moved = baked_rest(glb, 1);
  moved[4] += 0.5f;
  BaseColor none;
  REQUIRE_MESSAGE(load_base_color_from_memory(glb, true, "three.glb", none, error, moved), error);
  CHECK(none.mesh == -2);
  CHECK(none.character_textured.empty());
  CHECK(none.source_vertex_count == 10);
  // Two meshes at the same rest positions in different materials: the asset cannot tell.
  const std::string stacked = three_mesh_character(true);
  BaseColor ambiguous;
  CHECK(!load_base_color_from_memory(stacked, true, "three.glb", ambiguous, error, baked_rest(stacked, 1)));
  CHECK(error ==
        "--source three.glb: mesh 1 'balls' and mesh 2 'eyes' both have the asset's render vertices, "
        "in different materials: the asset does not say which it was baked from");
}
