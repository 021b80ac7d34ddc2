// The tools as a pipeline script calls them:
// --version and --help exit 0 on stdout, a usage error exits 2 on stderr; --inspect
// reports every warning the bake prints; one prefix per message; a zero rotation axis
// is named; --spec - reads stdin; -o decides the format by extension or refuses
// (exit 2, nothing written).
#include "lrc/lrc.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

using lrc::test::quote;
using lrc::test::TempDir;
using lrc::test::ToolRun;

namespace {

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kPose = LRC_BINARY_DIR "/runtime/lrc-pose";
const std::string kMorph = LRC_BINARY_DIR "/offline/lrc-morph";

struct Tool {
  const char* name;
  const char* path;  // below the build folder
  bool required;     // built by every configuration that builds lrc_tests
};

const Tool kTools[] = {
    {"lrc-bake", "/offline/lrc-bake", true},
    {"lrc-pose", "/runtime/lrc-pose", true},
    {"lrc-pose-gltf", "/offline/lrc-pose-gltf", true},
    {"lrc-morph", "/offline/lrc-morph", true},
    {"lrc-make-samples", "/offline/lrc-make-samples", true},
    {"lrc-demo", "/demo/lrc-demo", false},
    {"lrc-bench-pose", "/bench/lrc-bench-pose", false},
    {"lrc-bench-morph", "/bench/lrc-bench-morph", false},
    {"lrc-bench-crowd", "/bench/lrc-bench-crowd", false},
    {"lrc-bench-width1", "/bench/lrc-bench-width1", false},
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// A bar whose OBJ makes the importer warn (an ignored 'l' statement) and the
// validation warn (a vertex no face uses), with a one-ROI spec.
void write_warning_bar(const TempDir& dir) {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / "bar.obj", bar.positions, bar.faces);
  lrc::test::write_file(dir / "bar.obj", lrc::test::read_file(dir / "bar.obj") + "l 1 2\nv 5 5 5\n");
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
}

// The "warning: " lines lrc-bake printed, without their "lrc-bake: warning: " prefix.
std::vector<std::string> bake_warnings(const std::string& err) {
  std::vector<std::string> out;
  const std::string prefix = "lrc-bake: warning: ";
  for (const std::string& line : lines(err))
    if (line.rfind(prefix, 0) == 0) out.push_back(line.substr(prefix.size()));
  return out;
}

}  // namespace

TEST_CASE(
    "pipeline: every tool answers --version and --help with exit 0 on stdout, and a usage error with exit 2 "
    "on stderr") {
  TempDir dir;
  const std::string expected_version = std::string(" ") + lrc::version_string() + " (asset format " +
                                       std::to_string(lrc::kFormatVersion) + ")\n";
  for (const Tool& tool : kTools) {
    CAPTURE(tool.name);
    const std::string path = LRC_BINARY_DIR + std::string(tool.path);
    if (!lrc::test::file_exists(path)) {
      REQUIRE_MESSAGE(!tool.required, path << " was not built");
      MESSAGE(tool.name << " is not built in this configuration: not checked");
      continue;
    }
    const ToolRun version = lrc::test::run_tool(path, dir, "--version");
    CHECK(version.code == 0);
    CHECK(version.out == tool.name + expected_version);
    CHECK(version.err.empty());
    const ToolRun help = lrc::test::run_tool(path, dir, "--help");
    CHECK(help.code == 0);
    CHECK(help.out.find("usage: " + std::string(tool.name)) != std::string::npos);
    CHECK(help.out.find("--version") != std::string::npos);
    CHECK(help.err.empty());
    const ToolRun bad = lrc::test::run_tool(path, dir, "--no-such-option");
    CHECK(bad.code == 2);
    CHECK(bad.out.empty());
    CHECK(bad.err.find("usage: " + std::string(tool.name)) != std::string::npos);
  }
  CHECK(dir.files().empty());
}

TEST_CASE("pipeline: inspect_mesh(ImportedMesh) reports the importer's warnings before the validation's") {
  lrc::offline::ImportedMesh imported;
  imported.mesh = lrc::offline::make_bar(4, 6, 0.1, 1.0);
  imported.mesh.positions.emplace_back(5, 5, 5);  // unused: a validation warning
  imported.warnings = {"m.obj: first importer warning", "m.obj: second importer warning"};
  const lrc::offline::Inspection from_mesh = lrc::offline::inspect_mesh(imported.mesh);
  const lrc::offline::Inspection in = lrc::offline::inspect_mesh(imported);
  REQUIRE(from_mesh.report.warnings.size() == 1);
  REQUIRE(in.report.warnings.size() == 3);
  CHECK(in.report.warnings[0] == imported.warnings[0]);
  CHECK(in.report.warnings[1] == imported.warnings[1]);
  CHECK(in.report.warnings[2] == from_mesh.report.warnings[0]);
  CHECK(in.bakeable());
}

TEST_CASE("pipeline: lrc-bake --inspect (text and --json) reports every warning the bake prints") {
  REQUIRE(lrc::test::file_exists(kBake));
  TempDir dir;
  write_warning_bar(dir);
  const ToolRun bake = lrc::test::run_tool(kBake, dir,
                                           quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") +
                                               " -o " + quote(dir / "bar.lrc") + " --quiet");
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  const std::vector<std::string> warned = bake_warnings(bake.err);
  REQUIRE(warned.size() == 2);  // the ignored 'l' statement (importer), the unused vertex (validation)
  CHECK(warned[0].find("ignored 1 'l' statement") != std::string::npos);

  const ToolRun json = lrc::test::run_tool(kBake, dir, "--inspect " + quote(dir / "bar.obj") + " --json");
  REQUIRE_MESSAGE(json.code == 0, json.err);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  CHECK(j["warnings"].get<std::vector<std::string>>() == warned);
  const ToolRun text = lrc::test::run_tool(kBake, dir, "--inspect " + quote(dir / "bar.obj"));
  REQUIRE_MESSAGE(text.code == 0, text.err);
  for (const std::string& w : warned) CHECK(text.out.find("  warning: " + w + "\n") != std::string::npos);
}

TEST_CASE("pipeline: lrc-bake --inspect fox.glb reports the importer warnings the bake prints") {
  const std::string fox = lrc::test::shared_mesh("fox.glb");
  if (fox.empty()) return;
  REQUIRE(lrc::test::file_exists(kBake));
  TempDir dir;
  const lrc::offline::ImportedMesh imported = lrc::offline::import_mesh_file(fox);
  // (The fox imports without warnings, so the list must be reported exactly: the
  // same count, each warning once.)
  const ToolRun json = lrc::test::run_tool(kBake, dir, "--inspect " + quote(fox) + " --json");
  REQUIRE_MESSAGE(json.code == 0, json.err);
  const std::vector<std::string> reported =
      nlohmann::json::parse(json.out)["warnings"].get<std::vector<std::string>>();
  CHECK(reported.size() == imported.warnings.size());
  for (const std::string& w : imported.warnings) CHECK(std::count(reported.begin(), reported.end(), w) == 1);
  const ToolRun text = lrc::test::run_tool(kBake, dir, "--inspect " + quote(fox));
  for (const std::string& w : imported.warnings)
    CHECK(text.out.find("  warning: " + w + "\n") != std::string::npos);
}

TEST_CASE("pipeline: one prefix per message in the tools' warnings and errors") {
  REQUIRE(lrc::test::file_exists(kMorph));
  TempDir dir;
  write_warning_bar(dir);
  // lrc-morph printed "lrc-morph: PATH: warning: PATH: ..." for the importer's warnings.
  const ToolRun morph = lrc::test::run_tool(
      kMorph, dir,
      quote(dir / "bar.obj") + " " + quote(dir / "bar.obj") + " --t 0.5 -o " + quote(dir / "mid.obj"));
  REQUIRE_MESSAGE(morph.code == 0, morph.err);
  const ToolRun bake = lrc::test::run_tool(kBake, dir,
                                           quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") +
                                               " -o " + quote(dir / "bar.lrc") + " --quiet");
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  const ToolRun pose = lrc::test::run_tool(
      kPose, dir, quote(dir / "bar.lrc") + " --handle bend/nope -o " + quote(dir / "p.obj"));
  CHECK(pose.code == 1);
  const ToolRun missing = lrc::test::run_tool(
      kBake, dir,
      quote(dir / "missing.obj") + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "x.lrc"));
  CHECK(missing.code == 1);
  struct Case {
    const ToolRun* run;
    const char* prefix;
    size_t warnings;  // lines with "warning:"
  };
  // The morph imports and validates A and B: one importer and one validation warning each.
  for (const Case& c : {Case{&morph, "lrc-morph: ", 4}, Case{&bake, "lrc-bake: ", 2},
                        Case{&pose, "lrc-pose: ", 0}, Case{&missing, "lrc-bake: ", 0}}) {
    size_t warning_lines = 0;
    for (const std::string& line : lines(c.run->err)) {
      CAPTURE(line);
      if (line.rfind("  ", 0) == 0 || line.rfind("usage", 0) == 0) continue;  // continuation lines
      CHECK(line.rfind(c.prefix, 0) == 0);
      CHECK(count(line, c.prefix) == 1);
      CHECK(count(line, "warning:") <= 1);
      CHECK(count(line, dir / "bar.obj") <= 1);
      warning_lines += count(line, "warning:");
    }
    CHECK(warning_lines == c.warnings);
  }
}

namespace {

// bar.lrc baked from a spec read on stdin (lrc-bake --spec -).
void bake_bar_from_stdin(const TempDir& dir) {
  REQUIRE(lrc::test::file_exists(kBake));
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / "bar.obj", bar.positions, bar.faces);
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
  const ToolRun baked =
      lrc::test::run_tool(kBake, dir,
                          quote(dir / "bar.obj") + " --spec - -o " + quote(dir / "bar.lrc") + " --quiet < " +
                              quote(dir / "spec.json"));
  REQUIRE_MESSAGE(baked.code == 0, baked.err);
}

}  // namespace

TEST_CASE("pipeline: lrc-bake --spec - reads the spec from stdin, the same asset as from the file") {
  TempDir dir;
  bake_bar_from_stdin(dir);
  const ToolRun from_file =
      lrc::test::run_tool(kBake, dir,
                          quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") + " -o " +
                              quote(dir / "file.lrc") + " --quiet");
  REQUIRE_MESSAGE(from_file.code == 0, from_file.err);
  // The same asset but for the spec's recorded name ("<stdin>", "spec.json"): the same input digest.
  const auto digest = [&](const std::string& asset) {
    const ToolRun run = lrc::test::run_tool(kBake, dir, "--inspect " + quote(asset));
    REQUIRE(run.code == 0);
    CHECK(run.out.find(asset == dir / "bar.lrc" ? "  spec <stdin>: " : "  spec spec.json: ") !=
          std::string::npos);
    const size_t at = run.out.find("input digest ");
    REQUIRE(at != std::string::npos);
    return run.out.substr(at, run.out.find('\n', at) - at);
  };
  CHECK(digest(dir / "bar.lrc") == digest(dir / "file.lrc"));
  CHECK(lrc::test::read_file(dir / "bar.lrc").size() == lrc::test::read_file(dir / "file.lrc").size());
  // A bad spec on stdin is named as stdin.
  const ToolRun bad = lrc::test::run_tool(
      kBake, dir, quote(dir / "bar.obj") + " --spec - -o " + quote(dir / "bad.lrc") + " < /dev/null");
  CHECK(bad.code == 1);
  CHECK(bad.err.find("<stdin>") != std::string::npos);
  CHECK_FALSE(lrc::test::file_exists(dir / "bad.lrc"));
}

TEST_CASE("pipeline: lrc-pose names a zero rotation axis instead of a generic bad transform") {
  TempDir dir;
  bake_bar_from_stdin(dir);
  for (const char* axis : {"0,0,0,30", "0,0,0,0", "-0,0,0,90"}) {
    CAPTURE(axis);
    const ToolRun run = lrc::test::run_tool(
        kPose, dir,
        quote(dir / "bar.lrc") + " --handle bend/tip --rotate " + axis + " -o " + quote(dir / "p.obj"));
    CHECK(run.code == 2);
    CHECK(run.err.find("--rotate: the axis ") != std::string::npos);
    CHECK(run.err.find("has zero length") != std::string::npos);
    CHECK(run.err.find("bad transform") == std::string::npos);
    CHECK_FALSE(lrc::test::file_exists(dir / "p.obj"));
  }
  const ToolRun ok = lrc::test::run_tool(
      kPose, dir,
      quote(dir / "bar.lrc") + " --handle bend/tip --rotate 0,0,1e-3,30 -o " + quote(dir / "p.obj"));
  CHECK_MESSAGE(ok.code == 0, ok.err);
}

TEST_CASE(
    "pipeline: lrc-pose and lrc-morph refuse an unsupported -o extension with exit 2 and write nothing") {
  TempDir dir;
  bake_bar_from_stdin(dir);
  const std::vector<std::string> before = dir.files();
  const std::string pose = quote(dir / "bar.lrc") + " --handle bend/tip --translate 0,0.1,0 -o ";
  const std::string morph = quote(dir / "bar.obj") + " " + quote(dir / "bar.obj") + " --t 0.5 -o ";
  const std::string steps = quote(dir / "bar.obj") + " " + quote(dir / "bar.obj") + " --steps 3 -o ";
  struct Case {
    const std::string* tool;
    const std::string* args;
    const char* out;
  };
  for (const Case& c :
       {Case{&kPose, &pose, "posed.stl"}, Case{&kPose, &pose, "posed"}, Case{&kPose, &pose, "posed.obj.txt"},
        Case{&kMorph, &morph, "mid.stl"}, Case{&kMorph, &morph, "mid"}, Case{&kMorph, &steps, "f_%d.off"}}) {
    CAPTURE(c.out);
    const ToolRun run = lrc::test::run_tool(*c.tool, dir, *c.args + quote(dir / c.out));
    CHECK(run.code == 2);
    CHECK(run.out.empty());                            // refused before any work: nothing prepared or posed
    CHECK(run.err.find(".obj") != std::string::npos);  // says which extensions are supported
    CHECK(run.err.find(".ply") != std::string::npos);
    CHECK(dir.files() == before);
  }
  // The extension is case-insensitive.
  const ToolRun upper = lrc::test::run_tool(kPose, dir, pose + quote(dir / "P.OBJ"));
  CHECK_MESSAGE(upper.code == 0, upper.err);
}

TEST_CASE("pipeline: -o NAME.ply writes a binary PLY with positions, normals and faces that reads back") {
  TempDir dir;
  bake_bar_from_stdin(dir);
  const std::string pose =
      quote(dir / "bar.lrc") + " --handle bend/tip --rotate 1,0,0,40 --translate 0,0.1,0 -o ";
  REQUIRE(lrc::test::run_tool(kPose, dir, pose + quote(dir / "p.obj")).code == 0);
  const ToolRun ply_run = lrc::test::run_tool(kPose, dir, pose + quote(dir / "p.ply"));
  REQUIRE_MESSAGE(ply_run.code == 0, ply_run.err);
  const std::string bytes = lrc::test::read_file(dir / "p.ply");
  CHECK(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
  CHECK(bytes.find("property float nx\nproperty float ny\nproperty float nz\n") != std::string::npos);
  const lrc::offline::ImportedMesh obj = lrc::offline::import_mesh_file(dir / "p.obj");
  const lrc::offline::ImportedMesh ply = lrc::offline::import_mesh_file(dir / "p.ply");
  // The bar has no seams: render vertices are the welded vertices, in the same order.
  REQUIRE(ply.mesh.positions.size() == obj.mesh.positions.size());
  CHECK(ply.mesh.faces == obj.mesh.faces);
  double worst = 0;
  for (size_t v = 0; v < obj.mesh.positions.size(); ++v)
    worst = std::max(worst, (ply.mesh.positions[v] - obj.mesh.positions[v]).norm());
  CHECK(worst < 1e-6);  // float in both; the OBJ prints 9 digits
  // Normals are unit length: the header's order puts them at bytes 12..23 of each vertex record.
  const size_t body = bytes.find("end_header\n") + 11;
  float n[3];
  std::memcpy(n, bytes.data() + body + 12, 12);
  CHECK(std::fabs(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1.0f) < 1e-5f);
  CHECK(bytes.size() == body + 24 * ply.mesh.positions.size() + 13 * ply.mesh.faces.size());

  // lrc-morph: every in-between of a --steps pattern as PLY, same positions as the OBJ output.
  const std::string morph = quote(dir / "bar.obj") + " " + quote(dir / "p.obj") + " --steps 2 -o ";
  REQUIRE(lrc::test::run_tool(kMorph, dir, morph + quote(dir / "m_%d.obj")).code == 0);
  const ToolRun morph_ply = lrc::test::run_tool(kMorph, dir, morph + quote(dir / "m_%d.ply"));
  REQUIRE_MESSAGE(morph_ply.code == 0, morph_ply.err);
  for (const char* k : {"000", "001"}) {
    const auto a = lrc::offline::import_mesh_file(dir / ("m_" + std::string(k) + ".obj"));
    const auto b = lrc::offline::import_mesh_file(dir / ("m_" + std::string(k) + ".ply"));
    REQUIRE(a.mesh.positions.size() == b.mesh.positions.size());
    CHECK(a.mesh.faces == b.mesh.faces);
    double d = 0;
    for (size_t v = 0; v < a.mesh.positions.size(); ++v)
      d = std::max(d, (a.mesh.positions[v] - b.mesh.positions[v]).norm());
    CHECK(d < 1e-6);
  }
}

TEST_CASE("pipeline: lrc-morph -o NAME.gltf writes the glTF as text with the buffer embedded, not OBJ") {
  TempDir dir;
  bake_bar_from_stdin(dir);
  const std::string pair = quote(dir / "bar.obj") + " " + quote(dir / "bar.obj") + " --steps 3 -o ";
  const ToolRun gltf = lrc::test::run_tool(kMorph, dir, pair + quote(dir / "mid.gltf"));
  REQUIRE_MESSAGE(gltf.code == 0, gltf.err);
  const ToolRun glb = lrc::test::run_tool(kMorph, dir, pair + quote(dir / "mid.glb"));
  REQUIRE_MESSAGE(glb.code == 0, glb.err);
  const nlohmann::json j = nlohmann::json::parse(lrc::test::read_file(dir / "mid.gltf"));
  CHECK(j["asset"]["version"] == "2.0");
  CHECK(j["buffers"][0]["uri"].get<std::string>().rfind("data:application/octet-stream;base64,", 0) == 0);
  CHECK(j["meshes"][0]["primitives"][0]["targets"].size() == 2);
  const auto from_text = lrc::offline::import_mesh_file(dir / "mid.gltf");
  const auto from_binary = lrc::offline::import_mesh_file(dir / "mid.glb");
  CHECK(from_text.mesh.positions == from_binary.mesh.positions);
  CHECK(from_text.mesh.faces == from_binary.mesh.faces);
}
