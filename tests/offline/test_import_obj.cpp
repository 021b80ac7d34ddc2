// OBJ import: every face-corner syntax, negative indices, seams, polygons, errors.
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>

using lrc::offline::Face;
using lrc::offline::MeshFormat;
using lrc::test::contains;
using lrc::test::import_error;
using lrc::test::import_string;

namespace {

const char* const square_vertices =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n";

}  // namespace

TEST_CASE("OBJ import: plain faces keep the file's vertex order and exact values") {
  const auto imported = import_string(std::string("# comment\n") + square_vertices +
                                          "v 0.1 -2.5e-3 +7\n"
                                          "f 1 2 3\n"
                                          "f 1 3 4\n",
                                      MeshFormat::obj);
  REQUIRE(imported.mesh.positions.size() == 5);
  CHECK(imported.mesh.positions[4] == Eigen::Vector3d(0.1, -2.5e-3, 7));
  REQUIRE(imported.mesh.faces.size() == 2);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
  // No seams: render vertex i is vertex i, unreferenced vertex 4 included.
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 3, 4});
  CHECK(imported.render.faces == imported.mesh.faces);
  CHECK(imported.warnings.empty());
}

TEST_CASE("OBJ import: v/vt, v//vn and v/vt/vn corners, CRLF, groups and materials") {
  const auto imported = import_string(
      "mtllib a.mtl\r\no square\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvt 0 1\r\nvn 0 0 1\r\n"
      "g top\r\nusemtl red\r\ns 1\r\n"
      "f 1/1 2/2 3/3\r\nf 1//1 3//1 4//1 # trailing comment\r\nf 1/1/1 3/3/1 4/4/1\r\n",
      MeshFormat::obj);
  REQUIRE(imported.mesh.faces.size() == 3);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
  CHECK(imported.mesh.faces[2] == Face{0, 2, 3});
  // 1/1, 1//1 and 1/1/1 are different corners: vertex 0 has a seam.
  CHECK(imported.render.render_to_vertex.size() > 4);
}

TEST_CASE("OBJ import: negative indices are relative to the vertices defined so far") {
  const auto imported =
      import_string(std::string(square_vertices) + "f -4 -3 -2\nv 5 5 5\nf -5 -3 -1\n", MeshFormat::obj);
  REQUIRE(imported.mesh.faces.size() == 2);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 4});
}

TEST_CASE("OBJ import: seams give render vertices per distinct (v, vt, vn) in first-appearance order") {
  // Two triangles sharing edge 1-3 in v, but vertex 3 has a different vt in each face.
  const auto imported = import_string(std::string(square_vertices) +
                                          "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                          "f 1/1 2/2 3/3\n"
                                          "f 1/1 3/5 4/4\n",
                                      MeshFormat::obj);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 2, 3});
  REQUIRE(imported.render.faces.size() == 2);
  CHECK(imported.render.faces[0] == Face{0, 1, 2});
  CHECK(imported.render.faces[1] == Face{0, 3, 4});
  for (size_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k)
      CHECK(imported.render.render_to_vertex[imported.render.faces[f][k]] == imported.mesh.faces[f][k]);
}

TEST_CASE("OBJ import: quads and pentagons are fan-triangulated with one warning, in file order") {
  const auto imported =
      import_string(std::string(square_vertices) + "v 0.5 2 0\nf 1 2 3 4\nf 4 3 5\nf 1 2 3 5 4\n",
                    MeshFormat::obj, "poly.obj");
  REQUIRE(imported.mesh.faces.size() == 2 + 1 + 3);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
  CHECK(imported.mesh.faces[2] == Face{3, 2, 4});
  CHECK(imported.mesh.faces[3] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[5] == Face{0, 4, 3});
  REQUIRE(imported.warnings.size() == 1);
  CHECK(contains(imported.warnings[0], "2 polygons"));
  CHECK(imported.render.faces == imported.mesh.faces);
}

TEST_CASE("OBJ import: line statements, backslash continuation and unknown keywords") {
  const auto imported =
      import_string(std::string(square_vertices) + "l 1 2\nf 1 2 \\\n 3\ncstype bezier\n", MeshFormat::obj);
  REQUIRE(imported.mesh.faces.size() == 1);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.warnings.size() == 2);
}

TEST_CASE("OBJ import errors name the line and the problem") {
  std::string msg = import_error(std::string(square_vertices) + "f 1 2 57\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5: face index 57 out of range (file has 4 vertices)"));

  msg = import_error(std::string(square_vertices) + "f 0 1 2\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5:"));
  CHECK(contains(msg, "index 0 is invalid"));

  msg = import_error(std::string(square_vertices) + "f -5 1 2\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5:"));
  CHECK(contains(msg, "-5 out of range"));

  // The most negative int64: the range check must not negate it (undefined; UBSan in CI).
  msg = import_error(std::string(square_vertices) + "f -9223372036854775808 1 2\n", MeshFormat::obj,
                     "file.obj");
  CHECK(contains(
      msg, "file.obj:5: face index -9223372036854775808 out of range (only 4 defined before this line)"));

  msg = import_error("v 0 0 0\nv 1 0 0\nv 1 nan 0\nf 1 2 3\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:3: vertex 2 has a non-finite coordinate"));

  msg = import_error("v 0 0 0\nv 1 0 0\nv 1 inf 0\nf 1 2 3\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "vertex 2 has a non-finite coordinate"));

  msg = import_error("v 0 0 0\nv 1 0x 0\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:2: malformed number '0x'"));

  msg = import_error("v 0 0\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:1: vertex needs 3 numbers"));

  msg = import_error(square_vertices, MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj: no faces"));

  msg = import_error("", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "no faces"));

  msg = import_error(std::string(square_vertices) + "f 1 2\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5: face has 2 vertices"));

  msg = import_error(std::string(square_vertices) + "f 1 2 a\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5: malformed face index 'a'"));

  msg = import_error(std::string(square_vertices) + "vt 0 0\nf 1/1 2/2 3/1\n", MeshFormat::obj, "file.obj");
  CHECK(
      contains(msg, "file.obj:6: texture coordinate index 2 out of range (file has 1 texture coordinates)"));

  msg = import_error(std::string(square_vertices) + "f 1//1 2//1 3//1\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "file.obj:5: normal index 1 out of range (file has 0 normals)"));

  msg = import_error(std::string(square_vertices) + "f 1/ 2 3\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "malformed face corner '1/'"));

  msg = import_error(std::string(square_vertices) + "f 1/1/1/1 2 3\n", MeshFormat::obj, "file.obj");
  CHECK(contains(msg, "malformed face corner"));
}
