// group_equal_columns() (offline/src/column_schedule.hpp) may renumber a ROI's free
// vertices only as another topological order of the elimination tree, keeping every
// supernode whole: then the factor is the same matrix, its rows and columns permuted
// (the same fill, the same values up to rounding), and only the order the runtime
// meets the columns in changes. Checked here against Eigen's factor in both orders,
// on a procedural bar and on a scanned armadillo (../shared/meshes), together with
// what the grouping is for: consecutive single columns of equal length and degree.
#include "column_schedule.hpp"
#include "cholesky_solve.hpp"

#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/topology.hpp"
#include "support/test_support.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace lrc;
using Sparse = Eigen::SparseMatrix<double>;

namespace {

// The uniform Laplacian of the vertices that are not among the first `fixed` (so that it
// is positive definite), in the natural order, as the baker builds L_ff; and each
// vertex's degree, which is its diagonal.
Sparse free_laplacian(const offline::Mesh& mesh, uint32_t fixed, std::vector<int>& degree) {
  const offline::Topology topo = offline::build_topology(mesh);
  const int n = int(mesh.positions.size()) - int(fixed);
  std::vector<Eigen::Triplet<double>> t;
  degree.assign(static_cast<size_t>(n), 0);
  for (int k = 0; k < n; ++k) {
    const uint32_t v = uint32_t(k) + fixed;
    degree[size_t(k)] = int(topo.degree(v));
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
      if (topo.ring[e] >= fixed) t.emplace_back(k, int(topo.ring[e] - fixed), -1.0);
    t.emplace_back(k, k, double(topo.degree(v)));
  }
  Sparse lap(n, n);
  lap.setFromTriplets(t.begin(), t.end());
  return lap;
}

std::vector<int> amd_order(const Sparse& lap) {
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(lap, perm);
  return std::vector<int>(perm.indices().data(), perm.indices().data() + perm.size());
}

// L of the Laplacian numbered by `order` (perm[new] = old), as CSC arrays with the
// diagonal first, like the asset's factor.
struct Factor {
  std::vector<uint32_t> col{0}, row;
  std::vector<double> val;
};

Factor factor_in(const Sparse& lap, const std::vector<int>& order) {
  const int n = int(order.size());
  std::vector<int> new_of_old(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) new_of_old[size_t(order[size_t(k)])] = k;
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < n; ++c)
    for (Sparse::InnerIterator it(lap, c); it; ++it)
      t.emplace_back(new_of_old[size_t(it.row())], new_of_old[size_t(c)], it.value());
  Sparse p(n, n);
  p.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLLT<Sparse, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(p);
  REQUIRE(llt.info() == Eigen::Success);
  const Sparse& l = llt.matrixL().nestedExpression();
  Factor f;
  for (int c = 0; c < n; ++c) {
    for (Sparse::InnerIterator it(l, c); it; ++it)
      f.row.push_back(uint32_t(it.row())), f.val.push_back(it.value());
    f.col.push_back(uint32_t(f.row.size()));
  }
  return f;
}

// The runtime's nested runs, uncut (find_supernodes() with no width cap and no groups):
// per run, its shape (width, rows below it).
std::map<std::pair<uint32_t, uint32_t>, int> run_shapes(const Factor& f, std::vector<uint32_t>& first) {
  const uint32_t n = uint32_t(f.col.size() - 1);
  first.assign(size_t(n) + 1, 0);
  const uint32_t count = detail::find_supernodes(f.col.data(), f.row.data(), n, n, first.data());
  std::map<std::pair<uint32_t, uint32_t>, int> shapes;
  for (uint32_t s = 0; s < count; ++s) {
    const uint32_t last = first[s + 1] - 1;
    ++shapes[{first[s + 1] - first[s], f.col[last + 1] - f.col[last] - 1}];
  }
  first.resize(size_t(count) + 1);
  return shapes;
}

// Of the single-column runs that follow another single-column run, the share whose
// length differs from the previous one's (what makes the substitution's loop exit
// unpredictable), and the share whose vertex degree does (the right-hand side's loop).
std::pair<double, double> changes(const Factor& f, const std::vector<uint32_t>& first,
                                  const std::vector<int>& order, const std::vector<int>& degree) {
  size_t pairs = 0, lengths = 0, degrees = 0;
  for (size_t s = 1; s + 1 < first.size(); ++s) {
    const uint32_t c = first[s];
    if (first[s + 1] - c != 1 || c - first[s - 1] != 1) continue;
    ++pairs;
    lengths += f.col[c + 1] - f.col[c] != f.col[c] - f.col[c - 1];
    degrees += degree[size_t(order[c])] != degree[size_t(order[c - 1])];
  }
  return pairs ? std::pair(double(lengths) / double(pairs), double(degrees) / double(pairs))
               : std::pair(0.0, 0.0);
}

void check_grouping(const std::string& name, const offline::Mesh& mesh, uint32_t fixed,
                    double max_changes_after) {
  CAPTURE(name);
  std::vector<int> degree;
  const Sparse lap = free_laplacian(mesh, fixed, degree);
  const std::vector<int> before = amd_order(lap);
  const std::vector<int> after = offline::group_equal_columns(lap, before, degree);
  const size_t n = before.size();

  // A permutation of the same vertices.
  REQUIRE(after.size() == n);
  std::vector<int> sorted = after;
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 0; k < n; ++k) REQUIRE(sorted[k] == int(k));
  CHECK(after != before);

  // The same elimination tree on the vertices (so the same filled graph), and the same
  // factor: every entry L(u, v) of one order is the entry of the other, up to rounding.
  const Factor fb = factor_in(lap, before), fa = factor_in(lap, after);
  CHECK(fa.row.size() == fb.row.size());
  std::vector<int> pos_after(n), pos_before(n);
  for (size_t k = 0; k < n; ++k) pos_after[size_t(after[k])] = int(k), pos_before[size_t(before[k])] = int(k);
  size_t parents_differ = 0, entries_differ = 0;
  double max_diff = 0;
  for (size_t c = 0; c < n; ++c) {
    const int vertex = before[c];
    const uint32_t ca = uint32_t(pos_after[size_t(vertex)]);
    const size_t len_b = fb.col[c + 1] - fb.col[c], len_a = fa.col[ca + 1] - fa.col[ca];
    if (len_a != len_b) {
      ++entries_differ;
      continue;
    }
    // Column ca holds the same vertices as column c, in the other numbering: map them back.
    std::vector<std::pair<int, double>> a, b;
    for (uint32_t e = fb.col[c]; e < fb.col[c + 1]; ++e) b.emplace_back(before[fb.row[e]], fb.val[e]);
    for (uint32_t e = fa.col[ca]; e < fa.col[ca + 1]; ++e) a.emplace_back(after[fa.row[e]], fa.val[e]);
    std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
    if (len_b > 1) {
      const int parent_b = before[fb.row[fb.col[c] + 1]], parent_a = after[fa.row[fa.col[ca] + 1]];
      parents_differ += parent_a != parent_b;
    }
    for (size_t e = 0; e < a.size(); ++e) {
      if (a[e].first != b[e].first) {
        ++entries_differ;
        break;
      }
      max_diff = std::max(max_diff, std::fabs(a[e].second - b[e].second) / std::fabs(b[e].second));
    }
  }
  CHECK(parents_differ == 0);
  CHECK(entries_differ == 0);
  CHECK(max_diff < 1e-9);

  // Every supernode kept whole: the same shapes of runs, as many of each.
  std::vector<uint32_t> first_b, first_a;
  const auto shapes_b = run_shapes(fb, first_b), shapes_a = run_shapes(fa, first_a);
  CHECK(shapes_a == shapes_b);

  // What it is for: equal lengths and degrees after each other.
  const auto [lengths_b, degrees_b] = changes(fb, first_b, before, degree);
  const auto [lengths_a, degrees_a] = changes(fa, first_a, after, degree);
  MESSAGE(name << ": " << n << " columns, " << first_b.size() - 1
               << " runs; single columns whose length differs from the one before: " << lengths_b
               << " in AMD order, " << lengths_a << " grouped; whose degree differs: " << degrees_b << ", "
               << degrees_a << " (largest relative change of a factor entry " << max_diff << ")");
  CHECK(lengths_b > 0.5);
  CHECK(lengths_a < max_changes_after);
  CHECK(degrees_a < max_changes_after / 5);
  CHECK(degrees_a <= degrees_b);
}

}  // namespace

TEST_CASE(
    "column grouping: the same elimination tree, factor and supernodes, equal lengths after each other") {
  check_grouping("bar", offline::make_bar(16, 120, 0.1, 1.0), 32, 0.05);
  const std::string path = test::shared_mesh("armadillo-14k.obj");
  if (path.empty()) return;
  check_grouping("armadillo-14k", offline::import_mesh_file(path).mesh, 100, 0.05);
}
