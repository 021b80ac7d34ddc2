// ROI spec parsing: selections resolve as documented (docs/roi-spec.md), and bad
// specs are an Error naming the place (the lrc-bake CLI cases are in test_bake_errors.cpp).
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/roi_spec.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <string>

using namespace lrc::offline;

namespace {

std::string error_of(const std::string& json, const Mesh& mesh, const Topology& topo) {
  try {
    parse_roi_spec(json, mesh, topo, "spec.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("roi spec: selections resolve to the documented vertex sets") {
  const Mesh grid = make_grid(6, 5);  // 7 x 6 vertices, vertex (i, j) = 7 j + i
  const Topology topo = build_topology(grid);
  const auto rois = parse_roi_spec(R"({"rois": [{"name": "r",
      "region": {"rings": {"around": {"indices": [24]}, "count": 1}},
      "handles": [{"name": "h", "select": {"indices": [24]}, "pivot": [1, 2, 3]}]}]})",
                                   grid, topo);
  REQUIRE(rois.size() == 1);
  CHECK(rois[0].region.size() == 7);  // vertex 24 and its 6 neighbours on the triangulated grid
  CHECK(rois[0].handles[0].vertices == std::vector<uint32_t>{24});
  CHECK(rois[0].handles[0].pivot->isApprox(Eigen::Vector3d(1, 2, 3)));
  const auto all = parse_roi_spec(R"({"rois": [{"name": "all", "region": {"all": true},
      "handles": [{"name": "c", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.01}}}]}]})",
                                  grid, topo);
  CHECK(all[0].region.size() == grid.positions.size());
  CHECK(all[0].handles[0].vertices == std::vector<uint32_t>{0});
}

TEST_CASE("roi spec: malformed JSON, overflowing numbers and unknown keys are errors that say where") {
  const Mesh grid = make_grid(6, 5);
  const Topology topo = build_topology(grid);
  // Found by fuzz_roi_spec: nlohmann reports number overflow as out_of_range, not parse_error.
  CHECK(error_of(R"({"rois": [{"name": 1e99999}]})", grid, topo).find("invalid JSON") != std::string::npos);
  CHECK(error_of("{", grid, topo).find("spec.json: invalid JSON") != std::string::npos);
  CHECK(
      error_of(
          R"({"rois": [{"name": "a", "region": {"all": true}, "handles": [{"name": "h", "selct": {"all": true}}]}]})",
          grid, topo)
          .find("rois[0].handles[0]: unknown key \"selct\"") != std::string::npos);
  CHECK(error_of(R"({"rois": [{"name": "a", "region": {"indices": [420]}, "handles": []}]})", grid, topo)
            .find("rois[0].region.indices[0]: vertex 420 out of range") != std::string::npos);
}

namespace {

// A spec whose region is `levels` nested "rings" around vertex 24 (count 0 each).
std::string nested_rings_spec(int levels) {
  std::string region = R"({"indices": [24]})";
  for (int k = 0; k < levels; ++k) region = R"({"rings": {"count": 0, "around": )" + region + "}}";
  return R"({"rois": [{"name": "r", "region": )" + region +
         R"(, "handles": [{"name": "h", "select": {"indices": [24]}}]}]})";
}

}  // namespace

TEST_CASE("roi spec: a huge ring count stops when the front is empty (issue 10 item 4)") {
  const Mesh grid = make_grid(6, 5);
  const Topology topo = build_topology(grid);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rois = parse_roi_spec(R"({"rois": [{"name": "r",
      "region": {"rings": {"around": {"indices": [0]}, "count": 9223372036854775807}},
      "handles": [{"name": "h", "select": {"indices": [24]}}]}]})",
                                   grid, topo);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));  // no spinning on an empty front
  REQUIRE(rois.size() == 1);
  CHECK(rois[0].region.size() ==
        grid.positions.size());  // the grid is connected: the rings reach every vertex
}

TEST_CASE("roi spec: nesting is limited with an error naming the limit (issue 10 item 4)") {
  const Mesh grid = make_grid(6, 5);
  const Topology topo = build_topology(grid);
  // 16 nested rings are accepted, 17 are refused by select(); 50,000 (which overflowed the stack) by the
  // pre-parse scan.
  CHECK(parse_roi_spec(nested_rings_spec(16), grid, topo).at(0).region == std::vector<uint32_t>{24});
  CHECK(error_of(nested_rings_spec(17), grid, topo).find("nested deeper than 16 levels of \"rings\"") !=
        std::string::npos);
  CHECK(error_of(nested_rings_spec(50000), grid, topo).find("spec.json: JSON nested deeper than 64 levels") !=
        std::string::npos);
  CHECK(error_of(std::string(100000, '[') + std::string(100000, ']'), grid, topo)
            .find("nested deeper than 64 levels (at byte 64)") != std::string::npos);
  // Brackets inside strings do not count.
  CHECK(error_of(R"({"rois": [{"name": ")" + std::string(40, '[') + R"("}]})", grid, topo)
            .find("nested deeper") == std::string::npos);
}
