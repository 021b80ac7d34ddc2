// The bake's progress callback: every stage is reported in order, per
// ROI then for the whole asset, with a nondecreasing fraction, and the callback
// does not change the bytes.
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace lrc;

TEST_CASE("bake progress: stages in order, fractions nondecreasing, same bytes as without a callback") {
  const offline::Mesh bar = offline::make_bar(8, 20, 0.1, 1.0);
  const offline::Topology topo = offline::build_topology(bar);
  std::vector<offline::RoiSpec> rois = {test::roi_where(
                                            bar, "low", [](const Eigen::Vector3d& x) { return x.z() < 0.3; },
                                            [](const Eigen::Vector3d& x) { return x.z() < 0.05; }),
                                        test::roi_where(
                                            bar, "high", [](const Eigen::Vector3d& x) { return x.z() > 0.6; },
                                            [](const Eigen::Vector3d& x) { return x.z() > 0.95; })};
  std::vector<std::string> seen;
  double last = -1;
  offline::BakeOptions options;
  options.progress = [&](const offline::BakeProgress& p) {
    CHECK(p.roi_count == 2);
    CHECK(p.fraction >= last);
    CHECK(p.fraction <= 1.0);
    last = p.fraction;
    seen.push_back(std::string(p.stage) + (p.roi_name ? " " + *p.roi_name : "") + " " +
                   std::to_string(p.roi));
  };
  const offline::BakeResult with = offline::bake_asset(bar, {}, topo, rois, options);
  const offline::BakeResult without = offline::bake_asset(bar, {}, topo, rois);
  CHECK(with.bytes == without.bytes);
  const std::vector<std::string> expected = {"factoring low 0", "weights low 0", "factoring high 1",
                                             "weights high 1",  "normals 2",     "writing 2"};
  CHECK(seen == expected);
  CHECK(last > 0.99);  // every ROI done before the whole-asset stages
}
