// Which build of the float substitution runs on this CPU. On x86-64 the kernel is
// compiled twice: for the build's baseline (SSE2) and, in solve_avx.cpp, with AVX,
// whose VEX encoding broadcasts a factor entry straight from memory (one load, no
// shuffle) and needs no register copies: three instructions per factor entry
// instead of four, for the same multiplies and subtracts in the same order. No FMA:
// both builds round alike, so a frame's bits do not depend on the CPU it ran on
// (tests/portable/test_supernodes.cpp checks it bit for bit, single and batched).
#pragma once

#include <cstdint>

#include "rhs_compact_kernel.hpp"

namespace lrc::detail {

using Solve4Supernodal = void (*)(const uint32_t* col, const uint32_t* row, const float* val,
                                  const uint32_t* first, uint32_t count, float* x);

// cholesky_solve4_many (cholesky_solve_batch.hpp): `instances` right-hand sides of
// one ROI, each in its own rows, the factor read once per 8.
using Solve4Many = void (*)(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                            uint32_t count, float* const* x, uint32_t instances);

// The baseline build's cholesky_solve4_supernodal (cholesky_solve.hpp) and cholesky_solve4_many.
void solve4_supernodal_baseline(const uint32_t* col, const uint32_t* row, const float* val,
                                const uint32_t* first, uint32_t count, float* x);
void solve4_many_baseline(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                          uint32_t count, float* const* x, uint32_t instances);

// The baseline build's rhs_compact (rhs_compact_kernel.hpp: SSE2 on x86, else the scalar form).
void rhs_compact4_baseline(const CompactRhsRows& rows);

#if defined(LRC_SOLVE_AVX)
// The AVX build of the same kernel (solve_avx.cpp); call it only where cpu_runs_avx().
void solve4_supernodal_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t count, float* x);
void solve4_many_avx(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                     uint32_t count, float* const* x, uint32_t instances);
void rhs_compact4_avx(const CompactRhsRows& rows);
#endif

// Whether the CPU has AVX and the operating system saves its registers (CPUID's AVX
// and OSXSAVE bits and XCR0's SSE and AVX state); false where the AVX build is absent.
bool cpu_runs_avx();

// The kernels for this CPU, single and batch (and the right-hand side's), from one build. CPUID is slow (a VM
// exit under a hypervisor) and this needs no static state: load_asset() calls it
// once and keeps the pointers in the Asset, so a frame pays one indirect call per ROI.
struct SolveKernels {
  Solve4Supernodal single;
  Solve4Many many;
  RhsCompact4 rhs_compact;  // the frame's compact right-hand side (float rows), from the same build
};
SolveKernels solve_kernels_for_cpu();
// Each of the two alone (benches and tests).
Solve4Supernodal solve4_supernodal_for_cpu();
Solve4Many solve4_many_for_cpu();

// "avx", or the baseline's kSolveSimd ("sse2", "neon", "scalar").
const char* solve4_supernodal_name(Solve4Supernodal kernel);

}  // namespace lrc::detail
