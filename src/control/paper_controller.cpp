#include "apfc/control/paper_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace apfc {

namespace {

void requireSize(const Matrix& A, int rows, int cols, const char* name) {
  if (A.rows() != rows || A.cols() != cols)
    throw std::invalid_argument(std::string(name) + ": expected a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " matrix, got " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
}

void requireSpd(const Matrix& A, const char* name) {
  if (!A.allFinite()) throw std::invalid_argument(std::string(name) + ": non-finite entry");
  if ((A - A.transpose()).norm() > 1e-12 * (1.0 + A.norm()))
    throw std::invalid_argument(std::string(name) + ": expected a symmetric matrix");
  Eigen::SelfAdjointEigenSolver<Matrix> es(A, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument(std::string(name) + ": expected a positive definite matrix");
}

}  // namespace

void PaperControllerParams::validate(int n, int r, int l) const {
  requireSize(K_v, n, n, "K_v");
  requireSpd(K_v, "K_v");
  requireSize(P, n, n, "P");
  requireSpd(P, "P");
  requireSize(K_f, n, n, "K_f");
  requireSpd(K_f, "K_f");
  if (!K_f.isDiagonal(0.0)) throw std::invalid_argument("K_f: expected a diagonal matrix (eq. 20)");
  requireSize(Gamma1, l, l, "Gamma1");
  requireSpd(Gamma1, "Gamma1");
  if (taylor.p < 1) throw std::invalid_argument("taylor.p: expected an integer >= 1");
  if (!(taylor.T > 0.0) || !std::isfinite(taylor.T))
    throw std::invalid_argument("taylor.T: expected a finite interval length > 0");
  requireSize(Gamma3, r * taylor.p, r * taylor.p, "Gamma3");
  requireSpd(Gamma3, "Gamma3");
  requireSize(B, n, n, "B");
  if (!B.allFinite() || std::abs(B.determinant()) < 1e-12)
    throw std::invalid_argument("B: expected a nonsingular matrix");
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + ": expected a finite number >= 0");
  };
  nonneg(rho_lambda, "rho_lambda");
  nonneg(rho_f, "rho_f");
  nonneg(eta, "eta");
  nonneg(eps_min, "eps_min");
  if (!(k_eps > 0.0) || !std::isfinite(k_eps))
    throw std::invalid_argument("k_eps: expected a finite number > 0");
  if (!(eps0 > 0.0) || !std::isfinite(eps0))
    throw std::invalid_argument("eps0: expected a finite number > 0");
  if (theta_hat0.size() != l)
    throw std::invalid_argument("theta_hat0: expected " + std::to_string(l) + " entries");
  if (!theta_hat0.allFinite()) throw std::invalid_argument("theta_hat0: non-finite entry");
}

double rhoLambdaFromBound(const Vector& bound, double T, int p) {
  double fact = 1.0;
  for (int k = 2; k <= p - 1; ++k) fact *= k;
  return bound.sum() * std::pow(T, p - 1) / fact;
}

PaperController::PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()),
      rp_(constraint.dim() * params.taylor.p),
      taylor_(constraint.dim(), params.taylor) {
  if (constraint.nq() != n_)
    throw std::invalid_argument("constraint and model disagree on the number of joints");
  prm_.validate(n_, r_, l_);
  rdata_ = model.createData();
  cdata_ = constraint.createData();
  Gamma1_inv_ = prm_.Gamma1.inverse();
  Gamma3_inv_ = prm_.Gamma3.inverse();
  IpKf_ = Matrix::Identity(n_, n_) + prm_.K_f;
  B_identity_ = prm_.B.isIdentity(0.0);
  B_lu_.compute(prm_.B);
  const int m = constraint.sensorDim();
  xb1_.setZero(n_);
  xb2_.setZero(n_);
  qr_d_.setZero(n_);
  qr_dd_.setZero(n_);
  f_d_.setZero(n_);
  lambda_hat_.setZero(r_);
  lambda_d_.setZero(r_);
  Gamma_.setZero(n_);
  du_.setZero(n_);
  s_.setZero(r_);
  Jxb2_.setZero(r_);
  Kfxb2_.setZero(n_);
  wts_.setZero(rp_);
  tmp_n_.setZero(n_);
  ytx_.setZero(l_);
  Y_.setZero(n_, l_);
  J_.setZero(r_, n_);
  Js_.setZero(m, n_);
  Y2_.setZero(n_, r_);
  JJt_.setZero(r_, r_);
  Y2tY2_.setZero(r_, r_);
  JJt_llt_ = Eigen::LLT<Matrix>(r_);
  eig_ = Eigen::SelfAdjointEigenSolver<Matrix>(r_);
}

void PaperController::initialState(double t0, VectorRef z) {
  z.head(l_) = prm_.theta_hat0;
  taylor_.reset(t0, z.segment(l_, rp_));
  z[l_ + rp_] = prm_.eps0;
}

void PaperController::applyEvent(VectorRef z) noexcept {
  taylor_.startNextInterval(z.segment(l_, rp_));
}

void PaperController::advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept {
  // adaptive laws by explicit Euler over the sample; eps by its exact exponential (eq. 35)
  z.head(l_ + rp_).noalias() += h * zdot.head(l_ + rp_);
  z[l_ + rp_] *= std::exp(-h / prm_.k_eps);
}

void PaperController::normalize(VectorRef z) const noexcept {
  double& eps = z[l_ + rp_];
  if (eps < prm_.eps_min) eps = prm_.eps_min;
}

Status PaperController::evaluate(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, const VectorCRef& z, VectorRef tau,
                                 VectorRef zdot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  const auto theta_hat = z.head(l_);
  const auto psi_hat = z.segment(l_, rp_);
  eps_ = z[l_ + rp_];

  // tracking errors (eq. 24) and the reference velocity/acceleration of eq. 26
  xb1_ = q - ref.q;
  xb2_ = qd - ref.qd;
  xb2_.noalias() += prm_.P * xb1_;
  qr_d_ = ref.qd;
  qr_d_.noalias() -= prm_.P * xb1_;
  tmp_n_ = qd - ref.qd;
  qr_dd_ = ref.qdd;
  qr_dd_.noalias() -= prm_.P * tmp_n_;

  // Y1 = -Y(q, qd, qr_d, qr_dd) (eq. 26); tau starts as -Y1 theta_hat = Y theta_hat
  model_.regressor(q, qd, qr_d_, qr_dd_, *rdata_, Y_);
  tau.noalias() = Y_ * theta_hat;

  // constraint Jacobian, Y2 = K_f J^T (eq. 27), the multiplier estimate W_lambda psi_hat (eq. 10)
  constraint_.jacobian(q, *cdata_, J_);
  Y2_.noalias() = prm_.K_f * J_.transpose();
  taylor_.estimate(t, psi_hat, lambda_hat_);
  tau.noalias() -= Y2_ * lambda_hat_;  // -Y3 psi_hat = -Y2 W_lambda psi_hat

  // desired force f_d (eq. 37) and the multipliers it stands for
  if (ref.cartesian_force) {
    constraint_.sensorJacobian(q, *cdata_, Js_);
    f_d_.noalias() = Js_.transpose() * ref.F_sd;
    JJt_.noalias() = J_ * J_.transpose();
    JJt_llt_.compute(JJt_);
    if (JJt_llt_.info() != Eigen::Success) return Status::SingularConstraint;
    lambda_d_.noalias() = J_ * f_d_;
    JJt_llt_.solveInPlace(lambda_d_);
  } else {
    lambda_d_ = ref.lambda_d;
    f_d_.noalias() = J_.transpose() * lambda_d_;
  }
  tau.noalias() += IpKf_ * f_d_;
  tau.noalias() -= prm_.K_v * xb2_;

  // robust term (eq. 32, 34): rho = rho_lambda |Y2| + rho_f + eta
  double y2norm;
  if (r_ == 1) {
    y2norm = Y2_.norm();
  } else {
    Y2tY2_.noalias() = Y2_.transpose() * Y2_;
    eig_.compute(Y2tY2_, Eigen::EigenvaluesOnly);
    y2norm = std::sqrt(std::max(0.0, eig_.eigenvalues().maxCoeff()));
  }
  rho_ = prm_.rho_lambda * y2norm + prm_.rho_f + prm_.eta;
  const double denom = rho_ * xb2_.norm() + eps_ * eps_;
  if (denom > 0.0)
    du_ = (-rho_ * rho_ / denom) * xb2_;
  else
    du_.setZero();
  tau += du_;

  // adaptive laws: theta_hat_dot = Gamma1^-1 Y1^T xb2 = -Gamma1^-1 Y^T xb2 (eq. 31)
  ytx_.noalias() = Y_.transpose() * xb2_;
  zdot.head(l_).noalias() = -Gamma1_inv_ * ytx_;
  // psi_hat_dot = Gamma3^-1 Y3^T xb2, Y3^T xb2 = W_lambda^T (J K_f xb2) (eq. 33)
  Kfxb2_.noalias() = prm_.K_f * xb2_;
  Jxb2_.noalias() = J_ * xb2_;
  s_.noalias() = J_ * Kfxb2_;
  taylor_.regressorTransposeTimes(t, s_, wts_);
  zdot.segment(l_, rp_).noalias() = Gamma3_inv_ * wts_;
  // eps_dot = -eps / k_eps (eq. 35), zero at the floor
  zdot[l_ + rp_] = eps_ > prm_.eps_min ? -eps_ / prm_.k_eps : 0.0;

  // actuator torques Gamma = B^-1 tau (eq. 15)
  if (B_identity_)
    Gamma_ = tau;
  else
    Gamma_ = B_lu_.solve(tau);

  if (!tau.allFinite() || !zdot.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

std::vector<std::string> PaperController::signalNames() const {
  std::vector<std::string> names = {"eps", "rho", "xb2_norm", "du_norm"};
  for (int i = 0; i < r_; ++i) names.push_back("J_xb2_" + std::to_string(i + 1));
  return names;
}

void PaperController::signals(VectorRef out) const noexcept {
  out[0] = eps_;
  out[1] = rho_;
  out[2] = xb2_.norm();
  out[3] = du_.norm();
  for (int i = 0; i < r_; ++i) out[4 + i] = Jxb2_[i];
}

}  // namespace apfc
