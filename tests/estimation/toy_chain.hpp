// A test-only 4-joint model with two holonomic constraints, so the estimators are exercised with
// n = 4, r = 2 (the paper's arm has n = 2, r = 1).
//
// Model: M(q) = sum_k theta_k M_k(q) (l = 4, configuration-dependent and coupled), Christoffel
// C from the analytic dM_k/dq_j (so Mdot - 2C is skew), G(q) = sum_k theta_k g_k(q):
//   M_1 = I,  M_2 = u u^T + 0.1 I,  u = [1, cos q2, sin q3, cos(q1 - q4)],
//   M_3 = diag(1 + sin^2 q2, 1, 1 + 0.5 cos q1, 1),  M_4 = w w^T,  w = [0, 1, cos q1, 0],
//   g_1 = 9.81 [0.3 cos q1, 0, 0, 0.2 sin q4],  g_3 = [0, 0.5 cos q2, 0, 0].
// Constraint: Phi_1 = sin q1 + 0.8 sin(q1 + q2) + 0.3 q4 - c1,  Phi_2 = q3 + 0.5 sin(q3 + q4) - c2,
// with c chosen so a given configuration lies on it.
#pragma once

#include <array>
#include <cmath>
#include <random>

#include "apfc/constraint/constraint.hpp"
#include "apfc/constraint/projection.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc::test {

class ToyChainModel final : public RobotModel {
 public:
  ToyChainModel() : theta_(4) { theta_ << 1.0, 0.5, 0.8, 0.3; }

  int nq() const override { return 4; }
  int numParameters() const override { return 4; }
  const Vector& parameters() const override { return theta_; }
  std::vector<std::string> parameterNames() const override { return {"t1", "t2", "t3", "t4"}; }
  std::unique_ptr<RobotData> createData() const override {
    auto d = std::make_unique<RobotData>();
    d->C.setZero(4, 4);
    d->g.setZero(4);
    return d;
  }

  void mass(const VectorCRef& theta, const VectorCRef& q, RobotData&, MatrixRef M) const override {
    M.setZero();
    for (int k = 0; k < 4; ++k) M += theta[k] * basis(k, q);
  }
  void coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData&,
                MatrixRef C) const override {
    C.setZero();
    for (int k = 0; k < 4; ++k) C += theta[k] * coriolisBasis(k, q, qd);
  }
  void gravity(const VectorCRef& theta, const VectorCRef& q, RobotData&,
               VectorRef G) const override {
    G.setZero();
    for (int k = 0; k < 4; ++k) G += theta[k] * gravityBasis(k, q);
  }
  void regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& v,
                 const VectorCRef& a, RobotData&, MatrixRef Y) const override {
    // column k: M_k a + C_k(q, qd) v + g_k
    for (int k = 0; k < 4; ++k)
      Y.col(k) = basis(k, q) * a + coriolisBasis(k, q, qd) * v + gravityBasis(k, q);
  }

 private:
  using M4 = Eigen::Matrix4d;
  using V4 = Eigen::Vector4d;

  static V4 u(const VectorCRef& q) {
    return V4(1.0, std::cos(q[1]), std::sin(q[2]), std::cos(q[0] - q[3]));
  }
  static V4 du(int j, const VectorCRef& q) {
    V4 d = V4::Zero();
    if (j == 1) d[1] = -std::sin(q[1]);
    if (j == 2) d[2] = std::cos(q[2]);
    if (j == 0) d[3] = -std::sin(q[0] - q[3]);
    if (j == 3) d[3] = std::sin(q[0] - q[3]);
    return d;
  }
  static V4 w(const VectorCRef& q) { return V4(0.0, 1.0, std::cos(q[0]), 0.0); }
  static V4 dw(int j, const VectorCRef& q) {
    V4 d = V4::Zero();
    if (j == 0) d[2] = -std::sin(q[0]);
    return d;
  }

  // M_k(q)
  static M4 basis(int k, const VectorCRef& q) {
    switch (k) {
      case 0:
        return M4::Identity();
      case 1:
        return u(q) * u(q).transpose() + 0.1 * M4::Identity();
      case 2: {
        V4 d(1.0 + std::sin(q[1]) * std::sin(q[1]), 1.0, 1.0 + 0.5 * std::cos(q[0]), 1.0);
        return d.asDiagonal();
      }
      default:
        return w(q) * w(q).transpose();
    }
  }
  // dM_k / dq_j
  static M4 basisDerivative(int k, int j, const VectorCRef& q) {
    switch (k) {
      case 0:
        return M4::Zero();
      case 1:
        return du(j, q) * u(q).transpose() + u(q) * du(j, q).transpose();
      case 2: {
        V4 d = V4::Zero();
        if (j == 1) d[0] = 2.0 * std::sin(q[1]) * std::cos(q[1]);
        if (j == 0) d[2] = -0.5 * std::sin(q[0]);
        return d.asDiagonal();
      }
      default:
        return dw(j, q) * w(q).transpose() + w(q) * dw(j, q).transpose();
    }
  }
  // C_k(q, qd)_ij = sum_m c_ijm qd_m, c_ijm = (dM_ij/dq_m + dM_im/dq_j - dM_jm/dq_i) / 2
  static M4 coriolisBasis(int k, const VectorCRef& q, const VectorCRef& qd) {
    std::array<M4, 4> dM;
    for (int j = 0; j < 4; ++j) dM[j] = basisDerivative(k, j, q);
    M4 C = M4::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int m = 0; m < 4; ++m)
          C(i, j) += 0.5 * (dM[m](i, j) + dM[j](i, m) - dM[i](j, m)) * qd[m];
    return C;
  }
  static V4 gravityBasis(int k, const VectorCRef& q) {
    if (k == 0) return 9.81 * V4(0.3 * std::cos(q[0]), 0.0, 0.0, 0.2 * std::sin(q[3]));
    if (k == 2) return V4(0.0, 0.5 * std::cos(q[1]), 0.0, 0.0);
    return V4::Zero();
  }

  Vector theta_;
};

class ToyChainConstraint final : public HolonomicConstraint {
 public:
  // Offsets so that q_on lies on the constraint.
  explicit ToyChainConstraint(const Vector& q_on) : c_(2) { c_ << raw1(q_on), raw2(q_on); }

  int nq() const override { return 4; }
  int dim() const override { return 2; }
  std::unique_ptr<ConstraintData> createData() const override {
    return std::make_unique<ConstraintData>();
  }
  void phi(const VectorCRef& q, ConstraintData&, VectorRef phi) const override {
    phi[0] = raw1(q) - c_[0];
    phi[1] = raw2(q) - c_[1];
  }
  void jacobian(const VectorCRef& q, ConstraintData&, MatrixRef J) const override {
    const double c12 = std::cos(q[0] + q[1]), c34 = std::cos(q[2] + q[3]);
    J.setZero();
    J(0, 0) = std::cos(q[0]) + 0.8 * c12;
    J(0, 1) = 0.8 * c12;
    J(0, 3) = 0.3;
    J(1, 2) = 1.0 + 0.5 * c34;
    J(1, 3) = 0.5 * c34;
  }
  void jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData&,
              VectorRef out) const override {
    const double s12 = std::sin(q[0] + q[1]), s34 = std::sin(q[2] + q[3]);
    const double w12 = qd[0] + qd[1], w34 = qd[2] + qd[3];
    out[0] = -std::sin(q[0]) * qd[0] * qd[0] - 0.8 * s12 * w12 * w12;
    out[1] = -0.5 * s34 * w34 * w34;
  }

 private:
  static double raw1(const VectorCRef& q) {
    return std::sin(q[0]) + 0.8 * std::sin(q[0] + q[1]) + 0.3 * q[3];
  }
  static double raw2(const VectorCRef& q) { return q[2] + 0.5 * std::sin(q[2] + q[3]); }
  Vector c_;
};

// A random state (q, qd) on a constraint: q by Gauss-Newton projection of a random point near q_c,
// qd the orthogonal projection of a random velocity onto ker J. Seeded by the caller's engine.
inline void randomConstrainedState(const HolonomicConstraint& c, const Vector& q_c, double spread,
                                   double speed, std::mt19937& rng, Vector& q, Vector& qd) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  ManifoldProjector pr(c);
  q = q_c;
  for (int i = 0; i < q.size(); ++i) q[i] += spread * U(rng);
  pr.projectConfiguration(q);
  qd = Vector(q.size());
  for (int i = 0; i < q.size(); ++i) qd[i] = speed * U(rng);
  pr.projectVelocity(q, qd);
}

}  // namespace apfc::test
