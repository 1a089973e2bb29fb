#include "apfc/constraint/task_sphere.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace apfc {

TaskSphereConstraint::TaskSphereConstraint(std::shared_ptr<const rbd::Chain> chain,
                                           const Eigen::Vector3d& centre, double radius)
    : TaskPointConstraint(std::move(chain)), centre_(centre), radius_(radius) {
  if (!centre.allFinite() || !(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("TaskSphereConstraint: centre must be finite and radius > 0");
  }
}

void TaskSphereConstraint::phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const {
  assert(phi.size() == 1);
  phi(0) = (point(q, data) - centre_).norm() - radius_;
}

void TaskSphereConstraint::jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const {
  assert(J.rows() == 1 && J.cols() == nq());
  TaskPointData& d = pointData(data);
  const auto Je = pointJacobian(q, d);
  const Eigen::Vector3d u = (d.chain.oXtip.p - centre_).normalized();
  J.noalias() = u.transpose() * Je;
}

void TaskSphereConstraint::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                                  VectorRef out) const {
  assert(out.size() == 1);
  TaskPointData& d = pointData(data);
  // pdot from the Jacobian, then d^2/dt^2 |e| = u . e_dd + (|e_d|^2 - (u . e_d)^2) / |e|
  const Eigen::Vector3d pdot = pointJacobian(q, d) * qd;
  const Eigen::Vector3d acc = pointJdotQd(q, qd, d);
  const Eigen::Vector3d e = d.chain.oXtip.p - centre_;
  const double dist = e.norm();
  const Eigen::Vector3d u = e / dist;
  const double radial = u.dot(pdot);
  out(0) = u.dot(acc) + (pdot.squaredNorm() - radial * radial) / dist;
}

bool TaskSphereConstraint::directJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                              ConstraintData& data, MatrixRef Jd) const {
  assert(Jd.rows() == 1 && Jd.cols() == nq());
  TaskPointData& d = pointData(data);
  // J = u^T J_e, u = e / |e|: Jdot = u_dot^T J_e + u^T Jdot_e, u_dot = (e_d - u (u . e_d)) / |e|
  const Matrix& Jde = pointJacobianRate(q, qd, d);
  const auto Je = d.chain.kin->J6.topRows<3>();
  const Eigen::Vector3d pdot = Je * qd;
  const Eigen::Vector3d e = d.chain.oXtip.p - centre_;
  const double dist = e.norm();
  const Eigen::Vector3d u = e / dist;
  const Eigen::Vector3d u_dot = (pdot - u * u.dot(pdot)) / dist;
  Jd.noalias() = u_dot.transpose() * Je;
  Jd.noalias() += u.transpose() * Jde;
  return true;
}

}  // namespace apfc
