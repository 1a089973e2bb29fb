// Tool point of a serial chain on a plane: one holonomic constraint (paper eq. 17-19)
//
//   Phi(q) = n . p(q) - d,   J = n^T J_e (1 x n),   Jdot qd = n . (Jdot_e qd),
//
// with n the unit plane normal and d the plane's offset along it, both in the base frame, p the
// tool point and J_e its linear Jacobian (task_point.hpp). Phi > 0 on the side n points to.
#pragma once

#include "apfc/constraint/task_point.hpp"

namespace apfc {

class TaskPlaneConstraint : public TaskPointConstraint {
 public:
  // normal (3, nonzero; normalised, with offset scaled alike) and offset (m), base frame.
  // Throws std::invalid_argument for a zero or non-finite normal.
  TaskPlaneConstraint(std::shared_ptr<const rbd::Chain> chain, const Eigen::Vector3d& normal,
                      double offset);

  int dim() const override { return 1; }
  void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const override;
  void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const override;
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
              VectorRef out) const override;
  bool directJacobianRate(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                          MatrixRef Jd) const override;

  const Eigen::Vector3d& normal() const { return normal_; }
  double offset() const { return offset_; }

 private:
  Eigen::Vector3d normal_;
  double offset_;
};

}  // namespace apfc
