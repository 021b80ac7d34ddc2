// A PLY header line without a keyword (Wuson.ply in assimp's test
// models has a comment written without `comment`) is read past with a warning naming
// the line, as assimp does, instead of refusing the file.
#include "lrc/offline/import.hpp"

#include <doctest/doctest.h>

#include <string>

TEST_CASE("PLY import: a header line with no PLY keyword is ignored with a warning naming its line") {
  const std::string ply =
      "ply\nformat ascii 1.0\nCreated by some exporter 1.2\nelement vertex 3\nproperty float x\nproperty "
      "float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const lrc::offline::ImportedMesh m =
      lrc::offline::import_mesh_memory(ply.data(), ply.size(), lrc::offline::MeshFormat::ply, "w.ply");
  CHECK(m.mesh.positions.size() == 3);
  CHECK(m.mesh.faces.size() == 1);
  REQUIRE(m.warnings.size() == 1);
  CHECK(m.warnings[0] ==
        "w.ply: line 3: header line 'Created by some exporter 1.2' starts with no PLY keyword (a comment "
        "without 'comment'?): ignored");
  // The keywords keep their checks: a property before any element is still refused.
  const std::string bad = "ply\nformat ascii 1.0\nproperty float x\nelement vertex 0\nend_header\n";
  CHECK_THROWS_WITH_AS(
      lrc::offline::import_mesh_memory(bad.data(), bad.size(), lrc::offline::MeshFormat::ply, "b.ply"),
      doctest::Contains("property before any element"), lrc::offline::Error);
}
