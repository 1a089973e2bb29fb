#include "apfc/estimation/blend_source.hpp"

#include <algorithm>

namespace apfc {

BlendSource::BlendSource(int r, int n, double weight, std::unique_ptr<MultiplierSource> first,
                         std::unique_ptr<MultiplierSource> second)
    : n1_(first->stateSize()),
      w_(weight),
      first_(std::move(first)),
      second_(std::move(second)),
      a2_(Vector::Zero(r)),
      lambda_(Vector::Zero(r)),
      B2_(Matrix::Zero(r, n)) {}

void BlendSource::initialState(double t0, const JointStart& start, VectorRef x) {
  first_->initialState(t0, start, x.head(n1_));
  second_->initialState(t0, start, x.tail(second_->stateSize()));
  lambda_.setZero();
}

Status BlendSource::estimate(double t, const VectorCRef& q, const VectorCRef& qd,
                             const VectorCRef& theta_hat, const VectorCRef& x, VectorRef a,
                             MatrixRef B_tau) noexcept {
  // a = (1 - w) a_1 + w a_2, B_tau = (1 - w) B_1 + w B_2 (B_1 written into B_tau first)
  Status st = first_->estimate(t, q, qd, theta_hat, x.head(n1_), a, B_tau);
  if (st != Status::Ok) return st;
  st = second_->estimate(t, q, qd, theta_hat, x.tail(second_->stateSize()), a2_, B2_);
  if (st != Status::Ok) return st;
  a *= 1.0 - w_;
  a.noalias() += w_ * a2_;
  if (first_->dependsOnTorque())
    B_tau *= 1.0 - w_;
  else if (second_->dependsOnTorque())
    B_tau.setZero();
  if (second_->dependsOnTorque()) B_tau.noalias() += w_ * B2_;
  return Status::Ok;
}

Status BlendSource::derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept {
  const int n2 = second_->stateSize();
  Status st = first_->derivative(p, x.head(n1_), xdot.head(n1_));
  if (st == Status::Ok) st = second_->derivative(p, x.tail(n2), xdot.tail(n2));
  lambda_ = (1.0 - w_) * first_->value() + w_ * second_->value();
  return st;
}

void BlendSource::advance(double h, const VectorCRef& xdot, VectorRef x) noexcept {
  const int n2 = second_->stateSize();
  first_->advance(h, xdot.head(n1_), x.head(n1_));
  second_->advance(h, xdot.tail(n2), x.tail(n2));
}

double BlendSource::nextEventTime() const {
  return std::min(first_->nextEventTime(), second_->nextEventTime());
}

void BlendSource::applyEvent(VectorRef x) noexcept {
  // each source's events due now (the controller's loop asks again until none is due)
  const double te = nextEventTime();
  if (first_->nextEventTime() <= te) first_->applyEvent(x.head(n1_));
  if (second_->nextEventTime() <= te) second_->applyEvent(x.tail(second_->stateSize()));
}

bool BlendSource::setForceMeasurement(const VectorCRef& lambda_meas) noexcept {
  bool ok = true;
  if (first_->usesForceMeasurement()) ok = first_->setForceMeasurement(lambda_meas) && ok;
  if (second_->usesForceMeasurement()) ok = second_->setForceMeasurement(lambda_meas) && ok;
  return ok;
}

std::vector<std::string> BlendSource::signalNames() const {
  std::vector<std::string> names =
      multiplierSignalNames("lambda_taylor_", static_cast<int>(lambda_.size()));
  for (auto& s : second_->signalNames()) names.push_back(s);
  return names;
}

void BlendSource::signals(VectorRef out) const noexcept {
  const int r = static_cast<int>(lambda_.size());
  out.head(r) = first_->value();
  second_->signals(out.tail(out.size() - r));
}

}  // namespace apfc
