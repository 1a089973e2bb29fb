#include "apfc/estimation/filtered_source.hpp"

#include <cmath>

namespace apfc {

FilteredSource::FilteredSource(int r, int n, double time_constant,
                               std::unique_ptr<MultiplierSource> inner)
    : r_(r),
      T_(time_constant),
      inner_(std::move(inner)),
      lambda_(Vector::Zero(r)),
      a_raw_(Vector::Zero(r)),
      B_raw_(Matrix::Zero(r, n)) {}

void FilteredSource::initialState(double t0, const JointStart& start, VectorRef x) {
  // the filter starts from zero
  x.head(r_).setZero();
  inner_->initialState(t0, start, x.tail(inner_->stateSize()));
  lambda_.setZero();
}

Status FilteredSource::estimate(double, const VectorCRef&, const VectorCRef&, const VectorCRef&,
                                const VectorCRef& x, VectorRef a, MatrixRef) noexcept {
  lambda_ = x.head(r_);
  a = lambda_;
  return Status::Ok;
}

Status FilteredSource::derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept {
  // lambda_raw = the inner estimate at the applied torque
  const auto xi = x.tail(inner_->stateSize());
  Status st = inner_->estimate(p.t, p.q, p.qd, p.theta_hat, xi, a_raw_, B_raw_);
  if (st != Status::Ok) return st;
  if (inner_->dependsOnTorque()) a_raw_.noalias() += B_raw_ * p.tau;
  st = inner_->derivative(p, xi, xdot.tail(inner_->stateSize()));
  if (st != Status::Ok) return st;
  // lambda_f_dot = (lambda_raw - lambda_f) / T
  xdot.head(r_) = (a_raw_ - x.head(r_)) / T_;
  return Status::Ok;
}

void FilteredSource::advance(double h, const VectorCRef& xdot, VectorRef x) noexcept {
  x.head(r_).noalias() += (T_ * -std::expm1(-h / T_)) * xdot.head(r_);
  const int ni = inner_->stateSize();
  inner_->advance(h, xdot.tail(ni), x.tail(ni));
}

std::vector<std::string> FilteredSource::signalNames() const {
  return multiplierSignalNames("lambda_obs_", r_);
}

}  // namespace apfc
