// The one-pass regressor as it was before the structure-of-arrays kernel (regressor.cpp): the
// carried axes kept as Motion pairs in data.Sx and each joint-body pair contracted with the
// body's force blocks one row at a time. Kept here as the baseline that bench_rbd times beside
// apfc::rbd::jointTorqueRegressor (../shared/STYLE.md, item 11).
#pragma once

#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd::bench {

namespace previous {

// L(x) (3 x 6) with I x = L(x) [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]^T for symmetric I.
inline Eigen::Matrix<double, 3, 6> inertiaProductMap(const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 6> L;
  L << x(0), x(1), x(2), 0.0, 0.0, 0.0,  //
      0.0, x(0), 0.0, x(1), x(2), 0.0,   //
      0.0, 0.0, x(0), 0.0, x(1), x(2);
  return L;
}

// [w]x L(x) (3 x 6): the moment w x (I x) per rotational-inertia entry, written out column by
// column (w x each sparse column of L(x)) instead of a dense 3 x 3 by 3 x 6 product.
inline Eigen::Matrix<double, 3, 6> crossInertiaProductMap(const Eigen::Vector3d& w,
                                                          const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 6> N;
  N << 0.0, -w(2) * x(0), w(1) * x(0), -w(2) * x(1), w(1) * x(1) - w(2) * x(2), w(1) * x(2),  //
      w(2) * x(0), w(2) * x(1), w(2) * x(2) - w(0) * x(0), 0.0, -w(0) * x(1), -w(0) * x(2),   //
      -w(1) * x(0), w(0) * x(0) - w(1) * x(1), -w(1) * x(2), w(0) * x(1), w(0) * x(2), 0.0;
  return N;
}

// The non-zero blocks of a body's force regressor A (bodyForceRegressor): the moment rows of the
// first-moment and rotational-inertia columns and the force rows of the mass and first-moment
// columns (the moment row of the mass column and the force rows of the inertia columns vanish).
struct BodyForceBlocks {
  BodyForceBlocks(const Motion& a, const Motion& v, const Motion& w) {
    f_m = a.v + 0.5 * (v.w.cross(w.v) + w.w.cross(v.v));
    n_h = 0.5 * (v.v.cross(w.w) + w.v.cross(v.w)) - a.v;
    // ([omega]x [omega_w]x + [omega_w]x [omega]x) / 2 = (omega_w omega^T + omega omega_w^T) / 2
    //   - (omega . omega_w) 1, plus [alpha]x
    f_h.noalias() = 0.5 * (w.w * v.w.transpose() + v.w * w.w.transpose());
    f_h.diagonal().array() -= v.w.dot(w.w);
    f_h += skew(a.w);
    // L(alpha) + ([omega]x L(omega_w) + [omega_w]x L(omega)) / 2
    n_I = inertiaProductMap(a.w) +
          0.5 * (crossInertiaProductMap(v.w, w.w) + crossInertiaProductMap(w.w, v.w));
  }
  Eigen::Vector3d f_m;              // force per unit mass (3)
  Eigen::Vector3d n_h;              // moment per first mass moment h: the 3 x 3 [n_h]x (3)
  Eigen::Matrix3d f_h;              // force per first mass moment h (3 x 3)
  Eigen::Matrix<double, 3, 6> n_I;  // moment per rotational-inertia entry (3 x 6)
};

}  // namespace previous

inline void jointTorqueRegressorPrevious(const Chain& model, ChainData& data, const VectorCRef& q,
                                         const VectorCRef& qd, const VectorCRef& qr_d,
                                         const VectorCRef& qr_dd, const Eigen::Vector3d& gravity,
                                         MatrixRef Y) {
  const int n = model.nq();
  assert(qd.size() == n && qr_d.size() == n && qr_dd.size() == n);
  assert(Y.rows() == n && Y.cols() == 10 * n);
  updateJointPlacements(model, data, q);

  // one outward pass of the two-velocity (Slotine-Li) recursion: body i's velocity v_i,
  // reference velocity w_i and acceleration a_i, the axes of joints 0..i carried into body i, and
  // the row entries S_k^T A_i of every joint k <= i that body i's force loads
  Motion v_parent;
  Motion w_parent;
  Motion a_parent;
  a_parent.v = -gravity;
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

    // the non-zero blocks of A_i (bodyForceRegressor): moment rows of the first-moment and
    // rotational-inertia columns, force rows of the mass and first-moment columns
    const previous::BodyForceBlocks A(a, v, w);

    // joint axes in body i: the parent's carried one body further, then joint i's own
    const std::size_t row = ui * static_cast<std::size_t>(n);
    for (int k = 0; k < i; ++k) {
      data.Sx[row + static_cast<std::size_t>(k)] =
          toChild(X, data.Sx[row - static_cast<std::size_t>(n) + static_cast<std::size_t>(k)]);
    }
    data.Sx[row + ui] = S;

    // Y(k, body i) = S_k^T A_i, with A_i's zero blocks left out (s_w^T [n_h]x = (s_w x n_h)^T);
    // zero for the joints after i
    for (int c = 0; c < 10; ++c) {
      double* col = &Y(0, 10 * i + c);
      for (int k = i + 1; k < n; ++k) col[k] = 0.0;
    }
    for (int k = 0; k <= i; ++k) {
      const Motion& s = data.Sx[row + static_cast<std::size_t>(k)];
      auto y = Y.block<1, 10>(k, 10 * i);
      y(0) = s.v.dot(A.f_m);
      y.segment<3>(1) = s.w.cross(A.n_h).transpose();
      y.segment<3>(1).noalias() += s.v.transpose() * A.f_h;
      y.segment<6>(4).noalias() = s.w.transpose() * A.n_I;
    }
  }
}

}  // namespace apfc::rbd::bench
