#include "apfc/control/natural_law_options.hpp"

#include <stdexcept>

#include "apfc/control/pseudo_inertia_retraction.hpp"
#include "apfc/control/pseudo_inertia_step.hpp"

namespace apfc {

PseudoInertiaStepFn pseudoInertiaStepFunction(NaturalStep step) noexcept {
  return step == NaturalStep::Retraction ? &pseudoInertiaRetraction : &pseudoInertiaStep;
}

NaturalStep parseNaturalStep(const std::string& name) {
  if (name == "exponential") return NaturalStep::Exponential;
  if (name == "retraction") return NaturalStep::Retraction;
  throw std::invalid_argument("natural.step: expected exponential or retraction, got " + name);
}

const char* toString(NaturalStep step) noexcept {
  return step == NaturalStep::Retraction ? "retraction" : "exponential";
}

}  // namespace apfc
