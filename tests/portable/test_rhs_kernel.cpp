// The right-hand sides' SIMD forms against their scalar forms, bit for bit, uniform and
// weighted, on a random graph whose free vertices have constrained neighbours too:
// the compact one (rhs_compact_kernel.hpp: the x86 baseline build, SSE2, and the AVX
// build where the CPU runs it; the build picked at load is one of them, or the scalar
// form without SIMD), and the frames and linear ones (rhs_kernel.hpp).
#include "rhs_kernel.hpp"
#include "solve_dispatch.hpp"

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

struct RhsCase : lrc::test::EdgeGraph {
  std::vector<float> coef, p, d;
  std::vector<lrc::detail::Mat3<float>> frames;
  std::vector<float> sums;
  std::vector<float> x_in;  // 4 lanes per vertex: the constrained rows' x, y, z set (their fourth lane and
                            // the free rows NaN)

  RhsCase(uint32_t free_count, uint32_t vertex_count, std::mt19937&& rng)
      : EdgeGraph(free_count, vertex_count, rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (uint32_t v = 0; v < nv; ++v) coef.push_back(unit(rng)), coef.push_back(unit(rng));
    for (int i = 0; i < 9; ++i) p.push_back(unit(rng)), d.push_back(unit(rng));
    for (uint32_t v = 0; v < nv; ++v) {  // frames near and far from I, one exactly I
      lrc::detail::Mat3<float> m = lrc::detail::Mat3<float>::identity();
      if (v % 13 != 0)
        for (float& e : m.m) e += (v % 2 ? 0.05f : 1.5f) * unit(rng);
      frames.push_back(m);
    }
    for (uint32_t k = 0; k < nf; ++k) {  // v_k, its fourth scalar 1 where k has a constrained neighbour
      for (int i = 0; i < 3; ++i) sums.push_back(unit(rng));
      bool constrained = false;
      for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e) constrained = constrained || adj[e] >= nf;
      sums.push_back(constrained ? 1.0f : 0.0f);
    }
    x_in.assign(4 * size_t(nv), std::numeric_limits<float>::quiet_NaN());
    for (uint32_t v = nf; v < nv; ++v)
      for (int i = 0; i < 3; ++i) x_in[4 * size_t(v) + i] = unit(rng);
  }

  lrc::detail::CompactRhsRows rows(bool weighted, float* x) const {
    lrc::detail::CompactRhsRows r{nf,
                                  adj_begin.data(),
                                  adj.data(),
                                  weighted ? edge_w.data() : nullptr,
                                  rest_edges.data(),
                                  coef.data(),
                                  {},
                                  {},
                                  x};
    for (int i = 0; i < 9; ++i) r.p[i] = p[size_t(i)], r.d[i] = d[size_t(i)];
    return r;
  }

  std::vector<float> scalar(bool weighted) const {
    std::vector<float> x = x_in;
    lrc::detail::rhs_compact_scalar<float, 4>(rows(weighted, x.data()));
    return x;
  }

  lrc::detail::FrameRhs<float> frame_rows(bool weighted, float* x) const {
    return {nf,
            adj_begin.data(),
            adj.data(),
            weighted ? edge_w.data() : nullptr,
            rest_edges.data(),
            frames.data(),
            x};
  }
  lrc::detail::LinearRhs<float> linear_rows(bool weighted, float* x) const {
    lrc::detail::LinearRhs<float> r{
        nf, adj_begin.data(), adj.data(), weighted ? edge_w.data() : nullptr, sums.data(), {}, x};
    for (int i = 0; i < 9; ++i) r.d[i] = d[size_t(i)];
    return r;
  }

  // x_in through f(x) in a 16-byte aligned buffer.
  template <class F>
  std::vector<float> run(F f) const {
    alignas(16) static float buffer[4 * 2048];
    REQUIRE(x_in.size() <= sizeof(buffer) / sizeof(float));
    std::memcpy(buffer, x_in.data(), x_in.size() * sizeof(float));
    f(buffer);
    return std::vector<float>(buffer, buffer + x_in.size());
  }

  std::vector<float> kernel(lrc::detail::RhsCompact4 f, bool weighted) const {
    alignas(16) static float buffer[4 * 2048];
    REQUIRE(x_in.size() <= sizeof(buffer) / sizeof(float));
    std::memcpy(buffer, x_in.data(), x_in.size() * sizeof(float));
    f(rows(weighted, buffer));
    return std::vector<float>(buffer, buffer + x_in.size());
  }
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("the compact right-hand side's SIMD forms give its scalar form's bits") {
  const RhsCase c(1500, 2000, std::mt19937(7));
  const lrc::detail::RhsCompact4 picked = lrc::detail::solve_kernels_for_cpu().rhs_compact;
  REQUIRE(bool(picked));
  for (bool weighted : {false, true}) {
    CAPTURE(weighted);
    const std::vector<float> want = c.scalar(weighted);
    for (size_t i = 0; i < 4 * size_t(c.nf); ++i)
      REQUIRE(std::isfinite(want[i]));  // every free row written, no NaN read
    CHECK(same_bits(c.kernel(lrc::detail::rhs_compact4_baseline, weighted), want));
    CHECK(same_bits(c.kernel(picked, weighted), want));
#if defined(LRC_SIMD_SSE2)
    CHECK(same_bits(c.kernel(lrc::detail::rhs_compact4_simd, weighted), want));
#else
    lrc::test::skip("no SIMD form in this build: the scalar form alone");
#endif
    if (lrc::detail::cpu_runs_avx())  // x86-64 built with GCC or Clang, on an AVX CPU: the AVX build was
                                      // picked
      CHECK(bool(picked != lrc::detail::rhs_compact4_baseline));
    else
      MESSAGE("no AVX build on this CPU or compiler: only the baseline build checked");
  }
}

TEST_CASE("the frames and linear right-hand sides' SIMD forms give their scalar forms' bits") {
  const RhsCase c(1500, 2000, std::mt19937(9));
  for (bool weighted : {false, true}) {
    CAPTURE(weighted);
    float dev_scalar = 0.25f, dev_simd = 0.25f;
    const std::vector<float> frames_scalar = c.run([&](float* x) {
      dev_scalar = lrc::detail::rhs_frames_scalar<float, 4>(c.frame_rows(weighted, x), dev_scalar);
    });
    const std::vector<float> linear_scalar =
        c.run([&](float* x) { lrc::detail::rhs_linear_scalar<float, 4>(c.linear_rows(weighted, x)); });
    for (size_t i = 0; i < 4 * size_t(c.nf); ++i)
      REQUIRE(
          (std::isfinite(frames_scalar[i]) && std::isfinite(linear_scalar[i])));  // every free row written
    CHECK(dev_scalar > 0.25f);  // the far frames raised the guard's deviation
#if defined(LRC_SIMD_SSE2)
    const std::vector<float> frames_simd = c.run(
        [&](float* x) { dev_simd = lrc::detail::rhs_frames4_simd(c.frame_rows(weighted, x), dev_simd); });
    const std::vector<float> linear_simd =
        c.run([&](float* x) { lrc::detail::rhs_linear4_simd(c.linear_rows(weighted, x)); });
    CHECK(same_bits(frames_simd, frames_scalar));
    CHECK(same_bits(linear_simd, linear_scalar));
    CHECK(std::memcmp(&dev_simd, &dev_scalar, sizeof dev_simd) == 0);
#else
    (void)dev_simd;
    lrc::test::skip("no SIMD form in this build");
#endif
  }
}
