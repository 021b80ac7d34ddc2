// The ROI-local order (the elimination order, which is also the order the runtime
// stores and sweeps a ROI's vertices in) changes the asset's bytes and the factor's
// fill, never the posed result beyond float round-off: AMD and
// METIS nested dissection bakes of the same ROIs pose alike, and both match the
// paper's two-system reference solver to the reference tests' 1e-5 of the bounding box.
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace lrc;
using namespace lrc::test;

namespace {

// Two ROIs on a bar (about 1,500 and 1,900 free vertices), three handles.
std::vector<offline::RoiSpec> bar_rois(const offline::Mesh& m) {
  std::vector<offline::RoiSpec> rois(2);
  rois[0].name = "lower";
  rois[1].name = "upper";
  offline::HandleSpec side, tip, ring;
  side.name = "side", tip.name = "tip", ring.name = "ring";
  for (uint32_t v = 0; v < m.positions.size(); ++v) {
    const Eigen::Vector3d& x = m.positions[v];
    if (x.z() > 0.05 && x.z() < 0.45) {
      rois[0].region.push_back(v);
      if (std::fabs(x.z() - 0.25) < 0.01 && x.x() > 0.05) side.vertices.push_back(v);
    }
    if (x.z() > 0.5) {
      rois[1].region.push_back(v);
      if (x.z() > 0.98)
        tip.vertices.push_back(v);
      else if (std::fabs(x.z() - 0.75) < 0.01)
        ring.vertices.push_back(v);
    }
  }
  rois[0].handles = {side};
  rois[1].handles = {tip, ring};
  return rois;
}

Baked bake_ordered(const offline::Mesh& mesh, const std::vector<offline::RoiSpec>& rois,
                   offline::Ordering ordering, offline::Precision precision = offline::Precision::single) {
  offline::BakeOptions options;
  options.ordering = ordering;
  options.precision = precision;
  return bake_and_load(mesh, rois, options);
}

HandleTransform rigid(const float (&axis)[3], float degrees, const float (&t)[3]) {
  HandleTransform h = transform_axis_angle(axis, degrees * 3.14159265f / 180.0f);
  for (int i = 0; i < 3; ++i) h.translation[i] = t[i];
  return h;
}

uint32_t factor_nonzeros(const Asset* a, uint32_t roi) {
  RoiInfo info;
  REQUIRE(asset_roi_info(a, roi, &info) == Status::ok);
  return info.factor_nonzeros;
}

}  // namespace

TEST_CASE(
    "bake order: AMD and METIS nested dissection bakes pose the same, and both match the reference solver") {
  if (!offline::nested_dissection_available())
    return skip("lrc::offline was built without METIS (libmetis-dev)");
  const offline::Mesh bar = offline::make_bar(16, 200, 0.1, 1.0);
  const std::vector<offline::RoiSpec> rois = bar_rois(bar);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const bool dbl = precision == offline::Precision::double_precision;
    CAPTURE(dbl);
    const Baked amd = bake_ordered(bar, rois, offline::Ordering::amd, precision);
    const Baked nd = bake_ordered(bar, rois, offline::Ordering::nested_dissection, precision);
    // Different orders, different factors: the comparison below is not of one asset with itself.
    REQUIRE(amd.bytes != nd.bytes);
    for (uint32_t r = 0; r < 2; ++r) {
      RoiInfo info;
      REQUIRE(asset_roi_info(nd.asset.get(), r, &info) == Status::ok);
      REQUIRE(info.free_count > 1000);
      MESSAGE("ROI " << r << ": " << info.free_count << " free, factor nonzeros AMD "
                     << factor_nonzeros(amd.asset.get(), r) << ", nested dissection "
                     << factor_nonzeros(nd.asset.get(), r));
    }

    const double diag = offline::bounding_box_diagonal(bar.positions);
    const offline::Encoding enc = offline::encode(bar, amd.topology);
    const float shear[9] = {1.0f, 0.3f, 0.0f, 0.0f, 1.1f, 0.0f, 0.1f, 0.0f, 0.9f};
    const float shift[3] = {0.01f, 0.0f, -0.02f};
    struct Edit {
      const char* what;
      std::vector<HandleTransform> t;
      Blend blend;
      Normalize normalize;
    };
    const Edit edits[] = {
        {"three rigid handles, normalized",
         {rigid({0, 1, 0}, 30, {0.02f, 0, 0}), rigid({1, 0.2f, 0}, 60, {0, 0.05f, 0}),
          rigid({0, 0, 1}, 20, {0, 0, 0})},
         Blend::linear,
         Normalize::automatic},
        {"rigid, not normalized",
         {rigid({0, 1, 0}, 30, {0.02f, 0, 0}), rigid({1, 0.2f, 0}, 60, {0, 0.05f, 0}), transform_identity()},
         Blend::linear,
         Normalize::never},
        {"shear (never normalized)",
         {transform_matrix(shear, shift), transform_matrix(shear), transform_identity()},
         Blend::linear,
         Normalize::automatic},
        {"rotation blend, 170 degrees",
         {rigid({0, 1, 0}, 10, {0, 0, 0}), rigid({0, 0, 1}, 170, {0, 0.02f, 0}), transform_identity()},
         Blend::rotation,
         Normalize::automatic},
    };
    for (const Edit& e : edits) {
      const std::string what = e.what;
      CAPTURE(what);
      std::vector<Eigen::Vector3d> amd_normals, nd_normals;
      const auto by_amd = pose(amd.asset.get(), e.t, e.blend, e.normalize, &amd_normals);
      const auto by_nd = pose(nd.asset.get(), e.t, e.blend, e.normalize, &nd_normals);
      const double moved = max_distance(by_amd, bar.positions) / diag;
      REQUIRE(moved > 0.01);  // the edit moves the bar: the orders are compared on a deformation
      const double between = max_distance(by_amd, by_nd) / diag;
      const double normals_between = max_distance(amd_normals, nd_normals);
      MESSAGE(std::string(e.what) << (dbl ? " (double)" : " (float)") << ": max |AMD - ND| = " << between
                                  << " x bbox diagonal, normals " << normals_between << " (max displacement "
                                  << moved << ")");
      CHECK(between <= (dbl ? 1e-10 : 1e-5));
      CHECK(normals_between <= (dbl ? 1e-6 : 1e-4));
    }
    // Both against the paper's two-system solver (linear blend, not normalized).
    const std::vector<HandleTransform> t = edits[1].t;
    const auto reference = reference_pose(nd, enc, t, false);
    CHECK(max_distance(pose(nd.asset.get(), t, Blend::linear, Normalize::never), reference) / diag <= 1e-5);
    CHECK(max_distance(pose(amd.asset.get(), t, Blend::linear, Normalize::never), reference) / diag <= 1e-5);
  }
}

TEST_CASE("bake order: the default is AMD; nested dissection bakes are deterministic") {
  const offline::Mesh bar = offline::make_bar(16, 200, 0.1, 1.0);
  const std::vector<offline::RoiSpec> rois = bar_rois(bar);
  const offline::Topology topology = offline::build_topology(bar);
  const std::vector<uint8_t> by_default = offline::bake_asset(bar, {}, topology, rois).bytes;
  CHECK(by_default == bake_ordered(bar, rois, offline::Ordering::amd).bytes);
  if (!offline::nested_dissection_available())
    return skip("lrc::offline was built without METIS (libmetis-dev)");
  const std::vector<uint8_t> nd = bake_ordered(bar, rois, offline::Ordering::nested_dissection).bytes;
  CHECK(nd != by_default);
  CHECK(nd == bake_ordered(bar, rois, offline::Ordering::nested_dissection).bytes);
}
