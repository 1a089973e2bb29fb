#include "apfc/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apfc/core/finite_sum.hpp"

namespace apfc {

namespace {

// allEntriesFinite(q, qd) (finite_sum.hpp: x - x is +0 for a finite x, NaN otherwise) for the few
// entries of a joint state: plain loops in order, without Eigen's reduction's alignment peel
bool jointStateFinite(const VectorCRef& q, const VectorCRef& qd) noexcept {
  double z = 0.0;
  const Eigen::Index n = q.size();
  if (qd.size() == n) {
    // one loop (each addend 0 or NaN: any order gives the same answer)
    for (Eigen::Index i = 0; i < n; ++i) z += (q[i] - q[i]) + (qd[i] - qd[i]);
    return z == 0.0;
  }
  for (Eigen::Index i = 0; i < n; ++i) z += q[i] - q[i];
  for (Eigen::Index i = 0; i < qd.size(); ++i) z += qd[i] - qd[i];
  return z == 0.0;
}

}  // namespace

SampledController::SampledController(Controller& controller, double period)
    : c_(controller),
      h_(period),
      z_(controller.stateSize()),
      zdot_(controller.stateSize()),
      theta_keep_(controller.numParameters()),
      qd_last_(Vector::Zero(controller.nq())),
      outputs_checked_(controller.checksFiniteOutputs()) {
  c_.initialState(0.0, z_);
}

void SampledController::setGuard(const SampleGuardOptions& o) {
  const int n = c_.nq();
  if (o.torque_limit.size() != 0 && o.torque_limit.size() != n)
    throw std::invalid_argument("torque limits: expected " + std::to_string(n) + " values");
  if (o.torque_limit.size() != 0 && !(o.torque_limit.array() > 0.0).all())
    throw std::invalid_argument("torque limits must be > 0");
  if (o.fault_damping.size() != 0 && o.fault_damping.size() != n)
    throw std::invalid_argument("fault damping: expected " + std::to_string(n) + " values");
  if (o.fault_damping.size() != 0 &&
      !(o.fault_damping.allFinite() && (o.fault_damping.array() >= 0.0).all()))
    throw std::invalid_argument("fault damping must be finite and >= 0");
  if (!(o.fault_decay > 0.0)) throw std::invalid_argument("fault decay must be > 0");
  if (!(o.late_tolerance >= 0.0)) throw std::invalid_argument("late tolerance must be >= 0");
  opt_ = o;
}

void SampledController::reset(double t0) {
  c_.initialState(t0, z_);
  qd_last_.setZero();
  have_prev_ = false;
  t_fault_ = 0.0;
  faults_ = {};
  counters_ = {};
}

int SampledController::saturate(VectorRef tau) const noexcept {
  if (opt_.torque_limit.size() == 0) return 0;
  int clamped = 0;
  for (int i = 0; i < tau.size(); ++i) {
    const double lim = opt_.torque_limit[i];
    if (std::abs(tau[i]) > lim) {
      tau[i] = std::copysign(lim, tau[i]);
      ++clamped;
    }
  }
  return clamped;
}

void SampledController::safeTorque(VectorRef tau) noexcept {
  t_fault_ += h_;
  if (opt_.fault_damping.size() == 0) {
    tau.setZero();
  } else {
    const double decay = std::exp(-t_fault_ / opt_.fault_decay);
    tau.noalias() = -decay * opt_.fault_damping.cwiseProduct(qd_last_);
  }
  saturate(tau);
}

Status SampledController::update(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, VectorRef tau) noexcept {
  faults_ = {};
  // the watchdog: this sample's time against the last one's
  if (have_prev_) {
    const double gap = t - t_prev_;
    faults_.gap = gap;
    if (!(gap > 0.0) || gap > (1.0 + opt_.late_tolerance) * h_) {
      faults_.late = true;
      ++counters_.late_samples;
      if (gap > 0.0) {
        // whole periods lost, saturated for an absurd jump (a clock read as 1e300)
        const double periods = std::min(std::floor(gap / h_ + 0.5), 1e15);
        faults_.missed = static_cast<long>(periods) - 1;
        if (faults_.missed > 0) counters_.missed_samples += faults_.missed;
      }
    }
    if (gap > counters_.max_gap) counters_.max_gap = gap;
  }
  t_prev_ = t;
  have_prev_ = true;

  if (!jointStateFinite(q, qd)) {
    faults_.nonfinite_measurement = true;
    ++counters_.nonfinite_measurements;
    safeTorque(tau);
    return Status::NonFinite;
  }
  // qd for the safe torque's damping (only read with one): sized once at nq(), written in place
  // by a plain loop, without the resizing assignment's checks and Eigen's alignment peel
  if (opt_.fault_damping.size() != 0) {
    double* __restrict dst = qd_last_.data();
    const double* __restrict src = qd.data();
    for (Eigen::Index i = 0; i < qd_last_.size(); ++i) dst[i] = src[i];
  }
  // events due at or before t (tolerance: a millionth of a sample)
  while (c_.nextEventTime() <= t + 1e-6 * h_) c_.applyEvent(z_);
  if (outputs_checked_ && opt_.torque_limit.size() == 0) {
    // nothing to check or clamp between the law's evaluation and its step: one call for both
    // (the controller's own, the paper's fixed-size path in one function)
    const Status s = c_.evaluateAndAdvance(t, q, qd, ref, h_, z_, tau, zdot_);
    if (s != Status::Ok) {
      faults_.law_failed = true;
      ++counters_.law_failures;
      safeTorque(tau);
      return s;
    }
    t_fault_ = 0.0;
    return Status::Ok;
  }
  const Status s = c_.evaluate(t, q, qd, ref, z_, tau, zdot_);
  if (s != Status::Ok || (!outputs_checked_ && !allEntriesFinite(tau, zdot_))) {
    faults_.law_failed = true;
    ++counters_.law_failures;
    safeTorque(tau);
    return s != Status::Ok ? s : Status::NonFinite;
  }
  t_fault_ = 0.0;
  // (the clamp called only with limits: a call and a copy of tau's Ref less a sample without)
  faults_.saturated_joints = opt_.torque_limit.size() == 0 ? 0 : saturate(tau);
  const bool freeze = faults_.saturated_joints > 0 && opt_.freeze_adaptation_on_saturation;
  if (faults_.saturated_joints > 0) ++counters_.saturated_samples;
  const int l = static_cast<int>(theta_keep_.size());
  if (freeze) theta_keep_ = z_.head(l);
  c_.advance(h_, zdot_, z_);
  c_.normalize(z_);
  if (freeze) z_.head(l) = theta_keep_;
  return Status::Ok;
}

}  // namespace apfc
