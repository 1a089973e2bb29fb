// The sampled step of the natural law (natural_adaptation_law.hpp) on one link's pseudo-inertia:
// the exponential map of the log-det metric along a held rate J_dot,
//   J+ = L exp(A) L^T,   A = h L^-1 J_dot L^-T (symmetrised),   J = L L^T (Cholesky),
// with the law's two guards: the eigenvalues of A clipped to [-10, 10] (trust region) and the
// eigenvalues of J+ kept above 1e-10 times its largest (conditioning floor).
//
// pseudoInertiaStep() is the per-sample route. When |A|_1 <= 10 no eigenvalue of A reaches the
// clip (|lambda| <= |A|_1), and exp(A) is the Taylor polynomial after scaling and squaring (degree
// chosen for a remainder below the double's rounding, a few 4 x 4 products); the floor is skipped
// when kappa_1(J+) = |J+|_1 |J+^-1|_1 <= 1e10, which bounds the 2-norm condition number from
// above, so the floor cannot be active. Otherwise, and always in pseudoInertiaStepByEigen() (the
// previous route, kept as the benchmark's baseline), A and J+ go through symmetric eigen-solves.
// Both give J+ to rounding (tests/arm/pseudo_inertia_step.cpp). No allocation, no exceptions.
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
// 1/4, its degree the first whose next term is below 2^-54, then s squarings.
Eigen::Matrix4d expSymmetric4(const Eigen::Matrix4d& A) noexcept;

}  // namespace apfc
