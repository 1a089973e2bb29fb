#include "apfc/control/controller.hpp"

namespace apfc {

SampledController::SampledController(Controller& controller, double period)
    : c_(controller), h_(period), z_(controller.stateSize()), zdot_(controller.stateSize()) {
  c_.initialState(0.0, z_);
}

void SampledController::reset(double t0) { c_.initialState(t0, z_); }

Status SampledController::update(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, VectorRef tau) noexcept {
  // events due at or before t (tolerance: a millionth of a sample)
  while (c_.nextEventTime() <= t + 1e-6 * h_) c_.applyEvent(z_);
  const Status s = c_.evaluate(t, q, qd, ref, z_, tau, zdot_);
  if (s != Status::Ok) return s;
  c_.advance(h_, zdot_, z_);
  c_.normalize(z_);
  return Status::Ok;
}

}  // namespace apfc
