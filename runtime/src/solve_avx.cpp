// The float substitution (single and batched) compiled with -mavx (runtime/CMakeLists.txt adds this file
// on x86-64 only). Its inline functions live in lrc::detail::avx, apart from the
// baseline copies (cholesky_solve.hpp); solve_dispatch.cpp calls it only where the
// CPU and the OS run AVX.
#define LRC_SOLVE_ISA_NAMESPACE avx
#include "cholesky_solve.hpp"
#include "cholesky_solve_batch.hpp"
#include "solve_dispatch.hpp"

#if !defined(__AVX__) || !defined(LRC_SOLVE_SSE)
#error "solve_avx.cpp must be compiled with -mavx for x86-64"
#endif

namespace lrc::detail {

void solve4_supernodal_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first, uint32_t count,
                           float* x) {
  avx::cholesky_solve4_supernodal(col, row, val, first, count, x);
}

void solve4_many_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first, uint32_t count,
                     float* const* x, uint32_t instances) {
  avx::cholesky_solve4_many(col, row, val, first, count, x, instances);
}

}  // namespace lrc::detail
