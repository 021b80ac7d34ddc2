// The factor's supernode partition as load_asset() derives it (asset_impl.hpp,
// cholesky_solve.hpp find_supernodes) on real bakes: it covers every column, its
// runs nest and are cut at kMaxSupernodeWidth, and the supernodal substitution the
// runtime uses matches a double substitution of the same factor and the column
// kernel within float tolerance. And a factor corrupted inside a wide run is refused.
#include "asset_impl.hpp"
#include "cholesky_solve.hpp"
#include "lrc/format.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/asset_edit.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

// Column c's rows below its diagonal are column c+1's rows (diagonal included).
bool nests(const uint32_t* col, const uint32_t* row, uint32_t c) {
  const uint32_t len = col[c + 2] - col[c + 1];
  return col[c + 1] - col[c] == len + 1 && std::equal(row + col[c] + 1, row + col[c + 1], row + col[c + 1]);
}

// The partition of every ROI of `a`: covers the columns, nests inside runs, breaks
// only where nesting breaks or at the width cut. Returns the widest run.
uint32_t check_partition(const Asset* a) {
  uint32_t widest = 0;
  for (uint32_t r = 0; r < a->counts->roi_count; ++r) {
    const format::RoiRecord& roi = a->rois[r];
    const uint32_t* col = a->factor_columns + roi.free_begin + r;
    const uint32_t* row = a->factor_rows + roi.factor_begin;
    const uint32_t* first = a->supernode_first + roi.free_begin + r;
    const uint32_t count = a->supernode_count[r];
    REQUIRE(count >= 1);
    REQUIRE(count <= roi.free_count);
    CHECK(first[count] == roi.free_count);
    CHECK(detail::entry_begin(first[0]) == 0);
    for (uint32_t s = 0; s < count; ++s) {
      const uint32_t c0 = detail::entry_begin(first[s]), c1 = detail::entry_begin(first[s + 1]);
      REQUIRE(c1 > c0);
      if (first[s] & detail::kColumnGroup) {  // width-1 runs, grouped: none nests with the next column
        CHECK(c1 - c0 <= detail::kMaxGroupColumns);
        for (uint32_t c = c0; c < c1 && c + 1 < roi.free_count; ++c) CHECK(!nests(col, row, c));
        continue;
      }
      const uint32_t w = c1 - c0;
      CHECK(w >= 2);
      CHECK(w <= detail::kMaxSupernodeWidth);
      widest = std::max(widest, w);
      for (uint32_t c = c0; c + 1 < c1; ++c) CHECK(nests(col, row, c));
      if (s + 1 < count && w < detail::kMaxSupernodeWidth) CHECK(!nests(col, row, c1 - 1));
    }
  }
  return widest;
}

struct Rows {
  explicit Rows(size_t n) : p(static_cast<float*>(std::aligned_alloc(16, 16 * n))) {}
  ~Rows() { std::free(p); }
  Rows(const Rows&) = delete;
  Rows& operator=(const Rows&) = delete;
  float* p;
};

// ROI 0's supernodal solve (the runtime's) against the column kernel and a double
// substitution of the same float entries, on a smooth right-hand side.
void check_solve(const Asset* a, const std::string& what) {
  const format::RoiRecord& roi = a->rois[0];
  const size_t n = roi.free_count;
  const uint32_t* col = a->factor_columns + roi.free_begin;
  const uint32_t* row = a->factor_rows + roi.factor_begin;
  const float* val = static_cast<const float*>(a->factor_values) + roi.factor_begin;
  Rows x(n), csc(n);
  std::vector<double> ref(3 * n);
  for (size_t v = 0; v < n; ++v) {
    for (size_t i = 0; i < 3; ++i)
      x.p[4 * v + i] = csc.p[4 * v + i] = float(std::sin(0.013 * double(v) + 1.3 * double(i)));
    x.p[4 * v + 3] = csc.p[4 * v + 3] = 0.0f;
    for (size_t i = 0; i < 3; ++i) ref[3 * v + i] = double(x.p[4 * v + i]);
  }
  detail::cholesky_solve4_supernodal(col, row, val, a->supernode_first + roi.free_begin,
                                     a->supernode_count[0], x.p);
  detail::cholesky_solve4(col, row, val, uint32_t(n), csc.p);
  for (size_t c = 0; c < n; ++c) {
    for (size_t i = 0; i < 3; ++i) ref[3 * c + i] /= double(val[col[c]]);
    for (uint32_t e = col[c] + 1; e < col[c + 1]; ++e)
      for (size_t i = 0; i < 3; ++i) ref[3 * size_t(row[e]) + i] -= double(val[e]) * ref[3 * c + i];
  }
  for (size_t c = n; c-- > 0;) {
    for (uint32_t e = col[c] + 1; e < col[c + 1]; ++e)
      for (size_t i = 0; i < 3; ++i) ref[3 * c + i] -= double(val[e]) * ref[3 * size_t(row[e]) + i];
    for (size_t i = 0; i < 3; ++i) ref[3 * c + i] /= double(val[col[c]]);
  }
  double worst = 0, worst_csc_ref = 0, scale = 0;
  size_t differ = 0;
  for (size_t v = 0; v < n; ++v)
    for (size_t i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(double(x.p[4 * v + i]) - ref[3 * v + i]));
      worst_csc_ref = std::max(worst_csc_ref, std::fabs(double(csc.p[4 * v + i]) - ref[3 * v + i]));
      scale = std::max(scale, std::fabs(ref[3 * v + i]));
      differ += x.p[4 * v + i] != csc.p[4 * v + i];
    }
  MESSAGE(what << ": " << a->supernode_count[0] << " partition entries (runs, groups of width-1 runs) over "
               << n << " columns; max |supernodal - double| = " << worst
               << ", |column kernel - double| = " << worst_csc_ref << " (solution up to " << scale << "); "
               << differ << " of " << 3 * n << " coordinates differ from the column kernel's bits");
  CHECK(scale > 1.0);
  // Both float kernels are within the same float tolerance of the double substitution.
  CHECK(worst <= 2e-6 * scale);
  CHECK(worst <= 2 * worst_csc_ref + 1e-7 * scale);
  for (size_t v = 0; v < n; ++v) CHECK(x.p[4 * v + 3] == 0.0f);  // the padding lane stays zero
}

}  // namespace

TEST_CASE(
    "supernodes: the loader's partition of a procedural bar's factor nests and its solve matches double") {
  const offline::Mesh bar = offline::make_bar(32, 400, 0.1, 2.0);
  const Baked f = bake_and_load(bar, {roi_above(bar, 0.2, 0.96)}, offline::Precision::single);
  const uint32_t widest = check_partition(f.asset.get());
  CHECK(widest == detail::kMaxSupernodeWidth);
  check_solve(f.asset.get(), "bar 32 x 400");
  const Baked d = bake_and_load(bar, {roi_above(bar, 0.2, 0.96)}, offline::Precision::double_precision);
  CHECK(check_partition(d.asset.get()) == widest);  // derived for double assets too (same factor structure)
  CHECK(d.asset->supernode_count[0] == f.asset->supernode_count[0]);
  // The double asset's supernodal solve (the runtime's) against cholesky_solve3.
  const Asset* a = d.asset.get();
  const uint32_t n = a->rois[0].free_count;
  const double* val = static_cast<const double*>(a->factor_values);
  std::vector<double> x(3 * size_t(n)), csc(x.size());
  for (size_t k = 0; k < x.size(); ++k) x[k] = csc[k] = std::sin(0.013 * double(k / 3) + 1.3 * double(k % 3));
  detail::cholesky_solve3_supernodal(a->factor_columns, a->factor_rows, val, a->supernode_first,
                                     a->supernode_count[0], x.data());
  detail::cholesky_solve3(a->factor_columns, a->factor_rows, val, n, csc.data());
  double worst = 0, scale = 0;
  for (size_t k = 0; k < x.size(); ++k)
    worst = std::max(worst, std::fabs(x[k] - csc[k])), scale = std::max(scale, std::fabs(csc[k]));
  MESSAGE("bar 32 x 400, double: max |supernodal - cholesky_solve3| = " << worst << " (solution up to "
                                                                        << scale << ")");
  CHECK(scale > 1.0);
  CHECK(worst <= 1e-12 * scale);
}

TEST_CASE(
    "supernodes: on armadillo-14k the loader's partition nests and the supernodal solve matches double") {
  const std::string path = shared_mesh("armadillo-14k.obj");
  if (path.empty()) return;  // recorded as skipped
  const offline::Mesh mesh = offline::import_mesh_file(path).mesh;
  const Baked f = bake_and_load(mesh, {roi_above(mesh, 0.05, 0.93)}, offline::Precision::single);
  CHECK(check_partition(f.asset.get()) == detail::kMaxSupernodeWidth);
  check_solve(f.asset.get(), "armadillo-14k");
}

TEST_CASE("supernodes: a factor corrupted inside a wide run is refused (bad_factor), never solved") {
  const offline::Mesh bar = offline::make_bar(32, 100, 0.1, 1.0);
  const Baked f = bake_and_load(bar, {roi_above(bar, 0.2, 0.9)}, offline::Precision::single);
  const Asset* a = f.asset.get();
  // The first run of width >= 3 with 2 or more shared rows below its block, and its first column.
  const uint32_t* first = a->supernode_first;
  uint32_t c0 = ~0u;
  for (uint32_t s = 0; s < a->supernode_count[0] && c0 == ~0u; ++s) {
    if (first[s] & detail::kColumnGroup) continue;
    const uint32_t c1 = detail::entry_begin(first[s + 1]);
    if (c1 - first[s] >= 3 && a->factor_columns[c1] - a->factor_columns[c1 - 1] >= 3) c0 = first[s];
  }
  REQUIRE(c0 != ~0u);
  const uint32_t n = a->rois[0].free_count;
  const uint32_t last = a->factor_columns[c0 + 1] - 1;  // column c0's last shared row
  const uint32_t prev = a->factor_rows[last - 1];
  const uint32_t moved = a->factor_rows[last] + 1 < n ? a->factor_rows[last] + 1 : prev + 1;
  REQUIRE(moved != a->factor_rows[last]);
  struct Case {
    const char* what;
    uint32_t value;
  };
  for (const Case& k : {Case{"row out of range", n}, Case{"row repeated", prev},
                        Case{"row moved (still increasing)", moved}}) {
    CAPTURE(k.what);
    AssetEdit e(f.bytes);
    uint32_t* rows = reinterpret_cast<uint32_t*>(e.b.data() + e.entry(format::kFactorRows).offset);
    rows[last] = k.value;
    const std::vector<uint8_t>& bytes = e.seal();
    Asset* loaded = nullptr;
    CHECK(load_asset(bytes.data(), bytes.size(), &loaded) == Status::bad_factor);
    CHECK(loaded == nullptr);
    destroy_asset(loaded);
  }
}
