#include "apfc/model/rbd/pseudo_inertia.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace apfc::rbd {

Eigen::Matrix4d pseudoInertia(const Vector10& pi) {
  Eigen::Matrix3d I;
  I << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  Eigen::Matrix4d J;
  // Sigma = tr(I_O) / 2 - I_O; h; m (Wensing et al. 2018, eq. 8)
  J.topLeftCorner<3, 3>() = 0.5 * I.trace() * Eigen::Matrix3d::Identity() - I;
  J.topRightCorner<3, 1>() = pi.segment<3>(1);
  J.bottomLeftCorner<1, 3>() = pi.segment<3>(1).transpose();
  J(3, 3) = pi(0);
  return J;
}

Vector10 parametersFromPseudoInertia(const Eigen::Matrix4d& J) {
  Eigen::Matrix3d Sigma = J.topLeftCorner<3, 3>().triangularView<Eigen::Upper>();
  Sigma.triangularView<Eigen::StrictlyLower>() = Sigma.transpose();
  // I_O = tr(Sigma) - Sigma
  const Eigen::Matrix3d I = Sigma.trace() * Eigen::Matrix3d::Identity() - Sigma;
  Vector10 pi;
  pi << J(3, 3), J(0, 3), J(1, 3), J(2, 3), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

double pseudoInertiaMinEigenvalue(const Vector10& pi) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(pseudoInertia(pi),
                                                           Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

bool isPhysicallyConsistent(const Vector10& pi, double tolerance) {
  const Eigen::Matrix4d J = pseudoInertia(pi);
  if (!J.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0) > tolerance * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
}

Eigen::Matrix4d pseudoInertiaDual(const Vector10& g) {
  // G = [[Gs, g_h / 2], [g_h^T / 2, g_m]] gives tr(G J) = tr(Gs Sigma) + g_h . h + g_m m. With K the
  // symmetric matrix of the inertia entries of g (tr(K I_O) = g_I . [Ixx, .., Izz]) and
  // Sigma = tr(I_O) / 2 - I_O, tr(Gs Sigma) = tr(K I_O) for every I_O requires
  // K = tr(Gs) / 2 - Gs, hence tr(K) = tr(Gs) / 2 and Gs = tr(K) - K.
  Eigen::Matrix3d K;
  K << g(4), 0.5 * g(5), 0.5 * g(6), 0.5 * g(5), g(7), 0.5 * g(8), 0.5 * g(6), 0.5 * g(8), g(9);
  Eigen::Matrix4d G;
  G.topLeftCorner<3, 3>() = K.trace() * Eigen::Matrix3d::Identity() - K;
  G.topRightCorner<3, 1>() = 0.5 * g.segment<3>(1);
  G.bottomLeftCorner<1, 3>() = 0.5 * g.segment<3>(1).transpose();
  G(3, 3) = g(0);
  return G;
}

Eigen::Matrix<double, 10, 10> logDetMetric(const Vector10& pi) {
  const Eigen::Matrix4d Jinv = pseudoInertia(pi).inverse();
  // J^-1 E_a for the images E_a = pseudoInertia(e_a) of the unit vectors, then pairwise traces
  Eigen::Matrix4d JE[10];
  for (int a = 0; a < 10; ++a) JE[a] = Jinv * pseudoInertia(Vector10::Unit(a));
  Eigen::Matrix<double, 10, 10> metric;
  for (int a = 0; a < 10; ++a) {
    for (int b = a; b < 10; ++b) metric(a, b) = metric(b, a) = (JE[a] * JE[b]).trace();
  }
  return metric;
}

}  // namespace apfc::rbd
