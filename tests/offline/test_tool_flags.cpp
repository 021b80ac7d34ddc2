// Command lines as the rest of a pipeline writes them: `--flag=value`
// wherever `--flag value` works (tools::SplitFlagValues, which every tool's main()
// runs first), and the benches' mesh folder from `--meshes DIR` or $LRC_MESHES.
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include "support/cli_run.hpp"
#include "support/test_support.hpp"
#include "tool_cli.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <string>
#include <vector>

using lrc::test::quote;
using lrc::test::TempDir;
using lrc::test::ToolRun;

namespace {

std::vector<std::string> split_words(std::vector<std::string> words) {
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(&w[0]);
  argv.push_back(nullptr);
  lrc::tools::SplitFlagValues split(int(words.size()), argv.data());
  std::vector<std::string> out;
  for (int i = 0; i < split.argc(); ++i) out.push_back(split.argv()[i]);
  CHECK(split.argv()[split.argc()] == nullptr);
  return out;
}

void write_bar(const TempDir& dir) {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / "bar.obj", bar.positions, bar.faces);
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
}

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kPose = LRC_BINARY_DIR "/runtime/lrc-pose";
const std::string kMorph = LRC_BINARY_DIR "/offline/lrc-morph";
const std::string kBenchSkin = LRC_BINARY_DIR "/bench/lrc-bench-skin";

}  // namespace

TEST_CASE(
    "tool flags: SplitFlagValues splits --flag=value at the first '=' and passes everything else through") {
  const std::vector<std::string> out =
      split_words({"tool", "--spec=a b.json", "--rotate=1,0,0,-60", "--clip=Walk=1", "--name=", "-o=x.obj",
                   "--=x", "pos=1.obj", "--quiet", "--translate", "-1,0,0"});
  const std::vector<std::string> expected = {
      "tool", "--spec",   "a b.json", "--rotate",  "1,0,0,-60", "--clip",      "Walk=1", "--name",
      "",     "-o=x.obj", "--=x",     "pos=1.obj", "--quiet",   "--translate", "-1,0,0"};
  CHECK(out == expected);
  CHECK(split_words({"--a=b"}) == std::vector<std::string>{"--a=b"});  // argv[0], the program, is never split
}

TEST_CASE(
    "tool flags: lrc-bake, lrc-pose and lrc-morph give the same outputs for --flag=value as for --flag "
    "value") {
  REQUIRE(lrc::test::file_exists(kBake));
  TempDir dir;
  write_bar(dir);
  const ToolRun spaced = lrc::test::run_tool(kBake, dir,
                                             quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") +
                                                 " --weights cotangent --precision double -o " +
                                                 quote(dir / "a.lrc") + " --quiet");
  REQUIRE_MESSAGE(spaced.code == 0, spaced.err);
  const ToolRun glued = lrc::test::run_tool(
      kBake, dir,
      quote(dir / "bar.obj") + " --spec=" + quote(dir / "spec.json") +
          " --weights=cotangent --precision=double --output=" + quote(dir / "b.lrc") + " --quiet");
  REQUIRE_MESSAGE(glued.code == 0, glued.err);
  CHECK(lrc::test::read_file(dir / "a.lrc") == lrc::test::read_file(dir / "b.lrc"));
  // The glued value is the value, not a flag: a bad one is named as before.
  const ToolRun bad = lrc::test::run_tool(kBake, dir,
                                          quote(dir / "bar.obj") + " --spec=" + quote(dir / "spec.json") +
                                              " --weights=cubic -o " + quote(dir / "c.lrc"));
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--weights must be uniform or cotangent, not \"cubic\"") != std::string::npos);

  const ToolRun pose_spaced = lrc::test::run_tool(
      kPose, dir,
      quote(dir / "a.lrc") + " --handle bend/tip --rotate 1,0,0,40 --translate -0.1,0,0 -o " +
          quote(dir / "a.obj"));
  REQUIRE_MESSAGE(pose_spaced.code == 0, pose_spaced.err);
  const ToolRun pose_glued = lrc::test::run_tool(
      kPose, dir,
      quote(dir / "a.lrc") +
          " --handle=bend/tip --rotate=1,0,0,40 --translate=-0.1,0,0 --output=" + quote(dir / "b.obj"));
  REQUIRE_MESSAGE(pose_glued.code == 0, pose_glued.err);
  CHECK(lrc::test::read_file(dir / "a.obj") == lrc::test::read_file(dir / "b.obj"));
  const ToolRun pose_other = lrc::test::run_tool(
      kPose, dir,
      quote(dir / "a.lrc") +
          " --handle=bend/tip --rotate=1,0,0,41 --translate=-0.1,0,0 --output=" + quote(dir / "c.obj"));
  REQUIRE_MESSAGE(pose_other.code == 0, pose_other.err);
  CHECK(lrc::test::read_file(dir / "a.obj") !=
        lrc::test::read_file(dir / "c.obj"));  // the value was read, not ignored

  const ToolRun morph_spaced = lrc::test::run_tool(
      kMorph, dir,
      quote(dir / "bar.obj") + " " + quote(dir / "a.obj") + " --steps 3 -o " + quote(dir / "m1.obj"));
  REQUIRE_MESSAGE(morph_spaced.code == 0, morph_spaced.err);
  const ToolRun morph_glued = lrc::test::run_tool(
      kMorph, dir,
      quote(dir / "bar.obj") + " " + quote(dir / "a.obj") + " --steps=3 --output=" + quote(dir / "m2.obj"));
  REQUIRE_MESSAGE(morph_glued.code == 0, morph_glued.err);
  const std::vector<std::string> files = dir.files();
  std::vector<std::string> morphs;
  for (const std::string& f : files)
    if (f.rfind("m1", 0) == 0 || f.rfind("m2", 0) == 0) morphs.push_back(f);
  REQUIRE(morphs.size() >= 2);
  REQUIRE(morphs.size() % 2 == 0);
  for (size_t k = 0; k < morphs.size() / 2; ++k) {  // sorted: every m1 file, then every m2 one
    CAPTURE(morphs[k]);
    CHECK(lrc::test::read_file(dir / morphs[k]) == lrc::test::read_file(dir / morphs[k + morphs.size() / 2]));
  }
}

TEST_CASE(
    "tool flags: lrc-bench-skin reads the shared meshes from --meshes DIR, --meshes=DIR or $LRC_MESHES, and "
    "takes a CHAR.glb") {
  if (!lrc::test::file_exists(kBenchSkin)) {
    MESSAGE("lrc-bench-skin is not built in this configuration: not checked");
    return;
  }
  TempDir dir;
  const char* env = std::getenv("LRC_MESHES");
  const std::string saved = env ? env : "";
  for (const std::string& args :
       {"--meshes " + quote(dir.path), "--meshes=" + quote(dir.path), std::string()}) {
    CAPTURE(args);
    if (args.empty()) setenv("LRC_MESHES", dir.path.c_str(), 1);  // the child inherits it
    const ToolRun run = lrc::test::run_tool(kBenchSkin, dir, args + " --frames=2 --iterations 1");
    if (env)
      setenv("LRC_MESHES", saved.c_str(), 1);
    else
      unsetenv("LRC_MESHES");
    REQUIRE_MESSAGE(run.code == 0, run.err);
    CHECK(run.out.find("skinned arm: ") != std::string::npos);
    CHECK(run.out.find("(fox.glb skipped: " + dir.path + "/fox.glb is absent)") != std::string::npos);
    CHECK(run.out.find("(cesium-man.glb skipped: " + dir.path + "/cesium-man.glb is absent)") !=
          std::string::npos);
  }
  const ToolRun missing = lrc::test::run_tool(kBenchSkin, dir, quote(dir / "none.glb") + " --frames 2");
  CHECK(missing.code == 1);
  CHECK(missing.err.find(dir / "none.glb") != std::string::npos);
  const std::string cesium = lrc::test::shared_mesh("cesium-man.glb");
  if (cesium.empty()) return;
  const ToolRun character =
      lrc::test::run_tool(kBenchSkin, dir, quote(cesium) + " --frames 2 --iterations 1");
  REQUIRE_MESSAGE(character.code == 0, character.err);
  CHECK(character.out.find(cesium + ": 2338 vertices, 19 joints") != std::string::npos);
  CHECK(character.out.find("clip animation0") != std::string::npos);  // its first clip
  CHECK(character.out.find("skinned arm") == std::string::npos);
  const ToolRun no_clip =
      lrc::test::run_tool(kBenchSkin, dir, quote(cesium) + " --clip=NoSuchClip --frames 2");
  CHECK(no_clip.code == 1);
  CHECK(no_clip.err.find("no clip NoSuchClip") != std::string::npos);
}
