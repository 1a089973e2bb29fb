// The composite metric's record step on its lower triangle (control/composite_metric.hpp):
// R <- c R + alpha Y^T Y for an n x l Y (column-major, leading dimension n) and an l x l R of which
// only the lower triangle is read and written (column-major, leading dimension l), the shape of
// the iiwa's record (n = 7 rows into l = 77). Each entry is
//   R_ij <- R_ij c + alpha (((0 + Y_0i Y_0j) + Y_1i Y_1j) + ... + Y_(n-1)i Y_(n-1)j),
// the sum over the rows in order from a zero start, the order of Eigen's rank update
// (selfadjointView<Lower>().rankUpdate(Y^T, alpha): its kernel's accumulators start at zero and
// add one row's product at a time when the depth n < 8, then res += alpha acc) after the decay's
// scaling (R *= c), so the same bits in one pass over the triangle. Four rows of a column side by
// side in a vector register, no FMA: the AVX2 and SSE2 versions (chosen at load time, GCC on
// x86-64 ELF) give the same bits. Real-time safe: no allocation, no exceptions.
#pragma once

namespace apfc {

// R's lower triangle (l x l) <- c R + alpha Y^T Y, Y n x l; work: l * n doubles (Y^T's copy).
void lowerRankUpdate(double* R, int l, const double* Y, int n, double c, double alpha,
                     double* work) noexcept;

}  // namespace apfc
