// OFF import: header variants, polygons, and every error a hand-edited OFF can have.
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>

using lrc::offline::Face;
using lrc::offline::MeshFormat;
using lrc::test::contains;
using lrc::test::import_error;
using lrc::test::import_string;

TEST_CASE("OFF import: tetrahedron with comments, exact values, identity render map") {
  const auto imported = import_string(
      "OFF\n# a comment\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 0.125\n\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
      MeshFormat::off);
  REQUIRE(imported.mesh.positions.size() == 4);
  CHECK(imported.mesh.positions[3] == Eigen::Vector3d(0, 0, 0.125));
  REQUIRE(imported.mesh.faces.size() == 4);
  CHECK(imported.mesh.faces[0] == Face{0, 2, 1});
  CHECK(imported.mesh.faces[3] == Face{1, 2, 3});
  CHECK(imported.render.render_to_vertex == std::vector<uint32_t>{0, 1, 2, 3});
  CHECK(imported.render.faces == imported.mesh.faces);
  CHECK(imported.warnings.empty());
}

TEST_CASE("OFF import: counts on the OFF line, COFF colours, quads, no header keyword") {
  auto imported =
      import_string("OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n", MeshFormat::off);
  REQUIRE(imported.mesh.faces.size() == 2);
  CHECK(imported.mesh.faces[0] == Face{0, 1, 2});
  CHECK(imported.mesh.faces[1] == Face{0, 2, 3});
  REQUIRE(imported.warnings.size() == 1);
  CHECK(contains(imported.warnings[0], "1 polygon with more than 3 corners"));

  imported =
      import_string("COFF\n3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n", MeshFormat::off);
  CHECK(imported.mesh.positions[1] == Eigen::Vector3d(1, 0, 0));

  imported = import_string("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::off);
  CHECK(imported.mesh.faces.size() == 1);
}

TEST_CASE("OFF import errors: counts that lie, bad indices, bad numbers, empty meshes") {
  const std::string header = "OFF\n3 1 0\n";
  std::string msg = import_error("OFF\n100 1 0\n0 0 0\n1 0 0\n", MeshFormat::off, "m.off");
  CHECK(
      contains(msg, "m.off: unexpected end of file: the header (line 2) says 100 vertices, the file has 2"));

  msg =
      import_error("OFF\n4000000000 1 0\n0 0 0\n", MeshFormat::off, "m.off");  // must not try to allocate it
  CHECK(contains(msg, "says 4000000000 vertices, the file has 1"));

  msg = import_error("OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "says 5 faces, the file has 1"));

  msg = import_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:6: face index 3 out of range (file has 3 vertices)"));

  msg = import_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:6: face index -1 out of range"));

  msg = import_error(header + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:4: vertex 1 has a non-finite coordinate"));

  msg = import_error(header + "0 0 0\n1 0 1.0.0\n0 1 0\n3 0 1 2\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:4: malformed number '1.0.0'"));

  msg = import_error(header + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:4: vertex 1 needs 3 coordinates"));

  msg = import_error(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:6: face 0 lists 2 of its 3 vertex indices"));

  msg = import_error(header + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "face 0 has 2 vertices"));

  msg = import_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:2: no faces"));

  msg = import_error("OFF\nthree 1 0\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off:2: malformed vertex count 'three'"));

  msg = import_error("OFF\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "file ends before the vertex and face counts"));

  msg = import_error("", MeshFormat::off, "m.off");
  CHECK(contains(msg, "m.off: empty file"));

  msg = import_error("4OFF\n1 1 0\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "not 3-dimensional"));

  msg = import_error("OFF BINARY\n", MeshFormat::off, "m.off");
  CHECK(contains(msg, "binary OFF is not supported"));
}
