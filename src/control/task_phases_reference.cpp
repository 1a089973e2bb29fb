// TaskPhases (control/task_phases.hpp): the two laws' references, of the free phases (Move,
// Excite, Approach, Retract, Hold) and of the constrained ones (Ramp, Press, Release).
#include <algorithm>
#include <cmath>

#include "apfc/control/task_phases.hpp"
#include "smooth_step.hpp"

namespace apfc {

Status TaskPhases::freeReference(double t) noexcept {
  // the free-space law's reference: that of the last free phase, continued while blending out
  int k = phase_;
  while (k > 0 && k < static_cast<int>(p_.phases.size()) &&
         (p_.phases[static_cast<size_t>(k)].kind == TaskPhase::Kind::Ramp ||
          p_.phases[static_cast<size_t>(k)].kind == TaskPhase::Kind::Press ||
          p_.phases[static_cast<size_t>(k)].kind == TaskPhase::Kind::Release))
    --k;
  if (done()) k = -1;
  const TaskPhase* ph = k >= 0 ? &p_.phases[static_cast<size_t>(k)] : nullptr;
  const double h = p_.period;
  if (ph && ph->kind == TaskPhase::Kind::Move) {
    // quintic from q_from to q_target, at rest at both ends
    const double T = ph->duration, x = std::min(1.0, std::max(0.0, (t - t_phase_) / T));
    const double s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    const double sd = 30.0 * x * x * (1.0 - 2.0 * x + x * x) / T;
    const double sdd = 60.0 * x * (1.0 - 3.0 * x + 2.0 * x * x) / (T * T);
    free_ref_.q = q_from_ + s * (ph->q_target - q_from_);
    free_ref_.qd = sd * (ph->q_target - q_from_);
    free_ref_.qdd = sdd * (ph->q_target - q_from_);
    return Status::Ok;
  }
  if (ph && ph->kind == TaskPhase::Kind::Excite) return excite_->evaluate(t, free_ref_);
  if (ph && ph->kind == TaskPhase::Kind::Approach) return approach_.step(h, free_ref_);
  if (ph && ph->kind == TaskPhase::Kind::Retract) return retract_.step(h, free_ref_);
  // Hold, done, aborted: at rest where the reference is
  free_ref_.qd.setZero();
  free_ref_.qdd.setZero();
  return Status::Ok;
}

Status TaskPhases::constrainedReference(double t) noexcept {
  // the path at the time since Press started (0 before, its end after), and lambda_d
  double tp = 0.0, lambda = con_ref_.lambda_d.size() ? con_ref_.lambda_d[0] : 0.0;
  if (!done()) {
    const TaskPhase& ph = current();
    const double x = (t - t_phase_) / ph.duration;
    switch (ph.kind) {
      case TaskPhase::Kind::Ramp:
        lambda = lambda_from_ + (ph.lambda_d - lambda_from_) * smoothStep(x);
        lambda_target_ = ph.lambda_d;
        break;
      case TaskPhase::Kind::Press:
        tp = t - t_press_;
        lambda = lambda_target_;
        break;
      case TaskPhase::Kind::Release:
        tp = t_path_end_;
        lambda = lambda_from_ + (ph.lambda_d - lambda_from_) * smoothStep(x);
        break;
      default:
        tp = t_path_end_;
        break;
    }
  }
  const Status s = path_->evaluate(tp, con_ref_);
  con_ref_.lambda_d.setConstant(lambda);
  return s;
}

}  // namespace apfc
