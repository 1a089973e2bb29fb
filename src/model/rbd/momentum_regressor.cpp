#include "apfc/model/rbd/momentum_regressor.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

namespace {

// The row s^T B(m) (1 x 10) of the force I m of one body for the axis s and the motion m, with
// I = (mass, h = m c, I_O) about the body origin: I m = (I_O m_w + h x m_v; mass m_v - h x m_w),
// so per [mass, h, I_O entries]: [s_v . m_v, m_v x s_w + s_v x m_w, s_w^T L(m_w)].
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

}  // namespace

void momentumRegressors(const Chain& model, ChainData& data, const VectorCRef& q,
                        const VectorCRef& qd, const Eigen::Vector3d& gravity, MatrixRef Phi,
                        MatrixRef Xi) {
  const int n = model.nq();
  assert(q.size() == n && qd.size() == n);
  assert(Phi.rows() == n && Phi.cols() == 10 * n && Xi.rows() == n && Xi.cols() == 10 * n);
  updateJointPlacements(model, data, q);

  // bodies' velocities v_i and gravity accelerations a_g,i, body coordinates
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

  // row k: joint k's axis s and its rate t = v_k x S_k carried outward through bodies i >= k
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
      bodyRow(s, data.v[ui], phi, ps);
      bodyRow(s, data.a[ui], xi, xs);
      bodyRow(t, data.v[ui], xi_t, 1);
      for (int c = 0; c < 10; ++c) xi[c * xs] -= xi_t[c];
    }
  }
}

}  // namespace apfc::rbd
