// The refinement's covariances (runtime/src/covariance_kernel.hpp): fan_covariance4_simd
// against fan_covariance_scalar<float, 4>, bit for bit: every free vertex's covariance,
// its energy, and the weighted edge vectors handed to the constrained neighbours, in
// order; uniform and weighted, with and without the energy, on a random graph with
// frames far from rotations and NaN in the rows' unused fourth lanes.
#include "arap_refine.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include "edge_graph.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

using lrc::detail::Mat3;

struct FanCase : lrc::test::EdgeGraph {
  std::vector<Mat3<float>> m;
  std::vector<float> d_storage;
  float* d = nullptr;  // 4 lanes per vertex, 16-byte aligned

  FanCase(uint32_t free_count, uint32_t vertex_count, std::mt19937&& rng)
      : EdgeGraph(free_count, vertex_count, rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (uint32_t v = 0; v < nv; ++v) {
      Mat3<float> r = Mat3<float>::identity();
      for (float& x : r.m) x += (v % 2 ? 0.1f : 1.2f) * unit(rng);
      m.push_back(r);
    }
    d_storage.assign(4 * size_t(nv) + 4, 0.0f);
    d = d_storage.data();
    while (reinterpret_cast<uintptr_t>(d) % 16) ++d;
    for (uint32_t v = 0; v < nv; ++v) {
      for (int i = 0; i < 3; ++i) d[4 * size_t(v) + size_t(i)] = 0.3f * unit(rng);
      d[4 * size_t(v) + 3] = std::numeric_limits<float>::quiet_NaN();
    }
  }

  lrc::detail::RoiView<float> view(bool weighted) const {
    lrc::detail::RoiView<float> v{};
    v.free_count = nf, v.vertex_count = nv;
    v.adjacency_begin = adj_begin.data(), v.adjacency = adj.data();
    v.edge_weights = weighted ? edge_w.data() : nullptr, v.rest_edges = rest_edges.data();
    return v;
  }
};

// What one form gives for every free vertex: S (9 floats), the energy, then each
// constrained edge's (e, j, c).
template <bool Weighted, bool Energy, bool Simd>
std::vector<float> run(const FanCase& c) {
  const lrc::detail::RoiView<float> v = c.view(Weighted);
  std::vector<float> out;
  for (uint32_t k = 0; k < c.nf; ++k) {
    Mat3<float> s;
    float energy = -1.0f;
    const auto constrained = [&](uint32_t e, uint32_t j, const float* cv) {
      out.push_back(float(e)), out.push_back(float(j));
      for (int i = 0; i < 3; ++i) out.push_back(cv[i]);
    };
    if constexpr (Simd) {
#if defined(LRC_SIMD_SSE2)
      lrc::detail::fan_covariance4_simd<Weighted, Energy>(v, c.m.data(), c.d, k, s, energy, constrained);
#endif
    } else {
      lrc::detail::fan_covariance_scalar<float, 4, Weighted, Energy>(v, c.m.data(), c.d, k, s, energy,
                                                                     constrained);
    }
    out.insert(out.end(), s.m, s.m + 9);
    out.push_back(energy);
  }
  return out;
}

template <bool Weighted, bool Energy>
void compare(const FanCase& c) {
  CAPTURE(Weighted);
  CAPTURE(Energy);
  const std::vector<float> scalar = run<Weighted, Energy, false>(c);
  for (float x : scalar) REQUIRE(std::isfinite(x));  // the NaN pad lanes reached nothing
#if defined(LRC_SIMD_SSE2)
  const std::vector<float> simd = run<Weighted, Energy, true>(c);
  REQUIRE(simd.size() == scalar.size());
  CHECK(std::memcmp(simd.data(), scalar.data(), scalar.size() * sizeof(float)) == 0);
#else
  lrc::test::skip("no SIMD form in this build");
#endif
}

}  // namespace

TEST_CASE("covariances: fan_covariance4_simd gives the scalar form's bits") {
  const FanCase c(700, 1000, std::mt19937(3));
  compare<false, false>(c);
  compare<false, true>(c);
  compare<true, false>(c);
  compare<true, true>(c);
}
