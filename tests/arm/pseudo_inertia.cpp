// Pseudo-inertia of the 10 inertial parameters (Wensing, Kim and Slotine 2018): the linear map
// and its inverse, positive definiteness exactly for physically consistent bodies, the dual map
// and the log-det metric.
#include "apfc/model/rbd/pseudo_inertia.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {
namespace {

// A box of mass m and sides a, b, c, centre of mass c0, rotated by R: consistent.
Vector10 boxParameters(double m, const Eigen::Vector3d& sides, const Eigen::Vector3d& c0,
                       const Eigen::Matrix3d& R) {
  Body body;
  body.mass = m;
  body.com = c0;
  const Eigen::Vector3d s2 = sides.cwiseProduct(sides);
  const Eigen::Vector3d d(s2(1) + s2(2), s2(0) + s2(2), s2(0) + s2(1));
  body.inertia = R * (m / 12.0 * d).asDiagonal() * R.transpose();
  return inertialParameters(body);
}

Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(PseudoInertia, RoundTripAndLinearity) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector10 pi;
    for (int k = 0; k < 10; ++k) pi(k) = u(rng);
    EXPECT_LT((parametersFromPseudoInertia(pseudoInertia(pi)) - pi).norm(), 1e-14);
    Vector10 p2;
    for (int k = 0; k < 10; ++k) p2(k) = u(rng);
    EXPECT_LT((pseudoInertia(2.0 * pi - p2) - (2.0 * pseudoInertia(pi) - pseudoInertia(p2))).norm(),
              1e-14);
  }
}

TEST(PseudoInertia, SecondMomentsOfAPointCloud) {
  // J equals sum_k m_k [x_k; 1][x_k; 1]^T of point masses, and the body parameters agree
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  Vector10 pi = Vector10::Zero();
  for (int k = 0; k < 8; ++k) {
    const double m = 0.5 + 0.5 * (u(rng) + 0.3);
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    Eigen::Vector4d xh;
    xh << x, 1.0;
    J += m * xh * xh.transpose();
    Body point;
    point.mass = m;
    point.com = x;
    pi += inertialParameters(point);
  }
  EXPECT_LT((pseudoInertia(pi) - J).norm(), 1e-13 * J.norm());
  EXPECT_TRUE(isPhysicallyConsistent(pi));
}

TEST(PseudoInertia, PositiveDefiniteExactlyWhenConsistent) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.5);
  // boxes anywhere, any orientation: positive definite
  for (int trial = 0; trial < 50; ++trial) {
    const Vector10 pi =
        boxParameters(u(rng) * 10.0, Eigen::Vector3d(u(rng), u(rng), u(rng)),
                      Eigen::Vector3d(u(rng), -u(rng), u(rng)), randomRotation(rng));
    EXPECT_GT(pseudoInertiaMinEigenvalue(pi), 0.0);
    EXPECT_TRUE(isPhysicallyConsistent(pi));
  }
  // a point mass: positive semidefinite of rank 1, singular
  Body point;
  point.mass = 2.0;
  point.com = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Vector10 pp = inertialParameters(point);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(pseudoInertia(pp));
  const double scale = eig.eigenvalues()(3);
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(std::abs(eig.eigenvalues()(0)), 1e-14 * scale);
  EXPECT_LT(std::abs(eig.eigenvalues()(2)), 1e-14 * scale);
  EXPECT_FALSE(isPhysicallyConsistent(pp, 1e-12));
  // a thin plate (zero thickness): singular too
  const Vector10 plate = boxParameters(1.0, Eigen::Vector3d(0.2, 0.3, 0.0), Eigen::Vector3d::Zero(),
                                       Eigen::Matrix3d::Identity());
  EXPECT_LT(std::abs(pseudoInertiaMinEigenvalue(plate)), 1e-15);
  // a negative mass: indefinite
  Vector10 neg = boxParameters(1.0, Eigen::Vector3d(0.2, 0.3, 0.1), Eigen::Vector3d::Zero(),
                               Eigen::Matrix3d::Identity());
  neg *= -1.0;
  neg.segment<6>(4) *= -1.0;  // inertia positive, mass and first moment negative
  EXPECT_LT(pseudoInertiaMinEigenvalue(neg), 0.0);
  EXPECT_FALSE(isPhysicallyConsistent(neg));
  // principal moments 1, 1, 3 (triangle inequality violated, each moment positive): indefinite
  Body bad;
  bad.mass = 1.0;
  bad.inertia = Eigen::Vector3d(1.0, 1.0, 3.0).asDiagonal();
  const Vector10 pb = inertialParameters(bad);
  EXPECT_LT(pseudoInertiaMinEigenvalue(pb), 0.0);
  // ... and 1, 1, 2 is the degenerate boundary (a flat disc-like distribution): singular
  bad.inertia = Eigen::Vector3d(1.0, 1.0, 2.0).asDiagonal();
  EXPECT_NEAR(pseudoInertiaMinEigenvalue(inertialParameters(bad)), 0.0, 1e-15);
}

TEST(PseudoInertia, DualAndMetric) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector10 pi = boxParameters(3.0, Eigen::Vector3d(0.2, 0.1, 0.4),
                                    Eigen::Vector3d(0.05, 0.1, -0.2), randomRotation(rng));
  const Eigen::Matrix4d J = pseudoInertia(pi);
  const Eigen::Matrix4d Jinv = J.inverse();
  for (int trial = 0; trial < 10; ++trial) {
    Vector10 g, a, b;
    for (int k = 0; k < 10; ++k) {
      g(k) = u(rng);
      a(k) = u(rng);
      b(k) = u(rng);
    }
    // tr(G J(a)) = g . a
    EXPECT_NEAR((pseudoInertiaDual(g) * pseudoInertia(a)).trace(), g.dot(a), 1e-13);
    // metric(a, b) = tr(J^-1 A J^-1 B), symmetric positive definite
    const Eigen::Matrix<double, 10, 10> Gm = logDetMetric(pi);
    const double direct = (Jinv * pseudoInertia(a) * Jinv * pseudoInertia(b)).trace();
    EXPECT_NEAR(a.dot(Gm * b), direct, 1e-9 * std::abs(direct) + 1e-9);
    // the natural gradient metric^-1 g is the pi of J G J (the flow of natural_adaptation.hpp)
    const Vector10 ng = Gm.ldlt().solve(g);
    const Vector10 jgj = parametersFromPseudoInertia(J * pseudoInertiaDual(g) * J);
    EXPECT_LT((ng - jgj).norm(), 1e-8 * jgj.norm());
  }
  using Solver10 = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>>;
  EXPECT_GT(Solver10(logDetMetric(pi)).eigenvalues()(0), 0.0);
}

}  // namespace
}  // namespace apfc::rbd
