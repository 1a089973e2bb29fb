#include "apfc/model/rbd/momentum_regressor.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "apfc/model/rbd/kinematics.hpp"
#include "independent_rows.hpp"

namespace apfc::rbd {

namespace {

// Rows (joints) whose carried axes and rates one sweep keeps on the stack; a longer chain is swept
// in blocks of this many rows.
constexpr int kRowBlock = 32;

// The axes s_ik = X_{i<-k} S_k and rates t_ik = X_{i<-k} (v_k x S_k) of the rows k of one block,
// carried body by body: component j of the angular part of row k at sw[j][k], and so on.
struct CarriedRows {
  double sw[3][kRowBlock];
  double sv[3][kRowBlock];
  double tw[3][kRowBlock];
  double tv[3][kRowBlock];
};

// A body's motion m = (w, v) as six numbers, the operand of s^T B(m).
struct BodyMotion {
  explicit BodyMotion(const Motion& m)
      : w0(m.w(0)), w1(m.w(1)), w2(m.w(2)), v0(m.v(0)), v1(m.v(1)), v2(m.v(2)) {}
  double w0, w1, w2, v0, v1, v2;
};

// s^T B(m) (10) for the axis s = (u, sv) and the motion m, with I = (mass, h = m c, I_O) about the
// body origin: I m = (I_O m_w + h x m_v; mass m_v - h x m_w), so per [mass, h, I_O entries]:
//   [sv . m_v,  m_v x u + sv x m_w,  u^T L(m_w)].
APFC_IN_SWEEP void bodyRow(double u0, double u1, double u2, double s0, double s1, double s2,
                           const BodyMotion& m, double* y) {
  y[0] = s0 * m.v0 + s1 * m.v1 + s2 * m.v2;
  y[1] = (m.v1 * u2 - m.v2 * u1) + (s1 * m.w2 - s2 * m.w1);
  y[2] = (m.v2 * u0 - m.v0 * u2) + (s2 * m.w0 - s0 * m.w2);
  y[3] = (m.v0 * u1 - m.v1 * u0) + (s0 * m.w1 - s1 * m.w0);
  y[4] = u0 * m.w0;
  y[5] = u0 * m.w1 + u1 * m.w0;
  y[6] = u0 * m.w2 + u2 * m.w0;
  y[7] = u1 * m.w1;
  y[8] = u1 * m.w2 + u2 * m.w1;
  y[9] = u2 * m.w2;
}

// One motion (w, v) carried one body further by X (toChild: w' = R^T w, v' = R^T (v + w x p)).
struct Carry {
  explicit Carry(const Pose& X)
      : r00(X.R(0, 0)),
        r01(X.R(0, 1)),
        r02(X.R(0, 2)),
        r10(X.R(1, 0)),
        r11(X.R(1, 1)),
        r12(X.R(1, 2)),
        r20(X.R(2, 0)),
        r21(X.R(2, 1)),
        r22(X.R(2, 2)),
        p0(X.p(0)),
        p1(X.p(1)),
        p2(X.p(2)) {}
  void operator()(double& w0, double& w1, double& w2, double& v0, double& v1, double& v2) const {
    const double a0 = w0, a1 = w1, a2 = w2;
    const double u0 = v0 + (a1 * p2 - a2 * p1);
    const double u1 = v1 + (a2 * p0 - a0 * p2);
    const double u2 = v2 + (a0 * p1 - a1 * p0);
    w0 = r00 * a0 + r10 * a1 + r20 * a2;
    w1 = r01 * a0 + r11 * a1 + r21 * a2;
    w2 = r02 * a0 + r12 * a1 + r22 * a2;
    v0 = r00 * u0 + r10 * u1 + r20 * u2;
    v1 = r01 * u0 + r11 * u1 + r21 * u2;
    v2 = r02 * u0 + r12 * u1 + r22 * u2;
  }
  double r00, r01, r02, r10, r11, r12, r20, r21, r22, p0, p1, p2;
};

// Rows [0, count) of body i's 10 columns of Phi (phi + c ps) and Xi (xi + c xs): the block's rows
// carried into body i by X, then Phi = s^T B(v_i), Xi = s^T B(a_g,i) - t^T B(v_i).
APFC_IN_SWEEP void carryAndContract(const Pose& X, const BodyMotion& v, const BodyMotion& a,
                                    CarriedRows& r, int count, double* phi, std::ptrdiff_t ps,
                                    double* xi, std::ptrdiff_t xs) {
  const Carry carry(X);
  APFC_INDEPENDENT_ROWS
  for (int k = 0; k < count; ++k) {
    double sw0 = r.sw[0][k], sw1 = r.sw[1][k], sw2 = r.sw[2][k];
    double sv0 = r.sv[0][k], sv1 = r.sv[1][k], sv2 = r.sv[2][k];
    double tw0 = r.tw[0][k], tw1 = r.tw[1][k], tw2 = r.tw[2][k];
    double tv0 = r.tv[0][k], tv1 = r.tv[1][k], tv2 = r.tv[2][k];
    carry(sw0, sw1, sw2, sv0, sv1, sv2);
    carry(tw0, tw1, tw2, tv0, tv1, tv2);
    r.sw[0][k] = sw0;
    r.sw[1][k] = sw1;
    r.sw[2][k] = sw2;
    r.sv[0][k] = sv0;
    r.sv[1][k] = sv1;
    r.sv[2][k] = sv2;
    r.tw[0][k] = tw0;
    r.tw[1][k] = tw1;
    r.tw[2][k] = tw2;
    r.tv[0][k] = tv0;
    r.tv[1][k] = tv1;
    r.tv[2][k] = tv2;
    double yp[10], ya[10], yt[10];
    bodyRow(sw0, sw1, sw2, sv0, sv1, sv2, v, yp);
    bodyRow(sw0, sw1, sw2, sv0, sv1, sv2, a, ya);
    bodyRow(tw0, tw1, tw2, tv0, tv1, tv2, v, yt);
    for (int c = 0; c < 10; ++c) {
      phi[c * ps + k] = yp[c];
      xi[c * xs + k] = ya[c] - yt[c];
    }
  }
}

// Rows [k_begin, k_end) of the 10 columns y + c ys: zero (the joints after the body), through a
// volatile zero so that the stores stay stores rather than one memset call per column.
APFC_IN_SWEEP void zeroRows(double* y, std::ptrdiff_t ys, int k_begin, int k_end) {
  static volatile double opaque_zero = 0.0;
  const double zero = opaque_zero;
  APFC_INDEPENDENT_ROWS
  for (int k = k_begin; k < k_end; ++k) {
    for (int c = 0; c < 10; ++c) y[c * ys + k] = zero;
  }
}

// Rows [k0, k0 + kRowBlock) of Phi and Xi, body by body outward from body k0: the axes s and
// rates t of the block's joints before i carried into body i and contracted in one sweep over the
// rows, then joint i's own row (s = S_i, t = v_i x S_i); the rows after i of body i's columns are
// zero. In the AVX2 version the sweeps run over four rows per register.
APFC_VECTOR_CLONES void sweepRowBlock(const Chain& model, const ChainData& data, int k0,
                                      CarriedRows& r, MatrixRef Phi, MatrixRef Xi) {
  const int n = model.nq();
  const int k1 = std::min(n, k0 + kRowBlock);
  const std::ptrdiff_t ps = Phi.outerStride(), xs = Xi.outerStride();
  for (int i = k0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const BodyMotion v(data.v[ui]), a(data.a[ui]);
    double* phi = Phi.data() + 10 * i * ps;
    double* xi = Xi.data() + 10 * i * xs;
    carryAndContract(data.X[ui], v, a, r, std::min(i, k1) - k0, phi + k0, ps, xi + k0, xs);
    if (k0 == 0) {
      zeroRows(phi, ps, i + 1, n);
      zeroRows(xi, xs, i + 1, n);
    }
    if (i >= k1) continue;
    const Motion& S = model.kinematics(i).S;
    const Motion t = cross(data.v[ui], S);
    const int j = i - k0;
    for (int c = 0; c < 3; ++c) {
      r.sw[c][j] = S.w(c);
      r.sv[c][j] = S.v(c);
      r.tw[c][j] = t.w(c);
      r.tv[c][j] = t.v(c);
    }
    double yp[10], ya[10], yt[10];
    bodyRow(S.w(0), S.w(1), S.w(2), S.v(0), S.v(1), S.v(2), v, yp);
    bodyRow(S.w(0), S.w(1), S.w(2), S.v(0), S.v(1), S.v(2), a, ya);
    bodyRow(t.w(0), t.w(1), t.w(2), t.v(0), t.v(1), t.v(2), v, yt);
    for (int c = 0; c < 10; ++c) {
      phi[c * ps + i] = yp[c];
      xi[c * xs + i] = ya[c] - yt[c];
    }
  }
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

  CarriedRows r;
  for (int k0 = 0; k0 < n; k0 += kRowBlock) sweepRowBlock(model, data, k0, r, Phi, Xi);
}

}  // namespace apfc::rbd
