// The float substitution built on simd.hpp's reference lane type (the plain four-float
// struct that builds without SIMD run), in the same test binary as the build's own
// SIMD form (solve_reference.cpp compiles it under LRC_NO_SIMD in an inline namespace
// of its own), so test_supernodes.cpp can compare the two bit for bit.
#pragma once

#include <cstdint>

namespace lrc::test {

// cholesky_solve4_supernodal and cholesky_solve4_many on the reference F4.
void solve4_supernodal_reference(const uint32_t* col, const uint32_t* row, const float* val,
                                 const uint32_t* first, uint32_t count, float* x);
void solve4_many_reference(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t count, float* const* x, uint32_t instances);

}  // namespace lrc::test
