#include "apfc/model/rbd/regressor.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "apfc/model/rbd/kinematics.hpp"
#include "independent_rows.hpp"

namespace apfc::rbd {

namespace {

// Rows (joints) whose base-frame axes one sweep of the kernel keeps in its structure-of-arrays
// workspace on the stack; a longer chain is swept in blocks of this many rows, the bodies' force
// columns formed again for each block.
constexpr int kRowBlock = 32;

// A body's force regressor A (bodyForceRegressor) in base coordinates, moments about the base
// origin: f_0 = X_{0<-i}^* A_i pi_i column by column. The force rows of the rotational-inertia
// columns stay zero (the force of those columns is zero in any frame); 42 numbers.
struct BaseForceColumns {
  double n4[3][4];  // moment rows of the columns m, h_x, h_y, h_z
  double f4[3][4];  // force rows of the same columns
  double nI[3][6];  // moment rows of the rotational-inertia columns [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]
};

// A's columns at the body's acceleration a = (alpha, a_v), velocity v = (omega, v_l) and reference
// velocity w = (omega_w, v_w), body frame, first in body coordinates (bodyForceRegressor):
//   force of m:   f_m = a_v + (omega x v_w + omega_w x v_l) / 2              (moment 0)
//   h_c:          moment n_h x e_c, n_h = (v_l x omega_w + v_w x omega) / 2 - a_v,
//                 force f_h e_c, f_h = sym(omega omega_w^T) - (omega . omega_w) 1 + [alpha]x
//   I entry c:    moment n_I e_c, n_I = L(alpha) + ([omega]x L(omega_w) + [omega_w]x L(omega)) / 2
// (the velocity products of the last two are d_r = omega_r omega_w,r and p_rc = (omega_r omega_w,c
// + omega_c omega_w,r) / 2), then carried to the base by the body's pose oX = (R, o): a column
// (n; f) becomes (R n + o x R f; R f), and R (n_h x e_c) = (R n_h) x R e_c.
void formBaseForceColumns(const Motion& a, const Motion& v, const Motion& w, const Pose& oX,
                          BaseForceColumns& F) {
  const Eigen::Vector3d& om = v.w;
  const Eigen::Vector3d& ow = w.w;
  const Eigen::Vector3d& al = a.w;
  const Eigen::Matrix3d& R = oX.R;
  const Eigen::Vector3d& o = oX.p;
  const double d0 = om(0) * ow(0), d1 = om(1) * ow(1), d2 = om(2) * ow(2);
  const double p01 = 0.5 * (om(0) * ow(1) + om(1) * ow(0));
  const double p02 = 0.5 * (om(0) * ow(2) + om(2) * ow(0));
  const double p12 = 0.5 * (om(1) * ow(2) + om(2) * ow(1));
  const double dot = d0 + d1 + d2;
  // the body-frame columns: forces of m, h_x, h_y, h_z and moments of the inertia entries
  Eigen::Matrix<double, 3, 4> f;
  f.col(0) = a.v + 0.5 * (om.cross(w.v) + ow.cross(v.v));
  f.col(1) << d0 - dot, p01 + al(2), p02 - al(1);
  f.col(2) << p01 - al(2), d1 - dot, p12 + al(0);
  f.col(3) << p02 + al(1), p12 - al(0), d2 - dot;
  Eigen::Matrix<double, 3, 6> nI;
  nI << al(0), al(1) - p02, al(2) + p01, -p12, d1 - d2, p12,  //
      p02, al(0) + p12, d2 - d0, al(1), al(2) - p01, -p02,    //
      -p01, d0 - d1, al(0) - p12, p01, al(1) + p02, al(2);
  const Eigen::Vector3d n_h = R * (0.5 * (v.v.cross(ow) + w.v.cross(om)) - a.v);
  // into the base: rotate, then the moment of the force about the base origin
  const Eigen::Matrix<double, 3, 4> fo = R * f;
  const Eigen::Matrix<double, 3, 6> nIo = R * nI;
  Eigen::Matrix<double, 3, 4> no;
  no.col(0) = o.cross(fo.col(0));
  for (int c = 0; c < 3; ++c) no.col(1 + c) = n_h.cross(R.col(c)) + o.cross(fo.col(1 + c));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      F.n4[r][c] = no(r, c);
      F.f4[r][c] = fo(r, c);
    }
    for (int c = 0; c < 6; ++c) F.nI[r][c] = nIo(r, c);
  }
}

// The joints' axes in base coordinates, Plucker about the base origin: joint k's S_k carried to
// the base, X_{0<-k} S_k = (R a_w; R a_v + o x R a_w) with body k's pose (R, o); component j of
// the angular part of row k at w[j][k], of the linear part at v[j][k].
struct BaseAxes {
  double w[3][kRowBlock];
  double v[3][kRowBlock];
};

void setBaseAxis(const Pose& oX, const Motion& S, BaseAxes& s, int r) {
  const Eigen::Vector3d sw = oX.R * S.w;
  const Eigen::Vector3d sv = oX.R * S.v + oX.p.cross(sw);
  for (int j = 0; j < 3; ++j) {
    s.w[j][r] = sw(j);
    s.v[j][r] = sv(j);
  }
}

// Rows [0, count) of body i's 10 columns y + c ys (c = 0..9): y_kc = (X_{0<-k} S_k)^T F_c, the
// pairing of a motion and a force being frame-invariant, (X_{i<-k} S_k)^T A_i = (X_{0<-k}
// S_k)^T X_{0<-i}^* A_i. Each row is independent of the others, so the loop runs over the rows in
// vector registers; nothing is carried from body to body.
void contractRows(const BaseForceColumns& F, const BaseAxes& s, int count, double* y,
                  std::ptrdiff_t ys) {
  const double* w0 = s.w[0];
  const double* w1 = s.w[1];
  const double* w2 = s.w[2];
  const double* v0 = s.v[0];
  const double* v1 = s.v[1];
  const double* v2 = s.v[2];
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
  const auto& n4 = F.n4;
  const auto& f4 = F.f4;
  const auto& nI = F.nI;
  APFC_INDEPENDENT_ROWS
  for (int k = 0; k < count; ++k) {
    const double a0 = w0[k], a1 = w1[k], a2 = w2[k];
    const double c0 = v0[k], c1 = v1[k], c2 = v2[k];
    y_m[k] = a0 * n4[0][0] + a1 * n4[1][0] + a2 * n4[2][0] + c0 * f4[0][0] + c1 * f4[1][0] +
             c2 * f4[2][0];
    y_h0[k] = a0 * n4[0][1] + a1 * n4[1][1] + a2 * n4[2][1] + c0 * f4[0][1] + c1 * f4[1][1] +
              c2 * f4[2][1];
    y_h1[k] = a0 * n4[0][2] + a1 * n4[1][2] + a2 * n4[2][2] + c0 * f4[0][2] + c1 * f4[1][2] +
              c2 * f4[2][2];
    y_h2[k] = a0 * n4[0][3] + a1 * n4[1][3] + a2 * n4[2][3] + c0 * f4[0][3] + c1 * f4[1][3] +
              c2 * f4[2][3];
    y_I0[k] = a0 * nI[0][0] + a1 * nI[1][0] + a2 * nI[2][0];
    y_I1[k] = a0 * nI[0][1] + a1 * nI[1][1] + a2 * nI[2][1];
    y_I2[k] = a0 * nI[0][2] + a1 * nI[1][2] + a2 * nI[2][2];
    y_I3[k] = a0 * nI[0][3] + a1 * nI[1][3] + a2 * nI[2][3];
    y_I4[k] = a0 * nI[0][4] + a1 * nI[1][4] + a2 * nI[2][4];
    y_I5[k] = a0 * nI[0][5] + a1 * nI[1][5] + a2 * nI[2][5];
  }
}

// Rows [k_begin, k_end) of the 10 columns y + c ys: zero (the joints after the body). The zero is
// read through a volatile, which keeps the compiler from turning the stores into one memset call
// per column: for the few rows of a chain the calls cost several times the stores themselves.
void zeroRows(double* y, std::ptrdiff_t ys, int k_begin, int k_end) {
  static volatile double opaque_zero = 0.0;
  const double zero = opaque_zero;
  APFC_INDEPENDENT_ROWS
  for (int k = k_begin; k < k_end; ++k) {
    for (int c = 0; c < 10; ++c) y[c * ys + k] = zero;
  }
}

// Outward pass of the two-velocity recursion (slotineLiRnea) on 3-vectors, the joint's subspace
// used through its type as in rnea(): data.v, data.w, data.a of every body, and the bodies' poses
// in the base, data.oX.
void twoVelocityPass(const Chain& model, ChainData& data, const VectorCRef& qd,
                     const VectorCRef& qr_d, const VectorCRef& qr_dd,
                     const Eigen::Vector3d& gravity) {
  // the parent's (omega, v_l), (omega_w, v_w), (alpha, a_v), kept in locals (stores into data
  // would make the compiler reload the poses after each)
  Eigen::Vector3d om_p = Eigen::Vector3d::Zero(), v_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d ow_p = Eigen::Vector3d::Zero(), vw_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d al_p = Eigen::Vector3d::Zero(), a_p = -gravity;
  Eigen::Matrix3d R_p = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o_p = Eigen::Vector3d::Zero();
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
    // the pose in the base: oX_i = oX_{i-1} X_i
    Pose& oX = data.oX[ui];
    oX.p = o_p;
    oX.p.noalias() += R_p * X.p;
    oX.R.noalias() = R_p * X.R;
    R_p = oX.R;
    o_p = oX.p;
  }
}

}  // namespace

void jointTorqueRegressor(const Chain& model, ChainData& data, const VectorCRef& q,
                          const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                          const Eigen::Vector3d& gravity, MatrixRef Y) {
  const int n = model.nq();
  assert(qd.size() == n && qr_d.size() == n && qr_dd.size() == n);
  assert(Y.rows() == n && Y.cols() == 10 * n);
  updateJointPlacements(model, data, q);
  twoVelocityPass(model, data, qd, qr_d, qr_dd, gravity);

  // per row block: body by body outward, A_i carried to the base once (formBaseForceColumns) and
  // contracted with the base-frame axes of the block's joints k <= i in one sweep over the rows;
  // joint i's axis joins the block's workspace when body i is reached. The rows after i of body
  // i's columns are zero.
  const std::ptrdiff_t ys = Y.outerStride();
  BaseAxes s;
  BaseForceColumns F;
  for (int k0 = 0; k0 < n; k0 += kRowBlock) {
    const int k1 = std::min(n, k0 + kRowBlock);
    for (int i = k0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (i < k1) setBaseAxis(data.oX[ui], model.kinematics(i).S, s, i - k0);
      formBaseForceColumns(data.a[ui], data.v[ui], data.w[ui], data.oX[ui], F);
      double* y = Y.data() + 10 * i * ys;
      contractRows(F, s, std::min(i + 1, k1) - k0, y + k0, ys);
      if (k0 == 0) zeroRows(y, ys, i + 1, n);
    }
  }
}

void frictionRegressor(const VectorCRef& qd, const VectorCRef& qr_d, MatrixRef Yf) {
  const Eigen::Index n = qd.size();
  assert(qr_d.size() == n && Yf.rows() == n && Yf.cols() == 2 * n);
  Yf.setZero();
  for (Eigen::Index k = 0; k < n; ++k) {
    Yf(k, 2 * k) = qr_d(k);
    Yf(k, 2 * k + 1) = static_cast<double>((qd(k) > 0.0) - (qd(k) < 0.0));
  }
}

std::vector<std::string> regressorParameterNames(int n, bool friction) {
  static const char* const kBody[10] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                        "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>((friction ? 12 : 10) * n));
  for (int i = 1; i <= n; ++i) {
    for (const char* p : kBody) names.push_back(p + std::to_string(i));
  }
  if (friction) {
    for (int i = 1; i <= n; ++i) {
      names.push_back("fv" + std::to_string(i));
      names.push_back("fc" + std::to_string(i));
    }
  }
  return names;
}

}  // namespace apfc::rbd
