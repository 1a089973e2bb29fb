#include "apfc/constraint/task_point.hpp"

#include <cassert>
#include <stdexcept>
#include <utility>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc {

TaskPointData::TaskPointData(const rbd::Chain& model)
    : chain(model), J6(Matrix::Zero(6, model.nq())), jdqd6(Vector::Zero(6)) {}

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

Eigen::Vector3d TaskPointConstraint::point(const VectorCRef& q, ConstraintData& data) const {
  return rbd::forwardKinematics(*chain_, pointData(data).chain, q).p;
}

Eigen::Block<Matrix, 3, Eigen::Dynamic> TaskPointConstraint::pointJacobian(const VectorCRef& q,
                                                                           TaskPointData& d) const {
  rbd::tipJacobian(*chain_, d.chain, q, d.J6);
  return d.J6.topRows<3>();
}

Eigen::Vector3d TaskPointConstraint::pointJdotQd(const VectorCRef& q, const VectorCRef& qd,
                                                 TaskPointData& d) const {
  rbd::tipJdotQd(*chain_, d.chain, q, qd, d.jdqd6);
  return d.jdqd6.head<3>();
}

void TaskPointConstraint::sensorJacobian(const VectorCRef& q, ConstraintData& data,
                                         MatrixRef Js) const {
  assert(Js.rows() == 3 && Js.cols() == nq());
  Js = pointJacobian(q, pointData(data));
}

}  // namespace apfc
