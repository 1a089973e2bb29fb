// The paper's planar two-link arm (section V, eq. 60), optionally with gravity in its plane.
//
//   M11 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I2
//   M12 = M21 = m2 l1 lc2 cos q2 + m2 lc2^2 + I2,   M22 = m2 lc2^2 + I2
//   C = m2 l1 lc2 sin q2 [[-qd2, -(qd1 + qd2)], [qd1, 0]]
//   G = g [m1 lc1 c1 + m2 (l1 c1 + lc2 c12),  m2 lc2 c12]   (gravity g along -y of the arm's plane)
//
// Two parameterisations of theta:
//   Masses: theta = [m1, m2]; the link inertias are I_i = m_i k_i with k_i fixed (k_i = l_i^2 / 12
//           for uniform rods, the paper scenario's choice), so the dynamics are linear in theta.
//   Base:   theta = [pi1..pi5] = [m1 (lc1^2 + k1) + m2 l1^2 (+ I terms), m2 l1 lc2, m2 lc2^2 + I2,
//           m1 lc1 + m2 l1, m2 lc2], the full identifiable set of the planar 2R arm.
#pragma once

#include "apfc/model/robot_model.hpp"

namespace apfc {

struct TwoLinkParams {
  double m1 = 1.0;         // mass of link 1 [kg], > 0
  double m2 = 1.0;         // mass of link 2 [kg], > 0
  double l1 = 1.0;         // length of link 1 [m], > 0
  double l2 = 1.0;         // length of link 2 [m], > 0 (kinematics only)
  double lc1 = 0.5;        // joint-1-to-centre-of-mass distance of link 1 [m]
  double lc2 = 0.5;        // joint-2-to-centre-of-mass distance of link 2 [m]
  double I1 = 1.0 / 12.0;  // inertia of link 1 about its centre of mass [kg m^2], >= 0
  double I2 = 1.0 / 12.0;  // inertia of link 2 about its centre of mass [kg m^2], >= 0
  double g = 0.0;          // gravity along -y of the arm's plane [m/s^2] (0 in the paper)
};

enum class TwoLinkParameterization { Masses, Base };

// The cosines and sine of the joint angles the two-link's terms use: cos q1, cos(q1 + q2) (the
// gravity columns, and the worktable's Jacobian) and cos q2, sin q2 (the inertia and Coriolis
// columns), computed once for the model and the constraint (law_terms.hpp).
struct TwoLinkAngles {
  double c1 = 0.0, c12 = 0.0, c2 = 0.0, s2 = 0.0;
};

class TwoLinkModel final : public RobotModel {
 public:
  TwoLinkModel(const TwoLinkParams& params, TwoLinkParameterization parameterization);

  int nq() const override { return 2; }
  int numParameters() const override;
  const Vector& parameters() const override { return theta_; }
  std::vector<std::string> parameterNames() const override;
  std::unique_ptr<RobotData> createData() const override;

  void mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
            MatrixRef M) const override;
  void coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
                MatrixRef C) const override;
  void gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
               VectorRef G) const override;
  void regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                 const VectorCRef& qr_dd, RobotData& data, MatrixRef Y) const override;
  void bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
            VectorRef h) const override;

  // mass() and bias() at one q in one call: the base parameters and the sine and cosine of q2
  // once, every entry by the same operations (so the same bits); the plant's right-hand side.
  void massAndBias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, MatrixRef M,
                   VectorRef h) const;

  // regressor() from the angles' cosines and sine (an.c1, an.c12 unused out of gravity), into Y of
  // any Eigen type sized 2 x numParameters(): the virtual regressor() and the paper law's
  // fixed-size path run these same operations.
  template <class VQd, class VV, class VA, class MY>
  void regressorAt(const TwoLinkAngles& an, const VQd& qd, const VV& v, const VA& a, MY& Y) const;

  const TwoLinkParams& params() const { return p_; }
  TwoLinkParameterization parameterization() const { return kind_; }

  // The five base parameters pi (see the header comment) for a given theta.
  Eigen::Matrix<double, 5, 1> baseParameters(const VectorCRef& theta) const;

 private:
  TwoLinkParams p_;
  TwoLinkParameterization kind_;
  double k1_, k2_;                 // I_i / m_i, fixed in the Masses parameterisation
  Eigen::Matrix<double, 5, 2> K_;  // d pi / d theta in the Masses parameterisation
  Vector theta_;
};

template <class VQd, class VV, class VA, class MY>
void TwoLinkModel::regressorAt(const TwoLinkAngles& an, const VQd& qd, const VV& v, const VA& a,
                               MY& Y) const {
  // columns of the base regressor: M a + C(q, qd) v + G = Yb pi (eq. 60)
  const double c2 = an.c2, s2 = an.s2;
  // out of gravity the gravity columns vanish without their cosines
  const double g = p_.g;
  const double c1 = g == 0.0 ? 0.0 : an.c1, c12 = g == 0.0 ? 0.0 : an.c12;
  // the columns' entries as scalars, not a stored matrix: a product reading a 2 x 5 matrix written
  // entry by entry stalls on every packet load
  const double y00 = a[0], y10 = 0.0;
  const double y01 = c2 * (2.0 * a[0] + a[1]) - s2 * (qd[1] * v[0] + (qd[0] + qd[1]) * v[1]);
  const double y11 = c2 * a[0] + s2 * qd[0] * v[0];
  const double y02 = a[0] + a[1], y12 = a[0] + a[1];
  const double y03 = g * c1, y13 = 0.0;
  const double y04 = g * c12, y14 = g * c12;
  // a Y of 2 columns at compile time takes the masses' regressor only, one of 5 the base one
  constexpr int cols = MY::ColsAtCompileTime;
  if constexpr (cols != 2) {
    if (kind_ == TwoLinkParameterization::Base) {
      Y(0, 0) = y00;
      Y(0, 1) = y01;
      Y(0, 2) = y02;
      Y(0, 3) = y03;
      Y(0, 4) = y04;
      Y(1, 0) = y10;
      Y(1, 1) = y11;
      Y(1, 2) = y12;
      Y(1, 3) = y13;
      Y(1, 4) = y14;
      return;
    }
  }
  if constexpr (cols != 5) {
    // chain rule through pi(theta) = K theta (linear in the masses): Y = Yb K, each entry summed
    // over the five columns in order (the order of Eigen's product Yb * K: the same bits)
    const auto& K = K_;
    // (a column in one store: the law's product reads it as one packet, which two scalar stores
    // would not forward to)
    for (int j = 0; j < 2; ++j)
      Y.col(j) = Eigen::Vector2d(
          y00 * K(0, j) + y01 * K(1, j) + y02 * K(2, j) + y03 * K(3, j) + y04 * K(4, j),
          y10 * K(0, j) + y11 * K(1, j) + y12 * K(2, j) + y13 * K(3, j) + y14 * K(4, j));
  }
}

}  // namespace apfc
