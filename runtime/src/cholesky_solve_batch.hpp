// The float substitution of cholesky_solve4_supernodal for several instances of one
// ROI at once, each in its own workspace (x[b], 4-lane rows, 16-byte aligned): entry
// by entry of the partition (a run, or a group of at most 32 width-1 runs), every
// instance's forward (then back) substitution of that entry before the next, so
// each entry's slice of the factor (a few KB) comes from memory once per batch and
// from the L1 cache for the other instances. Each instance runs exactly the single kernel's operations (the
// same run bodies), so it gets exactly the bits of its own cholesky_solve4_supernodal call. The factor is
// streamed twice per batch instead of twice per instance.
#pragma once

#include "cholesky_solve.hpp"

namespace lrc::detail {
inline namespace LRC_SOLVE_ISA_NAMESPACE {  // compiled per build like cholesky_solve.hpp

// B instances in one pass (the batch size of PoseJob::solve_roi_batch is 8).
template <int B>
void cholesky_solve4_batch(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t count, float* const* x) {
  for (uint32_t s = 0; s < count; ++s)
    for (int b = 0; b < B; ++b) forward_entry4(col, row, val, first, s, x[b]);
  for (uint32_t s = count; s-- > 0;)
    for (int b = 0; b < B; ++b) backward_entry4(col, row, val, first, s, x[b]);
}

// Any count: batches of 8, 4, 2 and 1.
inline void cholesky_solve4_many(const uint32_t* col, const uint32_t* row, const float* val,
                                 const uint32_t* first, uint32_t count, float* const* x, uint32_t instances) {
  uint32_t k = 0;
  for (; k + 8 <= instances; k += 8) cholesky_solve4_batch<8>(col, row, val, first, count, x + k);
  if (k + 4 <= instances) cholesky_solve4_batch<4>(col, row, val, first, count, x + k), k += 4;
  if (k + 2 <= instances) cholesky_solve4_batch<2>(col, row, val, first, count, x + k), k += 2;
  if (k < instances) cholesky_solve4_supernodal(col, row, val, first, count, x[k]);
}

}  // namespace LRC_SOLVE_ISA_NAMESPACE
}  // namespace lrc::detail
