// A checksum-valid asset whose factor is not the Cholesky factor of the ROI's
// free-vertex Laplacian. The attack: replace the factor by that of L_ff - x x^T / g,
// with x orthogonal to a fixed probe vector (one a loader could use if its probe did
// not change between loads) and g chosen so that the last pivot vanishes (set to
// 1e-30 in float, 1e-100 in double), then reseal the checksum. A loader that checks
// only that one probe accepts it, and the pose is NaN (float) / Inf (double). It must
// be refused at load (bad_factor) or the pose refused with a Status, never NaN
// output. Also: the per-frame guard itself.
#include "lrc/format.hpp"
#include "lrc/offline/procedural.hpp"
#include "solve_guard.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

const Baked& bar_asset(bool dbl) {
  static const offline::Mesh bar = offline::make_bar(6, 16, 0.1, 1.0);
  auto rois = [] {
    return std::vector<offline::RoiSpec>{roi_where(
        bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
        [](const Eigen::Vector3d& x) { return x.z() > 0.95; })};
  };
  static const Baked f = bake_and_load(bar, rois(), offline::Precision::single);
  static const Baked d = bake_and_load(bar, rois(), offline::Precision::double_precision);
  return dbl ? d : f;
}

template <class T>
T* section(std::vector<uint8_t>& b, uint32_t tag) {
  const auto* table = reinterpret_cast<const format::SectionEntry*>(b.data() + sizeof(format::Header));
  for (uint32_t s = 0; s < reinterpret_cast<const format::Header*>(b.data())->section_count; ++s)
    if (table[s].tag == tag) return reinterpret_cast<T*>(b.data() + table[s].offset);
  FAIL("section not found");
  return nullptr;
}

void reseal(std::vector<uint8_t>& b) {
  auto* h = reinterpret_cast<format::Header*>(b.data());
  h->checksum = format::crc32(b.data() + sizeof(format::Header), b.size() - sizeof(format::Header));
}

// A fixed probe, the same at every load: v_k = 0.5 + (LCG state >> 8) / 2^24.
std::vector<double> old_fixed_probe(uint32_t n) {
  std::vector<double> v(n);
  uint32_t state = 0x9E3779B9u;
  for (uint32_t k = 0; k < n; ++k) {
    state = state * 1664525u + 1013904223u;
    v[k] = 0.5 + double(state >> 8) / double(1u << 24);
  }
  return v;
}

// Rewrites the trailing 2x2 block of ROI 0's factor: L' L'^T = L L^T - x x^T / g with
// x = (v_n, -v_{n-1}) on the last two rows (orthogonal to the fixed probe v) and g making
// the updated block singular; the last pivot is then set to `last_pivot`. The
// sparsity pattern is unchanged (the trailing block of a factor is dense).
template <class T>
std::vector<uint8_t> attack(const std::vector<uint8_t>& original, double last_pivot) {
  std::vector<uint8_t> b = original;
  const auto& roi = section<format::RoiRecord>(b, format::kRois)[0];
  const uint32_t n = roi.free_count;
  REQUIRE(n >= 2);
  const uint32_t* cols = section<uint32_t>(b, format::kFactorColumns) + roi.free_begin;
  const uint32_t* rows = section<uint32_t>(b, format::kFactorRows) + roi.factor_begin;
  T* vals = section<T>(b, format::kFactorValues) + roi.factor_begin;
  const uint32_t c1 = cols[n - 2], c2 = cols[n - 1];
  REQUIRE(cols[n - 1] - cols[n - 2] == 2);  // column n-2: its diagonal and row n-1
  REQUIRE(rows[c1 + 1] == n - 1);
  // Trailing block of L L^T contributed by the last two columns: B B^T, B = [a 0; b c].
  const double a = vals[c1], bb = vals[c1 + 1], c = vals[c2];
  const double s11 = a * a, s21 = a * bb, s22 = bb * bb + c * c;
  const std::vector<double> v = old_fixed_probe(n);
  const double x1 = v[n - 1], x2 = -v[n - 2];
  // g = x^T (B B^T)^-1 x makes B B^T - x x^T / g singular.
  const double det = s11 * s22 - s21 * s21;
  const double g = (x1 * x1 * s22 - 2 * x1 * x2 * s21 + x2 * x2 * s11) / det;
  const double t11 = s11 - x1 * x1 / g, t21 = s21 - x1 * x2 / g;
  REQUIRE(t11 > 0);
  const double na = std::sqrt(t11), nb = t21 / na;
  vals[c1] = T(na);
  vals[c1 + 1] = T(nb);
  vals[c2] = T(last_pivot);
  reseal(b);
  return b;
}

// Either refused at load, or the pose refused with a Status and untouched outputs; never NaN.
void require_refused(const std::vector<uint8_t>& bytes, Status expected_load) {
  Asset* asset = nullptr;
  const Status s = load_asset(bytes.data(), bytes.size(), &asset);
  CHECK(s == expected_load);
  if (s != Status::ok) {
    CHECK(asset == nullptr);
    return;
  }
  AssetPtr keep(asset);
  PoseBuffers p(asset, 7.0f);
  const float axis[3] = {1, 0, 0};
  for (HandleTransform& h : p.handles) h = transform_axis_angle(axis, 0.8f);
  const Status pose = p.job(Blend::linear, Normalize::always).run();
  if (pose == Status::ok) {
    for (float f : p.positions) REQUIRE(std::isfinite(f));
  } else {
    for (float f : p.positions) REQUIRE(f == 7.0f);
  }
}

}  // namespace

TEST_CASE(
    "pose attack: the issue-10 factor (L_ff - x x^T/g, x orthogonal to the old probe, last pivot 1e-30) is "
    "refused") {
  SUBCASE("float, last pivot 1e-30") {
    require_refused(attack<float>(bar_asset(false).bytes, 1e-30), Status::bad_factor);
  }
  SUBCASE("double, last pivot 1e-100") {
    require_refused(attack<double>(bar_asset(true).bytes, 1e-100), Status::bad_factor);
  }
  SUBCASE("the unmodified assets still load (the attack, not the resealing, is what is refused)") {
    for (bool dbl : {false, true}) {
      std::vector<uint8_t> b = bar_asset(dbl).bytes;
      reseal(b);
      Asset* a = nullptr;
      CHECK(load_asset(b.data(), b.size(), &a) == Status::ok);
      destroy_asset(a);
    }
  }
}

TEST_CASE("pose attack: a pivot that satisfies the pivot bound still fails the random probes") {
  // Same update, but the last pivot is kept at sqrt(1/n) >= the lower bound: only
  // the probes (drawn at load time) can see that L L^T != L_ff.
  for (bool dbl : {false, true}) {
    CAPTURE(dbl);
    const std::vector<uint8_t>& original = bar_asset(dbl).bytes;
    std::vector<uint8_t> copy = original;
    const uint32_t n = section<format::RoiRecord>(copy, format::kRois)[0].free_count;
    const double pivot = std::sqrt(1.0 / n);
    const std::vector<uint8_t> b = dbl ? attack<double>(original, pivot) : attack<float>(original, pivot);
    for (int repeat = 0; repeat < 20; ++repeat)
      require_refused(b, Status::bad_factor);  // fresh probes each load
  }
}

TEST_CASE("pose guard: non-finite or absurd displacements are refused, genuine ones pass") {
  // 4 free vertices, 4 lanes; D = 0.1, h = 0.05, sigma = 1: bound = 4 (0.1 + 2 sqrt(4 * 16) (0.05 + 0.1)) +
  // 5e-8 ~ 10.
  std::vector<float> x(16, 0.0f);
  const double D2 = 0.01, h2 = 0.0025, s2 = 1.0;
  CHECK(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  x[5] = 5.0f;  // within the bound
  CHECK(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  x[5] = 50.0f;  // far beyond what the solve can produce for these inputs
  CHECK_FALSE(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  x[5] = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  x[5] = std::numeric_limits<float>::infinity();
  CHECK_FALSE(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  x[5] = 1e20f;  // its square overflows float: still refused, not accepted as Inf <= limit
  CHECK_FALSE(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
  std::vector<double> y(12, 0.0);
  y[11] = 1e200;
  CHECK_FALSE(detail::displacements_plausible(y.data(), 3, 4, 16, D2, h2, s2));
  // The pad lane is not read.
  x.assign(16, 0.0f);
  x[3] = std::numeric_limits<float>::quiet_NaN();
  CHECK(detail::displacements_plausible(x.data(), 4, 4, 16, D2, h2, s2));
}

TEST_CASE("pose guard: genuine extreme edits on a genuine asset pass the guard") {
  // Extreme accepted transforms (1e4 I, 1e7 translation, 1e-6 scale, a 1e2 shear) on
  // both blends and precisions: ok (the guard must not refuse what a genuine factor solves).
  for (bool dbl : {false, true}) {
    const Asset* a = bar_asset(dbl).asset.get();
    const float big[9] = {1e4f, 0, 0, 0, 1e4f, 0, 0, 0, 1e4f},
                tiny[9] = {1e-6f, 0, 0, 0, 1e-6f, 0, 0, 0, 1e-6f};
    const float shear[9] = {1, 1e2f, 0, 0, 1, 0, 0, 0, 1}, t[3] = {1e7f, -1e7f, 1e7f};
    for (const float* m : {big, tiny, shear})
      for (Blend blend : {Blend::linear, Blend::rotation})
        for (Normalize nz : {Normalize::never, Normalize::always}) {
          PoseBuffers p(a);
          for (HandleTransform& h : p.handles) h = transform_matrix(m, t);
          CAPTURE(dbl);
          CAPTURE(m[0]);
          REQUIRE(p.job(blend, nz).run() == Status::ok);
          for (float f : p.positions) REQUIRE(std::isfinite(f));
        }
  }
}

TEST_CASE("asset load: a vertex movable in two ROIs is refused (bad_mesh)") {
  // Two solves would both write it. ROI 1's first free vertex is remapped onto
  // ROI 0's first free vertex (a dirty vertex, so only this check can see it).
  static const offline::Mesh bar = offline::make_bar(6, 16, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {roi_where(
                                          bar, "low", [](const Eigen::Vector3d& x) { return x.z() < 0.3; },
                                          [](const Eigen::Vector3d& x) { return x.z() < 0.05; }),
                                      roi_where(
                                          bar, "high", [](const Eigen::Vector3d& x) { return x.z() > 0.6; },
                                          [](const Eigen::Vector3d& x) { return x.z() > 0.95; })});
  for (bool edit : {false, true}) {
    std::vector<uint8_t> bytes = b.bytes;
    const auto* rois = section<format::RoiRecord>(bytes, format::kRois);
    uint32_t* map = section<uint32_t>(bytes, format::kRegionMap);
    if (edit) {
      // A free vertex of ROI 1 whose neighbours are all free: its own faces keep a
      // moving corner, so the dirty-face lists stay consistent without it.
      const uint32_t* adj_begin = section<uint32_t>(bytes, format::kAdjacencyBegin) + rois[1].free_begin + 1;
      const uint32_t* adj = section<uint32_t>(bytes, format::kAdjacency) + rois[1].adjacency_begin;
      uint32_t pick = rois[1].free_count;
      for (uint32_t k = 0; k < rois[1].free_count && pick == rois[1].free_count; ++k) {
        bool interior = true;
        for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e)
          interior = interior && adj[e] < rois[1].free_count;
        if (interior) pick = k;
      }
      REQUIRE(pick < rois[1].free_count);
      map[rois[1].region_begin + pick] = map[rois[0].region_begin];
    }
    reseal(bytes);
    Asset* a = nullptr;
    CHECK(load_asset(bytes.data(), bytes.size(), &a) == (edit ? Status::bad_mesh : Status::ok));
    destroy_asset(a);
  }
}
