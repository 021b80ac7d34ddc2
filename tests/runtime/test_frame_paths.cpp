// The per-frame job's two frame paths against each other. A ROI with one
// handle in linear mode takes the compact path (pose_job.cpp: M_i = I + a_i P + b_i D,
// two scalars per vertex gathered by the right-hand side, M materialized only for
// the refinement); a ROI with several handles takes the general one (nine scalars
// per vertex, Newton's polar). Harmonic weights are linear in the handle's boundary
// values, so one handle H1 u H2 has the weights w1 + w2 of the two handles H1 and H2:
// the same rigid edit given to both handles poses the same mesh by either path, up
// to float rounding. A wrong coefficient (a, b), a dropped constrained neighbour, a
// lost edge weight or a refinement that starts from the coefficient table instead of
// M all move vertices by far more than the tolerance.
#include <doctest/doctest.h>

#include "lrc/offline/procedural.hpp"
#include "lrc/offline/validate.hpp"
#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"

#include <cmath>
#include <string>

using namespace lrc;
using namespace lrc::test;

namespace {

struct Pair {
  Baked one, two;  // the same region, the top as one handle and as two
};

Pair bake_pair(offline::Precision precision, offline::LaplacianWeights weights) {
  const offline::Mesh bar = offline::make_bar(16, 120, 0.1, 2.0);
  offline::RoiSpec one, two;
  one.name = two.name = "roi";
  offline::HandleSpec h, h1, h2;
  h.name = "top", h1.name = "top+x", h2.name = "top-x";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const Eigen::Vector3d& x = bar.positions[v];
    if (x.z() <= 0.5) continue;
    one.region.push_back(v), two.region.push_back(v);
    if (x.z() <= 1.9) continue;
    h.vertices.push_back(v);
    (x.x() >= 0 ? h1 : h2).vertices.push_back(v);
  }
  REQUIRE(!h1.vertices.empty());
  REQUIRE(!h2.vertices.empty());
  one.handles = {h};
  two.handles = {h1, h2};
  offline::BakeOptions options;
  options.precision = precision;
  options.weights = weights;
  return {bake_and_load(bar, {one}, options), bake_and_load(bar, {two}, options)};
}

// The same rigid motion x -> A (x - c) + c + t for every handle of `asset`, whatever
// its pivot p: translation t + (A - I)(p - c).
std::vector<HandleTransform> edit(const Asset* asset, double degrees) {
  const float axis[3] = {1.0f, 0.2f, 0.1f}, t[3] = {0.05f, 0.15f, -0.02f}, c[3] = {0.0f, 0.0f, 2.0f};
  std::vector<HandleTransform> out;
  for (uint32_t h = 0; h < asset_handle_count(asset); ++h) {
    HandleInfo info;
    REQUIRE(asset_handle_info(asset, h, &info) == Status::ok);
    HandleTransform x = transform_axis_angle(axis, float(degrees * M_PI / 180), 1.0f, t);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        x.translation[i] += (x.linear[3 * i + j] - (i == j ? 1.0f : 0.0f)) * (info.pivot[j] - c[j]);
    out.push_back(x);
  }
  return out;
}

}  // namespace

TEST_CASE(
    "frame paths: one handle (compact path) poses as two handles with its union's weights (general path)") {
  for (const offline::Precision precision :
       {offline::Precision::single, offline::Precision::double_precision}) {
    for (const offline::LaplacianWeights weights :
         {offline::LaplacianWeights::uniform, offline::LaplacianWeights::cotangent}) {
      const Pair p = bake_pair(precision, weights);
      const double diag = offline::bounding_box_diagonal(p.one.mesh.positions);
      // The handle transforms are float in both precisions (1.2e-7 here), the solves
      // round differently (compact P, D sums against M's nine entries, closed-form
      // polar against Newton's) and the two bakes' weights differ by rounding.
      const double tolerance = precision == offline::Precision::single ? 1e-5 : 1e-6;
      for (const double degrees : {60.0, 170.0}) {
        const std::vector<HandleTransform> t1 = edit(p.one.asset.get(), degrees),
                                           t2 = edit(p.two.asset.get(), degrees);
        REQUIRE(t1.size() == 1);
        REQUIRE(t2.size() == 2);
        for (const Normalize normalize : {Normalize::automatic, Normalize::never}) {
          std::vector<Eigen::Vector3d> n1, n2;
          const auto x1 = pose(p.one.asset.get(), t1, Blend::linear, normalize, &n1);
          const auto x2 = pose(p.two.asset.get(), t2, Blend::linear, normalize, &n2);
          const double err = max_distance(x1, x2) / diag,
                       moved = max_distance(x1, p.one.mesh.positions) / diag;
          const double normal_err = max_distance(n1, n2);
          const std::string what = std::string(precision == offline::Precision::single ? "float" : "double") +
                                   ", " +
                                   (weights == offline::LaplacianWeights::uniform ? "uniform" : "cotangent") +
                                   ", " + (normalize == Normalize::never ? "raw" : "normalized");
          MESSAGE(what << ", " << degrees << " deg: max |one - two| = " << err << " x bbox diagonal (moved "
                       << moved << "), normals " << normal_err);
          CHECK(moved > 0.05);
          CHECK(err <= tolerance);
          CHECK(normal_err <=
                1e-3);  // unit normals of small faces amplify position rounding (170 degrees: 3e-4)
        }
        // The refinement starts from the frames M that the compact path materializes.
        const auto r1 = pose_refined(p.one.asset.get(), t1, 3);
        const auto r2 = pose_refined(p.two.asset.get(), t2, 3);
        const double err = max_distance(r1, r2) / diag;
        MESSAGE("refined k=3, " << degrees << " deg: max |one - two| = " << err << " x bbox diagonal");
        CHECK(err <= tolerance);
      }
    }
  }
}

// A translation (A = I exactly) makes every frame transform I, normalized or not:
// with Normalize::automatic it takes the unnormalized path (the loader's edge sums),
// so the two settings pose the same bits; and the result is the reference solver's.
TEST_CASE("frame paths: a translated handle poses the same bits normalized or not, and as the reference") {
  for (const offline::LaplacianWeights weights :
       {offline::LaplacianWeights::uniform, offline::LaplacianWeights::cotangent}) {
    const Pair p = bake_pair(offline::Precision::single, weights);
    const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0.3f, -0.1f, 0.05f};
    const std::vector<HandleTransform> shift = {transform_matrix(identity, t)};
    std::vector<Eigen::Vector3d> n_auto, n_never;
    const auto x_auto = pose(p.one.asset.get(), shift, Blend::linear, Normalize::automatic, &n_auto);
    const auto x_never = pose(p.one.asset.get(), shift, Blend::linear, Normalize::never, &n_never);
    CHECK(x_auto == x_never);
    CHECK(n_auto == n_never);
    const double diag = offline::bounding_box_diagonal(p.one.mesh.positions);
    const double err = max_distance(x_auto, reference_pose(p.one, offline::encode(p.one.mesh, p.one.topology),
                                                           shift, false)) /
                       diag;
    MESSAGE("translated handle: max |runtime - reference| = " << err << " x bbox diagonal");
    CHECK(err <= 1e-5);
    CHECK(max_distance(x_auto, p.one.mesh.positions) / diag > 0.05);
  }
}
