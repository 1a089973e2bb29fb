#include "apfc/constraint/task_point.hpp"

#include <cassert>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc {

TaskPointData::TaskPointData(const rbd::Chain& model)
    : chain(model),
      J6(Matrix::Zero(6, model.nq())),
      jdqd6(Vector::Zero(6)),
      q_poses(Vector::Zero(model.nq())) {}

TaskPointConstraint::TaskPointConstraint(std::shared_ptr<const rbd::Chain> chain)
    : chain_(std::move(chain)) {
  if (!chain_) throw std::invalid_argument("task constraint: null chain");
}

std::unique_ptr<ConstraintData> TaskPointConstraint::createData() const {
  return std::make_unique<TaskPointData>(*chain_);
}

TaskPointData& TaskPointConstraint::pointData(ConstraintData& data) {
  assert(dynamic_cast<TaskPointData*>(&data) != nullptr);
  return static_cast<TaskPointData&>(data);
}

void TaskPointConstraint::updatePoses(const VectorCRef& q, TaskPointData& d) const {
  const std::size_t bytes = static_cast<std::size_t>(nq()) * sizeof(double);
  if (d.poses_valid && std::memcmp(q.data(), d.q_poses.data(), bytes) == 0) return;
  rbd::forwardKinematics(*chain_, d.chain, q);
  d.q_poses = q;
  d.poses_valid = true;
  d.jacobian_valid = false;
}

Eigen::Vector3d TaskPointConstraint::point(const VectorCRef& q, ConstraintData& data) const {
  TaskPointData& d = pointData(data);
  updatePoses(q, d);
  return d.chain.oXtip.p;
}

Eigen::Block<Matrix, 3, Eigen::Dynamic> TaskPointConstraint::pointJacobian(const VectorCRef& q,
                                                                           TaskPointData& d) const {
  updatePoses(q, d);
  if (!d.jacobian_valid) rbd::tipJacobianAtPoses(*chain_, d.chain, d.J6);
  d.jacobian_valid = true;
  return d.J6.topRows<3>();
}

Eigen::Vector3d TaskPointConstraint::pointJdotQd(const VectorCRef& q, const VectorCRef& qd,
                                                 TaskPointData& d) const {
  updatePoses(q, d);
  rbd::tipJdotQdAtPoses(*chain_, d.chain, qd, d.jdqd6);
  return d.jdqd6.head<3>();
}

void TaskPointConstraint::sensorJacobian(const VectorCRef& q, ConstraintData& data,
                                         MatrixRef Js) const {
  assert(Js.rows() == 3 && Js.cols() == nq());
  Js = pointJacobian(q, pointData(data));
}

}  // namespace apfc
