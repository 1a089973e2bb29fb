// The reference routes of regressor.hpp: one body's dense force regressor A (6 x 10) and the
// blockwise joint-torque regressor built from it, which the tests compare the one-pass kernel of
// regressor.cpp with (and bench_rbd times beside it).
#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/regressor.hpp"  // IWYU pragma: associated

namespace apfc::rbd {

namespace {

// L(x) (3 x 6) with I x = L(x) [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]^T for symmetric I.
Eigen::Matrix<double, 3, 6> inertiaProductMap(const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 6> L;
  L << x(0), x(1), x(2), 0.0, 0.0, 0.0,  //
      0.0, x(0), 0.0, x(1), x(2), 0.0,   //
      0.0, 0.0, x(0), 0.0, x(1), x(2);
  return L;
}

}  // namespace

Eigen::Matrix<double, 6, 10> bodyForceRegressor(const Motion& a, const Motion& v, const Motion& w) {
  // f = I a + (v x* I w + w x* I v) / 2 with I = (m, h, I_O), a = (alpha, a_v), v = (omega, v_l),
  // w = (omega_w, v_w); the mass terms of the moment cancel (v_l x v_w + v_w x v_l = 0):
  //   n = I_O alpha + h x a_v + (omega x I_O omega_w + omega_w x I_O omega
  //       + omega x (h x v_w) + omega_w x (h x v_l) + v_l x (omega_w x h) + v_w x (omega x h)) / 2
  //   f = m (a_v + (omega x v_w + omega_w x v_l) / 2) + alpha x h
  //       + (omega x (omega_w x h) + omega_w x (omega x h)) / 2
  Eigen::Matrix<double, 6, 10> A;
  const Eigen::Matrix3d S_om = skew(v.w);
  const Eigen::Matrix3d S_omw = skew(w.w);
  // mass column
  A.block<3, 1>(0, 0).setZero();
  A.block<3, 1>(3, 0) = a.v + 0.5 * (v.w.cross(w.v) + w.w.cross(v.v));
  // first-moment columns: with [a]x[b]x - [b]x[a]x = [a x b]x the moment part is
  // -[a_v]x + [v_l x omega_w + v_w x omega]x / 2
  A.block<3, 3>(0, 1) = 0.5 * skew(v.v.cross(w.w) + w.v.cross(v.w)) - skew(a.v);
  A.block<3, 3>(3, 1).noalias() = 0.5 * (S_om * S_omw + S_omw * S_om);
  A.block<3, 3>(3, 1) += skew(a.w);
  // rotational-inertia columns: I_O alpha + (omega x I_O omega_w + omega_w x I_O omega) / 2
  A.block<3, 6>(0, 4) = inertiaProductMap(a.w);
  A.block<3, 6>(0, 4).noalias() += 0.5 * (S_om * inertiaProductMap(w.w));
  A.block<3, 6>(0, 4).noalias() += 0.5 * (S_omw * inertiaProductMap(v.w));
  A.block<3, 6>(3, 4).setZero();
  return A;
}

void jointTorqueRegressorBlockwise(const Chain& model, ChainData& data, const VectorCRef& q,
                                   const VectorCRef& qd, const VectorCRef& qr_d,
                                   const VectorCRef& qr_dd, const Eigen::Vector3d& gravity,
                                   MatrixRef Y) {
  const int n = model.nq();
  assert(qd.size() == n && qr_d.size() == n && qr_dd.size() == n);
  assert(Y.rows() == n && Y.cols() == 10 * n);
  updateJointPlacements(model, data, q);
  updateSubspacesInBodies(model, data);
  Y.setZero();

  // forward pass of the Slotine-Li recursion (as in slotineLiRnea), then the blocks of body i
  Motion v_parent;
  Motion w_parent;
  Motion a_parent;
  a_parent.v = -gravity;
  Vector6 s;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = data.X[ui];
    const Motion& S = model.kinematics(i).S;
    const Motion vJ = S * qd(i);
    const Motion wJ = S * qr_d(i);
    Motion& v = data.v[ui];
    Motion& w = data.w[ui];
    Motion& a = data.a[ui];
    v = toChild(X, v_parent) + vJ;
    w = toChild(X, w_parent) + wJ;
    a = toChild(X, a_parent) + S * qr_dd(i) + (cross(v, wJ) + cross(w, vJ)) * 0.5;
    v_parent = v;
    w_parent = w;
    a_parent = a;

    const Eigen::Matrix<double, 6, 10> A = bodyForceRegressor(a, v, w);
    const std::size_t row = ui * static_cast<std::size_t>(n);
    for (int k = 0; k <= i; ++k) {
      const Motion& Sk = data.Sx[row + static_cast<std::size_t>(k)];
      s.head<3>() = Sk.w;
      s.tail<3>() = Sk.v;
      Y.block<1, 10>(k, 10 * i).noalias() = s.transpose() * A;
    }
  }
}

}  // namespace apfc::rbd
