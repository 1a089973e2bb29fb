// Why an evaluation of the paper's law failed, named from the state it was evaluated at (issue
// 11, item 4): checked in this order,
//   1. M_hat = M(theta_hat, q) is not positive definite (lambda_min reported): the model
//      multiplier, the observer and eq. 30 all invert it;
//   2. the sampled loop's margin is exceeded, T_s lambda_max(M_hat^-1 K_eff) >= 2 with
//      K_eff = K_v + rho^2 / (rho |xb2| + eps^2) I (eq. 32's damping at the failing xb2; rho^2 /
//      eps^2 near xb2 = 0, docs/tuning.md), with the joint that carries the largest
//      entry of the worst eigenvector and the amount over the limit;
//   3. J M_hat^-1 J^T is singular (condition number above 1e12);
// "NaN or Inf" stays the message only when none of these holds. Not for the loop: allocates.
#pragma once

#include <string>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/paper_params.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct FailureCause {
  Status status = Status::Ok;  // IndefiniteInertia, Diverged (margin), SingularConstraint; Ok: none
  std::string what;            // one line with the numbers; empty when none found
};

// q (n), theta_hat (l), eps, rho and |xb2| of the law at the failing evaluation; Ts the control
// period (0: continuous, no margin check).
FailureCause explainPaperFailure(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params, const VectorCRef& q,
                                 const VectorCRef& theta_hat, double eps, double rho,
                                 double xb2_norm, double Ts);

}  // namespace apfc
