// The compact right-hand side's x86 builds (rhs_compact_kernel.hpp), baseline SSE2
// and AVX, against a scalar loop that runs pose_job.cpp's rhs_compact_impl
// operations in its order: bit for bit, uniform and weighted, on a random graph
// whose free vertices have constrained neighbours too. Off x86 no build is picked
// and pose_job.cpp runs that scalar loop itself.
#include "solve_dispatch.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#if defined(LRC_RHS_SSE)
namespace {

struct RhsCase {
  uint32_t nf = 0, nv = 0;
  std::vector<uint32_t> adj_begin, adj;
  std::vector<float> edge_w, rest_edges, coef, p, d;
  std::vector<float> x_in;  // 4 lanes per vertex: the constrained rows' x, y, z set (their fourth lane and
                            // the free rows NaN)

  RhsCase(uint32_t free_count, uint32_t vertex_count, uint32_t seed) : nf(free_count), nv(vertex_count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), positive(0.05f, 2.0f);
    std::uniform_int_distribution<uint32_t> degree(1, 9), vertex(0, nv - 1);
    adj_begin.push_back(0);
    for (uint32_t k = 0; k < nf; ++k) {
      for (uint32_t n = degree(rng); n > 0; --n) {
        uint32_t j = vertex(rng);
        if (j == k) j = (j + 1) % nv;
        adj.push_back(j);
      }
      adj_begin.push_back(uint32_t(adj.size()));
    }
    for (size_t e = 0; e < adj.size(); ++e) edge_w.push_back(positive(rng));
    for (size_t i = 0; i < 3 * adj.size() + 1; ++i)
      rest_edges.push_back(unit(rng));  // padded by one scalar, as loaded
    for (uint32_t v = 0; v < nv; ++v) coef.push_back(unit(rng)), coef.push_back(unit(rng));
    for (int i = 0; i < 9; ++i) p.push_back(unit(rng)), d.push_back(unit(rng));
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

  // pose_job.cpp's rhs_compact_impl<float>, operation for operation.
  std::vector<float> scalar(bool weighted) const {
    std::vector<float> x = x_in;
    for (uint32_t k = 0; k < nf; ++k) {
      float u[3] = {0, 0, 0}, v[3] = {0, 0, 0}, b[3] = {0, 0, 0};
      for (uint32_t e = adj_begin[k]; e < adj_begin[k + 1]; ++e) {
        const uint32_t j = adj[e];
        float dv[3] = {rest_edges[3 * e], rest_edges[3 * e + 1], rest_edges[3 * e + 2]};
        if (weighted)
          for (float& di : dv) di *= edge_w[e];
        const float a = coef[2 * k] + coef[2 * j], bb = coef[2 * k + 1] + coef[2 * j + 1];
        for (int i = 0; i < 3; ++i) u[i] += a * dv[i], v[i] += bb * dv[i];
        if (j >= nf) {
          const float w2 = weighted ? 2 * edge_w[e] : 2.0f;
          for (int i = 0; i < 3; ++i) b[i] += w2 * x[4 * size_t(j) + size_t(i)];
        }
      }
      for (int i = 0; i < 3; ++i)
        b[i] -= p[3 * i] * u[0] + p[3 * i + 1] * u[1] + p[3 * i + 2] * u[2] + d[3 * i] * v[0] +
                d[3 * i + 1] * v[1] + d[3 * i + 2] * v[2];
      for (int i = 0; i < 3; ++i) x[4 * size_t(k) + size_t(i)] = 0.5f * b[i];
      x[4 * size_t(k) + 3] = 0;
    }
    return x;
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
#endif

TEST_CASE("the compact right-hand side's x86 builds give the scalar loop's bits") {
#if defined(LRC_RHS_SSE)
  const RhsCase c(1500, 2000, 7);
  const lrc::detail::RhsCompact4 picked = lrc::detail::solve_kernels_for_cpu().rhs_compact;
  REQUIRE(bool(picked));
  for (bool weighted : {false, true}) {
    CAPTURE(weighted);
    const std::vector<float> want = c.scalar(weighted);
    for (size_t i = 0; i < 4 * size_t(c.nf); ++i)
      REQUIRE(std::isfinite(want[i]));  // every free row written, no NaN read
    CHECK(same_bits(c.kernel(lrc::detail::rhs_compact4_baseline, weighted), want));
    CHECK(same_bits(c.kernel(picked, weighted), want));
    if (lrc::detail::cpu_runs_avx())  // x86-64 built with GCC or Clang, on an AVX CPU: the AVX build was the
                                      // one picked
      CHECK(bool(picked != lrc::detail::rhs_compact4_baseline));
    else
      MESSAGE("no AVX build on this CPU or compiler: only the baseline build checked");
  }
#else
  CHECK(!lrc::detail::solve_kernels_for_cpu().rhs_compact);  // off x86: pose_job.cpp's scalar loop
#endif
}
