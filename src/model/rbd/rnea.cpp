#include "apfc/model/rbd/rnea.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

namespace {

// The Slotine-Li pass on the generic Motion / Force operations: the velocity-product terms in the
// symmetric (Christoffel) form of rnea.hpp in qd and qr_d.
void slotineLiPass(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                   const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                   const Eigen::Vector3d& gravity, VectorRef tau) {
  const int n = model.nq();
  assert(pi.size() == 10 * n && q.size() == n && qd.size() == n && qr_d.size() == n &&
         qr_dd.size() == n && tau.size() == n);
  updateJointPlacements(model, data, q);

  // forward pass: velocities and accelerations outward, the base accelerating at -gravity
  Motion v_parent;
  Motion w_parent;
  Motion a_parent;
  a_parent.v = -gravity;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = data.X[ui];
    const Motion& S = model.kinematics(i).S;
    const Motion vJ = S * qd(i);
    Motion& v = data.v[ui];
    Motion& a = data.a[ui];
    v = toChild(X, v_parent) + vJ;
    const Inertia& I = data.inertia[ui] = inertiaFromParameters(pi.segment<10>(10 * i));
    const Motion wJ = S * qr_d(i);
    Motion& w = data.w[ui];
    w = toChild(X, w_parent) + wJ;
    a = toChild(X, a_parent) + S * qr_dd(i) + (cross(v, wJ) + cross(w, vJ)) * 0.5;
    data.f[ui] = I * a + (crossStar(v, I * w) + crossStar(w, I * v)) * 0.5;
    w_parent = w;
    v_parent = v;
    a_parent = a;
  }

  // backward pass: project each body's accumulated force on its joint, pass it to the parent
  for (int i = n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    tau(i) = dot(model.kinematics(i).S, data.f[ui]);
    if (i > 0) data.f[ui - 1] = data.f[ui - 1] + toParent(data.X[ui], data.f[ui]);
  }
}

// I_O x for the symmetric rotational inertia stored as [Ixx, Ixy, Ixz, Iyy, Iyz, Izz] at p.
inline Eigen::Vector3d symmetricTimes(const double* p, const Eigen::Vector3d& x) {
  return {p[0] * x(0) + p[1] * x(1) + p[2] * x(2), p[1] * x(0) + p[3] * x(1) + p[4] * x(2),
          p[2] * x(0) + p[4] * x(1) + p[5] * x(2)};
}

}  // namespace

void rnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
          const VectorCRef& qd, const VectorCRef& qdd, const Eigen::Vector3d& gravity,
          VectorRef tau) {
  const int n = model.nq();
  assert(pi.size() == 10 * n && q.size() == n && qd.size() == n && qdd.size() == n &&
         tau.size() == n);
  updateJointPlacements(model, data, q);

  // forward pass (Featherstone 2008, Table 5.1) on 3-vectors, the joint's motion subspace used
  // through its type: revolute S = (axis, 0), prismatic S = (0, axis)
  Eigen::Vector3d w_p = Eigen::Vector3d::Zero();   // parent's angular velocity
  Eigen::Vector3d v_p = Eigen::Vector3d::Zero();   // parent's linear velocity (origin)
  Eigen::Vector3d al_p = Eigen::Vector3d::Zero();  // parent's angular acceleration
  Eigen::Vector3d a_p = -gravity;                  // parent's linear acceleration (origin)
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = data.X[ui];
    const JointKinematics& k = model.kinematics(i);
    // the parent's motion in body i: w = R^T w_p, v = R^T (v_p + w_p x p)
    Eigen::Vector3d w, v, al, a;
    w.noalias() = X.R.transpose() * w_p;
    v.noalias() = X.R.transpose() * (v_p + w_p.cross(X.p));
    al.noalias() = X.R.transpose() * al_p;
    a.noalias() = X.R.transpose() * (a_p + al_p.cross(X.p));
    // plus the joint's own: v += S qd, a += S qdd + v x S qd
    if (k.type == JointType::Revolute) {
      const Eigen::Vector3d wJ = k.S.w * qd(i);
      w += wJ;
      al += k.S.w * qdd(i) + w.cross(wJ);
      a += v.cross(wJ);
    } else {
      const Eigen::Vector3d vJ = k.S.v * qd(i);
      v += vJ;
      a += k.S.v * qdd(i) + w.cross(vJ);
    }
    // f = I a + v x* (I v), I = (m, h, I_O) read from pi
    const double* p = pi.data() + 10 * i;
    const double m = p[0];
    const Eigen::Vector3d h(p[1], p[2], p[3]);
    const Eigen::Vector3d Iv_n = symmetricTimes(p + 4, w) + h.cross(v);
    const Eigen::Vector3d Iv_f = m * v + w.cross(h);
    Force& f = data.f[ui];
    f.n = symmetricTimes(p + 4, al) + h.cross(a) + w.cross(Iv_n) + v.cross(Iv_f);
    f.f = m * a + al.cross(h) + w.cross(Iv_f);
    data.v[ui] = {w, v};
    data.a[ui] = {al, a};
    data.inertia[ui].m = m;
    data.inertia[ui].h = h;
    data.inertia[ui].I << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
    w_p = w;
    v_p = v;
    al_p = al;
    a_p = a;
  }

  // backward pass: project each body's accumulated force on its joint, pass it to the parent
  for (int i = n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const JointKinematics& k = model.kinematics(i);
    const Force& f = data.f[ui];
    tau(i) = k.type == JointType::Revolute ? k.S.w.dot(f.n) : k.S.v.dot(f.f);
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

void nonLinearEffects(const Chain& model, ChainData& data, const VectorCRef& pi,
                      const VectorCRef& q, const VectorCRef& qd, const Eigen::Vector3d& gravity,
                      VectorRef h) {
  rnea(model, data, pi, q, qd, data.zero, gravity, h);
}

void generalizedGravity(const Chain& model, ChainData& data, const VectorCRef& pi,
                        const VectorCRef& q, const Eigen::Vector3d& gravity, VectorRef G) {
  rnea(model, data, pi, q, data.zero, data.zero, gravity, G);
}

void slotineLiRnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                   const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                   const Eigen::Vector3d& gravity, VectorRef tau) {
  slotineLiPass(model, data, pi, q, qd, qr_d, qr_dd, gravity, tau);
}

}  // namespace apfc::rbd
