// lrc-pose on a skinned asset: no edit writes the rest pose; --joint NAME --rotate
// poses by joints (local frame, after the rest rotation, descendants follow, flags
// compose); --skinning lbs writes linear blend skinning of the same pose.
#include "skinned_arm.hpp"

#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

using namespace lrc;
using namespace lrc::test;

TEST_CASE("lrc-pose: --joint/--rotate poses a skinned asset by joints, --skinning lbs for comparison") {
  const std::string tool = LRC_BINARY_DIR "/runtime/lrc-pose";
  REQUIRE(file_exists(tool));
  const BakedArm& b = arm();
  TempDir dir("lrc-joint-cli");
  const std::string asset = quote(dir / "arm.lrc");
  write_file(dir / "arm.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  auto run = [&](const std::string& args) {
    const ToolRun r = run_tool(tool, dir, asset + " " + args + " -o " + quote(dir / "out.obj"));
    REQUIRE_MESSAGE(r.code == 0, r.err);
    return obj_positions(read_file(dir / "out.obj"));
  };
  const std::vector<Eigen::Vector3d>& rest = b.sample.mesh.positions;
  CHECK(max_distance(run(""), rest) < 1e-5);
  CHECK(max_distance(run("--skinning lbs"), rest) < 1e-5);

  SkeletonPose twist(b.asset.get());
  twist.rotate("elbow", 0, 0, 1, 150);
  CHECK(max_distance(run("--joint elbow --rotate 0,0,1,150"), twist.lrc()) < 1e-6);
  CHECK(max_distance(run("--joint elbow --rotate 0,0,1,150 --skinning lbs"), twist.lbs()) < 1e-6);
  CHECK(max_distance(run("--joint elbow --rotate 0,0,1,150 --skinning dqs"), twist.dqs()) < 1e-6);
  CHECK(max_distance(twist.dqs(), twist.lbs()) > 1e-3);  // the pose tells the two apart

  // Descendants follow and flags compose in order (two 60-degree turns are one of 120).
  SkeletonPose chain(b.asset.get());
  chain.rotate("shoulder", 0, 1, 0, 30);
  chain.rotate("elbow", 1, 0, 0, 120);
  const std::vector<Eigen::Vector3d> composed = run(
      "--joint shoulder --rotate 0,1,0,30 --joint elbow --rotate 1,0,0,60 --joint elbow --rotate 1,0,0,60");
  CHECK(max_distance(composed, chain.lrc()) < 1e-5);
  // The axis is in the joint's local frame: the elbow's local x is the world y, so
  // the wrist's tip moves in the x-z plane only (its y stays 1 up to the radius).
  const std::vector<Eigen::Vector3d> bent = run("--joint elbow --rotate 1,0,0,90");
  const Eigen::Vector3d tip = bent[rest.size() - 1];  // the top cap's centre
  CHECK(tip.y() == doctest::Approx(1.0).epsilon(1e-4));
  CHECK(tip.x() == doctest::Approx(offline::kArmLength - offline::kArmElbow).epsilon(1e-3));

  auto fails = [&](const std::string& args, int code, const std::string& message) {
    CAPTURE(args);
    const ToolRun r = run_tool(tool, dir, asset + " " + args + " -o " + quote(dir / "bad.obj"));
    CHECK(r.code == code);
    CHECK_MESSAGE(r.err.find(message) != std::string::npos, r.err);
    CHECK_FALSE(file_exists(dir / "bad.obj"));
  };
  fails("--joint knee --rotate 1,0,0,10", 1, "no joint \"knee\" in");
  fails("--joint knee --rotate 1,0,0,10", 1, "(it has: shoulder, elbow, wrist)");
  fails("--joint elbow", 2, "--joint elbow needs a --rotate");
  fails("--joint elbow --rotate 0,0,0,10", 2, "zero length");
  fails("--joint elbow --translate 0,1,0", 2, "a --joint takes --rotate only");
  fails("--joint elbow --rotate 1,0,0,10 --rotate 1,0,0,10", 2, "two --rotate");
  fails("--skinning dq", 2, "--skinning must be lrc, lbs or dqs");
  fails("--handle arm/elbow --rotate 1,0,0,10 --skinning lbs", 2, "--handle edits have no meaning");

  // An asset without a skeleton: --joint and --skinning lbs are refused by name.
  offline::BakeOptions plain;
  const std::vector<uint8_t> no_rig =
      offline::bake_asset(b.sample.mesh, {}, offline::build_topology(b.sample.mesh), b.sample.rois, plain)
          .bytes;
  write_file(dir / "plain.lrc", std::string(no_rig.begin(), no_rig.end()));
  const ToolRun r =
      run_tool(tool, dir, quote(dir / "plain.lrc") + " --skinning lbs -o " + quote(dir / "bad.obj"));
  CHECK(r.code == 1);
  CHECK(r.err.find("has no skeleton") != std::string::npos);
}
