// The natural law's numerical options (natural_adaptation_law.hpp; controller.natural.step and
// controller.natural.metric_every, src/control/paper_params.cpp; docs/tuning.md, "The natural law
// in the controller"): the sampled step on each link's pseudo-inertia and the grid on which the
// composite metric's plain-law part D_e is formed. The defaults are the law as shipped.
#pragma once

#include <Eigen/Core>
#include <string>

namespace apfc {

// exponential: the exponential map of the log-det metric (pseudo_inertia_step.hpp);
// retraction: its second-order retraction (pseudo_inertia_retraction.hpp).
enum class NaturalStep { Exponential, Retraction };

struct NaturalLawOptions {
  NaturalStep step = NaturalStep::Exponential;
  // D_e formed on every metric_every-th refresh of the composite metric (>= 1; 1: every one)
  int metric_every = 1;
};

// The per-link step as one call: J+ of J (positive definite), J_dot and h >= 0; false (Jp
// untouched) when J is not positive definite or J_dot is not finite. No allocation, no exceptions.
using PseudoInertiaStepFn = bool (*)(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                                     Eigen::Matrix4d& Jp) noexcept;
PseudoInertiaStepFn pseudoInertiaStepFunction(NaturalStep step) noexcept;

NaturalStep parseNaturalStep(const std::string& name);  // throws std::invalid_argument
const char* toString(NaturalStep step) noexcept;

}  // namespace apfc
