// lrc-pose --instances N --threads T: N instances posed per frame by T threads on
// one shared asset give every instance the single job's bytes (instance 0 is written).
// --batch (ROIs solved 8 instances at a time, PoseJob::solve_roi_batch) too.
#include <doctest/doctest.h>

#include "lrc/offline/procedural.hpp"
#include "support/cli_run.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

using namespace lrc;
using namespace lrc::test;

TEST_CASE("lrc-pose: --instances N --threads T writes the single job's output and times the crowd") {
  const std::string tool = LRC_BINARY_DIR "/runtime/lrc-pose";
  REQUIRE(file_exists(tool));
  const offline::Mesh bar = offline::make_bar(8, 40, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {roi_where(
                                         bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.2; },
                                         [](const Eigen::Vector3d& x) { return x.z() > 0.95; })});
  TempDir dir("lrc-crowd-cli");
  write_file(dir / "bar.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  const std::string edit =
      quote(dir / "bar.lrc") + " --handle bend/tip --rotate 1,0,0,50 --translate 0,-0.1,0 --refine";
  const ToolRun single = run_tool(tool, dir, edit + " -o " + quote(dir / "one.obj"));
  REQUIRE_MESSAGE(single.code == 0, single.err);
  for (const char* crowd :
       {"--instances 5 --threads 2", "--instances 3 --threads 3", "--instances 1 --threads 2",
        "--instances 19 --threads 2 --batch", "--instances 1 --batch"}) {
    CAPTURE(crowd);
    const ToolRun run =
        run_tool(tool, dir, edit + " " + crowd + " --repeat 4 -o " + quote(dir / "crowd.obj"));
    REQUIRE_MESSAGE(run.code == 0, run.err);
    CHECK(read_file(dir / "crowd.obj") == read_file(dir / "one.obj"));
    CHECK(run.out.find("per-frame median: ") == 0);
  }
  const ToolRun five =
      run_tool(tool, dir, edit + " --instances 5 --threads 2 --repeat 2 -o " + quote(dir / "crowd.obj"));
  CHECK(five.out.find("5 instances on 2 threads") != std::string::npos);
  for (const char* bad : {"--instances 0", "--threads 0", "--instances 5 --threads 999"}) {
    CAPTURE(bad);
    const ToolRun run = run_tool(tool, dir, edit + " " + bad + " -o " + quote(dir / "bad.obj"));
    CHECK(run.code == 2);
    CHECK_FALSE(file_exists(dir / "bad.obj"));
  }
}
