// The composite term normalised per direction (control/composite_metric.hpp): on a linear
// regression whose singular values spread over 1e3, every direction's error decays at the designed
// rate omega_a where the plain composite term leaves the weak one still; P^-1 stays symmetric
// positive definite and between its bounds; the cutoff follows its start-up schedule; in the
// natural law the pseudo-inertias stay positive definite with the normalised term.
#include "apfc/control/composite_metric.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "arm_on_plane.hpp"

namespace apfc {
namespace {

constexpr double kRate = 2.0;  // omega_a [1/s]
constexpr double kH = 1e-3;    // sample [s]

// W(t) (1 x 3): three sines of amplitudes sigma, so that the Gram average is diag(sigma^2 / 2)
Matrix regressor(double t, const Eigen::Vector3d& sigma) {
  Matrix W(1, 3);
  W << sigma(0) * std::sin(23.0 * t), sigma(1) * std::sin(37.0 * t + 0.4),
      sigma(2) * std::sin(51.0 * t + 1.1);
  return W;
}

// theta_tilde at t1 and T of theta_tilde_dot = -rate(W^T W theta_tilde), sampled at kH, from
// ones; normalised: the metric's omega_a P, else the plain law omega_a D_e^-1, D_e = sigma_0^2 / 2
Eigen::Vector3d run(bool normalised, const Eigen::Vector3d& sigma, double t1, double T,
                    Eigen::Vector3d& x1) {
  CompositeMetric metric(3, kRate, 0.0, 1e-8);
  const Matrix De = 0.5 * sigma(0) * sigma(0) * Matrix::Identity(3, 3);
  metric.reset(0.0);
  Vector x = Vector::Ones(3), g(3);
  for (int k = 0; k * kH < T; ++k) {
    const double t = k * kH;
    const Matrix W = regressor(t, sigma);
    g = W.transpose() * (W * x);
    if (normalised) {
      if (metric.due(t)) {
        metric.record(t, W);
        EXPECT_TRUE(metric.refresh(De));
      }
      EXPECT_TRUE(metric.apply(g));
    } else {
      g = kRate * De.inverse() * g;
    }
    x -= kH * g;
    if (std::abs(t + kH - t1) < 0.5 * kH) x1 = x;
  }
  return x;
}

TEST(CompositeMetric, EveryDirectionConvergesAtTheDesignedRate) {
  const Eigen::Vector3d sigma(1.0, 0.0316, 1e-3);  // singular values spread over 1e3
  // the start term w_0 D_e is forgotten at omega_a: after t1 = 8 s it weighs e^-16 / 16 of D_e,
  // far below the weakest direction's 1e-6; the rates are measured over [t1, T]
  const double t1 = 8.0, T = 11.0;
  Eigen::Vector3d ls1, plain1;
  const Eigen::Vector3d ls = run(true, sigma, t1, T, ls1), plain = run(false, sigma, t1, T, plain1);
  for (int i = 0; i < 3; ++i) {
    // the error along each direction decays at omega_a within a factor 1.5
    const double rate = std::log(std::abs(ls1(i)) / std::abs(ls(i))) / (T - t1);
    std::printf("direction %d (sigma %.3g): rate %.3f 1/s (omega_a %.1f), plain %.3g 1/s\n", i,
                sigma(i), rate, kRate,
                std::log(std::abs(plain1(i)) / std::abs(plain(i))) / (T - t1));
    EXPECT_GT(rate, kRate / 1.5) << "direction " << i << ": " << ls.transpose();
    EXPECT_LT(rate, 1.5 * kRate) << "direction " << i << ": " << ls.transpose();
  }
  // the plain term: the strongest direction converged (to the level the others' errors leave
  // through the cross terms), the weaker ones 1e-3 and 1e-6 times slower
  EXPECT_LT(std::abs(plain(0)), 0.01);
  EXPECT_LT(std::log(std::abs(plain1(2)) / std::abs(plain(2))) / (T - t1), 1e-3 * kRate);
  EXPECT_GT(std::abs(plain(2)), 0.999);
  EXPECT_GT(std::abs(plain(1)), 0.95);
}

TEST(CompositeMetric, InverseGainStaysSymmetricPositiveDefiniteAndBounded) {
  const int l = 4;
  const double rho = 1e-3;
  CompositeMetric metric(l, 30.0, 0.5, rho);
  const Matrix De = Matrix::Identity(l, l);
  metric.reset(0.0);
  double wmax = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k;
    // a rank-2 regressor that turns, with bursts 100 times the plain metric's size
    Matrix W(2, l);
    const double a = (k / 500) % 2 == 0 ? 1.0 : 10.0;
    W << a * std::cos(3.0 * t), a * std::sin(3.0 * t), 0.0, 0.0, 0.0, 0.0, std::sin(7.0 * t), 0.0;
    if (!metric.due(t)) continue;
    metric.record(t, W);
    wmax = std::max(wmax, (W.transpose() * W).eval().norm());
    ASSERT_TRUE(metric.refresh(De));
    const Matrix A = metric.inverseGain().selfadjointView<Eigen::Lower>();
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(A);
    // rho D_e <= P^-1 <= (max(1, lambda_max(W^T W)) + rho) D_e
    EXPECT_GE(eig.eigenvalues().minCoeff(), rho * (1.0 - 1e-9)) << "t " << t;
    EXPECT_LE(eig.eigenvalues().maxCoeff(), (std::max(1.0, wmax) + rho) * (1.0 + 1e-9))
        << "t " << t;
    // the direction no data reach keeps the floor rho, plus the start term forgotten at omega_a
    EXPECT_LE(A(3, 3), rho + 4.0 * std::exp(-30.0 * t));
  }
  // P = A^-1 applied: omega_a A^-1 v
  const Matrix A = metric.inverseGain().selfadjointView<Eigen::Lower>();
  Vector v = Vector::Ones(l);
  const Vector expect = 30.0 * A.ldlt().solve(v);
  ASSERT_TRUE(metric.apply(v));
  EXPECT_LT((v - expect).norm(), 1e-9 * expect.norm());
  // a metric that is not positive definite is refused and the last P kept
  ASSERT_FALSE(metric.refresh(-De));
  Vector w = Vector::Ones(l);
  ASSERT_TRUE(metric.apply(w));
  EXPECT_LT((w - expect).norm(), 1e-9 * expect.norm());
}

TEST(CompositeMetric, CutoffFollowsItsStartUpSchedule) {
  // rho(t) = rho_f + (rho_0 - rho_f) e^(-t / T): a direction no data reach has P^-1 = rho(t) D_e
  // once the start term is forgotten, so the unseen direction's gain is bounded by D_e^-1 / rho_0
  // at the start and rises to D_e^-1 / rho_f; without a time constant the cutoff stays rho_f
  const int l = 2;
  const double rho_f = 1e-4, rho_0 = 1e-3, T = 1.0;
  CompositeMetric scheduled(l, 25.0, 0.05, rho_f, rho_0, T), constant(l, 25.0, 0.05, rho_f);
  const Matrix De = Matrix::Identity(l, l);
  scheduled.reset(0.0);
  constant.reset(0.0);
  EXPECT_EQ(scheduled.cutoff(), rho_0);
  Matrix W(1, l);
  W << 1.0, 0.0;  // the second direction never seen
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k;
    for (CompositeMetric* m : {&scheduled, &constant}) {
      m->record(t, W);
      ASSERT_TRUE(m->refresh(De));
    }
    const double rho = rho_f + (rho_0 - rho_f) * std::exp(-t / T);
    EXPECT_NEAR(scheduled.cutoff(), rho, 1e-15) << "t " << t;
    EXPECT_EQ(constant.cutoff(), rho_f);
    if (t < 1.0) continue;  // the start term e^(-25 t) / 25 forgotten
    EXPECT_NEAR(scheduled.inverseGain()(1, 1), rho, 1e-6 * rho) << "t " << t;
    EXPECT_NEAR(constant.inverseGain()(1, 1), rho_f, 1e-6 * rho_f) << "t " << t;
  }
  // after four time constants within 2 % of rho_f above it
  EXPECT_LT(scheduled.cutoff(), rho_f + 0.02 * (rho_0 - rho_f) + 1e-12);
  EXPECT_GT(scheduled.cutoff(), rho_f);
}

TEST(CompositeMetric, NaturalLawKeepsThePseudoInertiasPositiveDefinite) {
  // random arm 2 with the normalised composite term and a far-off start (half the parameters):
  // every step's pseudo-inertias stay positive definite (the exponential map of the combined rate)
  const test::ArmOnPlane a2(2);
  const rbd::RandomArm& arm = a2.arm;
  const rbd::ChainRobotModel& model = a2.model;
  const TaskPlaneConstraint& plane = a2.plane;
  const int n = a2.n, l = a2.l;
  CompositeAdaptationParams cp;
  cp.gain = 1.0;
  cp.filter_bandwidth = 30.0;
  cp.least_squares = true;
  cp.cutoff = 1e-4;
  const Vector theta0 = 0.5 * model.parameters();
  NaturalAdaptationLaw law(model, plane, theta0, Vector::Ones(n), &cp);
  Vector x(law.stateSize()), xdot(law.stateSize()), q = arm.q0, qd(n);
  auto data = model.createData();
  Matrix Y(n, l);
  const JointStart start{theta0, q, Vector::Zero(n), true};
  law.initialState(0.0, start, x);
  const Vector xb2 = Vector::Constant(n, 0.01);
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    a2.motion(t, q, qd);
    model.regressor(q, qd, qd, qd, *data, Y);
    const Vector tau = Y * model.parameters();  // the torque of the true parameters
    const VectorCRef qr(q), qdr(qd), taur(tau);
    const AdaptationPoint ap{t, qr, qdr, Y, xb2, taur};
    ASSERT_EQ(law.rate(ap, x, xdot), Status::Ok) << "t " << t;
    law.advance(1e-3, xdot, x);
    for (int i = 0; i < n; ++i)
      ASSERT_GT(rbd::pseudoInertiaMinEigenvalue(x.segment<10>(10 * i)), 0.0)
          << "link " << i + 1 << " at t " << t;
  }
  EXPECT_TRUE(x.allFinite());
}

TEST(CompositeMetric, AppliesPAtTheIiwasSizeAsADenseSolve) {
  // l = 70, n = 7 (the iiwa's full parameters): the written-out solves against a dense LU solve
  constexpr int l = 70, n = 7;
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  const Matrix B = Matrix::NullaryExpr(l, l, [&] { return nd(gen); });
  const Matrix De = B * B.transpose() / l + 0.1 * Matrix::Identity(l, l);
  CompositeMetric metric(l, 2.0, 0.05, 1e-3);
  metric.reset(0.0);
  for (int k = 0; k < 12; ++k) {
    const Matrix Yf = Matrix::NullaryExpr(n, l, [&] { return nd(gen); });
    metric.record(0.01 * k, Yf);
  }
  ASSERT_TRUE(metric.refresh(De));
  const Matrix A = metric.inverseGain().selfadjointView<Eigen::Lower>();
  for (int trial = 0; trial < 3; ++trial) {
    Vector v = Vector::NullaryExpr(l, [&] { return nd(gen); });
    const Vector expect = 2.0 * A.partialPivLu().solve(v);
    ASSERT_TRUE(metric.apply(v));
    EXPECT_LT((v - expect).norm(), 1e-10 * expect.norm()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace apfc
