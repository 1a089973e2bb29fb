// The two products of the Slotine-Li joint-torque regressor (regressor.hpp) without forming it
// (Niemeyer and Slotine 1991, "Performance in adaptive manipulator control", IJRR 10(2): the
// two-velocity Newton-Euler form of Y theta; Wang, Wensing et al.'s recursive Slotine-Li law):
//
//   Y(q, qd, qr_d, qr_dd) pi   (n)     and     Y^T s   (10 n)
//
// with pi the full parameter vector (chain.hpp) and s (n) any joint vector (the gradient law's
// xb2, eq. 31). Both ride on the outward two-velocity pass of slotineLiRnea() (rnea.hpp): body i's
// velocity v_i, reference velocity w_i and acceleration a_i give its force regressor
// A_i = A(a_i, v_i, w_i) (6 x 10, bodyForceRegressor), whose non-zero blocks are formed once.
//  - Y pi: body i's force f_i = A_i pi_i (its inertia from pi), then the inward pass
//    tau_k = S_k . (f_k + sum of the children's forces carried back), as in RNEA.
//  - Y^T s: the (k, i) block of Y is (X_{i<-k} S_k)^T A_i for k <= i (zero for k > i), so body
//    i's 10 entries are A_i^T u_i with u_i = sum_{k <= i} X_{i<-k} S_k s_k, the motion carried
//    outward with the velocities: u_i = X_i u_{i-1} + S_i s_i (u_{-1} = 0).
// O(n) against the regressor's O(n^2) and the two O(n l) products; equal to them to rounding
// (the sums run in another order). No allocation; fills data.X and data.f (the bodies' forces).
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Ypi (n) = Y(q, qd, qr_d, qr_dd) pi and Yts (10 n) = Y^T s at q, qd, qr_d, qr_dd, s (n), pi
// (10 n), gravity (3) in the base frame.
void slotineLiProducts(const Chain& model, ChainData& data, const VectorCRef& pi,
                       const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                       const VectorCRef& qr_dd, const VectorCRef& s, const Eigen::Vector3d& gravity,
                       VectorRef Ypi, VectorRef Yts);

}  // namespace apfc::rbd
