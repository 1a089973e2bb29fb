#include "apfc/control/pseudo_inertia_retraction.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>

#include "apfc/control/pseudo_inertia_step.hpp"
#include "cholesky4.hpp"

namespace apfc {

namespace {

// smallest ratio of a pseudo-inertia's eigenvalues kept (pseudo_inertia_step.hpp's floor)
constexpr double kMinRatio = 1e-10;
// largest |a| with 1 + a + a^2 / 2 <= e^10 (the exponential's trust region): 1 + 208 + 208^2 / 2
// = 21841 < e^10 = 22026.47
constexpr double kMaxRate = 208.0;

double norm1(const Eigen::Matrix4d& A) noexcept { return A.cwiseAbs().colwise().sum().maxCoeff(); }

}  // namespace

bool pseudoInertiaRetraction(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                             Eigen::Matrix4d& Jp) noexcept {
  Eigen::Matrix4d L, Li;
  if (!detail::cholesky4(J, L, Li) || !Jd.allFinite()) return false;
  // |a| <= |A|_2 <= h |L^-1|_2^2 |J_dot|_2 <= h |L^-1|_F^2 |J_dot|_1
  const double li2 = Li.squaredNorm();
  if (!(h * li2 * norm1(Jd) <= kMaxRate)) {
    // the exponential's clipped step (its floor's reconstruction symmetrised here too)
    Eigen::Matrix4d out;
    pseudoInertiaStepByEigen(J, Jd, h, out);
    Jp = (0.5 * (out + out.transpose())).eval();
    return true;
  }
  // J+ = (J + W W^T) / 2, W = K L^-T, K = J + h J_dot (the header's form)
  const Eigen::Matrix4d K = J + h * Jd;
  Eigen::Matrix4d W, out;
  W.noalias() = K * Li.transpose();
  out.noalias() = W * W.transpose();
  out = (0.5 * (J + out)).eval();
  out = (0.5 * (out + out.transpose())).eval();
  // kappa_2(J+) <= |J+|_2 |J+^-1|_2 <= |J+|_1 2 |L^-1|_F^2; else kappa_1 (>= kappa_2)
  const double n1 = norm1(out);
  if (!(2.0 * n1 * li2 <= 1.0 / kMinRatio) && !(n1 * norm1(out.inverse()) <= 1.0 / kMinRatio)) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(out);
    const double floor = kMinRatio * eig.eigenvalues()(3);
    if (eig.eigenvalues()(0) < floor) {
      const Eigen::Matrix4d V = eig.eigenvectors();
      out = V * eig.eigenvalues().cwiseMax(floor).asDiagonal() * V.transpose();
      out = (0.5 * (out + out.transpose())).eval();
    }
  }
  Jp = out;
  return true;
}

}  // namespace apfc
