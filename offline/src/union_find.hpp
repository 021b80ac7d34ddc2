// Disjoint sets with path halving: connected components of faces and vertices
// (validate.cpp, repair.cpp). Private to lrc::offline.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace lrc::offline {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), size_t{0}); }
  size_t find(size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(size_t a, size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<size_t> parent_;
};

}  // namespace lrc::offline
