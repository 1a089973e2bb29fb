// The integrators on problems with known solutions: a harmonic oscillator (every kind to its
// tolerance), a stiff linear relaxation (Rosenbrock4's L-stability: large steps where dopri5 is held
// to its stability limit), the projection hook after every accepted step, and the trouble codes.
#include "apfc/sim/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace apfc;

namespace {

using Kind = IntegratorOptions::Kind;

IntegratorOptions options(Kind kind, double tol) {
  IntegratorOptions o;
  o.kind = kind;
  o.dt = 1e-3;
  o.abs_tol = o.rel_tol = tol;
  o.dt_max = 0.1;
  return o;
}

Status oscillator(const OdeIntegrator::State& x, OdeIntegrator::State& dx, double) {
  dx[0] = x[1];
  dx[1] = -x[0];
  return Status::Ok;
}

Status noProjection(OdeIntegrator::State&, double) { return Status::Ok; }

}  // namespace

TEST(Integrator, EveryKindFollowsTheOscillatorToItsTolerance) {
  for (const Kind kind : {Kind::Rk4, Kind::Dopri5, Kind::Rosenbrock4}) {
    OdeIntegrator integ(options(kind, 1e-9));
    OdeIntegrator::State x{1.0, 0.0};
    const double T = 2.0 * M_PI;
    ASSERT_EQ(integ.integrate(x, 0.0, T, oscillator, noProjection), Status::Ok);
    // one period: back at (1, 0); RK4 at 1 ms has a global error ~ T h^4 / 120 ~ 5e-14, the adaptive
    // ones keep a local 1e-9 per step over some hundreds of steps
    const double tol = kind == Kind::Rk4 ? 1e-10 : 1e-6;
    EXPECT_NEAR(x[0], 1.0, tol) << static_cast<int>(kind);
    EXPECT_NEAR(x[1], 0.0, tol) << static_cast<int>(kind);
    EXPECT_GT(integ.steps(), 0);
  }
}

TEST(Integrator, RosenbrockTakesLargeStepsOnAStiffRelaxation) {
  // x' = -k (x - cos t), k = 1e4: x follows cos t + O(1/k) after a 1e-4 s transient; an explicit
  // method is held to h < ~3 / k by stability, the L-stable Rosenbrock4 only by the accuracy of
  // the slow part. Slow solution: x = (k^2 cos t + k sin t) / (k^2 + 1) + c e^{-k t}.
  const double k = 1e4;
  auto rhs = [k](const OdeIntegrator::State& x, OdeIntegrator::State& dx, double t) {
    dx[0] = -k * (x[0] - std::cos(t));
    return Status::Ok;
  };
  long steps[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    OdeIntegrator integ(options(i == 0 ? Kind::Dopri5 : Kind::Rosenbrock4, 1e-6));
    OdeIntegrator::State x{0.0};
    ASSERT_EQ(integ.integrate(x, 0.0, 2.0, rhs, noProjection), Status::Ok);
    const double exact = (k * k * std::cos(2.0) + k * std::sin(2.0)) / (k * k + 1.0);
    EXPECT_NEAR(x[0], exact, 1e-5) << i;
    steps[i] = integ.steps() + integ.rejected();
  }
  EXPECT_LT(10 * steps[1], steps[0]) << "dopri5 " << steps[0] << ", rosenbrock4 " << steps[1];
}

TEST(Integrator, ProjectionRunsAfterEveryAcceptedStep) {
  for (const Kind kind : {Kind::Rk4, Kind::Dopri5, Kind::Rosenbrock4}) {
    OdeIntegrator integ(options(kind, 1e-8));
    OdeIntegrator::State x{1.0, 0.0};
    long calls = 0;
    double last_t = 0.0;
    // the projection onto the unit circle, which the oscillator keeps anyway
    auto project = [&](OdeIntegrator::State& xs, double t) {
      ++calls;
      EXPECT_GT(t, last_t);
      last_t = t;
      const double r = std::hypot(xs[0], xs[1]);
      xs[0] /= r;
      xs[1] /= r;
      return Status::Ok;
    };
    ASSERT_EQ(integ.integrate(x, 0.0, 1.0, oscillator, project), Status::Ok);
    EXPECT_EQ(calls, integ.steps()) << static_cast<int>(kind);
    EXPECT_EQ(last_t, 1.0);
    EXPECT_NEAR(x[0], std::cos(1.0), 1e-6);
  }
}

TEST(Integrator, RightHandSideTroubleEndsTheRun) {
  for (const Kind kind : {Kind::Rk4, Kind::Dopri5, Kind::Rosenbrock4}) {
    OdeIntegrator integ(options(kind, 1e-8));
    OdeIntegrator::State x{1.0, 0.0};
    auto rhs = [](const OdeIntegrator::State& xs, OdeIntegrator::State& dx, double t) {
      oscillator(xs, dx, t);
      return t > 0.5 ? Status::SingularConstraint : Status::Ok;
    };
    EXPECT_EQ(integ.integrate(x, 0.0, 1.0, rhs, noProjection), Status::SingularConstraint);
  }
}
