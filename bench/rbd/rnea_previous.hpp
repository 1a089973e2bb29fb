// The RNEA as it was before its specialisation by joint type (rnea.cpp): one generic pass on
// Motion / Force pairs, the body inertia rebuilt from pi each call. Kept here as the baseline that
// bench_rbd times beside apfc::rbd::rnea and KDL (../shared/STYLE.md, item 11).
#pragma once

#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd::bench {

inline void rneaPrevious(const Chain& model, ChainData& data, const VectorCRef& pi,
                         const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qdd,
                         const Eigen::Vector3d& gravity, VectorRef tau) {
  const int n = model.nq();
  updateJointPlacements(model, data, q);
  // forward pass: velocities and accelerations outward, the base accelerating at -gravity
  Motion v_parent;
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
    a = toChild(X, a_parent) + S * qdd(i) + cross(v, vJ);
    data.f[ui] = I * a + crossStar(v, I * v);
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

}  // namespace apfc::rbd::bench
