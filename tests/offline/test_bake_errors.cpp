// lrc-bake on bad inputs: a non-zero exit, a message naming the problem, no output
// file (and an existing one left byte-identical). And deterministic bakes.
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include "support/cli_run.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";

using lrc::test::quote;
using lrc::test::TempDir;
using Run = lrc::test::ToolRun;
std::string read_all(const std::string& path) { return lrc::test::read_file(path); }
void write_all(const std::string& path, const std::string& text) { lrc::test::write_file(path, text); }
bool exists(const std::string& path) { return lrc::test::file_exists(path); }
Run bake(const TempDir& dir, const std::string& args) { return lrc::test::run_tool(kBake, dir, args); }

// An OBJ from text lines.
std::string obj(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// The valid mesh every spec case uses: a closed bar along +z, z in [0, 1].
void write_bar(const TempDir& dir, const std::string& name) {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(8, 12, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / name, bar.positions, bar.faces);
}

// A spec ROI: region above z0 (sphere selection), handle near the top.
const char* kGoodSpec =
    R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
  "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})";

struct Case {
  const char* what;
  std::string mesh_name, mesh;      // mesh file written (empty name: the good bar)
  std::string spec_name, spec;      // --spec (or --sel when the name ends in .sel)
  std::vector<const char*> expect;  // stderr must contain one of these
};

void check_failure(const TempDir& dir, const Case& c) {
  std::string mesh_path = dir / "bar.obj";
  if (!c.mesh_name.empty()) {
    mesh_path = dir / c.mesh_name;
    write_all(mesh_path, c.mesh);
  }
  const std::string spec_path = dir / c.spec_name;
  write_all(spec_path, c.spec);
  const bool sel = c.spec_name.size() > 4 && c.spec_name.substr(c.spec_name.size() - 4) == ".sel";
  const std::string args = quote(mesh_path) + (sel ? " --sel " : " --spec ") + quote(spec_path) + " -o ";
  const std::string what = c.what;

  // 1. No output exists before: none afterwards, and no temporary left behind.
  const std::string out = dir / "out.lrc";
  const std::vector<std::string> before = dir.files();
  const Run r = bake(dir, args + quote(out));
  CHECK_MESSAGE(r.code != 0, what << ": exit code 0");
  CHECK_MESSAGE(r.code < 128, what << ": killed by a signal");
  bool named = false;
  for (const char* e : c.expect) named = named || r.err.find(e) != std::string::npos;
  CHECK_MESSAGE(named, what << ": stderr does not name the problem: " << r.err);
  CHECK_MESSAGE(!exists(out), what << ": output written");
  CHECK_MESSAGE(dir.files() == before, what << ": files left behind in the output folder");

  // 2. An existing output is left byte-identical.
  const std::string previous = "previous asset contents\n";
  write_all(out, previous);
  const Run r2 = bake(dir, args + quote(out));
  CHECK_MESSAGE(r2.code != 0, what << ": exit code 0 (existing output)");
  CHECK_MESSAGE(read_all(out) == previous, what << ": existing output changed");
  std::remove(out.c_str());
  if (!c.mesh_name.empty()) std::remove(mesh_path.c_str());
  std::remove(spec_path.c_str());
}

}  // namespace

TEST_CASE("bake: lrc-bake exists and bakes the good input") {
  REQUIRE_MESSAGE(exists(kBake), "lrc-bake not built at " << kBake);
  TempDir dir;
  write_bar(dir, "bar.obj");
  write_all(dir / "spec.json", kGoodSpec);
  const Run r = bake(
      dir, quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "out.lrc"));
  CHECK_MESSAGE(r.code == 0, r.err);
  CHECK(exists(dir / "out.lrc"));
}

TEST_CASE("bake: bad meshes are rejected with a message naming the problem and no output") {
  REQUIRE(exists(kBake));
  TempDir dir;
  write_bar(dir, "bar.obj");
  const std::string tri_spec =
      R"({"rois": [{"name": "r", "region": {"all": true}, "handles": [{"name": "h", "select": {"indices": [0]}}]}]})";
  // A binary PLY whose header promises 4 vertices and 2 faces, cut inside the vertex data.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
      "float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  ply += std::string(20, '\0');
  const std::vector<Case> cases = {
      {"non-manifold edge (3 faces on edge 1-2)",
       "nm.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0", "v 0 0 1", "v 1 1 1", "f 1 2 3", "f 2 1 4", "f 1 2 5"}),
       "s.json",
       tri_spec,
       {"is shared by 3 faces"}},
      {"bowtie vertex",
       "bowtie.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0", "v -1 0 0", "v 0 -1 0", "f 1 2 3", "f 1 4 5"}),
       "s.json",
       tri_spec,
       {"separate fans"}},
      {"inconsistent orientation",
       "flip.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0", "v 0 -1 0", "f 1 2 3", "f 1 2 4"}),
       "s.json",
       tri_spec,
       {"inconsistent orientation"}},
      {"zero-area face",
       "zero.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0", "v 0 2 0", "f 1 2 3", "f 3 2 4", "f 1 3 4"}),
       "s.json",
       tri_spec,
       {"zero area"}},
      {"coordinate of 1e16 (the loader's limit is 1e15)",
       "huge.obj",
       obj({"v 0 0 0", "v 1e16 0 0", "v 0 1 0", "f 1 2 3"}),
       "s.json",
       tri_spec,
       {"vertex 1 has a coordinate of magnitude"}},
      {"NaN coordinate",
       "nan.obj",
       obj({"v 0 0 0", "v nan 0 0", "v 0 1 0", "f 1 2 3"}),
       "s.json",
       tri_spec,
       {"non-finite", "malformed number"}},
      {"out-of-range index",
       "range.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0", "f 1 2 9"}),
       "s.json",
       tri_spec,
       {"out of range"}},
      {"empty mesh (no faces)", "empty.obj", "", "s.json", tri_spec, {"no faces", "empty"}},
      {"vertices only",
       "points.obj",
       obj({"v 0 0 0", "v 1 0 0", "v 0 1 0"}),
       "s.json",
       tri_spec,
       {"no faces"}},
      {"truncated binary PLY", "cut.ply", ply, "s.json", tri_spec, {"truncated", "unexpected end"}},
      {"truncated ASCII PLY header",
       "cut2.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\n",
       "s.json",
       tri_spec,
       {"end_header"}},
  };
  for (const Case& c : cases) check_failure(dir, c);
}

TEST_CASE("bake: bad ROI specs are rejected with a message naming the problem and no output") {
  REQUIRE(exists(kBake));
  TempDir dir;
  write_bar(dir, "bar.obj");
  const std::string region = R"({"sphere": {"center": [0, 0, 1], "radius": 0.6}})";
  const std::string tip = R"({"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}})";
  auto spec = [&](const std::string& rois) { return "{\"rois\": [" + rois + "]}"; };
  auto roi = [&](const std::string& name, const std::string& reg, const std::string& handles,
                 const std::string& extra = "") {
    return "{\"name\": \"" + name + "\", \"region\": " + reg + ", \"handles\": [" + handles + "]" + extra +
           "}";
  };
  // Two disjoint bars, the second with no handle: its free vertices touch nothing constrained.
  {
    const lrc::offline::Mesh bar = lrc::offline::make_bar(8, 12, 0.1, 1.0);
    std::vector<Eigen::Vector3d> p = bar.positions;
    std::vector<lrc::offline::Face> f = bar.faces;
    const uint32_t n = uint32_t(p.size());
    for (const auto& x : bar.positions) p.push_back(x + Eigen::Vector3d(1, 0, 0));
    for (const auto& face : bar.faces) f.push_back({face[0] + n, face[1] + n, face[2] + n});
    lrc::tools::write_obj_file(dir / "two.obj", p, f);
  }
  const std::vector<Case> cases = {
      {"unknown ROI key",
       "",
       "",
       "s.json",
       spec(roi("bend", region, tip, ", \"colour\": 1")),
       {"unknown key \"colour\""}},
      {"unknown top-level key", "", "", "s.json", R"({"rois": [], "extra": 1})", {"unknown key \"extra\""}},
      {"unknown selection key",
       "",
       "",
       "s.json",
       spec(roi("bend", R"({"box": [0, 1]})", tip)),
       {"unknown key \"box\""}},
      {"unknown handle key",
       "",
       "",
       "s.json",
       spec(roi("bend", region, R"({"name": "tip", "select": {"all": true}, "weight": 2})")),
       {"unknown key \"weight\""}},
      {"two selection kinds",
       "",
       "",
       "s.json",
       spec(roi("bend", R"({"all": true, "indices": [1]})", tip)),
       {"exactly one of"}},
      {"index out of range",
       "",
       "",
       "s.json",
       spec(roi("bend", region, R"({"name": "tip", "select": {"indices": [99999]}})")),
       {"out of range"}},
      {"negative index",
       "",
       "",
       "s.json",
       spec(roi("bend", region, R"({"name": "tip", "select": {"indices": [-1]}})")),
       {"out of range", "not an integer", "indices[0]"}},
      {"empty selection (sphere far away)",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                R"({"name": "tip", "select": {"sphere": {"center": [9, 9, 9], "radius": 0.1}}})")),
       {"selects no vertex"}},
      {"empty index list",
       "",
       "",
       "s.json",
       spec(roi("bend", region, R"({"name": "tip", "select": {"indices": []}})")),
       {"selects no vertex"}},
      {"handle outside its region",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                R"({"name": "foot", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.15}}})")),
       {"outside the region"}},
      {"overlapping ROIs",
       "",
       "",
       "s.json",
       spec(roi("a", region, tip) + ", " + roi("b", region, tip)),
       {"overlap"}},
      {"duplicate ROI names",
       "",
       "",
       "s.json",
       spec(roi("same", region, tip) + ", " +
            roi("same", R"({"sphere": {"center": [0, 0, 0], "radius": 0.3}})",
                R"({"name": "foot", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.1}}})")),
       {"duplicate ROI name"}},
      {"duplicate handle names",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                std::string(tip) + ", " +
                    R"({"name": "tip", "select": {"sphere": {"center": [0, 0, 0.6], "radius": 0.12}}})")),
       {"duplicate handle name"}},
      {"vertex in two handles",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                std::string(tip) + ", " +
                    R"({"name": "tip2", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}})")),
       {"is in handles"}},
      {"ROI name with a slash", "", "", "s.json", spec(roi("a/b", region, tip)), {"must be 1 to 47 bytes"}},
      // What the runtime's loader refuses is refused here, naming the place.
      {"handle named \\u0000",
       "",
       "",
       "s.json",
       spec(roi("bend", region, R"({"name": "\u0000", "select": {"all": true}})")),
       {"handles[0].name: contains a NUL character"}},
      {"handles that differ only after a NUL",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                R"({"name": "a\u0000x", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}, )"
                R"({"name": "a\u0000y", "select": {"sphere": {"center": [0, 0, 0.6], "radius": 0.12}}})")),
       {"handles[0].name: contains a NUL character (\\u0000) at byte 1"}},
      {"ROI name of 48 bytes",
       "",
       "",
       "s.json",
       spec(roi(std::string(48, 'r'), region, tip)),
       {"must be 1 to 47 bytes"}},
      {"pivot beyond 1e15",
       "",
       "",
       "s.json",
       spec(roi(
           "bend", region,
           R"({"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}, "pivot": [1e16, 0, 0]})")),
       {"handles[0].pivot: a coordinate of magnitude"}},

      {"missing handles",
       "",
       "",
       "s.json",
       spec("{\"name\": \"bend\", \"region\": " + region + "}"),
       {"handles"}},
      {"empty rois", "", "", "s.json", R"({"rois": []})", {"non-empty \"rois\""}},
      {"invalid JSON", "", "", "s.json", R"({"rois": [ {"name": "bend", )", {"invalid JSON"}},
      {"not JSON at all", "", "", "s.json", "hello", {"invalid JSON"}},
      {"negative sphere radius",
       "",
       "",
       "s.json",
       spec(roi("bend", R"({"sphere": {"center": [0, 0, 1], "radius": -1}})", tip)),
       {"must be positive"}},
      {"free component with no constrained vertex",
       "two.obj",
       read_all(dir / "two.obj"),
       "s.json",
       spec(roi("both", R"({"all": true})", tip)),
       {"singular"}},
      {"no free vertex",
       "",
       "",
       "s.json",
       spec(roi("bend", region,
                R"({"name": "all", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.6}}})")),
       {"no free vertex"}},
      {"missing spec file", "", "", "s.json", "", {"invalid JSON", "cannot open", "empty"}},
      // .sel files (one label per vertex: 0 fixed, 1 region, 2 handle)
      {".sel with too few labels", "", "", "bad.sel", "0 1 2\n", {"labels for a mesh of"}},
      {".sel with a bad label", "", "", "bad.sel", "# comment\n0 1 3\n", {"label \"3\""}},
      {".sel with too many labels",
       "",
       "",
       "bad.sel",
       [] {
         std::string s;
         for (int k = 0; k < 2000; ++k) s += "1\n";
         return s;
       }(),
       {"more labels than"}},
      {".sel with no handle",
       "",
       "",
       "bad.sel",
       [] {
         std::string s;
         for (int k = 0; k < 8 * 12 + 2; ++k) s += k % 2 ? "1\n" : "0\n";
         return s;
       }(),
       {"empty handle"}},
  };
  for (const Case& c : cases) check_failure(dir, c);
}

TEST_CASE("bake: usage errors exit non-zero without output") {
  REQUIRE(exists(kBake));
  TempDir dir;
  write_bar(dir, "bar.obj");
  write_all(dir / "spec.json", kGoodSpec);
  const std::string base = quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json");
  const struct {
    std::string args;
    const char* expect;
  } cases[] = {
      {base + " -o " + quote(dir / "out.lrc") + " --precision half", "--precision must be float or double"},
      {base, "no output given"},
      {quote(dir / "bar.obj") + " -o " + quote(dir / "out.lrc"),
       "exactly one of --spec, --sel or --rig skin"},
      {base + " -o " + quote(dir / "out.lrc") + " --frobnicate", "unknown option"},
      {quote(dir / "missing.obj") + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "out.lrc"),
       "cannot open"},
      {quote(dir / "bar.xyz") + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "out.lrc"),
       "unknown mesh format"},
      {base + " -o " + quote(dir / "no-such-dir/out.lrc"), "no-such-dir"},
  };
  for (const auto& c : cases) {
    const Run r = bake(dir, c.args);
    CHECK_MESSAGE(r.code != 0, c.args);
    CHECK_MESSAGE(r.err.find(c.expect) != std::string::npos, c.args << ": " << r.err);
    CHECK(!exists(dir / "out.lrc"));
  }
}

TEST_CASE("bake: -o naming an input is refused, compared by file identity (issue 10 item 8)") {
  REQUIRE(exists(kBake));
  TempDir dir;
  write_bar(dir, "bar.obj");
  write_all(dir / "spec.json", kGoodSpec);
  const std::string mesh_before = read_all(dir / "bar.obj"), spec_before = read_all(dir / "spec.json");
  REQUIRE(system(("ln -s bar.obj " + quote(dir / "link.obj")).c_str()) == 0);
  const std::string base = quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") + " -o ";
  for (const std::string& out :
       {dir / "bar.obj", dir / "spec.json", dir.path + "/./bar.obj", dir / "link.obj"}) {
    const Run r = bake(dir, base + quote(out));
    CHECK_MESSAGE(r.code == 1, out);
    CHECK_MESSAGE(r.err.find("is the input") != std::string::npos, out << ": " << r.err);
  }
  CHECK(read_all(dir / "bar.obj") == mesh_before);
  CHECK(read_all(dir / "spec.json") == spec_before);
  CHECK(dir.files() == std::vector<std::string>{"bar.obj", "link.obj", "spec.json"});
}

TEST_CASE("bake: two bakes of the same input are byte-identical (float and double)") {
  REQUIRE(exists(kBake));
  TempDir dir;
  write_bar(dir, "bar.obj");
  write_all(dir / "spec.json", R"({"rois": [
    {"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
     "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}},
                 {"name": "side", "select": {"sphere": {"center": [0.1, 0, 0.7], "radius": 0.08}}, "pivot": [0, 0, 0.7]}]},
    {"name": "foot", "region": {"sphere": {"center": [0, 0, 0], "radius": 0.3}},
     "handles": [{"name": "base", "select": {"indices": [0]}}]}]})");
  const std::string base = quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") + " --quiet";
  std::string first_float;
  for (const char* precision : {"float", "double"}) {
    const std::string args = base + " --precision " + precision + " -o ";
    const Run a = bake(dir, args + quote(dir / "a.lrc"));
    const Run b = bake(dir, args + quote(dir / "b.lrc"));
    REQUIRE_MESSAGE(a.code == 0, a.err);
    REQUIRE_MESSAGE(b.code == 0, b.err);
    const std::string x = read_all(dir / "a.lrc"), y = read_all(dir / "b.lrc");
    CHECK(x.size() > 64);
    CHECK_MESSAGE(x == y, precision << ": two bakes differ");
    // Re-baking over an existing output replaces it with the same bytes.
    const Run c = bake(dir, args + quote(dir / "a.lrc"));
    CHECK(c.code == 0);
    CHECK(read_all(dir / "a.lrc") == x);
    if (std::string(precision) == "float")
      first_float = x;
    else
      CHECK(x != first_float);
    std::remove((dir / "a.lrc").c_str());
    std::remove((dir / "b.lrc").c_str());
  }
}
