// Slotine-Li joint-torque regressor of a serial Chain, linear in the inertial parameters
// (Slotine and Li 1987; Atkeson, An and Hollerbach 1986; Khalil and Dombre 2002, ch. 9):
//
//   Y(q, qd, qr_d, qr_dd) pi = M(q) qr_dd + C(q, qd) qr_d + G(q)                  (n)
//
// with pi the full parameter vector (10 n; per body [m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy,
// Iyz, Izz], inertia about the body frame origin, body axes; chain.hpp) and C the
// Christoffel-consistent matrix of coriolis.hpp. Body i's force of the Slotine-Li recursion
// (rnea.hpp) is linear in its parameters, f_i = A_i pi_i with A_i (6 x 10) from (a_i, v_i, w_i);
// joint k <= i sees it through its axis carried into body i, so the (k, i) block of Y is
// (X_{i<-k} S_k)^T A_i and blocks below the diagonal vanish.
//
// Optional joint friction adds 2 columns per joint, ordered [fv_1, fc_1, ..., fv_n, fc_n]:
//   tau_f,k = fv_k qr_d,k + fc_k sign(qd_k)
// (viscous on the reference velocity like every velocity-linear term, Coulomb on the measured
// velocity, sign(0) = 0), so that with qr_d = qd, qr_dd = qdd each row is the whole joint torque.
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Inertial regressor Y (n x 10 n) at q, qd, qr_d, qr_dd (n), gravity (3) in the base frame.
// The outward pass of the two-velocity recursion (Niemeyer and Slotine 1991; Atkeson, An and
// Hollerbach 1986) gives body i's (v_i, w_i, a_i) and from them the 33 non-zero entries of A_i;
// the axes X_{i<-k} S_k of the joints before i, kept as a structure of arrays (one array per
// component, on the stack, in blocks of 32 joints), are carried one body further and contracted
// with A_i in one sweep over the rows k, so the (k, i) blocks of body i are formed together in
// vector registers (four rows at once where the processor has AVX2, chosen at load time); joint
// i's own row takes its axis's sparsity (a revolute joint about a coordinate axis picks one row of
// A_i). O(n^2), no allocation; fills data.X, data.v, data.w, data.a, not data.Sx (the carried
// axes stay in the workspace) (src/model/rbd/regressor.cpp; the reference route in
// regressor_blockwise.cpp).
void jointTorqueRegressor(const Chain& model, ChainData& data, const VectorCRef& q,
                          const VectorCRef& qd, const VectorCRef& qr_d, const VectorCRef& qr_dd,
                          const Eigen::Vector3d& gravity, MatrixRef Y);

// The same Y by the previous blockwise route: the forward pass, then updateSubspacesInBodies() and
// each block as a dense (1 x 6) (6 x 10) product with the full A_i. Kept as the reference the
// tests compare jointTorqueRegressor() with and as the baseline of bench_rbd; equal to rounding.
void jointTorqueRegressorBlockwise(const Chain& model, ChainData& data, const VectorCRef& q,
                                   const VectorCRef& qd, const VectorCRef& qr_d,
                                   const VectorCRef& qr_dd, const Eigen::Vector3d& gravity,
                                   MatrixRef Y);

// Friction regressor Yf (n x 2 n): Yf(k, 2k) = qr_d,k, Yf(k, 2k + 1) = sign(qd_k), zero elsewhere.
void frictionRegressor(const VectorCRef& qd, const VectorCRef& qr_d, MatrixRef Yf);

// Regressor A (6 x 10) of one body's force in the symmetrised Slotine-Li recursion,
//   f = I a + (v x* (I w) + w x* (I v)) / 2 = A(a, v, w) pi_body,
// a (acceleration), v (velocity), w (reference velocity), all in the body frame; rows (n; f).
Eigen::Matrix<double, 6, 10> bodyForceRegressor(const Motion& a, const Motion& v, const Motion& w);

// Names of the 10 n (+ 2 n with friction) parameters: m1, mcx1, mcy1, mcz1, Ixx1, Ixy1, Ixz1, Iyy1,
// Iyz1, Izz1, m2, ..., then fv1, fc1, ... (1-based joint numbers). Allocates.
std::vector<std::string> regressorParameterNames(int n, bool friction);

}  // namespace apfc::rbd
