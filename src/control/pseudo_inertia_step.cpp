#include "apfc/control/pseudo_inertia_step.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace apfc {

namespace {

// largest |log| of an eigenvalue of a step's exponential (natural_adaptation.hpp's trust region)
constexpr double kMaxLog = 10.0;
// smallest ratio of a pseudo-inertia's eigenvalues kept
constexpr double kMinRatio = 1e-10;
// an upper bound of exp(kMaxLog) = 22026.4657948...
constexpr double kExpMaxLog = 22026.5;
// highest Taylor degree and power of B the exponential uses
constexpr int kMaxDegree = 20;
constexpr int kMaxPower = 5;
// 1 / k! for k = 0 .. kMaxDegree
constexpr double kInverseFactorial[kMaxDegree + 1] = {1.0,
                                                      1.0,
                                                      1.0 / 2.0,
                                                      1.0 / 6.0,
                                                      1.0 / 24.0,
                                                      1.0 / 120.0,
                                                      1.0 / 720.0,
                                                      1.0 / 5040.0,
                                                      1.0 / 40320.0,
                                                      1.0 / 362880.0,
                                                      1.0 / 3628800.0,
                                                      1.0 / 39916800.0,
                                                      1.0 / 479001600.0,
                                                      1.0 / 6227020800.0,
                                                      1.0 / 87178291200.0,
                                                      1.0 / 1307674368000.0,
                                                      1.0 / 20922789888000.0,
                                                      1.0 / 355687428096000.0,
                                                      1.0 / 6402373705728000.0,
                                                      1.0 / 121645100408832000.0,
                                                      1.0 / 2432902008176640000.0};

double norm1(const Eigen::Matrix4d& A) noexcept { return A.cwiseAbs().colwise().sum().maxCoeff(); }

// A = (h / 2) (L^-1 J_dot L^-T + its transpose)
Eigen::Matrix4d exponent(const Eigen::LLT<Eigen::Matrix4d>& llt, const Eigen::Matrix4d& Jd,
                         double h) noexcept {
  Eigen::Matrix4d A = llt.matrixL().solve(Jd);
  A = llt.matrixL().solve(A.transpose().eval()).eval();
  return (0.5 * h) * (A + A.transpose()).eval();
}

// J+ = L V exp(clip(D)) V^T L^T for A = V D V^T, symmetrised, then the conditioning floor
void stepByEigen(const Eigen::Matrix4d& L, const Eigen::Matrix4d& A, Eigen::Matrix4d& Jp,
                 double* lambda_min) noexcept {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A);
  const Eigen::Vector4d ex = eig.eigenvalues().array().max(-kMaxLog).min(kMaxLog).exp();
  const Eigen::Matrix4d LV = L * eig.eigenvectors();
  Jp = LV * ex.asDiagonal() * LV.transpose();
  Jp = (0.5 * (Jp + Jp.transpose())).eval();
  eig.compute(Jp);
  const double floor = kMinRatio * eig.eigenvalues()(3);
  if (eig.eigenvalues()(0) < floor) {
    const Eigen::Matrix4d W = eig.eigenvectors();
    Jp = W * eig.eigenvalues().cwiseMax(floor).asDiagonal() * W.transpose();
  }
  if (lambda_min) *lambda_min = std::max(eig.eigenvalues()(0), floor);
}

// J = L L^T (L lower triangular) and Li = L^-1, written out for 4 x 4 (Eigen's LLT and a
// triangular solve cost several times the few dozen flops); false when J is not positive
// definite (a pivot <= 0 or not finite, as Eigen's LLT).
bool cholesky4(const Eigen::Matrix4d& J, Eigen::Matrix4d& L, Eigen::Matrix4d& Li) noexcept {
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

}  // namespace

Eigen::Matrix4d expSymmetric4(const Eigen::Matrix4d& A) noexcept {
  const double a = norm1(A);
  const int s = a > 0.25 ? static_cast<int>(std::ceil(std::log2(a / 0.25))) : 0;
  // 2^-s, exact (a few squarings at most)
  const double scale = s > 0 ? std::ldexp(1.0, -s) : 1.0;
  const Eigen::Matrix4d B = scale * A;
  const double b = scale * a;
  // degree m: the first with b^(m+1) / (m+1)! < 2^-54 (at most 13 for b = 1/4)
  int m = 0;
  for (double term = 1.0; m < kMaxDegree; ++m) {
    term *= b / (m + 1);
    if (term < 0x1p-54) break;
  }
  // Paterson-Stockmeyer: P_j = B^j for j <= p = ceil(sqrt(m)), then Horner in B^p over the
  // chunks Q_i = sum_j c_(ip+j) B^j (c_k = 1/k!); p - 1 + ceil(m/p) - 1 products instead of m
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  if (m == 0) return I;
  int p = 1;
  while (p * p < m) ++p;
  Eigen::Matrix4d P[kMaxPower + 1];
  P[0] = I;
  P[1] = B;
  for (int j = 2; j <= p; ++j) P[j].noalias() = P[j - 1] * B;
  const int q = m / p;
  // the top chunk (degrees q p .. m); a lone c_m I times B^p is c_m B^p, no product
  Eigen::Matrix4d E;
  int i = q;
  if (m == q * p) {
    E = kInverseFactorial[m] * P[p];
    --i;
    for (int j = 0; j < p; ++j) E += kInverseFactorial[i * p + j] * P[j];
  } else {
    E = kInverseFactorial[q * p] * I;
    for (int j = 1; j <= m - q * p; ++j) E += kInverseFactorial[q * p + j] * P[j];
  }
  for (--i; i >= 0; --i) {
    Eigen::Matrix4d T;
    T.noalias() = P[p] * E;
    E = T;
    for (int j = 0; j < p; ++j) E += kInverseFactorial[i * p + j] * P[j];
  }
  for (int k = 0; k < s; ++k) E = (E * E).eval();
  return E;
}

bool pseudoInertiaStep(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                       Eigen::Matrix4d& Jp) noexcept {
  Eigen::Matrix4d L, Li;
  if (!cholesky4(J, L, Li) || !Jd.allFinite()) return false;
  // A = (h / 2) (L^-1 J_dot L^-T + its transpose)
  Eigen::Matrix4d T, A;
  T.noalias() = Li * Jd;
  A.noalias() = T * Li.transpose();
  A = ((0.5 * h) * (A + A.transpose())).eval();
  const double a = norm1(A);
  if (!(a <= kMaxLog)) {
    // an eigenvalue of A may reach the trust region's clip: the eigen route (its own factor)
    return pseudoInertiaStepByEigen(J, Jd, h, Jp);
  }
  T.noalias() = L * expSymmetric4(A);
  Eigen::Matrix4d out;
  out.noalias() = T * L.transpose();
  out = (0.5 * (out + out.transpose())).eval();
  // J+^-1 = L^-T exp(-A) L^-1, so kappa_2(J+) <= |J+|_1 |L^-1|_F^2 exp(|A|_1); when that bound
  // does not settle it, kappa_1 = |J+|_1 |J+^-1|_1 (>= kappa_2): at most 1 / kMinRatio, the floor
  // is not active
  // (here a <= kMaxLog, so exp(a) < kExpMaxLog: a bound that holds with kExpMaxLog holds with
  // exp(a), rounding being monotone, and settles it without the exponential)
  const double n1 = norm1(out);
  const double bound = n1 * Li.squaredNorm();
  const bool settled =
      bound * kExpMaxLog <= 1.0 / kMinRatio || bound * std::exp(a) <= 1.0 / kMinRatio;
  if (!settled && !(n1 * norm1(out.inverse()) <= 1.0 / kMinRatio)) {
    return pseudoInertiaStepByEigen(J, Jd, h, Jp);
  }
  Jp = out;
  return true;
}

bool pseudoInertiaStepByEigen(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                              Eigen::Matrix4d& Jp, double* lambda_min) noexcept {
  const Eigen::LLT<Eigen::Matrix4d> llt(J);
  if (llt.info() != Eigen::Success || !Jd.allFinite()) return false;
  const Eigen::Matrix4d L = llt.matrixL();
  stepByEigen(L, exponent(llt, Jd, h), Jp, lambda_min);
  return true;
}

}  // namespace apfc
