// Why: a scanned mesh's factor is mostly single columns (60% of the armadillo's
// columns are runs of width 1) whose lengths vary from 3 to 15 rows. The substitution
// loops over each column's rows, so in elimination (AMD) order the loop ends at a
// different count from one column to the next; the exit branch then mispredicts
// about once per column per pass, and that costs three times the column's own
// arithmetic (bench/bench_width1.cpp: 10.4 ns a column against 3.4 ns for the same
// lengths sorted). Any topological order of the elimination tree gives the same
// filled graph (an "equivalent reordering"), so the baker is free to put columns of
// equal length together, and the runtime's loops become predictable with no change
// to the runtime or the format (docs/benchmarks.md, "Columns grouped by shape").
#include "column_schedule.hpp"

#include <map>
#include <set>
#include <tuple>

namespace lrc::offline {

namespace {

// The elimination tree of L (parent[c], or -1 at a root) and, per column, the number of
// entries of L below the diagonal, for the Laplacian numbered by `order`. Symbolic only:
// row k of L is the union of the paths from each of row k's earlier neighbours up the
// tree to k (Liu's row subtrees), so walking those paths, marking each column passed
// with k, counts every entry once.
void elimination_tree(const Eigen::SparseMatrix<double>& lap, const std::vector<int>& order,
                      std::vector<int>& parent, std::vector<int>& below) {
  const size_t n = order.size();
  std::vector<int> new_of_old(n), mark(n, -1);
  for (size_t k = 0; k < n; ++k) new_of_old[size_t(order[k])] = int(k);
  parent.assign(n, -1);
  below.assign(n, 0);
  for (int k = 0; k < int(n); ++k) {
    mark[size_t(k)] = k;
    for (Eigen::SparseMatrix<double>::InnerIterator it(lap, order[size_t(k)]); it; ++it)
      for (int j = new_of_old[size_t(it.row())]; j < k && mark[size_t(j)] != k; j = parent[size_t(j)]) {
        if (parent[size_t(j)] < 0) parent[size_t(j)] = k;
        ++below[size_t(j)];
        mark[size_t(j)] = k;
      }
  }
}

}  // namespace

std::vector<int> group_equal_columns(const Eigen::SparseMatrix<double>& lap, const std::vector<int>& order,
                                     const std::vector<int>& degree) {
  const int n = int(order.size());
  std::vector<int> parent, below;
  elimination_tree(lap, order, parent, below);

  // Units: the nested runs, kept whole, and the single columns. Column c nests into c + 1
  // when c + 1 is its parent and its structure below is c + 1's plus c + 1 itself (the
  // structure of a child minus its parent is always inside the parent's, so the counts
  // decide): find_supernodes()'s test in cholesky_solve.hpp.
  const auto nests = [&](int c) {
    return parent[size_t(c)] == c + 1 && below[size_t(c)] == below[size_t(c) + 1] + 1;
  };
  std::vector<int> unit_of(static_cast<size_t>(n)), begin;
  for (int c = 0; c < n; ++c) {
    if (c == 0 || !nests(c - 1)) begin.push_back(c);
    unit_of[size_t(c)] = int(begin.size()) - 1;
  }
  const int units = int(begin.size());
  begin.push_back(n);

  // Per unit: its parent unit, how many child units are still to be placed, and its shape
  // (single columns and runs never share a shape: a run's width is part of its key). A
  // single column's shape also holds its vertex's degree: the right-hand side loops over
  // each free vertex's neighbours in this same order, and its loop exit is as
  // unpredictable (degrees 3 to 12 on the armadillo).
  using Shape = std::tuple<int, int, int>;  // (width, rows below the unit's last column, degree or 0)
  std::vector<int> up(size_t(units), -1), waiting(size_t(units), 0);
  std::vector<Shape> shape(static_cast<size_t>(units));
  for (int u = 0; u < units; ++u) {
    const int last = begin[size_t(u) + 1] - 1;
    const int width = last - begin[size_t(u)] + 1;
    shape[size_t(u)] = {width, below[size_t(last)], width == 1 ? degree[size_t(order[size_t(last)])] : 0};
    if (parent[size_t(last)] >= 0) ++waiting[size_t(up[size_t(u)] = unit_of[size_t(parent[size_t(last)])])];
  }

  // Kahn's algorithm over the unit tree. The next unit is the earliest placeable one
  // (which alone would reproduce `order`) unless a placeable unit of the same kind
  // (single column or run) has the shape last placed of that kind: then the earliest of
  // those, so that equal shapes follow each other until the tree runs out of them.
  std::set<int> ready;
  std::map<Shape, std::set<int>> ready_by_shape;
  const auto make_ready = [&](int u) { ready.insert(u), ready_by_shape[shape[size_t(u)]].insert(u); };
  for (int u = 0; u < units; ++u)
    if (!waiting[size_t(u)]) make_ready(u);
  Shape last_placed[2] = {{0, -1, 0}, {0, -1, 0}};  // per kind: [0] single columns, [1] runs
  std::vector<int> out;
  out.reserve(size_t(n));
  while (!ready.empty()) {
    int u = *ready.begin();
    Shape& last = last_placed[std::get<0>(shape[size_t(u)]) > 1];
    const auto same = ready_by_shape.find(last);
    if (same != ready_by_shape.end() && !same->second.empty()) u = *same->second.begin();
    last = shape[size_t(u)];
    ready.erase(u), ready_by_shape[shape[size_t(u)]].erase(u);
    for (int c = begin[size_t(u)]; c < begin[size_t(u) + 1]; ++c) out.push_back(order[size_t(c)]);
    if (up[size_t(u)] >= 0 && --waiting[size_t(up[size_t(u)])] == 0) make_ready(up[size_t(u)]);
  }
  return out;
}

}  // namespace lrc::offline
