// PLY import: ASCII and binary bodies, property order and types, extra elements, errors.
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <utility>

using lrc::offline::Face;
using lrc::offline::MeshFormat;
using lrc::test::contains;
using lrc::test::import_error;
using lrc::test::import_string;

namespace {

// Appends `value` in little-endian (the host's order here) or big-endian byte order.
template <class T>
void put(std::string& out, T value, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

// A binary square: vertices carry an extra leading int and trailing uchar; double
// coordinates in the order z, x, y; faces have an int list count and a uint flags
// property after the list; an "edge" element sits between vertices and faces.
std::string binary_square(bool big_endian, size_t vertices_written = 4) {
  std::string ply =
      std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\ncomment made by the test\n"
      "element vertex 4\nproperty int id\nproperty double z\nproperty double x\nproperty float y\n"
      "property uchar red\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
      "element face 2\nproperty list int uint vertex_index\nproperty uint flags\nend_header\n";
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (size_t v = 0; v < vertices_written; ++v) {
    put<int32_t>(ply, static_cast<int32_t>(v), big_endian);
    put<double>(ply, 0.5 * static_cast<double>(v), big_endian);
    put<double>(ply, xy[v][0] + 0.1, big_endian);
    put<float>(ply, static_cast<float>(xy[v][1]), big_endian);
    put<uint8_t>(ply, 200);
  }
  if (vertices_written < 4) return ply;
  put<int32_t>(ply, 0, big_endian);
  put<int32_t>(ply, 1, big_endian);
  put<int32_t>(ply, 3, big_endian);  // a triangle
  for (uint32_t i : {0u, 1u, 2u}) put<uint32_t>(ply, i, big_endian);
  put<uint32_t>(ply, 7, big_endian);
  put<int32_t>(ply, 3, big_endian);
  for (uint32_t i : {0u, 2u, 3u}) put<uint32_t>(ply, i, big_endian);
  put<uint32_t>(ply, 7, big_endian);
  return ply;
}

const char* const ascii_header =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

}  // namespace

TEST_CASE("PLY import: ASCII with extra vertex properties in any order, quads triangulated") {
  const auto imported = import_string(
      "ply\r\nformat ascii 1.0\r\ncomment x\r\nobj_info y\r\n"
      "element vertex 4\r\nproperty float confidence\r\nproperty double y\r\nproperty int x\r\nproperty "
      "float z\r\n"
      "property uchar intensity\r\n"
      "element face 2\r\nproperty uchar flags\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "0.9 0.25 1 -3 255\r\n0.9 0 2 0 255\r\n0.9 1 3 0 255\r\n0.9 1e-3 4 1.5 255\r\n"
      "0 3 0 1 2\r\n1 4 0 1 2 3\r\n",
      MeshFormat::ply, "a.ply");
  REQUIRE(imported.mesh.positions.size() == 4);
  CHECK(imported.mesh.positions[0] == Eigen::Vector3d(1, 0.25, -3));
  CHECK(imported.mesh.positions[3] == Eigen::Vector3d(4, 1e-3, static_cast<double>(1.5f)));
  REQUIRE(imported.mesh.faces.size() == 3);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[2] == Face{0, 2, 3});
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 3});
  REQUIRE(imported.warnings.size() == 1);
  CHECK(contains(imported.warnings[0], "a.ply: 1 polygon"));
}

TEST_CASE("PLY import: binary little- and big-endian with extra properties and elements") {
  for (bool big_endian : {false, true}) {
    CAPTURE(big_endian);
    const auto imported = import_string(binary_square(big_endian), MeshFormat::ply);
    REQUIRE(imported.mesh.positions.size() == 4);
    CHECK(imported.mesh.positions[0] == Eigen::Vector3d(0.1, 0, 0));
    CHECK(imported.mesh.positions[2] == Eigen::Vector3d(1.1, 1, 1.0));
    CHECK(imported.mesh.positions[3] == Eigen::Vector3d(0.1, 1, 1.5));
    REQUIRE(imported.mesh.faces.size() == 2);
    CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
    CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
    CHECK(imported.warnings.empty());
  }
}

TEST_CASE("PLY import: every scalar type as coordinates and index lists") {
  for (const char* type :
       {"char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint16", "float64"}) {
    CAPTURE(type);
    const std::string t(type);
    const auto imported =
        import_string("ply\nformat ascii 1.0\nelement vertex 3\nproperty " + t + " x\nproperty " + t +
                          " y\nproperty " + t + " z\nelement face 1\nproperty list uchar " + t +
                          " vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                      MeshFormat::ply);
    CHECK(imported.mesh.positions[1] == Eigen::Vector3d(1, 0, 0));
    CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  }
}

TEST_CASE("PLY import errors: binary truncation names the byte and the element") {
  // Header, then 2 of the 4 vertices (25 bytes each), then the file ends.
  const std::string full = binary_square(false);
  const std::string header = full.substr(0, full.find("end_header\n") + 11);
  const std::string truncated = binary_square(false, 2);
  std::string msg = import_error(truncated, MeshFormat::ply, "b.ply");
  CHECK(contains(msg, "b.ply: byte " + std::to_string(header.size() + 2 * 25) +
                          ": truncated binary vertex data (vertex 2 of 4)"));

  // Cut inside the face data.
  msg = import_error(full.substr(0, full.size() - 6), MeshFormat::ply, "b.ply");
  CHECK(contains(msg, "truncated binary face data (face 1 of 2)"));

  // A face index past the vertex count.
  std::string bad = full;
  bad[bad.size() - 8] = 9;  // last index of face 1 (little-endian low byte)
  msg = import_error(bad, MeshFormat::ply, "b.ply");
  CHECK(contains(msg, "b.ply: byte " + std::to_string(full.size() - 8) +
                          ": face 1 index 9 out of range (file has 4 vertices)"));

  // A NaN coordinate.
  bad = full;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&bad[header.size() + 25 + 4], &nan, sizeof nan);
  msg = import_error(bad, MeshFormat::ply, "b.ply");
  CHECK(contains(msg, "vertex 1 has a non-finite coordinate"));
}

TEST_CASE("PLY import errors: ASCII counts that lie, indices, numbers, headers") {
  std::string msg = import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply: unexpected end of file in vertex 2 of 3"));

  msg = import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 0\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "unexpected end of file in face 0 of 1"));

  msg = import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:13: face 0 index 3 out of range (file has 3 vertices)"));

  msg = import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:13: face 0 index -1 out of range"));

  msg =
      import_error(std::string(ascii_header) + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:11: malformed number 'zero'"));

  msg =
      import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:12: vertex 2 has a non-finite coordinate"));

  msg =
      import_error(std::string(ascii_header) + "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:11: vertex 1 has 4 values, the header describes 3"));

  msg = import_error(std::string(ascii_header) + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:11: vertex 1 has too few values"));

  msg = import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "face 0 has 2 vertices"));

  msg =
      import_error(std::string(ascii_header) + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:13: malformed integer '1.5'"));

  msg = import_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
      MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply: no faces"));

  msg = import_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nend_header\n",
      MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "no face element"));

  msg = import_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
      MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "lacks an x, y or z property"));

  msg = import_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int indices\nend_header\n",
      MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "no vertex_indices (or vertex_index) list"));

  msg = import_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\n", MeshFormat::ply,
                     "a.ply");
  CHECK(contains(msg, "a.ply:4: unknown property type"));

  msg = import_error("ply\nformat ascii 1.0\nelement vertex 3\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "no end_header"));

  msg = import_error("ply\nformat binary_middle_endian 1.0\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:2: unknown PLY format"));

  msg = import_error("ply\nelement vertex many\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "a.ply:2: malformed element count 'many'"));

  msg = import_error("OFF\n", MeshFormat::ply, "a.ply");
  CHECK(contains(msg, "not a PLY file"));
}

TEST_CASE("PLY import: a float index list is range-checked before it is converted (fuzz_import_ply UBSan)") {
  // Found by fuzz_import_ply in CI: a float index of 7.68e31 was converted to int64 for
  // the error message, which is undefined. Each bad index is named as the file holds it.
  const std::pair<double, const char*> cases[] = {
      {7.68184e31, "index 7.68184e+31 out of range"},
      {std::numeric_limits<double>::quiet_NaN(), "index nan out of range"},
      {-std::numeric_limits<double>::infinity(), "index -inf out of range"},
      {2.5, "index 2.5 out of range"},
      {-1.0, "index -1 out of range"},
      {3.0, "index 3 out of range (file has 3 vertices)"},
  };
  for (const auto& [index, expected] : cases) {
    CAPTURE(index);
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
        "y\nproperty float z\n"
        "element face 1\nproperty list uchar double vertex_indices\nend_header\n";
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put<float>(ply, v);
    put<uint8_t>(ply, 3);
    for (double i : {0.0, 1.0, index}) put<double>(ply, i);
    const std::string msg = import_error(ply, MeshFormat::ply, "f.ply");
    CHECK(contains(msg, std::string("face 0 ") + expected));
  }
  // Integral float indices in range are accepted.
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1.0 "
      "2e0\n";
  const auto imported = import_string(ply, MeshFormat::ply);
  REQUIRE(imported.mesh.faces.size() == 1);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
}

TEST_CASE(
    "PLY import: an element without properties is skipped whatever its count (fuzz_import_ply timeout)" *
    doctest::timeout(2.0)) {
  // Found by fuzz_import_ply in CI: a binary element with no properties and a count of
  // 4,000,000,188 took 11 s to walk, item by item, through nothing.
  for (const char* format : {"binary_little_endian", "ascii"}) {
    CAPTURE(format);
    std::string ply = std::string("ply\nformat ") + format +
                      " 1.0\nelement nothing 4000000188\nelement vertex 3\nproperty float x\nproperty float "
                      "y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    if (std::string(format) == "ascii") {
      ply += "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    } else {
      for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put<float>(ply, v);
      put<uint8_t>(ply, 3);
      for (int32_t i : {0, 1, 2}) put<int32_t>(ply, i);
    }
    const auto imported = import_string(ply, MeshFormat::ply);
    CHECK(imported.mesh.positions.size() == 3);
    REQUIRE(imported.mesh.faces.size() == 1);
    CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  }
}
