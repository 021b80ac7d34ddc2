// What drives each joint's vertices, as `lrc-bake --inspect CHAR.glb` and `lrc-bake
// --rig skin` report it (docs/skins.md "Rig from the skin"), on CesiumMan and the fox
// (../shared/meshes; skipped with a message when absent).
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

using lrc::test::contains;

TEST_CASE(
    "lrc-bake --inspect CHAR.glb: joints, clips, and per joint its max weight and what drives its vertices") {
  const std::string path = lrc::test::shared_mesh("fox.glb");
  if (path.empty()) return;
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  lrc::test::TempDir dir;
  const auto text = lrc::test::run_tool(bake, dir, "--inspect " + lrc::test::quote(path));
  REQUIRE(text.code == 0);
  CHECK(contains(text.out, "skin: 24 joints, 3 clip(s): Survey ("));
  CHECK(contains(text.out, "--rig skin: 16 handles (0 of them peaks)"));
  CHECK(contains(text.out, "  b_Head_05: max weight 1.000 over "));
  CHECK(contains(text.out, "  b_LeftFoot01_017: max weight 0.840 over "));
  CHECK(contains(text.out,
                 "  b_LeftFoot01_017: max weight 0.840 over 18 vertices; no handle of its own: its vertices "
                 "turn with the handles"));
  CHECK(contains(text.out, "  b_Root_00: no weighted vertex (moves none)"));

  const auto json =
      lrc::test::run_tool(bake, dir, "--inspect " + lrc::test::quote(path) + " --json --peaks all");
  REQUIRE(json.code == 0);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  REQUIRE(j["gltf_meshes"].size() == 1);
  CHECK(j["gltf_meshes"][0]["imported"] == true);
  CHECK(j["gltf_meshes"][0]["skin"] == 0);
  const auto& joints = j["skin"]["joints"];
  REQUIRE(joints.size() == 24);
  CHECK(j["skin"]["clips"].size() == 3);
  CHECK(j["skin"]["peak_handles"] == 6);
  size_t peaks = 0;
  for (const auto& joint : joints) {
    if (joint["drive"] != "peak") continue;
    ++peaks;
    CHECK(joint["handle_vertices"].get<size_t>() >= 1);
    CHECK(joint["min_handle_weight"].get<double>() >= joint["max_weight"].get<double>() - 0.1);
    CHECK(joint["max_weight"].get<double>() < 0.9);
  }
  CHECK(peaks == 6);

  // The bake prints the same per-joint lines.
  const auto run = lrc::test::run_tool(
      bake, dir, lrc::test::quote(path) + " --rig skin --peaks all -o " + lrc::test::quote(dir / "f.lrc"));
  REQUIRE(run.code == 0);
  CHECK(contains(run.out, "rig from skin: 24 joints, 22 handles (core weight 0.9; 6 peaks, margin 0.1)"));
  CHECK(contains(run.out, "  b_LeftFoot01_017: max weight 0.840 over "));
  CHECK(contains(run.out, "handle: its peak, "));
  CHECK(contains(run.err,
                 "6 joint(s) have fewer than 3 vertices weighted >= 0.9: their handles are their peaks"));
  const auto bad = lrc::test::run_tool(
      bake, dir, lrc::test::quote(path) + " --rig skin --peaks some -o " + lrc::test::quote(dir / "g.lrc"));
  CHECK(bad.code == 2);
  CHECK(contains(bad.err, "--peaks must be unreached or all, not \"some\""));
}
