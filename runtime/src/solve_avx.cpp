// The float substitution (single and batched) and the compact right-hand side
// (rhs_compact_kernel.hpp) compiled with -mavx: runtime/CMakeLists.txt
// does so on x86-64 with GCC or Clang and defines LRC_SOLVE_AVX for the library.
// Its inline functions live in lrc::detail::avx, apart from the baseline copies
// (cholesky_solve.hpp); solve_dispatch.cpp calls it only where the CPU and the OS
// run AVX. A build that compiles every runtime source with one set of flags (an
// engine vendoring the sources) gets an empty object here and the baseline kernel
// only; to get this build too, compile this file with -mavx and every runtime
// source with -DLRC_SOLVE_AVX=1 (docs/runtime.md, "The AVX build").
#if defined(__AVX__) && (defined(__x86_64__) || defined(_M_X64)) && !defined(LRC_NO_SIMD)
#define LRC_SOLVE_ISA_NAMESPACE avx
#include "cholesky_solve.hpp"
#include "cholesky_solve_batch.hpp"
#include "rhs_compact_kernel.hpp"
#include "solve_dispatch.hpp"

namespace lrc::detail {

void solve4_supernodal_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t count, float* x) {
  avx::cholesky_solve4_supernodal(col, row, val, first, count, x);
}

void solve4_many_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                     uint32_t count, float* const* x, uint32_t instances) {
  avx::cholesky_solve4_many(col, row, val, first, count, x, instances);
}

void rhs_compact4_avx(const CompactRhsRows& rows) { avx::rhs_compact4_simd(rows); }

}  // namespace lrc::detail
#endif
