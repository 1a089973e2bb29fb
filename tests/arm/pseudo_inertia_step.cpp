// The natural law's per-link step (pseudo_inertia_step.hpp): the Taylor exponential equals the
// eigen-solve exponential to rounding at every norm up to the trust region, the step equals the
// eigen-solve route (the previous one) to rounding, and both guards (trust region, conditioning
// floor) act as in that route.
#include "apfc/control/pseudo_inertia_step.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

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

Eigen::Matrix4d expByEigen(const Eigen::Matrix4d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A);
  return eig.eigenvectors() * eig.eigenvalues().array().exp().matrix().asDiagonal() *
         eig.eigenvectors().transpose();
}

double relDiff(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return (a - b).norm() / b.norm();
}

TEST(PseudoInertiaStep, TaylorExponentialIsTheEigenOneToRounding) {
  std::mt19937 rng(11);
  for (double norm : {0.0, 1e-9, 1e-4, 0.1, 0.25, 0.3, 1.0, 4.0, 10.0}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Matrix4d A = randomSymmetric(rng, norm);
      // the error of either route grows with the spread of exp over the spectrum
      EXPECT_LT(relDiff(expSymmetric4(A), expByEigen(A)), 1e-14 * (1.0 + 4.0 * norm))
          << "norm " << norm;
    }
  }
}

TEST(PseudoInertiaStep, StepIsTheEigenRouteToRounding) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-4.0, 0.0);
  int compared = 0;
  for (int k = 0; k < 200; ++k) {
    // eigenvalues spread over 4 decades, like a real link's (mass against second moments)
    Eigen::Vector4d ev;
    for (int i = 0; i < 4; ++i) ev(i) = std::pow(10.0, u(rng));
    const Eigen::Matrix4d J = randomSpd(rng, ev);
    const Eigen::Matrix4d Jd = randomSymmetric(rng, std::pow(10.0, u(rng) + 1.0));
    for (double h : {1e-4, 1e-3, 1e-2}) {
      Eigen::Matrix4d fast, slow;
      ASSERT_TRUE(pseudoInertiaStep(J, Jd, h, fast));
      ASSERT_TRUE(pseudoInertiaStepByEigen(J, Jd, h, slow));
      EXPECT_LT(relDiff(fast, slow), 1e-12);
      EXPECT_EQ(fast, fast.transpose());
      ++compared;
    }
  }
  EXPECT_EQ(compared, 600);
}

TEST(PseudoInertiaStep, GuardsActAsInTheEigenRoute) {
  std::mt19937 rng(13);
  const Eigen::Matrix4d J = randomSpd(rng, Eigen::Vector4d(1.0, 0.5, 0.2, 0.1));
  // a huge step: the exponent's eigenvalues are clipped to +-10, the same route, the same bits
  const Eigen::Matrix4d Jd = randomSymmetric(rng, 1e6);
  Eigen::Matrix4d fast, slow;
  ASSERT_TRUE(pseudoInertiaStep(J, Jd, 1.0, fast));
  ASSERT_TRUE(pseudoInertiaStepByEigen(J, Jd, 1.0, slow));
  EXPECT_EQ(fast, slow);
  // a nearly singular result: the floor keeps lambda_min >= 1e-10 lambda_max in both routes
  const Eigen::Matrix4d thin = randomSpd(rng, Eigen::Vector4d(1.0, 1e-3, 1e-6, 1e-13));
  double lmin = 0.0;
  ASSERT_TRUE(pseudoInertiaStep(thin, Eigen::Matrix4d::Zero(), 1e-3, fast));
  ASSERT_TRUE(pseudoInertiaStepByEigen(thin, Eigen::Matrix4d::Zero(), 1e-3, slow, &lmin));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(fast);
  EXPECT_GE(eig.eigenvalues()(0), 0.999e-10 * eig.eigenvalues()(3));
  EXPECT_LT(relDiff(fast, slow), 1e-12);
  EXPECT_NEAR(lmin, 1e-10 * eig.eigenvalues()(3), 1e-3 * lmin);
  // not positive definite, or a non-finite rate: refused, Jp untouched
  Eigen::Matrix4d keep = Eigen::Matrix4d::Constant(7.0), out = keep;
  EXPECT_FALSE(pseudoInertiaStep(-J, Jd, 1e-3, out));
  Eigen::Matrix4d bad = Jd;
  bad(1, 2) = bad(2, 1) = std::nan("");
  EXPECT_FALSE(pseudoInertiaStep(J, bad, 1e-3, out));
  EXPECT_EQ(out, keep);
}

}  // namespace
}  // namespace apfc
