#include "apfc/control/task_guard.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apfc {

void TaskGuard::setOptions(const SampleGuardOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("TaskGuard: " + what); };
  if (o.torque_limit.size() != 0 && o.torque_limit.size() != n_)
    bad("torque limits: expected " + std::to_string(n_) + " values");
  if (o.torque_limit.size() != 0 && !(o.torque_limit.array() > 0.0).all())
    bad("torque limits must be > 0");
  if (o.fault_damping.size() != 0 && o.fault_damping.size() != n_)
    bad("fault damping: expected " + std::to_string(n_) + " values");
  if (o.fault_damping.size() != 0 &&
      !(o.fault_damping.allFinite() && (o.fault_damping.array() >= 0.0).all()))
    bad("fault damping must be finite and >= 0");
  if (!(o.fault_decay > 0.0)) bad("fault decay must be > 0");
  if (!(o.late_tolerance >= 0.0)) bad("late tolerance must be >= 0");
  opt_ = o;
}

void TaskGuard::reset() noexcept {
  qd_last_.setZero();
  have_prev_ = false;
  t_fault_ = 0.0;
  faults_ = {};
  counters_ = {};
}

bool TaskGuard::begin(double t, const VectorCRef& q, const VectorCRef& qd, double h) noexcept {
  // real-time safe: as SampledController::update's watchdog and measurement check
  faults_ = {};
  if (have_prev_) {
    const double gap = t - t_prev_;
    faults_.gap = gap;
    if (!(gap > 0.0) || gap > (1.0 + opt_.late_tolerance) * h) {
      faults_.late = true;
      ++counters_.late_samples;
      if (gap > 0.0) {
        const double periods = std::min(std::floor(gap / h + 0.5), 1e15);
        faults_.missed = static_cast<long>(periods) - 1;
        if (faults_.missed > 0) counters_.missed_samples += faults_.missed;
      }
    }
    counters_.max_gap = std::max(counters_.max_gap, gap);
  }
  t_prev_ = t;
  have_prev_ = true;
  if (!q.allFinite() || !qd.allFinite()) {
    faults_.nonfinite_measurement = true;
    ++counters_.nonfinite_measurements;
    return false;
  }
  qd_last_ = qd;
  return true;
}

void TaskGuard::safeTorque(VectorRef tau, double h, bool law_failed) noexcept {
  if (law_failed) {
    faults_.law_failed = true;
    ++counters_.law_failures;
  }
  t_fault_ += h;
  if (opt_.fault_damping.size() == 0)
    tau.setZero();
  else
    tau.noalias() =
        -std::exp(-t_fault_ / opt_.fault_decay) * opt_.fault_damping.cwiseProduct(qd_last_);
  clamp(tau);
}

int TaskGuard::clamp(VectorRef tau) const noexcept {
  if (opt_.torque_limit.size() == 0) return 0;
  int clamped = 0;
  for (int i = 0; i < tau.size(); ++i)
    if (std::abs(tau[i]) > opt_.torque_limit[i]) {
      tau[i] = std::copysign(opt_.torque_limit[i], tau[i]);
      ++clamped;
    }
  return clamped;
}

bool TaskGuard::saturate(VectorRef tau) noexcept {
  // a sample the laws got through: the fault time restarts
  t_fault_ = 0.0;
  faults_.saturated_joints = clamp(tau);
  if (faults_.saturated_joints == 0) return false;
  ++counters_.saturated_samples;
  return opt_.freeze_adaptation_on_saturation;
}

}  // namespace apfc
