// Recursive Newton-Euler inverse dynamics of a serial Chain for given inertial parameters
// (Featherstone 2008, sec. 5.3, Table 5.1; Luh, Walker and Paul 1980), and its Slotine-Li form.
//
//   tau = M(q) qdd + C(q, qd) qd + G(q)
//
// Every function takes the full parameter vector pi (10 n, order and frames in chain.hpp), so the
// same chain evaluates the true dynamics (chain.inertialParameters()) or any estimate; nothing
// requires pi to be physically consistent. gravity (3) is the gravitational acceleration in the
// base frame, e.g. (0, 0, -9.81) m/s^2; it enters as a fictitious base acceleration -gravity.
// O(n), no allocation; fills data.X, data.v, data.a, data.f, data.inertia. rnea(), and through it
// nonLinearEffects() and generalizedGravity(), runs a pass specialised on the joint type (revolute
// / prismatic subspace); slotineLiRnea() the generic one.
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Inverse dynamics tau (n) = M qdd + C qd + G at q, qd, qdd (n).
void rnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
          const VectorCRef& qd, const VectorCRef& qdd, const Eigen::Vector3d& gravity,
          VectorRef tau);

// Bias h (n) = C(q, qd) qd + G(q): RNEA with qdd = 0.
void nonLinearEffects(const Chain& model, ChainData& data, const VectorCRef& pi,
                      const VectorCRef& q, const VectorCRef& qd, const Eigen::Vector3d& gravity,
                      VectorRef h);

// Gravity torque G (n) at q: RNEA with qd = qdd = 0.
void generalizedGravity(const Chain& model, ChainData& data, const VectorCRef& pi,
                        const VectorCRef& q, const Eigen::Vector3d& gravity, VectorRef G);

// Slotine-Li modified RNEA (Slotine and Li 1987; Niemeyer and Slotine 1991):
//   tau (n) = M(q) qr_dd + C(q, qd) qr_d + G(q)
// with the reference velocity qr_d and acceleration qr_dd (n) in place of qd and qdd, and C the
// Christoffel-consistent Coriolis matrix of coriolis.hpp. Body i carries the velocity v_i = J_i qd,
// the reference velocity w_i = J_i qr_d and the acceleration
//   a_i = X_i a_{i-1} + S_i qr_dd,i + (v_i x S_i qr_d,i + w_i x S_i qd_i) / 2    (a_0 = -gravity)
// and exerts f_i = I_i a_i + (v_i x* I_i w_i + w_i x* I_i v_i) / 2; tau_i = S_i . (sum of f
// beyond). Every velocity product is symmetrised in (qd, qr_d), which makes C(q, x) y = C(q, y) x,
// i.e. C is the Christoffel-symbol matrix. With qr_d = qd, qr_dd = qdd it equals rnea().
void slotineLiRnea(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                   const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                   const Eigen::Vector3d& gravity, VectorRef tau);

}  // namespace apfc::rbd
