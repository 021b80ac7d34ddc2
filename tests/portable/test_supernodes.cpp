// The supernodal substitution (cholesky_solve.hpp: find_supernodes,
// cholesky_solve4_supernodal; cholesky_solve_batch.hpp) on a procedural factor with
// wide nested runs: the partition's invariants, the solve against a double
// substitution of the same float factor, against the column-by-column kernel, and
// the batch against the single kernel bit for bit, and the build picked for this CPU
// (AVX on x86-64) against the baseline build bit for bit. Runtime only (the cross builds
// run it under qemu-user).
#include "cholesky_solve.hpp"
#include "cholesky_solve_batch.hpp"
#include "factor.hpp"
#include "solve_dispatch.hpp"
#include "solve_reference.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

using lrc::test::double_substitution;
using lrc::test::Factor;

// Nested dissection of a side x side grid by hand: each half, then the separating
// line, so the separators' columns come out as dense nested runs (what AMD and METIS
// give on meshes). Appends grid indices to `order`.
void dissect(int x0, int x1, int y0, int y1, int side, std::vector<int>& order) {
  if (x1 - x0 <= 2 && y1 - y0 <= 2) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) order.push_back(y * side + x);
    return;
  }
  if (x1 - x0 >= y1 - y0) {
    const int m = (x0 + x1) / 2;
    dissect(x0, m, y0, y1, side, order);
    dissect(m + 1, x1, y0, y1, side, order);
    for (int y = y0; y < y1; ++y) order.push_back(y * side + m);
  } else {
    const int m = (y0 + y1) / 2;
    dissect(x0, x1, y0, m, side, order);
    dissect(x0, x1, m + 1, y1, side, order);
    for (int x = x0; x < x1; ++x) order.push_back(m * side + x);
  }
}

// The Cholesky factor of the grid Laplacian plus a diagonal shift in that order,
// computed densely in double with its symbolic structure (an entry is stored where
// elimination makes it structurally nonzero, whatever its value), rounded to float,
// in the runtime's layout (CSC, diagonal first, rows increasing).
Factor dissected_grid_factor(int side) {
  std::vector<int> order;
  dissect(0, side, 0, side, side, order);
  const int n = side * side;
  std::vector<int> position(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) position[size_t(order[size_t(k)])] = k;
  std::vector<double> a(size_t(n) * size_t(n), 0.0);
  std::vector<uint8_t> nz(a.size(), 0);
  auto at = [&](int i, int j) -> double& { return a[size_t(i) * size_t(n) + size_t(j)]; };
  auto link = [&](int u, int v, double w) {
    const int i = position[size_t(u)], j = position[size_t(v)];
    at(i, j) = at(j, i) = w;
    nz[size_t(i) * size_t(n) + size_t(j)] = nz[size_t(j) * size_t(n) + size_t(i)] = 1;
  };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int v = y * side + x;
      link(v, v, 4.5);
      if (x + 1 < side) link(v, v + 1, -1.0);
      if (y + 1 < side) link(v, v + side, -1.0);
    }
  for (int j = 0; j < n; ++j) {  // in place: the lower triangle becomes L
    at(j, j) = std::sqrt(at(j, j));
    for (int i = j + 1; i < n; ++i) at(i, j) /= at(j, j);
    for (int k = j + 1; k < n; ++k) {
      if (!nz[size_t(k) * size_t(n) + size_t(j)]) continue;
      for (int i = k; i < n; ++i)
        if (nz[size_t(i) * size_t(n) + size_t(j)])
          at(i, k) -= at(i, j) * at(k, j), nz[size_t(i) * size_t(n) + size_t(k)] = 1;
    }
  }
  Factor f;
  f.n = uint32_t(n);
  f.col.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i)
      if (nz[size_t(i) * size_t(n) + size_t(j)])
        f.row.push_back(uint32_t(i)), f.val.push_back(float(at(i, j)));
    f.col.push_back(uint32_t(f.row.size()));
  }
  return f;
}

bool nests(const Factor& f, uint32_t c) {  // column c's rows below its diagonal == column c+1's rows
  const uint32_t len = f.col[c + 2] - f.col[c + 1];
  if (f.col[c + 1] - f.col[c] != len + 1) return false;
  return std::equal(f.row.begin() + f.col[c] + 1, f.row.begin() + f.col[c + 1], f.row.begin() + f.col[c + 1]);
}

struct Rows {  // 4-lane rows, 16-byte aligned
  explicit Rows(size_t n) : p(static_cast<float*>(std::aligned_alloc(16, 16 * n))), n(n) {}
  ~Rows() { std::free(p); }
  Rows(const Rows&) = delete;
  Rows& operator=(const Rows&) = delete;
  float* p;
  size_t n;
};

void fill(Rows& x, double phase) {
  for (size_t v = 0; v < x.n; ++v) {
    for (size_t i = 0; i < 3; ++i)
      x.p[4 * v + i] = float(std::sin(0.37 * double(v) + 1.3 * double(i) + phase));
    x.p[4 * v + 3] = 0.0f;
  }
}

}  // namespace

TEST_CASE("supernodes: find_supernodes cuts a factor into maximal nested runs of at most the width asked") {
  // Hand-made 4-column factors: dense (one run), column 0 not nesting, and the cut.
  const std::vector<uint32_t> col = {0, 4, 7, 9, 10}, dense_rows = {0, 1, 2, 3, 1, 2, 3, 2, 3, 3};
  uint32_t first[5];
  REQUIRE(lrc::detail::find_supernodes(col.data(), dense_rows.data(), 4, 8, first) == 1);
  CHECK((first[0] == 0 && first[1] == 4));
  REQUIRE(lrc::detail::find_supernodes(col.data(), dense_rows.data(), 4, 3, first) == 2);
  CHECK((first[0] == 0 && first[1] == 3 && first[2] == 4));
  // Column 0's rows {0, 1, 3}: below its diagonal {1, 3} != column 1's {1, 2, 3}.
  const std::vector<uint32_t> col2 = {0, 3, 6, 8, 9}, rows2 = {0, 1, 3, 1, 2, 3, 2, 3, 3};
  REQUIRE(lrc::detail::find_supernodes(col2.data(), rows2.data(), 4, 8, first) == 2);
  CHECK((first[0] == 0 && first[1] == 1 && first[2] == 4));
  // Lengths that fit, different rows: column 0 {0, 1, 3} and column 1 {1, 2} do not
  // nest; column 1 and column 2 {2} do.
  const std::vector<uint32_t> col3 = {0, 3, 5, 6, 7}, rows3 = {0, 1, 3, 1, 2, 2, 3};
  REQUIRE(lrc::detail::find_supernodes(col3.data(), rows3.data(), 4, 8, first) == 3);
  CHECK((first[0] == 0 && first[1] == 1 && first[2] == 3 && first[3] == 4));
  // With groups: each width-1 run flagged as (the start of) a group of columns.
  constexpr uint32_t G = lrc::detail::kColumnGroup;
  REQUIRE(lrc::detail::find_supernodes(col3.data(), rows3.data(), 4, 8, first, 32) == 3);
  CHECK((first[0] == (0 | G) && first[1] == 1 && first[2] == (3 | G) && first[3] == 4));
  // A diagonal factor: four width-1 runs, grouped by at most 3.
  const std::vector<uint32_t> col4 = {0, 1, 2, 3, 4}, rows4 = {0, 1, 2, 3};
  REQUIRE(lrc::detail::find_supernodes(col4.data(), rows4.data(), 4, 8, first, 3) == 2);
  CHECK((first[0] == (0 | G) && first[1] == (3 | G) && first[2] == 4));
  REQUIRE(lrc::detail::find_supernodes(col4.data(), rows4.data(), 4, 8, first) == 4);

  const Factor f = dissected_grid_factor(40);
  std::vector<uint32_t> part(f.n + 1);
  const uint32_t count = lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n,
                                                      lrc::detail::kMaxSupernodeWidth, part.data());
  REQUIRE(count >= 1);
  REQUIRE(part[0] == 0);
  REQUIRE(part[count] == f.n);
  uint32_t widest = 0, wide_columns = 0;
  for (uint32_t s = 0; s < count; ++s) {
    const uint32_t w = part[s + 1] - part[s];
    REQUIRE(w >= 1);
    REQUIRE(w <= lrc::detail::kMaxSupernodeWidth);
    widest = std::max(widest, w);
    if (w > 1) wide_columns += w;
    for (uint32_t c = part[s]; c + 1 < part[s + 1]; ++c) CHECK(nests(f, c));  // inside a run: nested
    // A boundary is either the cut or a column that does not nest with the next.
    if (s + 1 < count && w < lrc::detail::kMaxSupernodeWidth) CHECK(!nests(f, part[s + 1] - 1));
  }
  // The loader's form (width-1 runs in groups of at most kMaxGroupColumns): the same runs.
  std::vector<uint32_t> grouped(f.n + 1);
  const uint32_t entries =
      lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, lrc::detail::kMaxSupernodeWidth,
                                   grouped.data(), lrc::detail::kMaxGroupColumns);
  std::vector<uint32_t> expanded;  // the groups split back into their columns
  for (uint32_t s = 0; s < entries; ++s) {
    const uint32_t c0 = lrc::detail::entry_begin(grouped[s]), c1 = lrc::detail::entry_begin(grouped[s + 1]);
    REQUIRE(c1 > c0);
    if (grouped[s] & lrc::detail::kColumnGroup) {
      CHECK(c1 - c0 <= lrc::detail::kMaxGroupColumns);
      const bool after_open_group =
          s > 0 && (grouped[s - 1] & lrc::detail::kColumnGroup) &&
          c0 - lrc::detail::entry_begin(grouped[s - 1]) < lrc::detail::kMaxGroupColumns;
      CHECK(!after_open_group);  // it would have joined the group before it
      for (uint32_t c = c0; c < c1; ++c) expanded.push_back(c);
    } else {
      expanded.push_back(c0);
    }
  }
  expanded.push_back(f.n);
  CHECK(grouped[entries] == f.n);
  CHECK(expanded == std::vector<uint32_t>(part.begin(), part.begin() + count + 1));
  CHECK(entries < count);
  MESSAGE("dissected 40x40 grid: " << count << " runs (" << entries << " entries with groups) over " << f.n
                                   << " columns, " << wide_columns
                                   << " columns in runs of width >= 2, widest " << widest);
  CHECK(widest == lrc::detail::kMaxSupernodeWidth);  // the separators are cut
  CHECK(wide_columns > f.n / 4);
}

TEST_CASE(
    "supernodes: the supernodal substitution matches a double substitution and the column kernel; the batch "
    "its bits") {
  const Factor f = dissected_grid_factor(40);
  const size_t n = f.n;
  // The loader's partition: runs of at most kMaxSupernodeWidth, width-1 runs grouped.
  std::vector<uint32_t> part(n + 1), singles(n + 1), grouped_singles(n + 1);
  const uint32_t count =
      lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, lrc::detail::kMaxSupernodeWidth,
                                   part.data(), lrc::detail::kMaxGroupColumns);
  for (size_t k = 0; k <= n; ++k) singles[k] = uint32_t(k);
  const uint32_t groups = lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, 1,
                                                       grouped_singles.data(), lrc::detail::kMaxGroupColumns);

  Rows x(n), csc(n), single_runs(n), grouped_runs(n);
  fill(x, 0.0), fill(csc, 0.0), fill(single_runs, 0.0), fill(grouped_runs, 0.0);
  std::vector<double> ref(3 * n);
  for (size_t v = 0; v < n; ++v)
    for (size_t i = 0; i < 3; ++i) ref[3 * v + i] = double(x.p[4 * v + i]);
  lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), part.data(), count, x.p);
  lrc::detail::cholesky_solve4(f.col.data(), f.row.data(), f.val.data(), f.n, csc.p);
  lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), singles.data(), f.n,
                                          single_runs.p);
  lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), grouped_singles.data(),
                                          groups, grouped_runs.p);
  // Every column its own run (alone or in groups): exactly the column kernel's operations.
  CHECK(std::memcmp(single_runs.p, csc.p, 16 * n) == 0);
  CHECK(std::memcmp(grouped_runs.p, csc.p, 16 * n) == 0);

  double_substitution(f, ref);  // the same substitutions in double on the same float entries
  double worst = 0, worst_csc = 0, scale = 0, pad = 0;
  for (size_t v = 0; v < n; ++v) {
    for (size_t i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(double(x.p[4 * v + i]) - ref[3 * v + i]));
      worst_csc = std::max(worst_csc, std::fabs(double(x.p[4 * v + i]) - double(csc.p[4 * v + i])));
      scale = std::max(scale, std::fabs(ref[3 * v + i]));
    }
    pad = std::max(pad, double(std::fabs(x.p[4 * v + 3])));
  }
  MESSAGE("supernodal (" << lrc::detail::kSolveSimd << "): " << count << " partition entries over " << n
                         << " columns, max |float - double| = " << worst
                         << ", max |supernodal - column kernel| = " << worst_csc << " (solution up to "
                         << scale << ")");
  CHECK(scale > 0.1);
  CHECK(worst <= 1e-5 * scale);
  CHECK(worst_csc <= 1e-5 * scale);
  CHECK(pad == 0.0);

  // Every width the kernels take (up to kMaxRunWidth, wider than the loader's cut): the same result within
  // float rounding.
  for (uint32_t cap = 1; cap <= lrc::detail::kMaxRunWidth; ++cap) {
    CAPTURE(cap);
    std::vector<uint32_t> cut(n + 1);
    const uint32_t entries = lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, cap, cut.data(),
                                                          lrc::detail::kMaxGroupColumns);
    Rows y(n);
    fill(y, 0.0);
    lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                            y.p);
    double off = 0;
    for (size_t v = 0; v < n; ++v)
      for (size_t i = 0; i < 3; ++i) off = std::max(off, std::fabs(double(y.p[4 * v + i]) - ref[3 * v + i]));
    CHECK(off <= 1e-5 * scale);
  }

  // The batch, 11 instances (8 + 2 + 1), each its own right-hand side: each gets the bits of its single
  // solve.
  constexpr int kInstances = 11;
  std::vector<Rows*> batch, single;
  std::vector<float*> xs;
  for (int b = 0; b < kInstances; ++b) {
    batch.push_back(new Rows(n)), single.push_back(new Rows(n));
    fill(*batch.back(), 0.5 * b), fill(*single.back(), 0.5 * b);
    xs.push_back(batch.back()->p);
    lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), part.data(), count,
                                            single.back()->p);
  }
  lrc::detail::cholesky_solve4_many(f.col.data(), f.row.data(), f.val.data(), part.data(), count, xs.data(),
                                    kInstances);
  for (int b = 0; b < kInstances; ++b) {
    CHECK(std::memcmp(batch[size_t(b)]->p, single[size_t(b)]->p, 16 * n) == 0);
    delete batch[size_t(b)];
    delete single[size_t(b)];
  }
}

TEST_CASE(
    "supernodes: the double substitution by supernodes matches cholesky_solve3 (bits with width-1 runs)") {
  const Factor f = dissected_grid_factor(40);
  const size_t n = f.n;
  const std::vector<double> val(f.val.begin(), f.val.end());
  std::vector<uint32_t> part(n + 1), singles(n + 1);
  const uint32_t count =
      lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, lrc::detail::kMaxSupernodeWidth,
                                   part.data(), lrc::detail::kMaxGroupColumns);
  const uint32_t groups = lrc::detail::find_supernodes(f.col.data(), f.row.data(), f.n, 1, singles.data(),
                                                       lrc::detail::kMaxGroupColumns);
  std::vector<double> x(3 * n), csc(3 * n), grouped(3 * n);
  for (size_t k = 0; k < 3 * n; ++k)
    x[k] = csc[k] = grouped[k] = std::sin(0.37 * double(k / 3) + 1.3 * double(k % 3));
  lrc::detail::cholesky_solve3_supernodal(f.col.data(), f.row.data(), val.data(), part.data(), count,
                                          x.data());
  lrc::detail::cholesky_solve3(f.col.data(), f.row.data(), val.data(), f.n, csc.data());
  lrc::detail::cholesky_solve3_supernodal(f.col.data(), f.row.data(), val.data(), singles.data(), groups,
                                          grouped.data());
  CHECK(grouped == csc);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < 3 * n; ++k)
    worst = std::max(worst, std::fabs(x[k] - csc[k])), scale = std::max(scale, std::fabs(csc[k]));
  MESSAGE("double supernodal: max |supernodal - cholesky_solve3| = " << worst << " (solution up to " << scale
                                                                     << ")");
  CHECK(scale > 0.1);
  CHECK(worst > 0.0);  // a different back-pass order: some last bits move, so the supernodal path did run
  CHECK(worst <= 1e-13 * scale);
}

namespace {

// Every run width up to kMaxRunWidth on two grids (odd and even shared-row counts):
// f(factor, partition, entries).
template <class F>
void for_each_partition(F f) {
  for (const int side : {17, 40}) {
    const Factor factor = dissected_grid_factor(side);
    for (uint32_t cap = 1; cap <= lrc::detail::kMaxRunWidth; ++cap) {
      CAPTURE(side);
      CAPTURE(cap);
      std::vector<uint32_t> cut(factor.n + 1);
      const uint32_t entries = lrc::detail::find_supernodes(factor.col.data(), factor.row.data(), factor.n,
                                                            cap, cut.data(), lrc::detail::kMaxGroupColumns);
      f(factor, cut, entries);
    }
  }
}

// `count` right-hand sides of n rows (instance b filled with phase 0.3 b).
struct Batch {
  std::vector<std::unique_ptr<Rows>> rows;
  std::vector<float*> x;
  Batch(size_t n, int count) {
    for (int b = 0; b < count; ++b) {
      rows.push_back(std::make_unique<Rows>(n));
      fill(*rows.back(), 0.3 * b);
      x.push_back(rows.back()->p);
    }
  }
};

}  // namespace

TEST_CASE(
    "supernodes: the build load_asset() picks for this CPU (solve_dispatch.hpp) gives the baseline's bits, "
    "single and batched") {
  const lrc::detail::Solve4Supernodal chosen = lrc::detail::solve4_supernodal_for_cpu();
  const std::string name = lrc::detail::solve4_supernodal_name(chosen);
  MESSAGE("float substitution for this CPU: " << name << " (baseline " << lrc::detail::kSolveSimd << ")");
  if (lrc::detail::cpu_runs_avx()) {
    CHECK(name == "avx");
  } else {
    CHECK((chosen == &lrc::detail::solve4_supernodal_baseline));
    CHECK(name == lrc::detail::kSolveSimd);
  }
  // Odd and even shared-row counts, every run width, and right-hand sides with both signs.
  for_each_partition([&](const Factor& f, const std::vector<uint32_t>& cut, uint32_t entries) {
    const size_t n = f.n;
    for (const double phase : {0.0, 2.1}) {
      Rows base(n), mine(n);
      fill(base, phase), fill(mine, phase);
      lrc::detail::solve4_supernodal_baseline(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                              base.p);
      chosen(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries, mine.p);
      CHECK(std::memcmp(base.p, mine.p, 16 * n) == 0);
    }
    // The same build's batch (11 = 8 + 2 + 1 instances): the baseline batch's bits.
    constexpr int kInstances = 11;
    Batch base(n, kInstances), mine(n, kInstances);
    lrc::detail::solve4_many_baseline(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                      base.x.data(), kInstances);
    lrc::detail::solve4_many_for_cpu()(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                       mine.x.data(), kInstances);
    for (int b = 0; b < kInstances; ++b)
      CHECK(std::memcmp(base.x[size_t(b)], mine.x[size_t(b)], 16 * n) == 0);
  });
}

TEST_CASE("supernodes: the build's substitution gives the reference lane type's bits, single and batched") {
  // x86 (SSE2) and 32-bit NEON round as the reference; AArch64 compilers fuse the
  // multiply and subtract in both (docs/runtime.md, "Targets"), so there the two
  // agree to rounding only.
#if defined(__aarch64__) || defined(_M_ARM64)
  const bool bitwise = false;
#else
  const bool bitwise = true;
#endif
  MESSAGE("the build's substitution: " << lrc::detail::kSolveSimd << ", against the reference lane type");
#if !defined(LRC_SIMD_SSE2) && !defined(LRC_SIMD_NEON)
  lrc::test::skip("no SIMD form in this build: the build's substitution is the reference");
  return;
#endif
  for_each_partition([&](const Factor& f, const std::vector<uint32_t>& cut, uint32_t entries) {
    const size_t n = f.n;
    constexpr int kInstances = 11;  // one single solve, then a batch of 10 = 8 + 2
    Batch build(n, kInstances), reference(n, kInstances);
    lrc::detail::cholesky_solve4_supernodal(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                            build.x[0]);
    lrc::test::solve4_supernodal_reference(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                           reference.x[0]);
    lrc::detail::cholesky_solve4_many(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                      build.x.data() + 1, kInstances - 1);
    lrc::test::solve4_many_reference(f.col.data(), f.row.data(), f.val.data(), cut.data(), entries,
                                     reference.x.data() + 1, kInstances - 1);
    for (int b = 0; b < kInstances; ++b) {
      const float* got = build.x[size_t(b)];
      const float* want = reference.x[size_t(b)];
      if (bitwise) {
        CHECK(std::memcmp(got, want, 16 * n) == 0);
        continue;
      }
      float worst = 0, scale = 0;
      for (size_t i = 0; i < 4 * n; ++i)
        worst = std::max(worst, std::fabs(got[i] - want[i])), scale = std::max(scale, std::fabs(want[i]));
      CHECK(worst <= 1e-5f * scale);
    }
  });
}
