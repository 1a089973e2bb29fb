// Common part of the task-space constraints on the tool point of a serial chain (paper eq. 17-19
// with J = D J_e): the tool point p(q) is the origin of the chain's tip frame in the base frame,
// J_e its 3 x n linear Jacobian and the sensor frame is the tool point itself, so that
// sensorJacobian() = J_e and f = J_e^T F for a Cartesian force F at the tool (eq. 37).
//
// Derived constraints Phi(q) = phi(p(q)) need only p, J_e and the point's velocity product
// Jdot_e qd, which point() and the protected helpers compute through the chain kinematics.
#pragma once

#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/constraint/jacobian_rate.hpp"
#include "apfc/model/rbd/chain.hpp"

namespace apfc {

// Workspace of a tool-point constraint. The poses and the tip Jacobian of a q live in the chain
// workspace's kinematics cache (rbd/chain_kinematics.hpp), keyed on q and shared with the other
// ChainData of its sharing scope, so that phi, J and Jdot qd at one q (a KKT solve, the
// polarization of Jdot, the parts of one controller sample) share one evaluation of the joints'
// sines and cosines; the same operations either way, so the same bits.
struct TaskPointData : ConstraintData {
  explicit TaskPointData(const rbd::Chain& chain);
  rbd::ChainData chain;  // kinematics workspace (its cache holds the poses and J6 at q)
  Vector jdqd6;          // tip velocity product Jdot qd (6)
  Matrix Jd3;            // rate of the tip's linear Jacobian, Jdot_e (3 x n)
};

class TaskPointConstraint : public HolonomicConstraint, public JacobianRate {
 public:
  int nq() const override { return chain_->nq(); }
  std::unique_ptr<ConstraintData> createData() const override;
  // The sensor frame is the tool point: 3 Cartesian force components in the base frame.
  int sensorDim() const override { return 3; }
  // J_s = J_e (3 x n): linear Jacobian of the tool point in the base frame.
  void sensorJacobian(const VectorCRef& q, ConstraintData& data, MatrixRef Js) const override;

  const rbd::Chain& chain() const { return *chain_; }
  // Tool point p(q) (3) in the base frame.
  Eigen::Vector3d point(const VectorCRef& q, ConstraintData& data) const;

 protected:
  explicit TaskPointConstraint(std::shared_ptr<const rbd::Chain> chain);
  // The tip Jacobian at q in the cache (d.chain.kin->J6); returns its linear rows J_e (3 x n).
  Eigen::Block<const Matrix, 3, Eigen::Dynamic> pointJacobian(const VectorCRef& q,
                                                              TaskPointData& d) const;
  // Classical acceleration Jdot_e qd (3) of the tool point at qdd = 0, base frame.
  Eigen::Vector3d pointJdotQd(const VectorCRef& q, const VectorCRef& qd, TaskPointData& d) const;
  // Fills d.Jd3 with Jdot_e(q, qd) (3 x n) from the poses and Jacobian at q; returns it.
  const Matrix& pointJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                  TaskPointData& d) const;
  static TaskPointData& pointData(ConstraintData& data);
  // The poses at q in d.chain's cache: forwardKinematics(), a no-op when they are those of q.
  void updatePoses(const VectorCRef& q, TaskPointData& d) const;

 private:
  std::shared_ptr<const rbd::Chain> chain_;
};

}  // namespace apfc
