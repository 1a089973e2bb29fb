#include "apfc/estimation/multiplier_estimator.hpp"

#include <stdexcept>

namespace apfc {

const char* toString(MultiplierEstimator e) noexcept {
  switch (e) {
    case MultiplierEstimator::Taylor:
      return "taylor";
    case MultiplierEstimator::ModelMultiplier:
      return "model_multiplier";
    case MultiplierEstimator::MomentumObserver:
      return "momentum_observer";
    case MultiplierEstimator::Blend:
      return "blend";
    case MultiplierEstimator::Measured:
      return "measured";
  }
  return "unknown";
}

const char* toString(MultiplierTorque m) noexcept {
  switch (m) {
    case MultiplierTorque::Current:
      return "current";
    case MultiplierTorque::Held:
      return "held";
  }
  return "unknown";
}

MultiplierEstimator parseMultiplierEstimator(const std::string& name) {
  for (auto e : {MultiplierEstimator::Taylor, MultiplierEstimator::ModelMultiplier,
                 MultiplierEstimator::MomentumObserver, MultiplierEstimator::Blend,
                 MultiplierEstimator::Measured})
    if (name == toString(e)) return e;
  throw std::invalid_argument("estimator: unknown value '" + name +
                              "' (taylor, model_multiplier, momentum_observer, blend, measured)");
}

MultiplierTorque parseMultiplierTorque(const std::string& name) {
  if (name == "current") return MultiplierTorque::Current;
  if (name == "held") return MultiplierTorque::Held;
  throw std::invalid_argument("model_multiplier.torque: unknown value '" + name +
                              "' (current, held)");
}

}  // namespace apfc
