// The per-frame guard on a ROI's solve (PoseJob refuses with
// Status::unstable_solve when it fails; the outputs are then left untouched).
//
// The solve minimizes E(u) = sum over the edges with a free end of
// |u_i - u_j - (t_ij - e_ij)|^2, t_ij = (M_i + M_j)/2 e_ij, for the displacement u
// from the rest pose, with u fixed on the constrained vertices (|u_c| <= D).
// With h the longest such edge and sigma = max_i |M_i - I|_F, |t_ij - e_ij| <= sigma h.
// E at u = 0 on the free vertices is <= m (sigma h + D)^2 (m edges, at most the
// ROI's adjacency entries), so at the minimum sqrt(sum |u_i - u_j|^2) <=
// 2 sqrt(m) (sigma h + D); a free vertex reaches a constrained one in at most nf
// edges, so by Cauchy-Schwarz |u_k| <= D + 2 sqrt(nf m) (sigma h + D) for the exact
// solution of a genuine factor. The check allows 4x that (rounding) plus 1e-6 h.
// A factor that the load checks missed and that amplifies (a near-zero pivot:
// NaN, Inf or 1e30 displacements) is refused.
#pragma once

#include <cmath>
#include <cstdint>

namespace lrc::detail {

// x: nf rows of `lanes` values (x, y, z[, pad]); the squared inputs as named above.
template <class T>
bool displacements_plausible(const T* x, int lanes, uint32_t nf, uint64_t adjacency_entries,
                             double displacement2, double edge2, double deviation2) {
  const double h = std::sqrt(edge2), D = std::sqrt(displacement2), sigma = std::sqrt(deviation2);
  const double bound =
      4 * (D + 2 * std::sqrt(double(nf) * double(adjacency_entries)) * (sigma * h + D)) + 1e-6 * h;
  const double bound2 = bound * bound;
  const T limit2 = bound2 < 1e30 ? T(bound2) : T(1e30);  // finite in float too
  for (uint32_t k = 0; k < nf; ++k) {
    const T* xk = x + size_t(lanes) * k;
    if (!(xk[0] * xk[0] + xk[1] * xk[1] + xk[2] * xk[2] <= limit2)) return false;  // false for NaN too
  }
  return true;
}

}  // namespace lrc::detail
