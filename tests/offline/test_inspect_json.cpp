// `lrc-bake --inspect --json` with names that are not UTF-8: the JSON library throws
// on them unless told otherwise; invalid bytes become U+FFFD.
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include "support/cli_run.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace {

const std::string kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

}  // namespace

TEST_CASE("inspect: inspection_json replaces invalid UTF-8 in the file name and the messages") {
  lrc::offline::Inspection in = lrc::offline::inspect_mesh(lrc::offline::make_bar(4, 6, 0.1, 1.0));
  REQUIRE(in.bakeable());
  in.report.warnings.push_back(
      "bad\xFF"
      "name.obj: a warning quoting the name");
  const std::string name =
      "bad\xFF\xFE"
      "name.obj";
  std::string text;
  REQUIRE_NOTHROW(text = lrc::offline::inspection_json(in, name));
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j["file"] == "bad" + kReplacement + kReplacement + "name.obj");
  CHECK(j["warnings"].back() == "bad" + kReplacement + "name.obj: a warning quoting the name");
  CHECK(j["bakeable"] == true);
  // Valid UTF-8 is kept as it is.
  CHECK(nlohmann::json::parse(lrc::offline::inspection_json(in, "caf\xC3\xA9.obj"))["file"] ==
        "caf\xC3\xA9.obj");
}

TEST_CASE("inspect: lrc-bake --inspect --json on a file whose name is not UTF-8") {
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  REQUIRE(lrc::test::file_exists(bake));
  lrc::test::TempDir dir;
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 6, 0.1, 1.0);
  const std::string path = dir / "m\xFF.obj";
  lrc::tools::write_obj_file(path, bar.positions, bar.faces);
  const lrc::test::ToolRun run =
      lrc::test::run_tool(bake, dir, "--inspect " + lrc::test::quote(path) + " --json");
  CHECK_MESSAGE(run.code == 0, run.err);
  nlohmann::json j;
  REQUIRE_NOTHROW(j = nlohmann::json::parse(run.out));
  CHECK(j["file"] == dir.path + "/m" + kReplacement + ".obj");
  CHECK(j["vertices"] == bar.positions.size());
}
