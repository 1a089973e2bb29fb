#include "apfc/estimation/free_identification.hpp"

#include <cmath>
#include <stdexcept>

#include "apfc/model/joint_friction_model.hpp"

namespace apfc {

FreeIdentification::FreeIdentification(const RobotModel& model,
                                       const FreeIdentificationParams& params)
    : model_(model),
      friction_(dynamic_cast<const JointFrictionModel*>(&model)),
      p_(params),
      n_(model.nq()),
      l_(model.numParameters()) {
  auto bad = [](const char* what) {
    throw std::invalid_argument(std::string("FreeIdentification: ") + what);
  };
  if (!(p_.filter_bandwidth > 0.0) || !std::isfinite(p_.filter_bandwidth))
    bad("filter_bandwidth: expected finite > 0");
  if (!(p_.skip >= 0.0) || !std::isfinite(p_.skip)) bad("skip: expected finite >= 0");
  if (!(p_.prior_weight >= 0.0) || !std::isfinite(p_.prior_weight))
    bad("prior_weight: expected finite >= 0");
  data_ = model_.createData();
  for (Matrix* m : {&Phi_, &Xi_, &Yg_, &Ytmp_, &Psi_, &U_, &Yf_}) m->setZero(n_, l_);
  A_.setZero(l_, l_);
  Areg_.setZero(l_, l_);
  for (Vector* v : {&b_, &rhs_, &sol_, &d_}) v->setZero(l_);
  tau_f_.setZero(n_);
  e_n_.setZero(n_);
  zero_n_.setZero(n_);
  ldlt_ = Eigen::LDLT<Matrix>(l_);
  eig_ = Eigen::SelfAdjointEigenSolver<Matrix>(l_);
}

void FreeIdentification::regressors(const VectorCRef& q, const VectorCRef& qd) noexcept {
  // from Y(q, qd, v, a) theta = M a + C(q, qd) v + G:
  //   G: Y(q, qd, 0, 0);  p = M qd: Y(q, qd, 0, qd) - Y_G;  (C^T qd)_i = qd^T (Y(q, qd, e_i, 0) -
  //   Y_G);  Xi theta = G - C^T qd
  model_.regressor(q, qd, zero_n_, zero_n_, *data_, Yg_);
  model_.regressor(q, qd, zero_n_, qd, *data_, Phi_);
  Phi_ -= Yg_;
  Xi_ = Yg_;
  for (int i = 0; i < n_; ++i) {
    e_n_.setZero();
    e_n_[i] = 1.0;
    model_.regressor(q, qd, e_n_, zero_n_, *data_, Ytmp_);
    Ytmp_ -= Yg_;
    Xi_.row(i).noalias() -= qd.transpose() * Ytmp_;
  }
  // a model with joint friction: its columns of Xi are tau_f(qd)'s, [qd_k, tanh(qd_k / v_s), 0]
  // (the e_i trick above reads them at the unit velocities); Phi's armature columns are right
  if (friction_) friction_->frictionColumns(qd, zero_n_, Xi_.rightCols(3 * n_));
  // the filters' input Xi - a Phi, held over the next sample
  U_ = Xi_ - p_.filter_bandwidth * Phi_;
}

void FreeIdentification::reset(double t0, const VectorCRef& q0, const VectorCRef& qd0) noexcept {
  // real-time safe: Psi(0) = -a Phi(q0, qd0), tau_f(0) = 0, the sums cleared
  t0_ = t0;
  A_.setZero();
  b_.setZero();
  tt_ = 0.0;
  samples_ = 0;
  cond_ = rms_ = 0.0;
  rank_ = 0;
  regressors(q0, qd0);
  Psi_ = -p_.filter_bandwidth * Phi_;
  tau_f_.setZero();
  started_ = true;
}

void FreeIdentification::step(double t, const VectorCRef& q, const VectorCRef& qd,
                              const VectorCRef& tau_prev, double h) noexcept {
  // real-time safe: the filters over the last sample (exact for the held inputs), then the sums
  if (!started_) return;
  const double a = p_.filter_bandwidth, ea = std::exp(-a * h);
  Psi_ = ea * Psi_ + (1.0 - ea) * U_;
  tau_f_ = ea * tau_f_ + (1.0 - ea) * tau_prev;
  regressors(q, qd);
  if (t - t0_ < p_.skip) return;
  Yf_ = a * Phi_ + Psi_;
  A_.noalias() += Yf_.transpose() * Yf_;
  b_.noalias() += Yf_.transpose() * tau_f_;
  tt_ += tau_f_.squaredNorm();
  ++samples_;
}

bool FreeIdentification::solve(const VectorCRef& theta_prior, VectorRef theta) noexcept {
  // real-time safe: (A + mu D) theta = b + mu D theta_0 by LDL^T in preallocated storage
  if (samples_ == 0) return false;
  const double floor = 1e-12 * A_.trace() / l_;
  d_ = A_.diagonal().array() + floor;
  Areg_ = A_;
  Areg_.diagonal() += p_.prior_weight * d_;
  rhs_ = b_ + p_.prior_weight * d_.cwiseProduct(theta_prior);
  ldlt_.compute(Areg_);
  if (ldlt_.info() != Eigen::Success) return false;
  sol_ = rhs_;
  ldlt_.solveInPlace(sol_);
  if (!sol_.allFinite()) return false;
  theta = sol_;
  // rms of tau_f - Y_f theta: (tt - 2 theta^T b + theta^T A theta) / (samples n)
  rhs_.noalias() = A_ * sol_;
  const double ss = tt_ - 2.0 * sol_.dot(b_) + sol_.dot(rhs_);
  rms_ = std::sqrt(std::max(0.0, ss) / static_cast<double>(samples_ * n_));
  // column-scaled condition number over the columns with a signal
  d_ = A_.diagonal();
  const double dmax = d_.maxCoeff();
  for (int i = 0; i < l_; ++i) d_[i] = d_[i] > 1e-12 * dmax ? 1.0 / std::sqrt(d_[i]) : 0.0;
  Areg_ = d_.asDiagonal() * A_ * d_.asDiagonal();
  eig_.compute(Areg_, Eigen::EigenvaluesOnly);
  // over the numerical rank: eigenvalues above 1e-12 of the largest (a combination of columns
  // that never moves apart, e.g. an armature and its link's inertia about the same axis, drops)
  const double hi = eig_.eigenvalues()[l_ - 1];
  rank_ = 0;
  double lo = hi;
  for (int i = 0; i < l_; ++i)
    if (eig_.eigenvalues()[i] > 1e-12 * hi) {
      ++rank_;
      lo = std::min(lo, eig_.eigenvalues()[i]);
    }
  cond_ = hi > 0.0 ? std::sqrt(hi / lo) : 0.0;
  return true;
}

}  // namespace apfc
