// See solve_reference.hpp. LRC_SOLVE_ISA_NAMESPACE keeps this copy's inline functions
// apart from the build's (as solve_avx.cpp does for the AVX build).
#ifndef LRC_NO_SIMD
#define LRC_NO_SIMD 1
#endif
#define LRC_SOLVE_ISA_NAMESPACE reference
#include "solve_reference.hpp"

#include "cholesky_solve.hpp"
#include "cholesky_solve_batch.hpp"

static_assert(lrc::detail::reference::kSolveSimd[0] == 's', "the reference copy is the scalar form");

namespace lrc::test {

void solve4_supernodal_reference(const uint32_t* col, const uint32_t* row, const float* val,
                                 const uint32_t* first, uint32_t count, float* x) {
  detail::reference::cholesky_solve4_supernodal(col, row, val, first, count, x);
}

void solve4_many_reference(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t count, float* const* x, uint32_t instances) {
  detail::reference::cholesky_solve4_many(col, row, val, first, count, x, instances);
}

}  // namespace lrc::test
