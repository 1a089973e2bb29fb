// The Cholesky factor A = L L^T of a symmetric positive definite n x n matrix given by its lower
// triangle, and the solve (L L^T)^-1 y by the factor, on raw column-major storage (leading
// dimension n) for the composite term's metric (control/composite_metric.hpp, l = 70 on the iiwa).
// Both run on contiguous columns in vector registers: the factor left-looking (each column of L the
// column of A less the earlier columns scaled by row j of L, summed in the order of the columns,
// sixteen rows at a time and the last 0-15 in one pass), the forward solve on L's columns and the
// backward one on those of L^T, which the factor also writes, four columns a pass. Each entry's
// operations run in the same order whatever the vector width, and no FMA is used, so the AVX2
// and SSE2 versions (chosen at load time, GCC on x86-64 ELF) give the same bits. Real-time safe:
// no allocation, no exceptions.
#pragma once

namespace apfc {

// L's lower triangle (n x n) from A's (lda >= n); Lt = L^T (column j holds L(j, 0..j)) and
// d_j = 1 / L_jj. False when a pivot is not positive or not finite (L, Lt and d then partial).
bool lowerCholesky(const double* A, int lda, int n, double* L, double* Lt, double* d) noexcept;

// y <- (L L^T)^-1 y from lowerCholesky's L, Lt and d (y: n).
void lowerCholeskySolve(const double* L, const double* Lt, const double* d, int n,
                        double* y) noexcept;

}  // namespace apfc
