#include "apfc/model/rbd/rnea.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

namespace {

// One RNEA pass. With kTwoVelocities the velocity-product terms are the symmetric (Christoffel)
// form of rnea.hpp in qd and qr_d; otherwise qr_d is qd and the momentum I v is formed once.
template <bool kTwoVelocities>
void rneaPass(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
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
    if constexpr (kTwoVelocities) {
      const Motion wJ = S * qr_d(i);
      Motion& w = data.w[ui];
      w = toChild(X, w_parent) + wJ;
      a = toChild(X, a_parent) + S * qr_dd(i) + (cross(v, wJ) + cross(w, vJ)) * 0.5;
      data.f[ui] = I * a + (crossStar(v, I * w) + crossStar(w, I * v)) * 0.5;
      w_parent = w;
    } else {
      a = toChild(X, a_parent) + S * qr_dd(i) + cross(v, vJ);
      data.f[ui] = I * a + crossStar(v, I * v);
    }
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

}  // namespace

void rnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
          const VectorCRef& qd, const VectorCRef& qdd, const Eigen::Vector3d& gravity,
          VectorRef tau) {
  rneaPass<false>(model, data, pi, q, qd, qd, qdd, gravity, tau);
}

void nonLinearEffects(const Chain& model, ChainData& data, const VectorCRef& pi,
                      const VectorCRef& q, const VectorCRef& qd, const Eigen::Vector3d& gravity,
                      VectorRef h) {
  rneaPass<false>(model, data, pi, q, qd, qd, data.zero, gravity, h);
}

void generalizedGravity(const Chain& model, ChainData& data, const VectorCRef& pi,
                        const VectorCRef& q, const Eigen::Vector3d& gravity, VectorRef G) {
  rneaPass<false>(model, data, pi, q, data.zero, data.zero, data.zero, gravity, G);
}

void slotineLiRnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                   const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                   const Eigen::Vector3d& gravity, VectorRef tau) {
  rneaPass<true>(model, data, pi, q, qd, qr_d, qr_dd, gravity, tau);
}

}  // namespace apfc::rbd
