// The 4 x 4 pseudo-inertia matrix of a rigid body and physical consistency of its 10 inertial
// parameters (Wensing, Kim and Slotine, "Linear matrix inequalities for physically consistent
// inertial parameter identification: a statistical perspective on the mass distribution",
// IEEE RA-L 3(1), 2018 (arXiv 2017), eq. 6-9).
//
// For a mass density rho(x) in body coordinates, the second moments of the distribution are
//   J = integral [x; 1] [x; 1]^T rho(x) dV = [[Sigma, h], [h^T, m]]                      (4 x 4)
// with m the mass, h = m c the first moment and Sigma = integral x x^T rho dV the second moment,
// related to the rotational inertia about the frame origin I_O (chain.hpp's pi) by
//   Sigma = tr(I_O) / 2 * 1 - I_O,        I_O = tr(Sigma) * 1 - Sigma.
// The parameters pi = [m, h_x, h_y, h_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] (10) map linearly and
// one-to-one to J. They are physically consistent (the moments of a nonnegative density whose
// support is not contained in a plane) exactly when J is positive definite (Wensing et al.,
// Theorem 1). J is positive semidefinite and singular for densities on a plane, a line or a point
// (a point mass has rank 1); a negative mass, or principal moments that violate the triangle
// inequality I_a <= I_b + I_c, make J indefinite. J >= 0 implies m >= 0, the triangle inequality
// and I_C >= 0 about the centre of mass (the conditions urdf_loader.cpp checks).
#pragma once

#include <Eigen/Core>

namespace apfc::rbd {

using Vector10 = Eigen::Matrix<double, 10, 1>;

// J (4 x 4, symmetric) of the 10 inertial parameters pi (order above; inertia about the origin).
Eigen::Matrix4d pseudoInertia(const Vector10& pi);

// pi (10) of a symmetric J (4 x 4); only the upper triangle of J is read. Inverse of
// pseudoInertia().
Vector10 parametersFromPseudoInertia(const Eigen::Matrix4d& J);

// Smallest eigenvalue of pseudoInertia(pi): > 0 consistent, = 0 degenerate (planar, line, point
// mass), < 0 not realisable by any mass distribution. Units of J (kg m^2 on Sigma, kg on m).
double pseudoInertiaMinEigenvalue(const Vector10& pi);

// True when pseudoInertia(pi) is positive definite with smallest eigenvalue above
// tolerance * max(1, |J|) (a relative test; tolerance >= 0).
bool isPhysicallyConsistent(const Vector10& pi, double tolerance = 0.0);

// The symmetric 4 x 4 matrix G with tr(G J) = g . pi for every pi, J = pseudoInertia(pi): the dual
// of the linear map pi -> J, which turns a Euclidean gradient g (10) of a function of pi into the
// gradient with respect to J (used by the natural adaptation law, natural_adaptation.hpp).
Eigen::Matrix4d pseudoInertiaDual(const Vector10& g);

// The Riemannian metric of the log-det divergence at pi, in pi coordinates (10 x 10):
//   g_pi(a, b) = tr(J^-1 A J^-1 B),   A = pseudoInertia(a), B = pseudoInertia(b)
// (the Hessian of -log det J; Lee, Kwon, Park and Wensing 2018, sec. III). Precondition: J > 0.
Eigen::Matrix<double, 10, 10> logDetMetric(const Vector10& pi);

}  // namespace apfc::rbd
