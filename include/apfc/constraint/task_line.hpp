// Tool point of a serial chain on a straight line: two holonomic constraints (paper eq. 17-19)
//
//   Phi(q) = N (p(q) - o) (2),   J = N J_e (2 x n),   Jdot qd = N (Jdot_e qd),
//
// with o a point of the line and N (2 x 3) two orthonormal rows normal to its direction, all in
// the base frame; p and J_e as in task_point.hpp. N is fixed at construction: row 0 is the base
// axis least aligned with the direction d, made orthogonal to d and unit; row 1 = d x row 0.
#pragma once

#include "apfc/constraint/task_point.hpp"

namespace apfc {

class TaskLineConstraint : public TaskPointConstraint {
 public:
  // point (3) on the line and direction (3, nonzero), base frame. Throws std::invalid_argument.
  TaskLineConstraint(std::shared_ptr<const rbd::Chain> chain, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& direction);

  int dim() const override { return 2; }
  void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const override;
  void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const override;
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
              VectorRef out) const override;
  bool directJacobianRate(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                          MatrixRef Jd) const override;

  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& direction() const { return direction_; }
  // The two normals N (2 x 3).
  const Eigen::Matrix<double, 2, 3>& normals() const { return normals_; }

 private:
  Eigen::Vector3d origin_;
  Eigen::Vector3d direction_;
  Eigen::Matrix<double, 2, 3> normals_;
};

}  // namespace apfc
