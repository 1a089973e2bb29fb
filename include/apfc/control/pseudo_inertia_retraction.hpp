// The natural law's sampled step on one link's pseudo-inertia by the second-order retraction of
// the log-det (affine-invariant) geometry (controller.natural.step: retraction; Jeuris,
// Vandebril and Vandereycken 2012, "A survey and comparison of contemporary algorithms for
// computing the matrix geometric mean", ETNA 39; Absil, Mahony and Sepulchre 2008, "Optimization
// Algorithms on Matrix Manifolds", ch. 4), the cheaper alternative to the exponential map of
// pseudo_inertia_step.hpp along the same held rate J_dot:
//   J+ = J + h J_dot + (h^2 / 2) J_dot J^-1 J_dot = J / 2 + K J^-1 K / 2,   K = J + h J_dot
// (K J^-1 K = J + 2 h J_dot + h^2 J_dot J^-1 J_dot).
//
// Positive definite at any h, for any symmetric J_dot: with J = L L^T and W = K L^-T,
// K J^-1 K = W W^T >= 0, so J+ >= J / 2 > 0 (Loewner order); computed as (J + W W^T) / 2, a sum of
// a positive definite and a Gram matrix. In L's frame, A = h L^-1 J_dot L^-T,
//   J+ = L (I + A + A^2 / 2) L^T,   the exponential map's J+ = L exp(A) L^T,
// so the two agree to O(h^3) (the remainder L (A^3 / 6 + ...) L^T), and every eigenvalue a of A
// becomes 1 + a + a^2 / 2 >= 1 / 2 in place of e^a.
//
// The exponential's guards become: (trust region) no step lowers J by more than a half,
// J+ >= J / 2, where the exponential's clip allows e^-10; growth 1 + a + a^2 / 2 <= e^10 while
// |a| <= 208, which holds when h |L^-1|_F^2 |J_dot|_1 <= 208 (|a| <= |A|_2); beyond that bound the
// exponential's eigen route with its clip (pseudoInertiaStepByEigen, symmetrised), so no step
// grows J by more than the exponential's e^10. (conditioning floor) J+^-1 <= 2 J^-1, so
// kappa_2(J+) <= 2 |J+|_1 |L^-1|_F^2; when that bound exceeds 1e10, kappa_1(J+) = |J+|_1
// |J+^-1|_1 (>= kappa_2), and only when that does too the eigenvalues of J+ are raised to 1e-10
// times its largest (an eigen-solve of J+, as the exponential's floor). Symmetric output. No
// allocation, no exceptions.
#pragma once

#include <Eigen/Core>

namespace apfc {

// J+ of J (symmetric, 4 x 4), J_dot (symmetric) and h >= 0; false (Jp untouched) when J is not
// positive definite or J_dot is not finite.
bool pseudoInertiaRetraction(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                             Eigen::Matrix4d& Jp) noexcept;

}  // namespace apfc
