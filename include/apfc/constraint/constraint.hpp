// Holonomic constraints Phi(q) = 0 on n joints, r equations (paper eq. 17-19).
//
//   Phi(q) = 0 (r),   J(q) = dPhi/dq (r x n),   J qd = 0,   J qdd + Jdot qd = 0.
//
// The constraint force in joint space is f = J^T lambda (eq. 19); lambda (r) are the multipliers.
// Scratch lives in a ConstraintData created once by createData(); no call allocates after that.
#pragma once

#include <memory>

#include "apfc/core/types.hpp"

namespace apfc {

// Workspace of a HolonomicConstraint; constraints derive their own.
struct ConstraintData {
  virtual ~ConstraintData() = default;
};

class HolonomicConstraint {
 public:
  virtual ~HolonomicConstraint() = default;

  // Number of joints n the constraint acts on.
  virtual int nq() const = 0;
  // Number of constraint equations r.
  virtual int dim() const = 0;
  // A workspace sized for this constraint. May allocate; call once.
  virtual std::unique_ptr<ConstraintData> createData() const = 0;

  // Constraint residual Phi(q), r (eq. 17).
  virtual void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const = 0;
  // Constraint Jacobian J(q) = dPhi/dq, r x n (eq. 19: J = D J_e).
  virtual void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const = 0;
  // The velocity product Jdot(q, qd) qd, r (second derivative of Phi along the motion).
  virtual void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                      VectorRef out) const = 0;

  // Rows of the sensor Jacobian J_s of eq. 37 (Cartesian force at a sensor frame); 0 when the
  // constraint has no sensor frame and desired forces must be given as multipliers.
  virtual int sensorDim() const { return 0; }
  // Sensor Jacobian J_s(q), sensorDim() x n, so that f_d = J_s^T F_sd (eq. 37).
  virtual void sensorJacobian(const VectorCRef& q, ConstraintData& data, MatrixRef Js) const;
};

}  // namespace apfc
