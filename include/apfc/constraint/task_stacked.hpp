// Several holonomic constraints on the same n joints acting together (paper eq. 17-19):
//
//   Phi = [Phi_1; Phi_2; ...] (r = sum r_k),   J = [J_1; J_2; ...],   Jdot qd = [...; ...],
//
// e.g. a tool point on the intersection of two planes, or a plane and a sphere. The members keep
// their own workspaces in the stack's data. The sensor frame is that of the first member that has
// one (all task constraints of one chain share the tool point): sensorDim() and sensorJacobian()
// delegate to it, or are 0 / empty when no member has a sensor.
#pragma once

#include <memory>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/constraint/jacobian_rate.hpp"

namespace apfc {

// Workspace of a StackedConstraint: one workspace per member.
struct StackedConstraintData : ConstraintData {
  std::vector<std::unique_ptr<ConstraintData>> members;
};

class StackedConstraint : public HolonomicConstraint, public JacobianRate {
 public:
  // members: at least one, all with the same nq(). Throws std::invalid_argument otherwise.
  explicit StackedConstraint(std::vector<std::shared_ptr<const HolonomicConstraint>> members);

  int nq() const override { return nq_; }
  int dim() const override { return dim_; }
  std::unique_ptr<ConstraintData> createData() const override;
  void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const override;
  void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const override;
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
              VectorRef out) const override;
  bool directJacobianRate(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                          MatrixRef Jd) const override;
  int sensorDim() const override;
  void sensorJacobian(const VectorCRef& q, ConstraintData& data, MatrixRef Js) const override;

  const std::vector<std::shared_ptr<const HolonomicConstraint>>& members() const {
    return members_;
  }

 private:
  std::vector<std::shared_ptr<const HolonomicConstraint>> members_;
  int nq_ = 0;
  int dim_ = 0;
  int sensor_member_ = -1;  // index of the member providing the sensor frame, -1 for none
};

}  // namespace apfc
