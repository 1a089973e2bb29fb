#include "apfc/model/rbd/slotine_li_products.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

namespace {

// The blocks of body i's force regressor A (bodyForceRegressor; regressor.cpp forms the same
// ones) at its acceleration a = (alpha, a_v), velocity v = (omega, v_l) and reference velocity
// w = (omega_w, v_w), rows (n; f):
//   f_m = a_v + (omega x v_w + omega_w x v_l) / 2     (force per unit mass)
//   n_h = (v_l x omega_w + v_w x omega) / 2 - a_v     (moment per first moment h: [n_h]x h)
//   f_h = sym(omega omega_w^T) - (omega . omega_w) 1 + [alpha]x   (force per h)
//   n_I = L(alpha) + ([omega]x L(omega_w) + [omega_w]x L(omega)) / 2   (moment per I entry)
// the other blocks zero.
struct Blocks {
  Eigen::Vector3d f_m, n_h;
  double f_h[3][3];
  double n_I[3][6];
};

inline void formBlocks(const Eigen::Vector3d& om, const Eigen::Vector3d& v,
                       const Eigen::Vector3d& ow, const Eigen::Vector3d& vw,
                       const Eigen::Vector3d& al, const Eigen::Vector3d& a, Blocks& A) {
  A.f_m = a + 0.5 * (om.cross(vw) + ow.cross(v));
  A.n_h = 0.5 * (v.cross(ow) + vw.cross(om)) - a;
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

// y (10) = A^T u for the motion u = (u_w, u_v): y_m = u_v . f_m, y_h = u_w x n_h + f_h^T u_v,
// y_I = n_I^T u_w (the contraction of regressor.cpp's sweep, one row)
inline void contract(const Blocks& A, const Eigen::Vector3d& uw, const Eigen::Vector3d& uv,
                     double* y) {
  y[0] = uv.dot(A.f_m);
  const Eigen::Vector3d c = uw.cross(A.n_h);
  for (int k = 0; k < 3; ++k)
    y[1 + k] = c(k) + uv(0) * A.f_h[0][k] + uv(1) * A.f_h[1][k] + uv(2) * A.f_h[2][k];
  for (int k = 0; k < 6; ++k)
    y[4 + k] = uw(0) * A.n_I[0][k] + uw(1) * A.n_I[1][k] + uw(2) * A.n_I[2][k];
}

// f = A pi_body (pi_body = [m, h, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]): f_f = m f_m + f_h h,
// f_n = n_h x h + n_I I
inline void bodyForce(const Blocks& A, const double* p, Force& f) {
  const Eigen::Vector3d h(p[1], p[2], p[3]);
  f.n = A.n_h.cross(h);
  for (int r = 0; r < 3; ++r) {
    f.f(r) = p[0] * A.f_m(r) + A.f_h[r][0] * h(0) + A.f_h[r][1] * h(1) + A.f_h[r][2] * h(2);
    f.n(r) += A.n_I[r][0] * p[4] + A.n_I[r][1] * p[5] + A.n_I[r][2] * p[6] + A.n_I[r][3] * p[7] +
              A.n_I[r][4] * p[8] + A.n_I[r][5] * p[9];
  }
}

// A revolute joint about a coordinate axis, S = (sign e_j, 0) (every iiwa joint turns about its
// z): j in 0..2, or -1 for any other axis or a prismatic joint.
struct CoordinateAxis {
  explicit CoordinateAxis(const JointKinematics& k) {
    if (k.type != JointType::Revolute) return;
    const Eigen::Vector3d& a = k.S.w;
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

}  // namespace

void slotineLiProducts(const Chain& model, ChainData& data, const VectorCRef& pi,
                       const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                       const VectorCRef& qr_dd, const VectorCRef& s, const Eigen::Vector3d& gravity,
                       VectorRef Ypi, VectorRef Yts) {
  const int n = model.nq();
  assert(pi.size() == 10 * n && q.size() == n && qd.size() == n && qr_d.size() == n &&
         qr_dd.size() == n && s.size() == n && Ypi.size() == n && Yts.size() == 10 * n);
  updateJointPlacements(model, data, q);

  // outward: the two-velocity pass of slotineLiRnea (rnea.hpp) on 3-vectors, the joint's
  // subspace used through its type (and its coordinate axis), and u_i = X_i u_{i-1} + S_i s_i; per body A_i's blocks, the
  // force A_i pi_i and the entries A_i^T u_i. The parent's motions in locals.
  Eigen::Vector3d om_p = Eigen::Vector3d::Zero(), v_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d ow_p = Eigen::Vector3d::Zero(), vw_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d al_p = Eigen::Vector3d::Zero(), a_p = -gravity;
  Eigen::Vector3d uw_p = Eigen::Vector3d::Zero(), uv_p = Eigen::Vector3d::Zero();
  Blocks A;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = data.X[ui];
    const JointKinematics& k = model.kinematics(i);
    // the parent's motions in body i (toChild): w = R^T w_p, v = R^T (v_p + w_p x p)
    Eigen::Vector3d om, v, ow, vw, al, a, uw, uv;
    om.noalias() = X.R.transpose() * om_p;
    v.noalias() = X.R.transpose() * (v_p + om_p.cross(X.p));
    ow.noalias() = X.R.transpose() * ow_p;
    vw.noalias() = X.R.transpose() * (vw_p + ow_p.cross(X.p));
    al.noalias() = X.R.transpose() * al_p;
    a.noalias() = X.R.transpose() * (a_p + al_p.cross(X.p));
    uw.noalias() = X.R.transpose() * uw_p;
    uv.noalias() = X.R.transpose() * (uv_p + uw_p.cross(X.p));
    // plus the joint's own: v += S qd, w += S qr_d, a += S qr_dd + (v x S qr_d + w x S qd) / 2,
    // u += S s
    const CoordinateAxis e(k);
    if (e.j >= 0) {
      // S = (sign e_j, 0): the same sums with the axis's zeros left out; x x e_j has
      // x_{j+2} at j+1 and -x_{j+1} at j+2
      const int j = e.j, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double c = e.sign * qd(i), cr = e.sign * qr_d(i);
      om(j) += c;
      ow(j) += cr;
      al(j) += e.sign * qr_dd(i);
      al(j1) += 0.5 * (om(j2) * cr + ow(j2) * c);
      al(j2) -= 0.5 * (om(j1) * cr + ow(j1) * c);
      a(j1) += 0.5 * (v(j2) * cr + vw(j2) * c);
      a(j2) -= 0.5 * (v(j1) * cr + vw(j1) * c);
      uw(j) += e.sign * s(i);
    } else if (k.type == JointType::Revolute) {
      const Eigen::Vector3d vJ = k.S.w * qd(i);
      const Eigen::Vector3d wJ = k.S.w * qr_d(i);
      om += vJ;
      ow += wJ;
      al += k.S.w * qr_dd(i) + 0.5 * (om.cross(wJ) + ow.cross(vJ));
      a += 0.5 * (v.cross(wJ) + vw.cross(vJ));
      uw += k.S.w * s(i);
    } else {
      const Eigen::Vector3d vJ = k.S.v * qd(i);
      const Eigen::Vector3d wJ = k.S.v * qr_d(i);
      v += vJ;
      vw += wJ;
      a += k.S.v * qr_dd(i) + 0.5 * (om.cross(wJ) + ow.cross(vJ));
      uv += k.S.v * s(i);
    }
    formBlocks(om, v, ow, vw, al, a, A);
    bodyForce(A, pi.data() + 10 * i, data.f[ui]);
    contract(A, uw, uv, Yts.data() + 10 * i);
    om_p = om;
    v_p = v;
    ow_p = ow;
    vw_p = vw;
    al_p = al;
    a_p = a;
    uw_p = uw;
    uv_p = uv;
  }

  // inward: project each body's accumulated force on its joint, pass it to the parent (RNEA)
  for (int i = n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const JointKinematics& k = model.kinematics(i);
    const Force& f = data.f[ui];
    Ypi(i) = k.type == JointType::Revolute ? k.S.w.dot(f.n) : k.S.v.dot(f.f);
    if (i > 0) {
      const Pose& X = data.X[ui];
      Force& fp = data.f[ui - 1];
      const Eigen::Vector3d Rf = X.R * f.f;
      fp.f += Rf;
      fp.n.noalias() += X.R * f.n;
      fp.n += X.p.cross(Rf);
    }
  }
}

}  // namespace apfc::rbd
