// Regressors of the joint momentum and of the bias G - C^T qd of a serial Chain, linear in the
// inertial parameters pi (10 n, chain.hpp), for the tangent-space prediction of the composite law
// (control/adaptation.hpp):
//
//   Phi(q, qd) pi = p = M(q) qd,       Xi(q, qd) pi = G(q) - C(q, qd)^T qd          (n x 10 n)
//
// so that pdot + Xi pi = tau - J^T lambda (Mdot = C + C^T). Body i's momentum h_i = I_i v_i and its
// gravity load I_i a_g,i (a_g,i = X_{i<-0} (-g)) are linear in pi_i, I_i m = B(m) pi_i; joint k <= i
// sees them through its axis s_ik = X_{i<-k} S_k. C^T qd is the kinetic energy's gradient,
// (C^T qd)_k = dT/dq_k = sum_{i >= k} t_ik^T h_i with t_ik = X_{i<-k} (v_k x S_k): turning joint k
// rotates the bodies beyond it, which changes their inertias and the axes after k (the terms in
// v_i cancel against those of the inertias, leaving v_k x S_k). Hence the (k, i) blocks
//   Phi: s_ik^T B(v_i),     Xi: s_ik^T B(a_g,i) - t_ik^T B(v_i),     zero for i < k.
// One pass for both, O(n^2), no allocation, instead of the n + 2 regressor evaluations of the
// generic route (Y(q, qd, 0, qd) - Y_G, and qd^T (Y(q, qd, e_k, 0) - Y_G) per row).
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Phi and Xi (n x 10 n each) at q, qd (n), gravity (3) in the base frame. Fills data.X, data.v and
// data.a (the bodies' gravity accelerations).
void momentumRegressors(const Chain& model, ChainData& data, const VectorCRef& q,
                        const VectorCRef& qd, const Eigen::Vector3d& gravity, MatrixRef Phi,
                        MatrixRef Xi);

}  // namespace apfc::rbd
