#include "apfc/constraint/task_line.hpp"

#include <cassert>
#include <stdexcept>
#include <utility>

namespace apfc {

TaskLineConstraint::TaskLineConstraint(std::shared_ptr<const rbd::Chain> chain,
                                       const Eigen::Vector3d& point,
                                       const Eigen::Vector3d& direction)
    : TaskPointConstraint(std::move(chain)), origin_(point) {
  const double norm = direction.norm();
  if (!point.allFinite() || !direction.allFinite() || !(norm > 0.0)) {
    throw std::invalid_argument("TaskLineConstraint: point finite and direction nonzero");
  }
  direction_ = direction / norm;
  // first normal: the base axis least aligned with d, made orthogonal to d
  Eigen::Index least = 0;
  direction_.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d n1 = Eigen::Vector3d::Unit(least);
  n1 = (n1 - direction_.dot(n1) * direction_).normalized();
  normals_.row(0) = n1.transpose();
  normals_.row(1) = direction_.cross(n1).transpose();
}

void TaskLineConstraint::phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const {
  assert(phi.size() == 2);
  phi.noalias() = normals_ * (point(q, data) - origin_);
}

void TaskLineConstraint::jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const {
  assert(J.rows() == 2 && J.cols() == nq());
  J.noalias() = normals_ * pointJacobian(q, pointData(data));
}

void TaskLineConstraint::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                                VectorRef out) const {
  assert(out.size() == 2);
  out.noalias() = normals_ * pointJdotQd(q, qd, pointData(data));
}

bool TaskLineConstraint::directJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                            ConstraintData& data, MatrixRef Jd) const {
  assert(Jd.rows() == 2 && Jd.cols() == nq());
  Jd.noalias() = normals_ * pointJacobianRate(q, qd, pointData(data));
  return true;
}

}  // namespace apfc
