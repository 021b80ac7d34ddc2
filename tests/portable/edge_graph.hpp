// A random ROI graph in the loader's layout for the kernel tests (test_rhs_kernel.cpp,
// test_covariance_kernel.cpp): nf free vertices with 1 to 9 neighbours each among nv
// ROI vertices (so constrained neighbours too), an edge weight and a rest edge per
// adjacency entry (the rest-edge table padded by one scalar, as loaded).
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace lrc::test {

struct EdgeGraph {
  uint32_t nf = 0, nv = 0;
  std::vector<uint32_t> adj_begin, adj;
  std::vector<float> edge_w, rest_edges;

  EdgeGraph(uint32_t free_count, uint32_t vertex_count, std::mt19937& rng)
      : nf(free_count), nv(vertex_count) {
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
    for (size_t i = 0; i < 3 * adj.size() + 1; ++i) rest_edges.push_back(unit(rng));
  }
};

}  // namespace lrc::test
