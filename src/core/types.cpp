#include "apfc/core/types.hpp"

namespace apfc {

const char* toString(Status s) noexcept {
  switch (s) {
    case Status::Ok:
      return "ok";
    case Status::NonFinite:
      return "NaN or Inf in the state, torque or multiplier";
    case Status::SingularConstraint:
      return "singular constraint system (J M^-1 J^T lost rank)";
    case Status::ProjectionFailed:
      return "projection onto the constraint manifold did not converge";
    case Status::StepTooSmall:
      return "adaptive integrator reached its minimum step";
    case Status::TooManySteps:
      return "adaptive integrator reached its maximum number of steps";
    case Status::Diverged:
      return "the state diverged";
    case Status::IndefiniteInertia:
      return "the estimated inertia matrix M(theta_hat, q) lost positive definiteness";
    case Status::SizeMismatch:
      return "an input of the wrong size (force reading or state)";
  }
  return "unknown status";
}

}  // namespace apfc
