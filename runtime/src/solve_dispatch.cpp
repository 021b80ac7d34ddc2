// The CPU check behind solve4_supernodal_for_cpu() (solve_dispatch.hpp).
#include "solve_dispatch.hpp"

#include "cholesky_solve.hpp"
#include "cholesky_solve_batch.hpp"

#if defined(LRC_SOLVE_AVX)
#include <cpuid.h>
#endif

namespace lrc::detail {

void solve4_supernodal_baseline(const uint32_t* col, const uint32_t* row, const float* val,
                                const uint32_t* first, uint32_t count, float* x) {
  cholesky_solve4_supernodal(col, row, val, first, count, x);
}

void solve4_many_baseline(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                          uint32_t count, float* const* x, uint32_t instances) {
  cholesky_solve4_many(col, row, val, first, count, x, instances);
}

void rhs_compact4_baseline(const CompactRhsRows& rows) { rhs_compact4(rows); }

bool cpu_runs_avx() {
#if defined(LRC_SOLVE_AVX)
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return false;
  const bool avx = ecx & (1u << 28), osxsave = ecx & (1u << 27);
  if (!avx || !osxsave) return false;
  uint32_t xcr0_low = 0, xcr0_high = 0;
  __asm__ volatile("xgetbv"
                   : "=a"(xcr0_low), "=d"(xcr0_high)
                   : "c"(0));        // XGETBV is allowed wherever OSXSAVE is set
  return (xcr0_low & 0x6u) == 0x6u;  // XMM and YMM state enabled by the OS
#else
  return false;
#endif
}

SolveKernels solve_kernels_for_cpu() {
#if defined(LRC_SOLVE_AVX)
  if (cpu_runs_avx()) return {solve4_supernodal_avx, solve4_many_avx, rhs_compact4_avx};
#endif
  return {solve4_supernodal_baseline, solve4_many_baseline, rhs_compact4_baseline};
}

Solve4Supernodal solve4_supernodal_for_cpu() { return solve_kernels_for_cpu().single; }

Solve4Many solve4_many_for_cpu() { return solve_kernels_for_cpu().many; }

const char* solve4_supernodal_name(Solve4Supernodal kernel) {
#if defined(LRC_SOLVE_AVX)
  if (kernel == solve4_supernodal_avx) return "avx";
#endif
  return kernel == solve4_supernodal_baseline ? kSolveSimd : "unknown";
}

}  // namespace lrc::detail
