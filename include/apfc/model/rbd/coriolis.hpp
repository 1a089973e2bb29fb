// Coriolis matrix C(q, qd) of a serial Chain with Mdot - 2C skew-symmetric (paper Property 2):
// the Christoffel-symbol matrix, computed by the symmetrised Slotine-Li Newton-Euler recursion
// (Slotine and Li 1987; Niemeyer and Slotine 1991; spatial form after Featherstone 2008, sec. 5.3).
//
// With J_i the 6 x n Jacobian of body i (columns S_j, j <= i, in inertial coordinates), the RNEA
// velocity terms are c(qd, qd) with the bilinear map
//   c(x, y) = sum_i J_i^T (I_i Jdot_i(x) y + (J_i x) x* I_i J_i y),
//   Jdot_i(x) y = sum_{j <= i} (J_j x) x S_j y_j.
// Every C with C(q, qd) qd = c(qd, qd) is a factorisation; the one symmetric in its two velocity
// arguments, C(q, x) y = (c(x, y) + c(y, x)) / 2, is unique (polarisation) and therefore equals
//   C_ij = sum_k Gamma_ijk qd_k,  Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2,
// for which C + C^T = Mdot, i.e. Mdot - 2C is skew-symmetric (Siciliano et al. 2009, sec. 7.2).
// Being a function of M alone, it adds no parameter combinations beyond those of M and G: the
// regressor of regressor.hpp has the classical base parameters. C qr_d is what slotineLiRnea()
// computes with qr_dd = 0 and no gravity.
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Coriolis matrix C(q, qd; pi) (n x n) at q, qd (n) for parameters pi (10 n, chain.hpp). Column j
// is the symmetrised Slotine-Li recursion with qr_d = e_j, qr_dd = 0 and no gravity: the reference
// velocity w = S_j enters at body j with acceleration (v_j x S_j) / 2 and travels outward, picking
// up (w x S_i qd_i) / 2 at each later joint; the forces f_i = I_i a_i + (v_i x* I_i w + w x* I_i
// v_i) / 2 are summed inward and projected on each joint axis (joints before j through data.Sx).
// O(n^2), no allocation; fills data.X, data.v, data.inertia, data.h, data.Sx, data.f.
void coriolisMatrix(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                    const VectorCRef& qd, MatrixRef C);

}  // namespace apfc::rbd
