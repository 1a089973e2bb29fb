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
  const Eigen::Matrix4d B = std::ldexp(1.0, -s) * A;
  const double b = std::ldexp(a, -s);
  // degree m: the first with b^(m+1) / (m+1)! < 2^-54 (at most 13 for b = 1/4)
  int m = 0;
  for (double term = 1.0; m < 20; ++m) {
    term *= b / (m + 1);
    if (term < 0x1p-54) break;
  }
  // Horner: I + B (I + B/2 (I + B/3 (... (I + B/m))))
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d E = I;
  for (int k = m; k >= 1; --k) E = I + (B * E) / static_cast<double>(k);
  for (int i = 0; i < s; ++i) E = (E * E).eval();
  return E;
}

bool pseudoInertiaStep(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                       Eigen::Matrix4d& Jp) noexcept {
  const Eigen::LLT<Eigen::Matrix4d> llt(J);
  if (llt.info() != Eigen::Success || !Jd.allFinite()) return false;
  const Eigen::Matrix4d L = llt.matrixL();
  const Eigen::Matrix4d A = exponent(llt, Jd, h);
  const double a = norm1(A);
  if (!(a <= kMaxLog)) {
    // an eigenvalue of A may reach the trust region's clip
    stepByEigen(L, A, Jp, nullptr);
    return true;
  }
  Eigen::Matrix4d out = L * expSymmetric4(A) * L.transpose();
  out = (0.5 * (out + out.transpose())).eval();
  // kappa_2 <= kappa_1 = |J+|_1 |J+^-1|_1: at most 1 / kMinRatio, the floor is not active
  const double k1 = norm1(out) * norm1(out.inverse());
  if (!(k1 <= 1.0 / kMinRatio)) {
    stepByEigen(L, A, Jp, nullptr);
    return true;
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
