// SampledController's run-time fault handling (control/sample_guard.hpp) on the paper's law of
// the two-link scenario, with injected faults: a NaN or Inf measurement, saturation with
// anti-windup, a late or missing sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "apfc/control/controller.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Loop {
  std::unique_ptr<Scenario> sc = loadScenario(test::sourcePath("scenarios/paper_2link.yaml"));
  std::unique_ptr<Controller> ctrl = sc->makeController();
  std::unique_ptr<ReferenceGenerator> reference = sc->makeReference();
  SampledController sampled{*ctrl, 1e-3};
  Reference ref = sc->ref_template;
  Vector q = sc->q0, qd = sc->qd0, tau = Vector::Zero(sc->model->nq());

  Status step(double t) {
    EXPECT_EQ(reference->evaluate(t, ref), Status::Ok);
    return sampled.update(t, q, qd, ref, tau);
  }
  // k good samples from t = 0, the velocity set to a known value
  void run(int k) {
    sampled.reset(0.0);
    qd << 0.3, -0.2;
    for (int i = 0; i < k; ++i) ASSERT_EQ(step(1e-3 * i), Status::Ok);
  }
};

}  // namespace

TEST(SampleGuard, NanMeasurementGivesFaultAndZeroTorqueByDefault) {
  Loop l;
  l.run(10);
  const Vector z = l.sampled.state();
  l.q[1] = kNaN;
  EXPECT_EQ(l.step(0.010), Status::NonFinite);
  EXPECT_TRUE(l.sampled.faults().nonfinite_measurement);
  EXPECT_TRUE(l.tau.allFinite());
  EXPECT_EQ(l.tau.norm(), 0.0);
  EXPECT_EQ(l.sampled.state(), z) << "the law's state must not move on a bad sample";
  EXPECT_EQ(l.sampled.counters().nonfinite_measurements, 1);
}

TEST(SampleGuard, InfVelocityGivesDecayingDampingFromLastFiniteVelocity) {
  Loop l;
  SampleGuardOptions g;
  g.fault_damping = Vector::Constant(2, 5.0);
  g.fault_decay = 0.01;
  l.sampled.setGuard(g);
  l.run(10);
  const Vector qd_good = l.qd;
  l.qd[0] = kInf;
  double last = kInf;
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(l.step(0.010 + 1e-3 * k), Status::NonFinite);
    ASSERT_TRUE(l.tau.allFinite());
    // -D qd_last exp(-t_fault / decay): opposes the last finite velocity, bounded, decaying
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::abs(l.tau[i]), 5.0 * std::abs(qd_good[i]) + 1e-12);
      EXPECT_LE(l.tau[i] * qd_good[i], 0.0);
    }
    EXPECT_LT(l.tau.norm(), last);
    last = l.tau.norm();
  }
  EXPECT_NEAR(l.tau.norm(), 5.0 * qd_good.norm() * std::exp(-0.020 / 0.01), 1e-12);
  // recovery: a finite sample is Ok again
  l.qd = qd_good;
  EXPECT_EQ(l.step(0.030), Status::Ok);
}

TEST(SampleGuard, SaturationClampsTorqueAndFreezesThetaHat) {
  Loop l;
  SampleGuardOptions g;
  g.torque_limit = Vector::Constant(2, 1e-3);  // far below what the law asks
  l.sampled.setGuard(g);
  l.run(5);
  const int np = l.ctrl->numParameters();
  ASSERT_GT(np, 0);
  const Vector z0 = l.sampled.state();
  ASSERT_EQ(l.step(0.005), Status::Ok);
  EXPECT_GT(l.sampled.faults().saturated_joints, 0);
  EXPECT_LE(l.tau.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(l.sampled.state().head(np), z0.head(np)) << "theta_hat advanced while saturated";
  EXPECT_NE(l.sampled.state().tail(l.sampled.state().size() - np), z0.tail(z0.size() - np));
  // anti-windup off: theta_hat moves over the same sample
  g.freeze_adaptation_on_saturation = false;
  l.sampled.setGuard(g);
  l.run(5);
  ASSERT_EQ(l.step(0.005), Status::Ok);
  EXPECT_NE(l.sampled.state().head(np), z0.head(np));
}

TEST(SampleGuard, WatchdogReportsLateMissedAndRepeatedSamples) {
  Loop l;
  l.run(3);  // t = 0, 1, 2 ms
  EXPECT_FALSE(l.sampled.faults().late);
  EXPECT_NEAR(l.sampled.faults().gap, 1e-3, 1e-15);
  ASSERT_EQ(l.step(0.0071), Status::Ok);  // the clock jumps: 4 samples missed
  EXPECT_TRUE(l.sampled.faults().late);
  EXPECT_EQ(l.sampled.faults().missed, 4);
  ASSERT_EQ(l.step(0.0081), Status::Ok);  // on time again
  EXPECT_FALSE(l.sampled.faults().late);
  ASSERT_EQ(l.step(0.0081), Status::Ok);  // the same time twice: the clock stalled
  EXPECT_TRUE(l.sampled.faults().late);
  const auto& c = l.sampled.counters();
  EXPECT_EQ(c.late_samples, 2);
  EXPECT_EQ(c.missed_samples, 4);
  EXPECT_NEAR(c.max_gap, 5.1e-3, 1e-12);
}

TEST(SampleGuard, RejectsBadOptions) {
  Loop l;
  SampleGuardOptions g;
  g.torque_limit = Vector::Constant(3, 1.0);
  EXPECT_THROW(l.sampled.setGuard(g), std::invalid_argument);
  g.torque_limit = Vector::Constant(2, 0.0);
  EXPECT_THROW(l.sampled.setGuard(g), std::invalid_argument);
  g.torque_limit.resize(0);
  g.fault_damping = Vector::Constant(2, -1.0);
  EXPECT_THROW(l.sampled.setGuard(g), std::invalid_argument);
}

// Anti-windup measured on a run that saturates: the iiwa table scenario at 1 kHz with torque
// limits 11% of the URDF's effort (joint 2 then saturates about 40% of the samples). With the adaptation frozen over saturated samples the
// parameter estimate winds up less than with it running on.
TEST(SampleGuard, AntiWindupOnASaturatingRun) {
  const std::vector<std::string> sets{"simulation.mode=sampled", "simulation.control_rate=1000",
                                      "simulation.duration=2"};
  auto sc = loadScenario(test::sourcePath("scenarios/iiwa14_table.yaml"), sets);
  const int n = sc->model->nq(), l = sc->model->numParameters();
  const Vector effort = (Vector(n) << 320, 320, 176, 176, 110, 40, 40).finished();
  struct Outcome {
    long saturated;
    double drift;  // max over the run of |theta_hat - theta_hat(0)|
    double max_tau;
  };
  auto run = [&](bool freeze) {
    sc->sim.guard.torque_limit = 0.11 * effort;
    sc->sim.guard.freeze_adaptation_on_saturation = freeze;
    RunOutput o = runScenario(*sc);
    EXPECT_TRUE(o.result.ok()) << o.result.message;
    const auto& log = o.result.log;
    const int c0 = log.column("theta_hat_1");
    double drift = 0.0;
    for (long k = 0; k < log.numRows(); ++k)
      for (int i = 0; i < l; ++i)
        drift = std::max(drift, std::abs(log.at(k, c0 + i) - log.at(0, c0 + i)));
    return Outcome{o.result.faults.saturated_samples, drift, o.metrics.max_tau};
  };
  const Outcome frozen = run(true), free = run(false);
  std::printf(
      "saturated samples %ld of 2001 (frozen) / %ld (free); theta_hat drift %.4g "
      "(frozen) vs %.4g (free); max |tau| %.4g / %.4g N m\n",
      frozen.saturated, free.saturated, frozen.drift, free.drift, frozen.max_tau, free.max_tau);
  EXPECT_GT(frozen.saturated, 0);
  EXPECT_GT(free.saturated, 0);
  EXPECT_LE(frozen.max_tau, 0.11 * 320 + 1e-9);
  EXPECT_LT(frozen.drift, free.drift);
}

// The guard's one-reduction finite check: exact at the edges a sum of the entries would get wrong
// (finite entries whose sum overflows), and any NaN or infinity, anywhere, seen.
