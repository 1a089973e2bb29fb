#include "apfc/trajectory/force_schedule.hpp"

#include <stdexcept>
#include <utility>

namespace apfc {

ForceSchedule::ForceSchedule(std::unique_ptr<ReferenceGenerator> motion, Vector lambda_d0,
                             std::vector<ForceStep> steps)
    : motion_(std::move(motion)), lambda_d0_(std::move(lambda_d0)), steps_(std::move(steps)) {
  if (!motion_) throw std::invalid_argument("ForceSchedule: no motion generator");
  for (size_t k = 0; k < steps_.size(); ++k) {
    if (steps_[k].lambda_d.size() != lambda_d0_.size())
      throw std::invalid_argument("ForceSchedule: step " + std::to_string(k + 1) +
                                  ": lambda_d of the wrong size");
    if (k > 0 && !(steps_[k].t > steps_[k - 1].t))
      throw std::invalid_argument("ForceSchedule: step times must increase");
  }
}

Status ForceSchedule::evaluate(double t, Reference& ref) noexcept {
  // real-time safe: the motion, then the last step due at t (a handful of steps: linear scan)
  const Status s = motion_->evaluate(t, ref);
  const Vector* value = &lambda_d0_;
  for (const auto& step : steps_) {
    if (t < step.t) break;
    value = &step.lambda_d;
  }
  ref.lambda_d = *value;
  return s;
}

}  // namespace apfc
