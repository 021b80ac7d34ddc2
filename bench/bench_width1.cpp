// lrc-bench-width1: what a width-1 column of the factor costs the substitution, on
// synthetic factors with the same number of columns and entries that differ in one
// property each (docs/benchmarks.md, "Width-1 factor columns"):
//   constant: every column 7 entries (the diagonal and 6 rows below it, at random
//             gaps, so that no two consecutive columns nest: every column is a run
//             of width 1, as most of a scanned mesh's leaves are);
//   variable: 2 to 12 entries, uniformly (the same mean, 7);
//   sorted:   2 to 12 entries, the columns in order of length (what the baker's
//             column grouping, offline/src/column_schedule.hpp, arranges);
//   chain:    constant 7, the first row below the diagonal being the next column
//             (each column's parent in the elimination tree comes next, as along
//             a postordered tree's paths).
// Times the float substitution the runtime runs on this CPU (solve_dispatch.hpp) on
// the loader's partition of each factor. Usage: lrc-bench-width1 [--columns N] [--runs R]
#include "cholesky_solve.hpp"
#include "solve_dispatch.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

namespace {

double thread_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

enum class Kind { constant, variable, sorted, chain };

struct Factor {
  std::vector<uint32_t> col{0}, row;
  std::vector<float> val;
};

Factor make_factor(uint32_t n, Kind kind) {
  std::mt19937 rng(1);
  Factor f;
  for (uint32_t c = 0; c < n; ++c) {
    const int entries = kind == Kind::variable ? 2 + int(rng() % 11)
                        : kind == Kind::sorted ? 2 + int((uint64_t(c) * 11) / n)
                                               : 7;
    f.row.push_back(c), f.val.push_back(2.0f);  // diagonal-dominant: the solution stays bounded
    uint32_t r = c;
    for (int i = 1; i < entries; ++i) {
      r += kind == Kind::chain && i == 1 ? 1 : 1 + uint32_t(rng() % 40);
      if (r >= n) break;
      f.row.push_back(r), f.val.push_back(0.01f);
    }
    f.col.push_back(uint32_t(f.row.size()));
  }
  return f;
}

}  // namespace

const char* const kUsage = "usage: lrc-bench-width1 [--columns N] [--runs R] | --help | --version";

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  uint32_t n = 40000;
  int runs = 200;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--columns") && i + 1 < argc)
      n = uint32_t(std::max(2, std::atoi(argv[++i])));
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--version"))
      return std::fputs(lrc::tools::version_line("lrc-bench-width1").c_str(), stdout), 0;
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help"))
      return std::puts(kUsage), 0;
    else
      return std::fprintf(stderr, "lrc-bench-width1: unknown argument %s\n%s\n", argv[i], kUsage), 2;
  }
  const lrc::detail::Solve4Supernodal solve = lrc::detail::solve4_supernodal_for_cpu();
  std::printf("float substitution built for %s, %u columns, median of %d solves\n\n",
              lrc::detail::solve4_supernodal_name(solve), n, runs);
  std::printf(
      "| factor | entries | partition entries (width-1 groups) | solve ms | ns per column per pass | ns per "
      "entry per pass |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const std::pair<const char*, Kind> kinds[] = {{"constant 7", Kind::constant},
                                                {"variable 2-12", Kind::variable},
                                                {"sorted 2-12", Kind::sorted},
                                                {"chain 7", Kind::chain}};
  for (const auto& [name, kind] : kinds) {
    const Factor f = make_factor(n, kind);
    std::vector<uint32_t> first(size_t(n) + 1);
    const uint32_t count =
        lrc::detail::find_supernodes(f.col.data(), f.row.data(), n, lrc::detail::kMaxSupernodeWidth,
                                     first.data(), lrc::detail::kMaxGroupColumns);
    float* x = static_cast<float*>(std::aligned_alloc(64, (size_t(16) * n + 63) / 64 * 64));
    std::vector<double> t;
    for (int r = 0; r <= runs; ++r) {
      for (size_t i = 0; i < 4 * size_t(n); ++i) x[i] = i % 4 == 3 ? 0.0f : 1.0f;
      const double t0 = thread_ms();
      solve(f.col.data(), f.row.data(), f.val.data(), first.data(), count, x);
      if (r > 0) t.push_back(thread_ms() - t0);  // the first warms the caches
    }
    std::free(x);
    std::sort(t.begin(), t.end());
    const double ms = t[t.size() / 2];
    std::printf("| %s | %zu | %u | %.3f | %.2f | %.3f |\n", name, f.row.size(), count, ms,
                ms * 1e6 / (2.0 * n), ms * 1e6 / (2.0 * double(f.row.size())));
  }
  return 0;
}
