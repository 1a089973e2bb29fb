// The sampled step of the natural law (natural_adaptation_law.hpp) on one link's pseudo-inertia:
// the exponential map of the log-det metric along a held rate J_dot,
//   J+ = L exp(A) L^T,   A = h L^-1 J_dot L^-T (symmetrised),   J = L L^T (Cholesky),
// with the law's two guards: the eigenvalues of A clipped to [-10, 10] (trust region) and the
// eigenvalues of J+ kept above 1e-10 times its largest (conditioning floor).
//
// pseudoInertiaStep() is the per-sample route. When |A|_1 <= 10 no eigenvalue of A reaches the
// clip (|lambda| <= |A|_1), and exp(A) is the Taylor polynomial after scaling and squaring (degree
// chosen for a remainder below the double's rounding), evaluated by Paterson-Stockmeyer (about
// 2 sqrt(m) 4 x 4 products for degree m). The floor is skipped when kappa_2(J+) is at most
// 1 / 1e-10: first through the bound kappa_2(J+) <= |J+|_1 |L^-1|_F^2 exp(|A|_1) (J+^-1 =
// L^-T exp(-A) L^-1), else through kappa_1(J+) = |J+|_1 |J+^-1|_1 >= kappa_2. Otherwise, and
// always in pseudoInertiaStepByEigen() (the route before the Taylor one, kept as the benchmark's
// baseline with bench/pseudo_inertia_step_previous.hpp), A and J+ go through symmetric
// eigen-solves. All give J+ to rounding (tests/arm/pseudo_inertia_step.cpp). No allocation, no
// exceptions.
#pragma once

#include <Eigen/Core>

namespace apfc {

// J+ of J (symmetric, 4 x 4), J_dot (symmetric) and h >= 0; false (Jp untouched) when J is not
// positive definite or J_dot is not finite.
bool pseudoInertiaStep(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                       Eigen::Matrix4d& Jp) noexcept;
// The same step through eigen-solves of A and J+ (the route before the Taylor one); lambda_min
// (if not null) gets the smallest eigenvalue of J+ after the floor.
bool pseudoInertiaStepByEigen(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h,
                              Eigen::Matrix4d& Jp, double* lambda_min = nullptr) noexcept;

// exp(A) of a symmetric 4 x 4 A with |A|_1 finite: Taylor polynomial of A / 2^s, |A / 2^s|_1 <=
// 1/4, its degree the first whose next term is below 2^-54 (Paterson-Stockmeyer), then s
// squarings.
Eigen::Matrix4d expSymmetric4(const Eigen::Matrix4d& A) noexcept;

}  // namespace apfc
