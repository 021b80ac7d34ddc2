// lrc-pose's limits: a --instances crowd sized by the
// instance before anything is allocated, an allocation failure reported instead
// of an uncaught bad_alloc, --time held at the clip's ends however far out, and
// names from the command line echoed at most 64 bytes long (the baker's clip and
// joint names: test_skeleton_scale_chain.cpp).
#include "skinned_arm.hpp"

#include "lrc/animation.hpp"
#include "support/cli_run.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace lrc;
using namespace lrc::test;

namespace {

const std::string kTool = LRC_BINARY_DIR "/runtime/lrc-pose";

}  // namespace

TEST_CASE("lrc-pose: --instances is sized by the instance; an allocation failure is an error, not an abort") {
  REQUIRE(file_exists(kTool));
  const offline::Mesh bar = offline::make_bar(12, 60, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {roi_where(
                                         bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.2; },
                                         [](const Eigen::Vector3d& x) { return x.z() > 0.95; })});
  TempDir dir("lrc-pose-limits");
  write_file(dir / "bar.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  const std::string edit = quote(dir / "bar.lrc") + " --handle bend/tip --rotate 1,0,0,50";
  // The cap (100,000) times this bar's instance is beyond lrc-pose's 4 GiB: refused
  // before any crowd allocation, naming the instance size and the largest count.
  const ToolRun huge = run_tool(kTool, dir, edit + " --instances 100000 -o " + quote(dir / "crowd.obj"));
  CHECK(huge.code == 2);
  CHECK_FALSE(file_exists(dir / "crowd.obj"));
  const std::string at_most = "lrc-pose allocates at most 4096 MB for a crowd (at most ";
  REQUIRE_MESSAGE(huge.err.find(at_most) != std::string::npos, huge.err);
  CHECK(huge.err.find("--instances 100000: each instance of ") != std::string::npos);
  const size_t most = std::stoul(huge.err.substr(huge.err.find(at_most) + at_most.size()));
  const size_t kb = std::stoul(huge.err.substr(huge.err.find(" needs ") + 7));
  CAPTURE(huge.err);
  CHECK(most > 1000);
  CHECK(most < 100000);
  // The instance's own arithmetic: a 64-aligned workspace and 2 x 3 floats per render vertex.
  CHECK(kb * 1024 >=
        pose_workspace_size(b.asset.get()) + 24 * size_t(asset_render_vertex_count(b.asset.get())));
  // The message rounds the instance up to whole KB: each is in ((kb - 1) KB, kb KB].
  CHECK(double(most) * double(kb - 1) * 1024 < 4294967296.0);
  CHECK(double(most + 1) * double(kb) * 1024 > 4294967296.0);
  if (kAddressSanitizer) {
    skip("AddressSanitizer build: the address-space limit part");
    return;
  }
  // Within the cap but beyond a 256 MB address space: the allocation fails and is
  // reported (it was an uncaught std::bad_alloc, SIGABRT).
  const size_t instances = std::min<size_t>(most, 512 * 1024 / kb + 1);
  const ToolRun limited =
      run_tool("/bin/sh", dir,
               "-c " + quote("ulimit -v 262144; exec " + quote(kTool) + " " + edit + " --instances " +
                             std::to_string(instances) + " -o " + quote(dir / "crowd.obj")));
  CHECK_MESSAGE(limited.code == 1, limited.err);
  CHECK_MESSAGE(limited.err.find("lrc-pose: --instances " + std::to_string(instances) +
                                 ": out of memory for the crowd (") == 0,
                limited.err);
  CHECK_FALSE(file_exists(dir / "crowd.obj"));
}

TEST_CASE("lrc-pose: --time beyond the clip is held at its ends; echoed names are capped") {
  REQUIRE(file_exists(kTool));
  const BakedArm& b = arm();
  TempDir dir("lrc-pose-limits");
  write_file(dir / "arm.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  const std::string asset = quote(dir / "arm.lrc");
  AnimationInfo info;
  REQUIRE(asset_animation_info(b.asset.get(), uint32_t(find_animation(b.asset.get(), "twist")), &info) ==
          Status::ok);
  const auto pose_at = [&](const std::string& time, const std::string& out) {
    const ToolRun run =
        run_tool(kTool, dir, asset + " --animation twist --time " + time + " -o " + quote(dir / out));
    CHECK_MESSAGE(run.code == 0, std::string(time + ": " + run.err));
    return read_file(dir / out);
  };
  const std::string end = pose_at(std::to_string(double(info.duration)), "end.obj"),
                    start = pose_at("0", "start.obj");
  REQUIRE(end != start);
  CHECK(pose_at("1e39", "far.obj") == end);  // was "bad handle transform": 1e39 is an infinite float
  CHECK(pose_at("1e300", "far.obj") == end);
  CHECK(pose_at("-1e39", "far.obj") == start);

  // A long name is quoted by its first 64 bytes and its size (it was echoed whole;
  // 100 KB: Linux passes at most 128 KB in one argument).
  const std::string name(100000, 'n');
  for (const std::string& args :
       {"--animation " + name + " --time 1", "--joint " + name + " --rotate 0,0,1,30",
        "--handle " + name + " --rotate 0,0,1,30", "--skinning " + name, "--" + name}) {
    const ToolRun run = run_tool(kTool, dir, asset + " " + args + " -o " + quote(dir / "bad.obj"));
    CHECK(run.code != 0);
    CHECK(run.code < 128);
    CHECK_MESSAGE(run.err.size() < 20000, run.err.substr(0, 200));  // an unknown option adds the usage text
    CHECK_MESSAGE(run.err.find(std::string(65, 'n')) == std::string::npos, run.err.substr(0, 200));
    CHECK_MESSAGE(run.err.find("nnn... (1000") != std::string::npos,
                  run.err.substr(0, 200));  // 100000 or 100002 bytes
    CHECK_FALSE(file_exists(dir / "bad.obj"));
  }
}
