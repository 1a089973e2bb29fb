// J = L L^T (L lower triangular) and Li = L^-1 of a symmetric 4 x 4 J, written out (Eigen's LLT
// and a triangular solve cost several times the few dozen flops); shared by the natural law's
// steps (pseudo_inertia_step.cpp, pseudo_inertia_retraction.cpp). Internal header.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace apfc::detail {

// false when J is not positive definite (a pivot <= 0 or not finite, as Eigen's LLT)
inline bool cholesky4(const Eigen::Matrix4d& J, Eigen::Matrix4d& L, Eigen::Matrix4d& Li) noexcept {
  // column k: L_kk = sqrt(J_kk - sum_j L_kj^2), L_ik = (J_ik - sum_j L_ij L_kj) / L_kk (j < k)
  const double x0 = J(0, 0);
  if (!(x0 > 0.0)) return false;
  const double l00 = std::sqrt(x0), d0 = 1.0 / l00;
  const double l10 = J(1, 0) * d0, l20 = J(2, 0) * d0, l30 = J(3, 0) * d0;
  const double x1 = J(1, 1) - l10 * l10;
  if (!(x1 > 0.0)) return false;
  const double l11 = std::sqrt(x1), d1 = 1.0 / l11;
  const double l21 = (J(2, 1) - l20 * l10) * d1, l31 = (J(3, 1) - l30 * l10) * d1;
  const double x2 = (J(2, 2) - l20 * l20) - l21 * l21;
  if (!(x2 > 0.0)) return false;
  const double l22 = std::sqrt(x2), d2 = 1.0 / l22;
  const double l32 = ((J(3, 2) - l30 * l20) - l31 * l21) * d2;
  const double x3 = ((J(3, 3) - l30 * l30) - l31 * l31) - l32 * l32;
  if (!(x3 > 0.0)) return false;
  const double l33 = std::sqrt(x3), d3 = 1.0 / l33;
  L << l00, 0.0, 0.0, 0.0,  //
      l10, l11, 0.0, 0.0,   //
      l20, l21, l22, 0.0,   //
      l30, l31, l32, l33;
  // L^-1 by forward substitution: Li_jj = 1 / L_jj, Li_ij = -(sum_{j <= k < i} L_ik Li_kj) / L_ii
  const double m10 = -(l10 * d0) * d1;
  const double m21 = -(l21 * d1) * d2;
  const double m20 = -(l20 * d0 + l21 * m10) * d2;
  const double m32 = -(l32 * d2) * d3;
  const double m31 = -(l31 * d1 + l32 * m21) * d3;
  const double m30 = -((l30 * d0 + l31 * m10) + l32 * m20) * d3;
  Li << d0, 0.0, 0.0, 0.0,  //
      m10, d1, 0.0, 0.0,    //
      m20, m21, d2, 0.0,    //
      m30, m31, m32, d3;
  return true;
}

}  // namespace apfc::detail
