// Import from files: format from the extension, missing files, write_obj_file round trips.
#include "offline_files.hpp"
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

using lrc::offline::Face;
using lrc::offline::MeshFormat;
using lrc::test::contains;

namespace {

// A fresh directory under the system temp dir, removed when the test ends.
struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("lrc-import-files-" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string error_of_file(const std::string& path) {
  try {
    lrc::offline::import_mesh_file(path);
  } catch (const lrc::offline::Error& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace

TEST_CASE("import: mesh format from the path's extension, case-insensitive") {
  using lrc::offline::mesh_format_from_path;
  CHECK(mesh_format_from_path("a/b.obj") == MeshFormat::obj);
  CHECK(mesh_format_from_path("B.OFF") == MeshFormat::off);
  CHECK(mesh_format_from_path("x.Ply") == MeshFormat::ply);
  CHECK(mesh_format_from_path("x.gltf") == MeshFormat::gltf);
  CHECK(mesh_format_from_path("dir.v2/x.glb") == MeshFormat::glb);
  CHECK_THROWS_WITH_AS(mesh_format_from_path("x.stl"), doctest::Contains("unknown mesh format '.stl'"),
                       lrc::offline::Error);
  CHECK_THROWS_WITH_AS(mesh_format_from_path("dir.v2/mesh"), doctest::Contains("no file extension"),
                       lrc::offline::Error);
}

TEST_CASE("import: files are read whole; missing files and unknown formats are errors") {
  TempDir dir;
  std::ofstream(dir.file("t.off")) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto imported = lrc::offline::import_mesh_file(dir.file("t.off"));
  CHECK(imported.mesh.faces == std::vector<Face>{{0, 1, 2}});

  std::ofstream(dir.file("bad.off")) << "OFF\n3 1 0\n0 0 0\n";
  CHECK(contains(error_of_file(dir.file("bad.off")), dir.file("bad.off") + ": unexpected end of file"));
  CHECK(contains(error_of_file(dir.file("none.obj")), dir.file("none.obj") + ": cannot open"));
  CHECK(contains(error_of_file(dir.file("t.stl")), "unknown mesh format"));
}

TEST_CASE("import: write_obj_file round-trips exact doubles and leaves no temp file") {
  TempDir dir;
  const std::vector<Eigen::Vector3d> positions = {{0.1, 1.0 / 3.0, -2e-300}, {1, 0, 0}, {0, 1, 1e300}};
  const std::vector<Face> faces = {{0, 1, 2}, {2, 1, 0}};
  const std::string path = dir.file("out.obj");
  lrc::tools::write_obj_file(path, positions, faces);
  const auto imported = lrc::offline::import_mesh_file(path);
  CHECK(imported.mesh.positions == positions);  // %.17g is exact for doubles
  CHECK(imported.mesh.faces == faces);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path)) files += entry.is_regular_file();
  CHECK(files == 1);

  // Overwrites in place.
  lrc::tools::write_obj_file(path, positions, {{0, 1, 2}});
  CHECK(lrc::offline::import_mesh_file(path).mesh.faces.size() == 1);
}

TEST_CASE("import: write_obj_file refuses bad input and reports unwritable paths") {
  TempDir dir;
  const std::vector<Eigen::Vector3d> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  CHECK_THROWS_WITH_AS(lrc::tools::write_obj_file(dir.file("a.obj"), positions, {{0, 1, 3}}),
                       doctest::Contains("face 0 index 3 out of range"), lrc::offline::Error);
  CHECK_THROWS_WITH_AS(lrc::tools::write_obj_file(dir.file("a.obj"),
                                                  {{0, 0, 0}, {1, 0, std::nan("")}, {0, 1, 0}}, {{0, 1, 2}}),
                       doctest::Contains("vertex 1 has a non-finite coordinate"), lrc::offline::Error);
  CHECK_THROWS_WITH_AS(lrc::tools::write_obj_file(dir.file("no/such/dir/a.obj"), positions, {{0, 1, 2}}),
                       doctest::Contains("cannot create temporary file"), lrc::offline::Error);
  // Renaming onto a directory fails: the temp file must be gone afterwards.
  std::filesystem::create_directories(dir.path / "taken.obj" / "x");
  CHECK_THROWS_WITH_AS(lrc::tools::write_obj_file(dir.file("taken.obj"), positions, {{0, 1, 2}}),
                       doctest::Contains("cannot rename"), lrc::offline::Error);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path)) files += entry.is_regular_file();
  CHECK(files == 0);
  CHECK(!std::filesystem::exists(dir.file("a.obj")));
}
