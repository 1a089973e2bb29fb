#include "apfc/estimation/observability_floor.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

namespace apfc {

namespace {

// lambda_max of a symmetric M: for n = 2 the larger root of its characteristic polynomial, the
// mean of the diagonal plus the half-difference's hypotenuse with the off-diagonal entry (the
// eigen-solver's value to rounding); an eigen-solve otherwise
double largestEigenvalue(const Matrix& M, Eigen::SelfAdjointEigenSolver<Matrix>& eig) {
  if (M.rows() == 2) {
    const double mean = 0.5 * (M(0, 0) + M(1, 1)), half = 0.5 * (M(0, 0) - M(1, 1));
    return mean + std::hypot(half, M(1, 0));
  }
  return eig.compute(M, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

}  // namespace

ObservabilityFloor observabilityFloor(const RobotModel& model,
                                      const HolonomicConstraint& constraint,
                                      const VectorCRef& theta, const VectorCRef& theta_hat0,
                                      const std::vector<PathSample>& path, double dt,
                                      const ObservabilityFloorOptions& o) {
  const int n = model.nq(), l = model.numParameters(), r = constraint.dim();
  if (theta.size() != l || theta_hat0.size() != l) {
    throw std::invalid_argument("observabilityFloor: theta and theta_hat0 need l entries");
  }
  if (path.empty() || !(dt > 0.0) || !(o.Ts > 0.0) || !(o.encoder_noise >= 0.0) ||
      !(o.filter_bandwidth > 0.0)) {
    throw std::invalid_argument("observabilityFloor: path, dt > 0, Ts > 0, noise >= 0 expected");
  }
  auto rd = model.createData();
  auto cd = constraint.createData();
  const Eigen::Index N = static_cast<Eigen::Index>(path.size());

  // parameter scales and the relative initial error
  ObservabilityFloor out;
  Vector s = theta.cwiseAbs();
  s = s.cwiseMax(1e-6 * s.maxCoeff());
  const Vector tilde = theta_hat0 - theta;
  out.delta = (tilde.cwiseQuotient(s)).norm() / std::sqrt(static_cast<double>(l));

  // stacked tangent-space regressor W (N n x l) and, per sample, the multiplier sensitivity
  // S^-1 J M^-1 Y (r x l, stacked); the factorizations' storage reused from sample to sample
  Matrix W(N * n, l), M(n, n), Y(n, l), J(r, n), Nk(n, n), MinvJt(n, r), S(r, r);
  Matrix sens(N * r, l);
  // the products' storage: J J^T, (J J^T)^-1 J, sqrt(dt) Nk Y, M^-1 J^T^T Y (no allocation per
  // sample; the same products and solves as the expressions they stand for)
  Matrix JJtM(r, r), X(r, n), NY(n, l), SY(r, l);
  Eigen::LLT<Matrix> Mllt(n);
  Eigen::LDLT<Matrix> JJt(r), Sldlt(r);
  Eigen::SelfAdjointEigenSolver<Matrix> eig(n);
  double mmax = 0.0;
  const double sdt = std::sqrt(dt);
  for (Eigen::Index k = 0; k < N; ++k) {
    const PathSample& p = path[static_cast<std::size_t>(k)];
    model.mass(theta, p.q, *rd, M);
    model.regressor(p.q, p.qd, p.qd, p.qdd, *rd, Y);
    constraint.jacobian(p.q, *cd, J);
    Mllt.compute(M);
    if (Mllt.info() != Eigen::Success) throw std::invalid_argument("observabilityFloor: M not SPD");
    mmax = std::max(mmax, largestEigenvalue(M, eig));
    JJtM.noalias() = J * J.transpose();
    JJt.compute(JJtM);
    X = J;
    JJt.solveInPlace(X);
    Nk.noalias() = J.transpose() * X;  // Nk = I - J^T (J J^T)^-1 J
    Nk = Matrix::Identity(n, n) - Nk;
    NY.noalias() = sdt * Nk * Y;
    W.middleRows(k * n, n).noalias() = NY * s.asDiagonal();
    MinvJt = Mllt.solve(J.transpose());
    S.noalias() = J * MinvJt;
    Sldlt.compute(S);
    SY.noalias() = MinvJt.transpose() * Y;
    Sldlt.solveInPlace(SY);
    sens.middleRows(k * r, r) = SY;
  }

  // cutoff from the encoder noise
  const double sigma_qd = std::sqrt(2.0) * o.encoder_noise / o.Ts;
  out.sigma_tau = o.filter_bandwidth * mmax * sigma_qd;
  out.cutoff = out.delta > 0.0 ? out.sigma_tau * std::sqrt(o.Ts) / out.delta : 0.0;

  // directions below the cutoff (the null space of W included)
  const Eigen::JacobiSVD<Matrix> svd(W, Eigen::ComputeFullV);
  out.singular_values = svd.singularValues();
  const Matrix& V = svd.matrixV();
  const Vector x = tilde.cwiseQuotient(s);  // relative error
  Vector xu = Vector::Zero(l);
  for (int i = 0; i < l; ++i) {
    const double sigma = i < out.singular_values.size() ? out.singular_values(i) : 0.0;
    if (sigma < out.cutoff) {
      xu += V.col(i) * V.col(i).dot(x);
      ++out.unidentified;
    }
  }
  const Vector theta_u = s.cwiseProduct(xu);
  for (Eigen::Index k = 0; k < N; ++k) {
    const auto Sk = sens.middleRows(k * r, r);
    out.floor = std::max(out.floor, (Sk * theta_u).norm());
    out.error_full = std::max(out.error_full, (Sk * tilde).norm());
  }
  return out;
}

}  // namespace apfc
