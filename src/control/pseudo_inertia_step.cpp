#include "apfc/control/pseudo_inertia_step.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "cholesky4.hpp"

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
  if (!detail::cholesky4(J, L, Li) || !Jd.allFinite()) return false;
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
