// Common types of apfc: Eigen aliases and the status returned by real-time-safe calls.
#pragma once

#include <Eigen/Core>

namespace apfc {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorRef = Eigen::Ref<Vector>;
using MatrixRef = Eigen::Ref<Matrix>;
using VectorCRef = Eigen::Ref<const Vector>;
using MatrixCRef = Eigen::Ref<const Matrix>;

// Outcome of a real-time-safe call (no exceptions there): Ok, or the first trouble found.
enum class Status {
  Ok = 0,
  NonFinite,           // NaN or Inf in an input or a result
  SingularConstraint,  // J M^-1 J^T (or J J^T) singular: the constraint Jacobian lost rank
  ProjectionFailed,    // Newton projection onto Phi = 0 did not converge
  StepTooSmall,        // adaptive integrator reached its minimum step
  TooManySteps,        // adaptive integrator reached its maximum step count
  Diverged,            // the state left any sensible bound
  IndefiniteInertia,   // the estimated inertia M(theta_hat, q) is not positive definite
  SizeMismatch,        // an input (e.g. a force reading) of the wrong size
};

// One-line description of a status, for error messages.
const char* toString(Status s) noexcept;

// True when every entry is finite.
template <typename Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}

}  // namespace apfc
