// The paper's worktable for any planar serial chain of revolute joints (eq. 61, 63):
//
//   Phi(q) = y(q) - y0,   y(q) = sum_i l_i sin(theta_i),   theta_i = q_1 + ... + q_i
//   J = dy/dq (1 x n),  J_j = sum_{i >= j} l_i cos(theta_i)         (eq. 63: J = D J_e, D = [0 1])
//   Jdot qd = -sum_i l_i sin(theta_i) thetad_i^2
//
// The sensor Jacobian J_s is the tip's planar Jacobian J_e (2 x n, rows x and y; eq. 63), so a
// Cartesian desired force F_sd = [F_x, F_y] gives f_d = J_s^T F_sd (eq. 37).
#pragma once

#include <vector>

#include "apfc/constraint/constraint.hpp"

namespace apfc {

class PlanarWorktable final : public HolonomicConstraint {
 public:
  // lengths: the chain's link lengths l_1..l_n [m]; y0: table height in the base frame [m].
  PlanarWorktable(std::vector<double> lengths, double y0);

  int nq() const override { return static_cast<int>(l_.size()); }
  int dim() const override { return 1; }
  std::unique_ptr<ConstraintData> createData() const override;
  void phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const override;
  void jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const override;
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
              VectorRef out) const override;
  int sensorDim() const override { return 2; }
  void sensorJacobian(const VectorCRef& q, ConstraintData& data, MatrixRef Js) const override;

  // jacobian() of a two-link chain (nq() == 2) from cos q1 and cos(q1 + q2), by the same
  // operations, into J (1 x 2) of any Eigen type: the paper law's fixed-size path shares the
  // cosines with the model (law_terms.hpp).
  // (J in one store: the law reads it as one packet, which two scalar stores would not forward to)
  template <class MJ>
  void jacobian2(double c1, double c12, MJ& J) const {
    const double j1 = l_[1] * c12;
    J = Eigen::RowVector2d(l_[0] * c1 + j1, j1);
  }

  // Tip position [x, y] in the base frame.
  Eigen::Vector2d tip(const VectorCRef& q) const;
  double height() const { return y0_; }
  const std::vector<double>& lengths() const { return l_; }

 private:
  std::vector<double> l_;
  double y0_;
};

}  // namespace apfc
