// The constraint Jacobian's rate Jdot(q, qd) (r x n), for laws that need the matrix and not only
// the velocity product Jdot qd (the composite filter's projector rate, control/adaptation.hpp).
//
// A constraint that can form Jdot directly from the kinematics it keeps for q (the task
// constraints: one pass over the joints, task_point.hpp) also derives from JacobianRate;
// jacobianRate() dispatches to it and otherwise polarizes the quadratic form Jdot(q, v) v from
// 2 n calls of jdotQd(), column j = (H(qd + s e_j) - H(qd - s e_j)) / (4 s), exact to rounding,
// s = 1 + max |qd_j| against cancellation. No call allocates.
#pragma once

#include "apfc/constraint/constraint.hpp"

namespace apfc {

class JacobianRate {
 public:
  virtual ~JacobianRate() = default;
  // Jdot(q, qd) (r x n); false when this constraint has no direct form after all (a stack with a
  // member that has none), Jd then unspecified.
  virtual bool directJacobianRate(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                                  MatrixRef Jd) const = 0;
};

// Jdot(q, qd) of c, directly when c has the form, else by polarization. Scratch: v (n), hp and hm
// (r), used only by the polarization.
void jacobianRate(const HolonomicConstraint& c, const VectorCRef& q, const VectorCRef& qd,
                  ConstraintData& data, MatrixRef Jd, VectorRef v, VectorRef hp, VectorRef hm);

// The polarization route alone (the baseline of the benchmark, and of constraints without the
// direct form).
void jacobianRateByPolarization(const HolonomicConstraint& c, const VectorCRef& q,
                                const VectorCRef& qd, ConstraintData& data, MatrixRef Jd,
                                VectorRef v, VectorRef hp, VectorRef hm);

}  // namespace apfc
