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
  double k1_, k2_;  // I_i / m_i, fixed in the Masses parameterisation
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
  Eigen::Matrix<double, 2, 5> Yb;
  Yb(0, 0) = a[0];
  Yb(1, 0) = 0.0;
  Yb(0, 1) = c2 * (2.0 * a[0] + a[1]) - s2 * (qd[1] * v[0] + (qd[0] + qd[1]) * v[1]);
  Yb(1, 1) = c2 * a[0] + s2 * qd[0] * v[0];
  Yb(0, 2) = a[0] + a[1];
  Yb(1, 2) = a[0] + a[1];
  Yb(0, 3) = g * c1;
  Yb(1, 3) = 0.0;
  Yb(0, 4) = g * c12;
  Yb(1, 4) = g * c12;
  // a Y of 2 columns at compile time takes the masses' regressor only, one of 5 the base one
  constexpr int cols = MY::ColsAtCompileTime;
  if constexpr (cols != 2) {
    if (kind_ == TwoLinkParameterization::Base) {
      Y = Yb;
      return;
    }
  }
  if constexpr (cols != 5) {
    // chain rule through pi(theta) = K theta (linear in the masses)
    Eigen::Matrix<double, 5, 2> K;
    K << p_.lc1 * p_.lc1 + k1_, p_.l1 * p_.l1, 0.0, p_.l1 * p_.lc2, 0.0, p_.lc2 * p_.lc2 + k2_,
        p_.lc1, p_.l1, 0.0, p_.lc2;
    Y.noalias() = Yb * K;
  }
}

}  // namespace apfc
