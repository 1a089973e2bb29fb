// Tool point of a serial chain on a sphere: one holonomic constraint (paper eq. 17-19)
//
//   Phi(q) = |p(q) - c| - R,   J = u^T J_e (1 x n),   u = (p - c) / |p - c|,
//   Jdot qd = u . (Jdot_e qd) + (|pdot|^2 - (u . pdot)^2) / |p - c|,   pdot = J_e qd,
//
// with centre c (base frame) and radius R; p and J_e as in task_point.hpp. The second term is the
// curvature of the distance along the motion. Precondition: p != c (the gradient is undefined at
// the centre; the calls then return non-finite values).
#pragma once

#include "apfc/constraint/task_point.hpp"

namespace apfc {

class TaskSphereConstraint : public TaskPointConstraint {
 public:
  // centre (3, base frame, m) and radius (m, > 0). Throws std::invalid_argument otherwise.
  TaskSphereConstraint(std::shared_ptr<const rbd::Chain> chain, const Eigen::Vector3d& centre,
                       double radius);

  int dim() const override { return 1; }
  void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const override;
  void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const override;
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
              VectorRef out) const override;
  bool directJacobianRate(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                          MatrixRef Jd) const override;

  const Eigen::Vector3d& centre() const { return centre_; }
  double radius() const { return radius_; }

 private:
  Eigen::Vector3d centre_;
  double radius_;
};

}  // namespace apfc
