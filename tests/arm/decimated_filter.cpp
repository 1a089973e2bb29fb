// The tangent filter at a lower rate than the loop (tangent_prediction_filter.hpp, filter_period =
// k h): k = 1 is the undecimated filter bit for bit; for a held input (q, qd, tau constant) the
// decimated filter equals the exact solution of its continuous filters at its samples and holds
// its outputs between them; on a moving arm it equals the undecimated filter run at the period k h
// when the torque is constant (the torque's mean is then the same).
#include <gtest/gtest.h>

#include <cmath>

#include "apfc/control/tangent_prediction_filter.hpp"
#include "arm_on_plane.hpp"

namespace apfc {
namespace {

constexpr double kLf = 10.0;

struct Outputs {
  Matrix Yf;
  Vector tf;
};

// evaluate + advance over `steps` loop samples of length h along the arm's motion (moving) or at
// its start (held), torque tau(t); the outputs of every sample
std::vector<Outputs> run(const test::ArmOnPlane& a, double period, double h, int steps, bool moving,
                         bool varying_torque) {
  TangentPredictionFilter f(a.model, a.plane, kLf, period);
  Vector x(f.stateSize()), xdot(f.stateSize()), q(a.n), qd(a.n), tau(a.n);
  a.motion(0.0, q, qd);
  if (!moving) qd.setConstant(0.2);
  EXPECT_EQ(f.initialState(q, qd, x), Status::Ok);
  std::vector<Outputs> out;
  for (int s = 0; s < steps; ++s) {
    const double t = s * h;
    if (moving) a.motion(t, q, qd);
    for (int j = 0; j < a.n; ++j) tau(j) = 1.0 + 0.1 * j + (varying_torque ? std::sin(3 * t) : 0.0);
    Outputs o{Matrix(a.n, a.l), Vector(a.n)};
    EXPECT_EQ(f.evaluate(q, qd, tau, x, o.Yf, o.tf, xdot), Status::Ok);
    f.advance(h, xdot, x);
    out.push_back(std::move(o));
  }
  return out;
}

TEST(DecimatedFilter, PeriodOfTheLoopGivesTheUndecimatedBits) {
  const test::ArmOnPlane a(6);
  const auto ref = run(a, 0.0, 1e-3, 300, true, true);
  const auto one = run(a, 1e-3, 1e-3, 300, true, true);
  for (size_t s = 0; s < ref.size(); ++s) {
    ASSERT_TRUE((ref[s].Yf.array() == one[s].Yf.array()).all()) << "sample " << s;
    ASSERT_TRUE((ref[s].tf.array() == one[s].tf.array()).all()) << "sample " << s;
  }
}

TEST(DecimatedFilter, HeldInputGivesTheExactFilterAtItsSamplesAndHoldsBetween) {
  // q, qd, tau constant: u = N Xi - Ndot Phi - lambda_f N Phi and N tau constant, so Psi(t) = u +
  // (Psi0 - u) e^(-lambda_f t), tau_f(t) = N tau (1 - e^(-lambda_f t)) exactly, and the
  // undelayed term lambda_f N Phi is constant
  const test::ArmOnPlane a(6);
  const double h = 1e-3;
  for (int k : {2, 5, 10}) {
    const auto dec = run(a, k * h, h, 40 * k, false, false);
    const auto ref = run(a, 0.0, h, 40 * k, false, false);  // exact for the held input as well
    for (size_t s = 0; s < dec.size(); ++s) {
      const size_t K = s - s % k;  // the last filter sample
      // at the filter samples the undecimated filter's outputs (both exact), between them held
      const double scale = 1.0 + ref[K].Yf.norm();
      ASSERT_LT((dec[s].Yf - ref[K].Yf).norm(), 1e-12 * scale) << "k " << k << " sample " << s;
      ASSERT_LT((dec[s].tf - ref[K].tf).norm(), 1e-12 * (1.0 + ref[K].tf.norm()))
          << "k " << k << " sample " << s;
      if (s % k != 0) {
        ASSERT_TRUE((dec[s].Yf.array() == dec[K].Yf.array()).all()) << "held, sample " << s;
        ASSERT_TRUE((dec[s].tf.array() == dec[K].tf.array()).all()) << "held, sample " << s;
      }
    }
    // and the closed form at the last filter sample: tau_f = N tau (1 - e^(-lambda_f t)), so the
    // ratio of tau_f at two filter samples t1 < t2 is (1 - e^(-lf t1)) / (1 - e^(-lf t2))
    const size_t K1 = 10 * k, K2 = 30 * k;
    const double r = (1.0 - std::exp(-kLf * K1 * h)) / (1.0 - std::exp(-kLf * K2 * h));
    EXPECT_LT((dec[K1].tf - r * dec[K2].tf).norm(), 1e-12 * (1.0 + dec[K2].tf.norm())) << k;
  }
}

TEST(DecimatedFilter, EqualsTheUndecimatedFilterAtTheLongerPeriodForAConstantTorque) {
  // on the moving arm the decimated filter samples N Phi, N Xi at t_K only, as the undecimated
  // filter sampled at k h does; with tau constant the two torque means agree too
  const test::ArmOnPlane a(6);
  const double h = 1e-3;
  const int k = 5;
  const auto dec = run(a, k * h, h, 500, true, false);
  const auto slow = run(a, 0.0, k * h, 100, true, false);
  double worst = 0.0;
  for (int K = 0; K < 100; ++K)
    worst = std::max(worst, (dec[K * k].Yf - slow[K].Yf).norm() / (1.0 + slow[K].Yf.norm()));
  EXPECT_LT(worst, 1e-12);
}

TEST(DecimatedFilter, StateSizeGrowsOnlyWithAPeriod) {
  const test::ArmOnPlane a(2);
  const TangentPredictionFilter f0(a.model, a.plane, kLf), f5(a.model, a.plane, kLf, 5e-3);
  EXPECT_EQ(f0.stateSize(), 2 * a.n * a.l + 2 * a.n + 1);
  EXPECT_EQ(f5.stateSize(), 3 * a.n * a.l + 3 * a.n + 2);
  EXPECT_EQ(f5.decimation(1e-3), 5);
  EXPECT_EQ(f0.decimation(1e-3), 1);
  EXPECT_EQ(f5.decimation(1e-2), 1);
}

}  // namespace
}  // namespace apfc
