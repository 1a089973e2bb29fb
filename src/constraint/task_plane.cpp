#include "apfc/constraint/task_plane.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace apfc {

TaskPlaneConstraint::TaskPlaneConstraint(std::shared_ptr<const rbd::Chain> chain,
                                         const Eigen::Vector3d& normal, double offset)
    : TaskPointConstraint(std::move(chain)) {
  const double norm = normal.norm();
  if (!normal.allFinite() || !(norm > 0.0) || !std::isfinite(offset)) {
    throw std::invalid_argument("TaskPlaneConstraint: normal must be finite and nonzero");
  }
  normal_ = normal / norm;
  offset_ = offset / norm;
}

void TaskPlaneConstraint::phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const {
  assert(phi.size() == 1);
  phi(0) = normal_.dot(point(q, data)) - offset_;
}

void TaskPlaneConstraint::jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const {
  assert(J.rows() == 1 && J.cols() == nq());
  J.noalias() = normal_.transpose() * pointJacobian(q, pointData(data));
}

void TaskPlaneConstraint::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                                 VectorRef out) const {
  assert(out.size() == 1);
  out(0) = normal_.dot(pointJdotQd(q, qd, pointData(data)));
}

bool TaskPlaneConstraint::directJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                             ConstraintData& data, MatrixRef Jd) const {
  assert(Jd.rows() == 1 && Jd.cols() == nq());
  Jd.noalias() = normal_.transpose() * pointJacobianRate(q, qd, pointData(data));
  return true;
}

}  // namespace apfc
