// The projected regressors of the composite filter (adaptation.hpp, TangentPredictionFilter):
//   N Phi   and   N Xi - Ndot Phi   (n x l),
// with N = I - J^+ J the null-space projector of J (r x n), J^+ = J^T (J J^T)^-1 and
// Ndot = -(Jp_dot J + J^+ Jdot).
//
// projectedRegressors() goes through J: N Phi = Phi - J^+ (J Phi) and
//   N Xi - Ndot Phi = Xi - J^+ (J Xi - Jdot Phi) + Jp_dot (J Phi),
// two r x l products and three n x r by r x l updates, O(r n l),
// against the dense n x n by n x l products of projectedRegressorsDense() (O(n^2 l), the previous
// route and the benchmark's baseline). The same values to rounding
// (tests/estimation/projected_regressors.cpp). Both are real-time safe; the first takes the dense
// route for r > 3 or l > kMaxProjectedColumns (its r x l scratch is on the stack; measured on
// the iiwa, a column-by-column loop of r-vectors was slower than the dense route).
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

constexpr int kMaxProjectedColumns = 512;

// NPhi = N Phi, out = N Xi - Ndot Phi; J, Jd (r x n), Jp, Jpd (n x r), N, Nd (n x n), Phi, Xi
// (n x l).
void projectedRegressors(const MatrixCRef& J, const MatrixCRef& Jd, const MatrixCRef& Jp,
                         const MatrixCRef& Jpd, const MatrixCRef& N, const MatrixCRef& Nd,
                         const MatrixCRef& Phi, const MatrixCRef& Xi, MatrixRef NPhi,
                         MatrixRef out) noexcept;
void projectedRegressorsDense(const MatrixCRef& N, const MatrixCRef& Nd, const MatrixCRef& Phi,
                              const MatrixCRef& Xi, MatrixRef NPhi, MatrixRef out) noexcept;

}  // namespace apfc
