#include "apfc/constraint/task_point.hpp"

#include <cassert>
#include <stdexcept>
#include <utility>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc {

TaskPointData::TaskPointData(const rbd::Chain& model)
    : chain(model), jdqd6(Vector::Zero(6)), Jd3(Matrix::Zero(3, model.nq())) {}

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
  rbd::forwardKinematics(*chain_, d.chain, q);
}

Eigen::Vector3d TaskPointConstraint::point(const VectorCRef& q, ConstraintData& data) const {
  TaskPointData& d = pointData(data);
  updatePoses(q, d);
  return d.chain.oXtip.p;
}

Eigen::Block<const Matrix, 3, Eigen::Dynamic> TaskPointConstraint::pointJacobian(
    const VectorCRef& q, TaskPointData& d) const {
  return rbd::cachedTipJacobian(*chain_, d.chain, q).topRows<3>();
}

Eigen::Vector3d TaskPointConstraint::pointJdotQd(const VectorCRef& q, const VectorCRef& qd,
                                                 TaskPointData& d) const {
  updatePoses(q, d);
  rbd::tipJdotQdAtPoses(*chain_, d.chain, qd, d.jdqd6);
  return d.jdqd6.head<3>();
}

const Matrix& TaskPointConstraint::pointJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                                     TaskPointData& d) const {
  // column j of J_e is z_j x (p - o_j) (revolute) or a_j (prismatic), z_j and a_j fixed in body
  // j - 1 and j, o_j on the axis; with w the angular velocity of body j - 1 and v_o that of the
  // point o_j (both base frame),
  //   d/dt (z_j x (p - o_j)) = (w x z_j) x (p - o_j) + z_j x (p_dot - v_o),   d/dt a_j = w x a_j
  const auto Je = pointJacobian(q, d);
  const Eigen::Vector3d& p = d.chain.oXtip.p;
  const Eigen::Vector3d p_dot = Je * qd;
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), v_o = Eigen::Vector3d::Zero(),
                  o_prev = Eigen::Vector3d::Zero();
  for (int j = 0; j < nq(); ++j) {
    const rbd::Pose& oX = d.chain.oX[static_cast<std::size_t>(j)];
    const rbd::JointKinematics& k = chain_->kinematics(j);
    // o_j moves with body j - 1
    v_o += w.cross(oX.p - o_prev);
    o_prev = oX.p;
    if (k.type == rbd::JointType::Revolute) {
      const Eigen::Vector3d z = oX.R * k.S.w;
      d.Jd3.col(j) = w.cross(z).cross(p - oX.p) + z.cross(p_dot - v_o);
      w += z * qd(j);
    } else {
      const Eigen::Vector3d a = oX.R * k.S.v;
      d.Jd3.col(j) = w.cross(a);
      v_o += a * qd(j);
    }
  }
  return d.Jd3;
}

void TaskPointConstraint::sensorJacobian(const VectorCRef& q, ConstraintData& data,
                                         MatrixRef Js) const {
  assert(Js.rows() == 3 && Js.cols() == nq());
  Js = pointJacobian(q, pointData(data));
}

}  // namespace apfc
