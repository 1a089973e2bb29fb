// The log-det natural adaptation law (natural_adaptation.hpp): its continuous rate is the natural
// gradient, its sampled step keeps every pseudo-inertia positive definite at any step size, it
// descends on a static regression problem and identifies the parameters from a consistent start,
// where a plain gradient step on the same problem leaves the consistent set.
#include "apfc/control/natural_adaptation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"

namespace apfc {
namespace {

// A random consistent body: box of mass 0.2..5 kg, sides 0.02..0.3 m, offset centre, any pose.
rbd::Vector10 randomBody(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  rbd::Body b;
  b.mass = 0.2 + 4.8 * u(rng);
  b.com = Eigen::Vector3d(0.2 * u(rng) - 0.1, 0.2 * u(rng) - 0.1, 0.3 * u(rng));
  Eigen::Vector3d s(0.02 + 0.28 * u(rng), 0.02 + 0.28 * u(rng), 0.02 + 0.28 * u(rng));
  s = s.cwiseProduct(s);
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  b.inertia =
      R * (b.mass / 12.0 * Eigen::Vector3d(s(1) + s(2), s(0) + s(2), s(0) + s(1))).asDiagonal() *
      R.transpose();
  return rbd::inertialParameters(b);
}

struct Problem {
  int links = 3, extra = 2;
  Vector theta, theta0;
  Vector scale;  // per parameter: m, 0.1 m, 0.01 m of its link, or the scalar's value
  Matrix Y;
  Vector tau;
};

// Y theta = tau with Y = Yn D^-1, Yn random (3 l x l, entries N(0, 1 / (3 l))) and D the
// parameters' scales (a regressor whose columns are scaled to the parameters, as a robot's are:
// a unit relative error of any parameter moves the torque alike); a consistent truth; theta0 a
// different consistent body set (each link replaced by another random body) and scalars off by
// factors 2 and 0.5.
Problem makeProblem(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Problem p;
  const int l = 10 * p.links + p.extra;
  p.theta.resize(l);
  p.theta0.resize(l);
  for (int i = 0; i < p.links; ++i) {
    p.theta.segment<10>(10 * i) = randomBody(rng);
    p.theta0.segment<10>(10 * i) = randomBody(rng);
  }
  p.theta.tail(2) << 0.5, 0.1;
  p.theta0.tail(2) << 1.0, 0.05;
  p.scale.resize(l);
  for (int i = 0; i < p.links; ++i) {
    const double m = p.theta(10 * i);
    p.scale.segment<10>(10 * i) << m, Vector::Constant(3, 0.1 * m), Vector::Constant(6, 0.01 * m);
  }
  p.scale.tail(2) = p.theta.tail(2);
  std::normal_distribution<double> n(0.0, 1.0 / std::sqrt(3.0 * l));
  p.Y =
      Matrix::NullaryExpr(3 * l, l, [&]() { return n(rng); }) * p.scale.cwiseInverse().asDiagonal();
  p.tau = p.Y * p.theta;
  return p;
}

NaturalAdaptationParams params(const Problem& p, double gamma) {
  NaturalAdaptationParams prm;
  prm.links = p.links;
  prm.extra = p.extra;
  prm.gamma = Vector::Constant(p.links + p.extra, gamma);
  prm.composite_gain = 1.0;
  return prm;
}

TEST(NaturalAdaptation, StateRoundTripAndRateIsTheNaturalGradient) {
  const Problem p = makeProblem(1);
  NaturalAdaptation law(params(p, 2.0), static_cast<int>(p.Y.rows()));
  Vector z(law.stateSize()), th(law.numParameters());
  law.initialState(p.theta0, z);
  law.theta(z, th);
  EXPECT_LT((th - p.theta0).norm(), 1e-14 * p.theta0.norm());
  // rate in theta coordinates = -gamma^-1 metric^-1 g per link, -x^2 g / gamma per scalar
  Vector g(law.numParameters()), zdot(law.stateSize());
  const Vector xb2 = Vector::Zero(p.Y.rows());
  ASSERT_EQ(law.gradient(z, p.Y, xb2, p.Y, p.tau, g), Status::Ok);
  EXPECT_LT((g - p.Y.transpose() * (p.Y * p.theta0 - p.tau)).norm(), 1e-12 * g.norm());
  ASSERT_EQ(law.rate(z, g, zdot), Status::Ok);
  Vector thdot(law.numParameters());
  law.theta(zdot, thdot);  // theta() is linear in z
  for (int i = 0; i < p.links; ++i) {
    const rbd::Vector10 expected =
        -rbd::logDetMetric(p.theta0.segment<10>(10 * i)).ldlt().solve(g.segment<10>(10 * i)) / 2.0;
    EXPECT_LT((thdot.segment<10>(10 * i) - expected).norm(), 1e-8 * expected.norm()) << i;
  }
  for (int j = 0; j < p.extra; ++j) {
    const int k = 10 * p.links + j;
    EXPECT_NEAR(thdot(k), -p.theta0(k) * p.theta0(k) * g(k) / 2.0, 1e-12 * std::abs(g(k)));
  }
  // the exponential map agrees with the rate to first order in h
  const double h = 1e-7;
  Vector z1 = z;
  ASSERT_EQ(law.advance(h, z1, g), Status::Ok);
  EXPECT_LT(((z1 - z) / h - zdot).norm(), 1e-4 * zdot.norm());
  // the log-det divergence vanishes at the truth and is positive elsewhere
  EXPECT_NEAR(law.divergence(p.theta, p.theta), 0.0, 1e-12);
  EXPECT_GT(law.divergence(p.theta, p.theta0), 0.0);
}

TEST(NaturalAdaptation, ConsistentAtAnyStepSize) {
  const Problem p = makeProblem(2);
  NaturalAdaptation law(params(p, 1.0), static_cast<int>(p.Y.rows()));
  Vector z(law.stateSize()), g(law.numParameters());
  const Vector xb2 = Vector::Zero(p.Y.rows());
  for (double h : {1e-2, 1.0, 1e2, 1e4}) {
    law.initialState(p.theta0, z);
    for (int k = 0; k < 20; ++k) {
      ASSERT_EQ(law.gradient(z, p.Y, xb2, p.Y, p.tau, g), Status::Ok);
      const Status s = law.advance(h, z, g);
      if (s != Status::Ok) break;  // overflow of exp() at absurd steps is reported, z kept
      ASSERT_GT(law.minEigenvalue(z), 0.0) << "h = " << h << ", step " << k;
    }
    EXPECT_TRUE(z.allFinite());
  }
  // a random gradient of any size: one step, still positive definite
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    law.initialState(p.theta0, z);
    for (int k = 0; k < g.size(); ++k) g(k) = 50.0 * n(rng);
    if (law.advance(1.0, z, g) == Status::Ok) {
      EXPECT_GT(law.minEigenvalue(z), 0.0);
    }
  }
}

TEST(NaturalAdaptation, DescendsAndIdentifiesOnAStaticRegression) {
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const Problem p = makeProblem(seed);
    NaturalAdaptation law(params(p, 1.0), static_cast<int>(p.Y.rows()));
    Vector z(law.stateSize()), g(law.numParameters()), th(law.numParameters());
    const Vector xb2 = Vector::Zero(p.Y.rows());
    law.initialState(p.theta0, z);
    const double d0 = law.divergence(p.theta, p.theta0);
    const double r0 = (p.Y * p.theta0 - p.tau).norm();
    double d_prev = d0, max_rise = 0.0;
    const double h = 0.01;
    for (int k = 0; k < 20000; ++k) {
      ASSERT_EQ(law.gradient(z, p.Y, xb2, p.Y, p.tau, g), Status::Ok);
      ASSERT_EQ(law.advance(h, z, g), Status::Ok);
      ASSERT_GT(law.minEigenvalue(z), 0.0);
      law.theta(z, th);
      const double d = law.divergence(p.theta, th);
      max_rise = std::max(max_rise, (d - d_prev) / d0);
      d_prev = d;
    }
    law.theta(z, th);
    const double err = (th - p.theta).norm() / p.theta.norm();
    std::printf(
        "seed %d: D %.3g -> %.3g, largest rise %.2g D0, |theta_tilde| %.3g, residual %.3g -> "
        "%.3g\n",
        static_cast<int>(seed), d0, d_prev, max_rise, err, r0, (p.Y * th - p.tau).norm());
    // the divergence never rises (the continuous law's V_dot = -k_e |Y theta_tilde|^2 / gamma,
    // kept by the step) and the parameters approach the truth from their 20-60 % start; the rate
    // is limited by the problem's conditioning (lambda_min / lambda_max of Yn^T Yn ~ 0.07)
    EXPECT_LE(max_rise, 0.0);
    EXPECT_LT(d_prev, 0.4 * d0);
    EXPECT_LT((p.Y * th - p.tau).norm(), 0.2 * r0);
    EXPECT_LT(err, 0.5 * (p.theta0 - p.theta).norm() / p.theta.norm());

    // the plain gradient step theta - h D^2 g (Gamma1^-1 = D^2, the parameter-scaled gain) on the
    // same problem and step leaves the consistent set on the way
    Vector t = p.theta0;
    bool left = false;
    for (int k = 0; k < 20000 && !left; ++k) {
      t -= h * p.scale.cwiseAbs2().asDiagonal() * (p.Y.transpose() * (p.Y * t - p.tau));
      for (int i = 0; i < p.links; ++i) {
        if (rbd::pseudoInertiaMinEigenvalue(t.segment<10>(10 * i)) < 0.0) left = true;
      }
      if (t.tail(2).minCoeff() < 0.0) left = true;
    }
    std::printf("  plain gradient left the consistent set: %s\n", left ? "yes" : "no");
    EXPECT_TRUE(left);
  }
}

}  // namespace
}  // namespace apfc
