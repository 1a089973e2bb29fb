// The retraction step of the natural law (pseudo_inertia_retraction.hpp): positive definite and
// above J / 2 at any step size and for any symmetric rate, symmetric bit for bit, the formula
// J + h J_dot + (h^2 / 2) J_dot J^-1 J_dot to rounding, the exponential map's step to O(h^3)
// (halving h divides the gap by ~8), the growth guard and the conditioning floor.
#include "apfc/control/pseudo_inertia_retraction.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "apfc/control/natural_law_options.hpp"
#include "apfc/control/pseudo_inertia_step.hpp"

namespace apfc {
namespace {

Eigen::Matrix4d randomSymmetric(std::mt19937& rng, double norm) {
  std::normal_distribution<double> nd;
  Eigen::Matrix4d A;
  for (int i = 0; i < 16; ++i) A(i) = nd(rng);
  A = (0.5 * (A + A.transpose())).eval();
  return norm / A.cwiseAbs().colwise().sum().maxCoeff() * A;
}

// J = R diag(ev) R^T, R a random rotation
Eigen::Matrix4d randomSpd(std::mt19937& rng, const Eigen::Vector4d& ev) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(randomSymmetric(rng, 1.0));
  const Eigen::Matrix4d R = eig.eigenvectors();
  return R * ev.asDiagonal() * R.transpose();
}

Eigen::Vector4d eigenvalues(const Eigen::Matrix4d& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

// h |L^-1|_F^2 |J_dot|_1: below 208 the retraction itself runs (no fallback to the exponential)
double rateBound(const Eigen::Matrix4d& J, const Eigen::Matrix4d& Jd, double h) {
  const Eigen::Matrix4d L = J.llt().matrixL();
  return h * L.inverse().squaredNorm() * Jd.cwiseAbs().colwise().sum().maxCoeff();
}

TEST(PseudoInertiaRetraction, PositiveDefiniteAboveHalfOfJAtAnyStep) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-4.0, 0.0);
  int own = 0, total = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::Vector4d ev;
    for (int i = 0; i < 4; ++i) ev(i) = std::pow(10.0, u(rng));
    const Eigen::Matrix4d J = randomSpd(rng, ev);
    // a rate of any sign pattern (indefinite), up to 1e4 times J's scale
    const Eigen::Matrix4d Jd = randomSymmetric(rng, std::pow(10.0, 4.0 * u(rng) + 4.0));
    for (double h : {1e-3, 0.1, 1.0, 10.0, 1e3, 1e6}) {
      Eigen::Matrix4d Jp;
      ASSERT_TRUE(pseudoInertiaRetraction(J, Jd, h, Jp));
      ++total;
      EXPECT_EQ(Jp, Jp.transpose());
      const Eigen::Vector4d e = eigenvalues(Jp);
      EXPECT_GT(e(0), 0.0) << "h " << h;
      EXPECT_GE(e(0), (1e-10 - 1e-13) * e(3));
      if (rateBound(J, Jd, h) <= 208.0) {
        ++own;
        // J+ - J / 2 = K J^-1 K / 2 >= 0 (to rounding of J+'s size)
        EXPECT_GE(eigenvalues(Jp - 0.5 * J)(0), -1e-13 * e(3)) << "h " << h;
        // ... and no eigenvalue grows by more than the exponential's e^10
        EXPECT_LE(e(3), 22026.5 * eigenvalues(J)(3) * 4.0);
      }
    }
  }
  EXPECT_EQ(total, 1800);
  EXPECT_GT(own, 300);          // the retraction itself, not only the fallback
  EXPECT_LT(own, total - 100);  // and the fallback too
}

TEST(PseudoInertiaRetraction, IsTheSecondOrderFormulaToRounding) {
  std::mt19937 rng(22);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix4d J = randomSpd(rng, Eigen::Vector4d(1.0, 0.3, 0.05, 0.01));
    const Eigen::Matrix4d Jd = randomSymmetric(rng, 1.0);
    for (double h : {1e-3, 1e-2, 0.1}) {
      Eigen::Matrix4d Jp;
      ASSERT_TRUE(pseudoInertiaRetraction(J, Jd, h, Jp));
      const Eigen::Matrix4d ref = J + h * Jd + (0.5 * h * h) * Jd * J.inverse() * Jd;
      EXPECT_LT((Jp - ref).norm(), 1e-12 * ref.norm()) << "h " << h;
    }
  }
}

TEST(PseudoInertiaRetraction, AgreesWithTheExponentialToThirdOrder) {
  std::mt19937 rng(23);
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Matrix4d J = randomSpd(rng, Eigen::Vector4d(1.0, 0.5, 0.2, 0.1));
    const Eigen::Matrix4d Jd = randomSymmetric(rng, 1.0);
    double last = 0.0;
    for (double h : {0.04, 0.02, 0.01, 0.005}) {
      Eigen::Matrix4d r, e;
      ASSERT_TRUE(pseudoInertiaRetraction(J, Jd, h, r));
      ASSERT_TRUE(pseudoInertiaStep(J, Jd, h, e));
      const double gap = (r - e).norm();
      if (last > 0.0) {
        // gap = |L (A^3 / 6 + O(h^4)) L^T|: ratio 8 for h -> 0
        EXPECT_GT(last / gap, 7.0) << "h " << h;
        EXPECT_LT(last / gap, 9.0) << "h " << h;
        ++checked;
      }
      last = gap;
    }
  }
  EXPECT_EQ(checked, 150);
}

TEST(PseudoInertiaRetraction, GrowthBeyondTheTrustRegionIsTheExponentialsClippedStep) {
  std::mt19937 rng(24);
  const Eigen::Matrix4d J = randomSpd(rng, Eigen::Vector4d(1.0, 0.5, 0.2, 0.1));
  const Eigen::Matrix4d Jd = randomSymmetric(rng, 1e6);
  ASSERT_GT(rateBound(J, Jd, 1.0), 208.0);
  Eigen::Matrix4d r, e;
  ASSERT_TRUE(pseudoInertiaRetraction(J, Jd, 1.0, r));
  ASSERT_TRUE(pseudoInertiaStepByEigen(J, Jd, 1.0, e));
  EXPECT_EQ(r, (0.5 * (e + e.transpose())).eval());
  EXPECT_EQ(r, r.transpose());
}

TEST(PseudoInertiaRetraction, ConditioningFloorHolds) {
  std::mt19937 rng(25);
  // J with kappa 1e9 and a rate that halves its smallest eigenvalue's direction each step
  Eigen::Matrix4d J = randomSpd(rng, Eigen::Vector4d(1.0, 0.5, 0.2, 1e-9));
  for (int k = 0; k < 60; ++k) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J);
    const Eigen::Vector4d v = eig.eigenvectors().col(0);
    // along v the rate -lambda v v^T: 1 + a + a^2 / 2 = 1/2 at a = -1 (h = 1)
    const Eigen::Matrix4d Jd = -eig.eigenvalues()(0) * v * v.transpose();
    Eigen::Matrix4d Jp;
    ASSERT_TRUE(pseudoInertiaRetraction(J, Jd, 1.0, Jp));
    const Eigen::Vector4d e = eigenvalues(Jp);
    EXPECT_GT(e(0), 0.0);
    EXPECT_GE(e(0), (1e-10 - 1e-13) * e(3)) << "step " << k;
    J = Jp;
  }
}

TEST(PseudoInertiaRetraction, RefusesWhatTheExponentialRefuses) {
  Eigen::Matrix4d Jp = Eigen::Matrix4d::Constant(7.0);
  const Eigen::Matrix4d Jd = Eigen::Matrix4d::Identity();
  EXPECT_FALSE(pseudoInertiaRetraction(-Eigen::Matrix4d::Identity(), Jd, 1e-3, Jp));
  Eigen::Matrix4d bad = Jd;
  bad(1, 2) = bad(2, 1) = std::nan("");
  EXPECT_FALSE(pseudoInertiaRetraction(Eigen::Matrix4d::Identity(), bad, 1e-3, Jp));
  EXPECT_EQ(Jp, Eigen::Matrix4d::Constant(7.0));
  // the key's names select the two steps
  EXPECT_EQ(pseudoInertiaStepFunction(parseNaturalStep("retraction")), &pseudoInertiaRetraction);
  EXPECT_EQ(pseudoInertiaStepFunction(parseNaturalStep("exponential")), &pseudoInertiaStep);
  EXPECT_THROW(parseNaturalStep("euler"), std::invalid_argument);
}

}  // namespace
}  // namespace apfc
