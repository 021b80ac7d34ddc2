// lrc-morph as a user runs it: usage errors exit 2, bad pairs exit 1 naming the
// problem with no output written, --steps writes every in-between, --repair makes a
// pose pair with a fin morphable, --coherence-angle reaches the solver.
#include "lrc/offline/export_gltf.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"
#include "support/cli_run.hpp"
#include "support/pose_harness.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace lrc::offline;
using lrc::test::max_distance;
using lrc::test::quote;
using lrc::test::TempDir;

namespace {

const std::string kMorph = LRC_BINARY_DIR "/offline/lrc-morph";

lrc::test::ToolRun morph_tool(const TempDir& dir, const std::string& args) {
  return lrc::test::run_tool(kMorph, dir, args);
}

// The bar twisted about its axis (z) by `angle` in total, growing linearly with z.
Mesh twisted_bar(double angle) {
  Mesh bar = make_bar(8, 16, 0.1, 1.0);
  for (auto& p : bar.positions) p = Eigen::AngleAxisd(angle * p.z(), Eigen::Vector3d::UnitZ()) * p;
  return bar;
}

// An oppositely oriented pair of faces hinged on edge (f[0], f[1]) of face `face`: a
// zero-volume fin, the camel's defect (validate_mesh() rejects it, repair drops it).
Mesh with_fin(Mesh m, size_t face) {
  const Face f = m.faces[face];
  const uint32_t tip = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back(1.5 * (m.positions[f[0]] + m.positions[f[1]]));
  m.faces.push_back({f[0], f[1], tip});
  m.faces.push_back({f[1], f[0], tip});
  return m;
}

// Meshes a and b as a.obj and b.obj in `dir`; returns the pair as lrc-morph's first two arguments.
std::string write_pair(const TempDir& dir, const Mesh& a, const Mesh& b) {
  lrc::tools::write_obj_file(dir / "a.obj", a.positions, a.faces);
  lrc::tools::write_obj_file(dir / "b.obj", b.positions, b.faces);
  return quote(dir / "a.obj") + " " + quote(dir / "b.obj");
}

}  // namespace

TEST_CASE("lrc-morph: usage errors exit 2 and write nothing") {
  REQUIRE_MESSAGE(lrc::test::file_exists(kMorph), "lrc-morph not built at " << kMorph);
  TempDir dir("lrc-morph-cli");
  const Mesh a = twisted_bar(0);
  lrc::tools::write_obj_file(dir / "a.obj", a.positions, a.faces);
  const std::string pair = quote(dir / "a.obj") + " " + quote(dir / "a.obj");
  const std::string out = " -o " + quote(dir / "out.obj");
  struct Case {
    std::string args, says;
  };
  for (const Case& c : {Case{pair + " --t 0.5", "-o"}, Case{pair + " --steps 1" + out, "--steps"},
                        Case{pair + " --t x" + out, "--t expects a finite number"},
                        Case{pair + " --t 0.5 --coherence-angle -1" + out, "--coherence-angle"},
                        Case{pair + " --t 0.5 --bogus" + out, "unknown option"}}) {
    const auto r = morph_tool(dir, c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.says) != std::string::npos);
  }
  CHECK(dir.files() == std::vector<std::string>{"a.obj"});
}

TEST_CASE("lrc-morph: a pair of different connectivity or a defective mesh exits 1 naming it") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const Mesh a = twisted_bar(0);
  const Mesh other = make_bar(8, 17, 0.1, 1.0);
  const Mesh fin = with_fin(a, 20);
  lrc::tools::write_obj_file(dir / "a.obj", a.positions, a.faces);
  lrc::tools::write_obj_file(dir / "other.obj", other.positions, other.faces);
  lrc::tools::write_obj_file(dir / "fin.obj", fin.positions, fin.faces);
  const auto different = morph_tool(
      dir, quote(dir / "a.obj") + " " + quote(dir / "other.obj") + " --t 0.5 -o " + quote(dir / "out.obj"));
  INFO(different.err);
  CHECK(different.code == 1);
  CHECK(different.err.find("different connectivity") != std::string::npos);
  const auto defective = morph_tool(
      dir, quote(dir / "fin.obj") + " " + quote(dir / "fin.obj") + " --t 0.5 -o " + quote(dir / "out.obj"));
  INFO(defective.err);
  CHECK(defective.code == 1);
  CHECK(defective.err.find("cannot be interpolated") != std::string::npos);
  CHECK(defective.err.find("--repair fixes") != std::string::npos);
  CHECK(dir.files() == std::vector<std::string>{"a.obj", "fin.obj", "other.obj"});
}

TEST_CASE("lrc-morph: --steps writes every in-between, t = 0 and 1 are the inputs") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const Mesh a = twisted_bar(0), b = twisted_bar(2.0);
  const auto r = morph_tool(dir, write_pair(dir, a, b) + " --steps 3 -o " + quote(dir / "m.obj"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("mean") != std::string::npos);
  CHECK(dir.files() == std::vector<std::string>{"a.obj", "b.obj", "m_000.obj", "m_001.obj", "m_002.obj"});
  const Mesh first = import_mesh_file(dir / "m_000.obj").mesh,
             last = import_mesh_file(dir / "m_002.obj").mesh;
  const Mesh middle = import_mesh_file(dir / "m_001.obj").mesh;
  CHECK(first.faces == a.faces);
  CHECK(max_distance(first.positions, a.positions) <= 1e-12);  // OBJ text keeps 17 digits
  Morph reference(a, b);
  CHECK(max_distance(last.positions, reference.at(1)) <= 1e-12);
  CHECK(max_distance(middle.positions, reference.at(0.5)) <= 1e-12);

  // --coherence-angle reaches the solver: 0 (uniform weights) gives another in-between.
  MorphOptions uniform;
  uniform.coherence_angle = 0;
  const auto u = morph_tool(dir, quote(dir / "a.obj") + " " + quote(dir / "b.obj") +
                                     " --t 0.5 --coherence-angle 0 -o " + quote(dir / "u.obj"));
  REQUIRE(u.code == 0);
  const Mesh uniform_middle = import_mesh_file(dir / "u.obj").mesh;
  CHECK(max_distance(uniform_middle.positions, Morph(a, b, uniform).at(0.5)) <= 1e-12);
  CHECK(max_distance(uniform_middle.positions, middle.positions) > 1e-5);
}

TEST_CASE("lrc-morph: --repair plans on A, applies to both and morphs") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const Mesh a = with_fin(twisted_bar(0), 20), b = with_fin(twisted_bar(1.0), 20);
  const auto r = morph_tool(dir, write_pair(dir, a, b) + " --repair --t 0 -o " + quote(dir / "m.obj"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("repair: dropped 2 duplicated faces") != std::string::npos);
  Mesh m = import_mesh_file(dir / "m.obj").mesh;
  const Mesh clean = twisted_bar(0);
  CHECK(m.faces == clean.faces);                      // the fin is gone, the bar's faces are untouched
  REQUIRE(m.positions.size() == a.positions.size());  // the fin's tip stays (unreferenced)
  m.positions.pop_back();
  CHECK(max_distance(m.positions, clean.positions) <= 1e-12);
}

TEST_CASE("lrc-morph: OUT.glb is one glTF file holding every in-between") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const Mesh a = twisted_bar(0), b = twisted_bar(2.0);
  const auto r = morph_tool(dir, write_pair(dir, a, b) + " --steps 4 --seconds 3 -o " + quote(dir / "m.glb"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("4 in-betweens (3 morph targets") != std::string::npos);
  CHECK(dir.files() == std::vector<std::string>{"a.obj", "b.obj", "m.glb"});
  // The file is exactly what the library writes for the same in-betweens.
  Morph morph(a, b);
  std::vector<std::vector<Eigen::Vector3d>> poses;
  GltfMorphOptions options;
  options.seconds = 3;
  for (int k = 0; k < 4; ++k) {
    poses.push_back(morph.at(k / 3.0));
    char name[32];
    std::snprintf(name, sizeof name, "t=%.4g", k / 3.0);
    options.names.push_back(name);
  }
  const std::vector<uint8_t> expected = gltf_morph_bytes(poses, a.faces, options);
  CHECK(lrc::test::read_file(dir / "m.glb") == std::string(expected.begin(), expected.end()));
  const Mesh base = import_mesh_file(dir / "m.glb").mesh;
  CHECK(base.faces == a.faces);
}

TEST_CASE("lrc-morph: -o naming A or B is refused, compared by file identity (issue 10 item 8)") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const std::string pair = write_pair(dir, twisted_bar(0), twisted_bar(1));
  const std::string a_before = lrc::test::read_file(dir / "a.obj"),
                    b_before = lrc::test::read_file(dir / "b.obj");
  // ./b.obj is B by inode, not by string; p_001.obj, a link to B, is the second output of the pattern
  // p_%d.obj.
  REQUIRE(std::system(("ln -s b.obj " + quote(dir / "p_001.obj")).c_str()) == 0);
  for (const std::string& args :
       {" --t 0.5 -o " + quote(dir / "a.obj"), " --t 0.5 -o " + quote(dir.path + "/./b.obj"),
        " --steps 3 -o " + quote(dir / "p_%d.obj")}) {
    const auto r = morph_tool(dir, pair + args);
    INFO(args << "\n" << r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find("is the input") != std::string::npos);
  }
  CHECK(lrc::test::read_file(dir / "a.obj") == a_before);
  CHECK(lrc::test::read_file(dir / "b.obj") == b_before);
  CHECK(dir.files() ==
        std::vector<std::string>{"a.obj", "b.obj", "p_001.obj"});  // checked before p_000.obj was written
}

TEST_CASE("lrc-morph: a .glb over 4 GiB is refused before any in-between is computed (issue 10 item 8)") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir("lrc-morph-cli");
  const std::string pair = write_pair(dir, twisted_bar(0), twisted_bar(1));
  const auto start = std::chrono::steady_clock::now();
  const auto r = morph_tool(dir, pair + " --steps 100000 -o " + quote(dir / "x.glb"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.err);
  CHECK(r.code == 1);
  CHECK(r.err.find("over the format's 4 GiB limit") != std::string::npos);
  CHECK(r.out.find("in-between") == std::string::npos);  // no pose was computed
  CHECK(seconds < 10);                                   // refused before 100,000 poses are computed
  CHECK(dir.files() == std::vector<std::string>{"a.obj", "b.obj"});
  // The bound is what gltf_morph_bytes() writes without its JSON chunk.
  const Mesh a = twisted_bar(0), b = twisted_bar(1);
  const std::vector<std::vector<Eigen::Vector3d>> poses = {a.positions, b.positions, a.positions};
  const uint64_t bound = gltf_morph_size_lower_bound(a.positions.size(), a.faces.size(), 3);
  const size_t actual = gltf_morph_bytes(poses, a.faces).size();
  CHECK(bound < actual);
  CHECK(actual - bound < 4096);  // only the JSON chunk is left out
  CHECK(gltf_morph_size_lower_bound(uint64_t(1) << 40, uint64_t(1) << 40, uint64_t(1) << 40) == UINT64_MAX);
}
