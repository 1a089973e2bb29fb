#include "apfc/control/paper_controller_failure.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

namespace apfc {

namespace {

std::string format(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

FailureCause explainPaperFailure(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params, const VectorCRef& q,
                                 const VectorCRef& theta_hat, double eps, double rho,
                                 double xb2_norm, double Ts) {
  FailureCause out;
  const int n = model.nq();
  if (q.size() != n || theta_hat.size() != model.numParameters() || !q.allFinite() ||
      !theta_hat.allFinite())
    return out;
  // 1. M_hat positive definite
  auto rd = model.createData();
  Matrix M(n, n);
  model.mass(theta_hat, q, *rd, M);
  if (!M.allFinite()) return out;
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (M + M.transpose()));
  const double lmin = eig.eigenvalues()(0), lmax = eig.eigenvalues()(n - 1);
  if (!(lmin > 0.0)) {
    out.status = Status::IndefiniteInertia;
    out.what = format(
        "the estimated inertia M(theta_hat, q) is not positive definite: lambda_min = %.4g kg m^2 "
        "(lambda_max %.4g)",
        lmin, lmax);
    return out;
  }
  // 2. the sampled loop's margin, T_s lambda_max(M_hat^-1 K_eff) < 2
  if (Ts > 0.0 && params.K_v.rows() == n) {
    Matrix K = params.K_v;
    // eq. 32's robust term as a damping at the failing xb2
    const double den = rho * xb2_norm + eps * eps;
    if (den > 0.0 && std::isfinite(rho) && std::isfinite(den))
      K.diagonal().array() += rho * rho / den;
    // the symmetric pencil: M_hat^-1/2 K M_hat^-1/2
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ge(0.5 * (K + K.transpose()), M);
    if (ge.info() == Eigen::Success) {
      const double b = Ts * ge.eigenvalues()(n - 1);
      if (b >= 2.0) {
        Eigen::Index joint = 0;
        ge.eigenvectors().col(n - 1).cwiseAbs().maxCoeff(&joint);
        out.status = Status::Diverged;
        out.what = format(
            "the sampled loop's margin is exceeded: T_s lambda_max(M_hat^-1 K_eff) = %.4g >= 2 "
            "(by %.4g), worst on joint %.0f (docs/tuning.md)",
            b, b - 2.0, static_cast<double>(joint + 1));
        return out;
      }
    }
  }
  // 3. J M_hat^-1 J^T
  const int r = constraint.dim();
  auto cd = constraint.createData();
  Matrix J(r, n);
  constraint.jacobian(q, *cd, J);
  const Matrix S = J * M.llt().solve(J.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (S + S.transpose()));
  const double smin = es.eigenvalues()(0), smax = es.eigenvalues()(r - 1);
  if (!(smin > 1e-12 * smax)) {
    out.status = Status::SingularConstraint;
    out.what = format("J M_hat^-1 J^T is singular: eigenvalues %.4g .. %.4g", smin, smax);
  }
  return out;
}

}  // namespace apfc
