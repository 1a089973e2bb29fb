// The momentum and bias regressors as they were before the structure-of-arrays kernel
// (momentum_regressor.cpp): each joint's axis s and rate t carried outward as Motion pairs, one
// row at a time, each (row, body) block written across the row. Kept here as the baseline that
// bench_rbd times beside apfc::rbd::momentumRegressors (../shared/STYLE.md, item 11).
#pragma once

#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd::bench {

namespace previous {

// s^T B(m) (1 x 10) for the axis s and the motion m: [s_v . m_v, m_v x s_w + s_v x m_w,
// s_w^T L(m_w)].
inline void bodyRow(const Motion& s, const Motion& m, double* y, std::ptrdiff_t stride) {
  const Eigen::Vector3d h = m.v.cross(s.w) + s.v.cross(m.w);
  const Eigen::Vector3d& x = m.w;
  const Eigen::Vector3d& u = s.w;
  y[0] = s.v.dot(m.v);
  y[stride] = h(0);
  y[2 * stride] = h(1);
  y[3 * stride] = h(2);
  y[4 * stride] = u(0) * x(0);
  y[5 * stride] = u(0) * x(1) + u(1) * x(0);
  y[6 * stride] = u(0) * x(2) + u(2) * x(0);
  y[7 * stride] = u(1) * x(1);
  y[8 * stride] = u(1) * x(2) + u(2) * x(1);
  y[9 * stride] = u(2) * x(2);
}

}  // namespace previous

inline void momentumRegressorsPrevious(const Chain& model, ChainData& data, const VectorCRef& q,
                                       const VectorCRef& qd, const Eigen::Vector3d& gravity,
                                       MatrixRef Phi, MatrixRef Xi) {
  const int n = model.nq();
  updateJointPlacements(model, data, q);
  Motion v_parent;
  Motion a_parent;
  a_parent.v = -gravity;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.v[ui] = toChild(data.X[ui], v_parent) + model.kinematics(i).S * qd(i);
    data.a[ui] = toChild(data.X[ui], a_parent);
    v_parent = data.v[ui];
    a_parent = data.a[ui];
  }
  const std::ptrdiff_t ps = Phi.outerStride(), xs = Xi.outerStride();
  double xi_t[10];
  for (int k = 0; k < n; ++k) {
    const Motion& S = model.kinematics(k).S;
    Motion s = S;
    Motion t = cross(data.v[static_cast<std::size_t>(k)], S);
    for (int c = 0; c < 10 * k; ++c) {
      Phi(k, c) = 0.0;
      Xi(k, c) = 0.0;
    }
    for (int i = k; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (i > k) {
        s = toChild(data.X[ui], s);
        t = toChild(data.X[ui], t);
      }
      double* phi = &Phi(k, 10 * i);
      double* xi = &Xi(k, 10 * i);
      previous::bodyRow(s, data.v[ui], phi, ps);
      previous::bodyRow(s, data.a[ui], xi, xs);
      previous::bodyRow(t, data.v[ui], xi_t, 1);
      for (int c = 0; c < 10; ++c) xi[c * xs] -= xi_t[c];
    }
  }
}

}  // namespace apfc::rbd::bench
