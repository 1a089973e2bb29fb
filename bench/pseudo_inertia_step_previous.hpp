// The natural law's per-link step as it was before the Paterson-Stockmeyer exponential and the
// conditioning bound from the Cholesky factor (src/control/pseudo_inertia_step.cpp): exp(A) by
// Horner, one 4 x 4 product and a division per degree, and kappa_1 through the inverse of J+.
// Kept as the baseline bench_core times beside apfc::pseudoInertiaStep (../shared/STYLE.md,
// item 11); its fallbacks go through apfc::pseudoInertiaStepByEigen.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "apfc/control/pseudo_inertia_step.hpp"

namespace apfc::bench {

inline double norm1Previous(const Eigen::Matrix4d& A) {
  return A.cwiseAbs().colwise().sum().maxCoeff();
}

// Taylor polynomial of A / 2^s (|A / 2^s|_1 <= 1/4) by Horner, then s squarings
inline Eigen::Matrix4d expSymmetric4Previous(const Eigen::Matrix4d& A) {
  const double a = norm1Previous(A);
  const int s = a > 0.25 ? static_cast<int>(std::ceil(std::log2(a / 0.25))) : 0;
  const Eigen::Matrix4d B = std::ldexp(1.0, -s) * A;
  const double b = std::ldexp(a, -s);
  int m = 0;
  for (double term = 1.0; m < 20; ++m) {
    term *= b / (m + 1);
    if (term < 0x1p-54) break;
  }
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d E = I;
  for (int k = m; k >= 1; --k) E = I + (B * E) / static_cast<double>(k);
  for (int i = 0; i < s; ++i) E = (E * E).eval();
  return E;
}

inline bool pseudoInertiaStepPrevious(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                                      Eigen::Matrix4d& Jp) {
  const Eigen::LLT<Eigen::Matrix4d> llt(J);
  if (llt.info() != Eigen::Success || !Jd.allFinite()) return false;
  const Eigen::Matrix4d L = llt.matrixL();
  Eigen::Matrix4d A = llt.matrixL().solve(Jd);
  A = llt.matrixL().solve(A.transpose().eval()).eval();
  A = ((0.5 * h) * (A + A.transpose())).eval();
  if (!(norm1Previous(A) <= 10.0)) return pseudoInertiaStepByEigen(J, Jd, h, Jp);
  Eigen::Matrix4d out = L * expSymmetric4Previous(A) * L.transpose();
  out = (0.5 * (out + out.transpose())).eval();
  const double k1 = norm1Previous(out) * norm1Previous(out.inverse());
  if (!(k1 <= 1e10)) return pseudoInertiaStepByEigen(J, Jd, h, Jp);
  Jp = out;
  return true;
}

}  // namespace apfc::bench
