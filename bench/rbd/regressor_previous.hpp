// The one-pass regressor as it was before the base-frame contraction (regressor.cpp): the axes of
// the joints before body i carried into body i as a structure of arrays (one motion transform per
// joint-body pair) and contracted with body i's 33 non-zero force-regressor entries in body
// coordinates. Kept here as the baseline that bench_rbd times beside
// apfc::rbd::jointTorqueRegressor (../shared/STYLE.md, item 11).
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "../../src/model/rbd/independent_rows.hpp"
#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd::bench {

namespace previous {

// Rows (joints) whose carried axes one sweep of the kernel keeps in its structure-of-arrays
// workspace on the stack; a longer chain is swept in blocks of this many rows, the bodies' force
// blocks formed again for each block.
constexpr int kRowBlock = 32;

// The non-zero entries of a body's force regressor A (bodyForceRegressor), rows (n; f): the force
// rows of the mass and first-moment columns and the moment rows of the first-moment and
// rotational-inertia columns (the moment rows of the mass column and the force rows of the
// inertia columns vanish); 33 numbers.
struct ForceBlocks {
  double f_m[3];     // force per unit mass
  double n_h[3];     // moment per first mass moment h: that 3 x 3 block is [n_h]x
  double f_h[3][3];  // force per first mass moment, f_h[r][c] the force row r of column h_c
  double n_I[3][6];  // moment per rotational-inertia entry [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]
};

// A's blocks at the body's acceleration a = (alpha, a_v), velocity v = (omega, v_l) and
// reference velocity w = (omega_w, v_w), body frame (the blocks of bodyForceRegressor):
//   f_m = a_v + (omega x v_w + omega_w x v_l) / 2,  n_h = (v_l x omega_w + v_w x omega) / 2 - a_v
//   f_h = sym(omega omega_w^T) - (omega . omega_w) 1 + [alpha]x
//   n_I = L(alpha) + ([omega]x L(omega_w) + [omega_w]x L(omega)) / 2
// The velocity products of the last two are the six numbers d_r = omega_r omega_w,r and
// p_rc = (omega_r omega_w,c + omega_c omega_w,r) / 2: the two 3 x 6 maps summed entry by entry.
inline void formForceBlocks(const Motion& a, const Motion& v, const Motion& w, ForceBlocks& A) {
  const Eigen::Vector3d& om = v.w;
  const Eigen::Vector3d& ow = w.w;
  const Eigen::Vector3d& al = a.w;
  const Eigen::Vector3d f_m = a.v + 0.5 * (om.cross(w.v) + ow.cross(v.v));
  const Eigen::Vector3d n_h = 0.5 * (v.v.cross(ow) + w.v.cross(om)) - a.v;
  for (int r = 0; r < 3; ++r) {
    A.f_m[r] = f_m(r);
    A.n_h[r] = n_h(r);
  }
  const double d0 = om(0) * ow(0), d1 = om(1) * ow(1), d2 = om(2) * ow(2);
  const double p01 = 0.5 * (om(0) * ow(1) + om(1) * ow(0));
  const double p02 = 0.5 * (om(0) * ow(2) + om(2) * ow(0));
  const double p12 = 0.5 * (om(1) * ow(2) + om(2) * ow(1));
  const double dot = d0 + d1 + d2;
  A.f_h[0][0] = d0 - dot;
  A.f_h[0][1] = p01 - al(2);
  A.f_h[0][2] = p02 + al(1);
  A.f_h[1][0] = p01 + al(2);
  A.f_h[1][1] = d1 - dot;
  A.f_h[1][2] = p12 - al(0);
  A.f_h[2][0] = p02 - al(1);
  A.f_h[2][1] = p12 + al(0);
  A.f_h[2][2] = d2 - dot;
  const double row0[6] = {al(0), al(1) - p02, al(2) + p01, -p12, d1 - d2, p12};
  const double row1[6] = {p02, al(0) + p12, d2 - d0, al(1), al(2) - p01, -p02};
  const double row2[6] = {-p01, d0 - d1, al(0) - p12, p01, al(1) + p02, al(2)};
  for (int c = 0; c < 6; ++c) {
    A.n_I[0][c] = row0[c];
    A.n_I[1][c] = row1[c];
    A.n_I[2][c] = row2[c];
  }
}

// The axes X_{i<-k} S_k of the joints k of one row block, carried body by body: component j of
// the angular part of row k at w[j][k], of the linear part at v[j][k].
struct CarriedAxes {
  double w[3][kRowBlock];
  double v[3][kRowBlock];
};

// Rows [0, count) of s carried one body further by X (toChild: w' = R^T w, v' = R^T (v + w x p)),
// copied to sx[0, count) (data.Sx) and contracted with the body's blocks A into rows [0, count) of
// its 10 columns y + c ys (c = 0..9): y = s^T A, A's zeros left out, s_w^T [n_h]x = (s_w x n_h)^T.
// Each row is independent of the others, so the loop runs over the rows in vector registers.
inline void carryAndContract(const Pose& X, const ForceBlocks& A, CarriedAxes& s, int count,
                             Motion* sx, double* y, std::ptrdiff_t ys) {
  const Eigen::Matrix3d& R = X.R;
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
  const double r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double p0 = X.p(0), p1 = X.p(1), p2 = X.p(2);
  double* w0 = s.w[0];
  double* w1 = s.w[1];
  double* w2 = s.w[2];
  double* v0 = s.v[0];
  double* v1 = s.v[1];
  double* v2 = s.v[2];
  double* y_m = y;
  double* y_h0 = y + ys;
  double* y_h1 = y + 2 * ys;
  double* y_h2 = y + 3 * ys;
  double* y_I0 = y + 4 * ys;
  double* y_I1 = y + 5 * ys;
  double* y_I2 = y + 6 * ys;
  double* y_I3 = y + 7 * ys;
  double* y_I4 = y + 8 * ys;
  double* y_I5 = y + 9 * ys;
  const auto& fh = A.f_h;
  const auto& nI = A.n_I;
  APFC_INDEPENDENT_ROWS
  for (int k = 0; k < count; ++k) {
    const double a0 = w0[k], a1 = w1[k], a2 = w2[k];
    const double u0 = v0[k] + a1 * p2 - a2 * p1;
    const double u1 = v1[k] + a2 * p0 - a0 * p2;
    const double u2 = v2[k] + a0 * p1 - a1 * p0;
    const double sw0 = r00 * a0 + r10 * a1 + r20 * a2;
    const double sw1 = r01 * a0 + r11 * a1 + r21 * a2;
    const double sw2 = r02 * a0 + r12 * a1 + r22 * a2;
    const double sv0 = r00 * u0 + r10 * u1 + r20 * u2;
    const double sv1 = r01 * u0 + r11 * u1 + r21 * u2;
    const double sv2 = r02 * u0 + r12 * u1 + r22 * u2;
    w0[k] = sw0;
    w1[k] = sw1;
    w2[k] = sw2;
    v0[k] = sv0;
    v1[k] = sv1;
    v2[k] = sv2;
    y_m[k] = sv0 * A.f_m[0] + sv1 * A.f_m[1] + sv2 * A.f_m[2];
    y_h0[k] = sw1 * A.n_h[2] - sw2 * A.n_h[1] + sv0 * fh[0][0] + sv1 * fh[1][0] + sv2 * fh[2][0];
    y_h1[k] = sw2 * A.n_h[0] - sw0 * A.n_h[2] + sv0 * fh[0][1] + sv1 * fh[1][1] + sv2 * fh[2][1];
    y_h2[k] = sw0 * A.n_h[1] - sw1 * A.n_h[0] + sv0 * fh[0][2] + sv1 * fh[1][2] + sv2 * fh[2][2];
    y_I0[k] = sw0 * nI[0][0] + sw1 * nI[1][0] + sw2 * nI[2][0];
    y_I1[k] = sw0 * nI[0][1] + sw1 * nI[1][1] + sw2 * nI[2][1];
    y_I2[k] = sw0 * nI[0][2] + sw1 * nI[1][2] + sw2 * nI[2][2];
    y_I3[k] = sw0 * nI[0][3] + sw1 * nI[1][3] + sw2 * nI[2][3];
    y_I4[k] = sw0 * nI[0][4] + sw1 * nI[1][4] + sw2 * nI[2][4];
    y_I5[k] = sw0 * nI[0][5] + sw1 * nI[1][5] + sw2 * nI[2][5];
  }
  for (int k = 0; k < count; ++k) {
    sx[k].w = Eigen::Vector3d(w0[k], w1[k], w2[k]);
    sx[k].v = Eigen::Vector3d(v0[k], v1[k], v2[k]);
  }
}

// A revolute joint about a coordinate axis, a = sign e_j (most arms: every iiwa joint turns
// about its z): j in 0..2, or -1 for any other axis.
struct CoordinateAxis {
  explicit CoordinateAxis(const Eigen::Vector3d& a) {
    for (int c = 0; c < 3; ++c) {
      if ((a(c) == 1.0 || a(c) == -1.0) && a((c + 1) % 3) == 0.0 && a((c + 2) % 3) == 0.0) {
        j = c;
        sign = a(c);
      }
    }
  }
  int j = -1;
  double sign = 1.0;
};

// Joint i's own row of its body's columns, S_i^T A_i, through the joint type: revolute S = (a, 0)
// loads the moment rows only, prismatic S = (0, a) the force rows only.
inline void contractOwnAxis(const JointKinematics& k, const ForceBlocks& A, double* y,
                            std::ptrdiff_t ys) {
  const CoordinateAxis e(k.S.w);
  if (k.type == JointType::Revolute && e.j >= 0) {
    // a = sign e_j: a x n_h = sign (.., -n_h,j+2 at j+1, n_h,j+1 at j+2), a^T n_I = sign n_I row j
    const int j1 = (e.j + 1) % 3, j2 = (e.j + 2) % 3;
    double* y_h = y + ys;
    y[0] = 0.0;
    y_h[e.j * ys] = 0.0;
    y_h[j1 * ys] = -e.sign * A.n_h[j2];
    y_h[j2 * ys] = e.sign * A.n_h[j1];
    for (int c = 0; c < 6; ++c) y[(4 + c) * ys] = e.sign * A.n_I[e.j][c];
  } else if (k.type == JointType::Revolute) {
    const Eigen::Vector3d& a = k.S.w;
    y[0] = 0.0;
    y[ys] = a(1) * A.n_h[2] - a(2) * A.n_h[1];
    y[2 * ys] = a(2) * A.n_h[0] - a(0) * A.n_h[2];
    y[3 * ys] = a(0) * A.n_h[1] - a(1) * A.n_h[0];
    for (int c = 0; c < 6; ++c) {
      y[(4 + c) * ys] = a(0) * A.n_I[0][c] + a(1) * A.n_I[1][c] + a(2) * A.n_I[2][c];
    }
  } else {
    const Eigen::Vector3d& a = k.S.v;
    y[0] = a(0) * A.f_m[0] + a(1) * A.f_m[1] + a(2) * A.f_m[2];
    for (int c = 0; c < 3; ++c) {
      y[(1 + c) * ys] = a(0) * A.f_h[0][c] + a(1) * A.f_h[1][c] + a(2) * A.f_h[2][c];
    }
    for (int c = 0; c < 6; ++c) y[(4 + c) * ys] = 0.0;
  }
}

// Rows [k_begin, k_end) of the 10 columns y + c ys: zero (the joints after the body). The zero is
// read through a volatile, which keeps the compiler from turning the stores into one memset call
// per column: for the few rows of a chain the calls cost several times the stores themselves.
inline void zeroRows(double* y, std::ptrdiff_t ys, int k_begin, int k_end) {
  static volatile double opaque_zero = 0.0;
  const double zero = opaque_zero;
  APFC_INDEPENDENT_ROWS
  for (int k = k_begin; k < k_end; ++k) {
    for (int c = 0; c < 10; ++c) y[c * ys + k] = zero;
  }
}

// Outward pass of the two-velocity recursion (slotineLiRnea) on 3-vectors, the joint's subspace
// used through its type as in rnea(): data.v, data.w, data.a of every body.
inline void twoVelocityPass(const Chain& model, ChainData& data, const VectorCRef& qd,
                            const VectorCRef& qr_d, const VectorCRef& qr_dd,
                            const Eigen::Vector3d& gravity) {
  // the parent's (omega, v_l), (omega_w, v_w), (alpha, a_v), kept in locals (stores into data
  // would make the compiler reload the poses after each)
  Eigen::Vector3d om_p = Eigen::Vector3d::Zero(), v_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d ow_p = Eigen::Vector3d::Zero(), vw_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d al_p = Eigen::Vector3d::Zero(), a_p = -gravity;
  for (int i = 0; i < model.nq(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = data.X[ui];
    const JointKinematics& k = model.kinematics(i);
    // the parent's motions in body i (toChild): w = R^T w_p, v = R^T (v_p + w_p x p)
    Eigen::Vector3d om, v, ow, vw, al, a;
    om.noalias() = X.R.transpose() * om_p;
    v.noalias() = X.R.transpose() * (v_p + om_p.cross(X.p));
    ow.noalias() = X.R.transpose() * ow_p;
    vw.noalias() = X.R.transpose() * (vw_p + ow_p.cross(X.p));
    al.noalias() = X.R.transpose() * al_p;
    a.noalias() = X.R.transpose() * (a_p + al_p.cross(X.p));
    // plus the joint's own: v += S qd, w += S qr_d, a += S qr_dd + (v x S qr_d + w x S qd) / 2
    if (k.type == JointType::Revolute) {
      const Eigen::Vector3d vJ = k.S.w * qd(i);
      const Eigen::Vector3d wJ = k.S.w * qr_d(i);
      om += vJ;
      ow += wJ;
      al += k.S.w * qr_dd(i) + 0.5 * (om.cross(wJ) + ow.cross(vJ));
      a += 0.5 * (v.cross(wJ) + vw.cross(vJ));
    } else {
      const Eigen::Vector3d vJ = k.S.v * qd(i);
      const Eigen::Vector3d wJ = k.S.v * qr_d(i);
      v += vJ;
      vw += wJ;
      a += k.S.v * qr_dd(i) + 0.5 * (om.cross(wJ) + ow.cross(vJ));
    }
    data.v[ui] = {om, v};
    data.w[ui] = {ow, vw};
    data.a[ui] = {al, a};
    om_p = om;
    v_p = v;
    ow_p = ow;
    vw_p = vw;
    al_p = al;
    a_p = a;
  }
}

}  // namespace previous

inline void jointTorqueRegressorPrevious(const Chain& model, ChainData& data, const VectorCRef& q,
                                         const VectorCRef& qd, const VectorCRef& qr_d,
                                         const VectorCRef& qr_dd, const Eigen::Vector3d& gravity,
                                         MatrixRef Y) {
  const int n = model.nq();
  assert(qd.size() == n && qr_d.size() == n && qr_dd.size() == n);
  assert(Y.rows() == n && Y.cols() == 10 * n);
  updateJointPlacements(model, data, q);
  previous::twoVelocityPass(model, data, qd, qr_d, qr_dd, gravity);
  // this route keeps its carried axes in data.Sx: the cache's Sx (chain_kinematics.hpp) is stale
  data.kin->Sx_valid = false;

  // body by body outward: A_i's blocks formed once, the axes of the joints before i carried into
  // body i and contracted with them in one sweep over the rows, then joint i's own row; the rows
  // after i of body i's columns are zero
  const std::ptrdiff_t ys = Y.outerStride();
  previous::CarriedAxes s;
  previous::ForceBlocks A;
  for (int k0 = 0; k0 < n; k0 += previous::kRowBlock) {
    const int k1 = std::min(n, k0 + previous::kRowBlock);
    for (int i = k0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      previous::formForceBlocks(data.a[ui], data.v[ui], data.w[ui], A);
      double* y = Y.data() + 10 * i * ys;
      Motion* sx = &data.Sx[ui * static_cast<std::size_t>(n)];
      previous::carryAndContract(data.X[ui], A, s, std::min(i, k1) - k0, sx + k0, y + k0, ys);
      if (k0 == 0) previous::zeroRows(y, ys, i + 1, n);
      if (i >= k1) continue;
      const JointKinematics& k = model.kinematics(i);
      const int r = i - k0;
      for (int j = 0; j < 3; ++j) {
        s.w[j][r] = k.S.w(j);
        s.v[j][r] = k.S.v(j);
      }
      sx[i] = k.S;
      previous::contractOwnAxis(k, A, y + i, ys);
    }
  }
}

}  // namespace apfc::rbd::bench
