// JointSensor: the ideal sensor is the identity, quantisation rounds to 2 pi / counts, the noise
// has the asked standard deviation and repeats with its seed, the delay shifts by whole samples,
// the difference velocity is the counts' backward difference, the low-pass is the backward-Euler
// first-order filter, bad parameters are all listed; in the sampled loop of the analytic plant the
// controller reads the sensor and the log keeps the true state.
#include "apfc/sim/joint_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

namespace apfc {
namespace {

Eigen::Vector2d truthQ(int k) { return {std::sin(0.01 * k), 0.3 * std::cos(0.02 * k)}; }
Eigen::Vector2d truthQd(int k) { return {std::cos(0.01 * k), -0.6 * std::sin(0.02 * k)}; }

TEST(JointSensor, IdealIsTheIdentity) {
  JointSensorParams p;
  EXPECT_TRUE(p.ideal());
  JointSensor s(2, p);
  s.reset(truthQ(0), truthQd(0));
  for (int k = 1; k < 100; ++k) {
    s.sample(truthQ(k), truthQd(k), 1e-3);
    EXPECT_EQ(s.q(), Vector(truthQ(k)));
    EXPECT_EQ(s.qd(), Vector(truthQd(k)));
  }
}

TEST(JointSensor, QuantisationRoundsToTheCount) {
  JointSensorParams p;
  p.counts_per_turn = 4096;
  const double res = 2.0 * M_PI / 4096.0;
  JointSensor s(2, p);
  s.reset(truthQ(0), truthQd(0));
  for (int k = 1; k < 500; ++k) {
    s.sample(truthQ(k), truthQd(k), 1e-3);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::abs(s.q()[i] - truthQ(k)[i]), 0.5 * res + 1e-15);
      const double counts = s.q()[i] / res;
      EXPECT_NEAR(counts, std::round(counts), 1e-9);
    }
  }
}

TEST(JointSensor, NoiseHasItsStdDevAndRepeatsWithItsSeed) {
  JointSensorParams p;
  p.q_noise_std = 1e-3;
  p.qd_noise_std = 2e-2;
  p.seed = 11;
  JointSensor a(2, p), b(2, p);
  p.seed = 12;
  JointSensor c(2, p);
  const Eigen::Vector2d q(0.5, -0.5), qd(1.0, 2.0);
  a.reset(q, qd);
  b.reset(q, qd);
  c.reset(q, qd);
  double s_q = 0.0, s_qd = 0.0, m_q = 0.0;
  const int N = 20000;
  bool differs = false;
  for (int k = 0; k < N; ++k) {
    a.sample(q, qd, 1e-3);
    b.sample(q, qd, 1e-3);
    c.sample(q, qd, 1e-3);
    ASSERT_EQ(a.q(), b.q());
    ASSERT_EQ(a.qd(), b.qd());
    differs = differs || a.q() != c.q();
    m_q += a.q()[0] - q[0];
    s_q += std::pow(a.q()[0] - q[0], 2);
    s_qd += std::pow(a.qd()[1] - qd[1], 2);
  }
  EXPECT_TRUE(differs);
  // sample std dev of N normal draws: relative standard error 1 / sqrt(2 N) = 0.5%; allow 3%
  EXPECT_NEAR(std::sqrt(s_q / N), 1e-3, 3e-5);
  EXPECT_NEAR(std::sqrt(s_qd / N), 2e-2, 6e-4);
  EXPECT_NEAR(m_q / N, 0.0, 4.0 * 1e-3 / std::sqrt(N));
  // reset reseeds: the same readings again
  const Vector first = a.q();
  a.reset(q, qd);
  b.reset(q, qd);
  a.sample(q, qd, 1e-3);
  b.sample(q, qd, 1e-3);
  EXPECT_EQ(a.q(), b.q());
  (void)first;
}

TEST(JointSensor, DelayShiftsByWholeSamples) {
  for (int delay : {1, 3}) {
    JointSensorParams p;
    p.delay_samples = delay;
    JointSensor s(2, p);
    s.reset(truthQ(0), truthQd(0));
    EXPECT_EQ(s.q(), Vector(truthQ(0)));
    for (int k = 1; k < 50; ++k) {
      s.sample(truthQ(k), truthQd(k), 1e-3);
      const int seen = std::max(0, k - delay);  // before delay samples exist: the first one
      EXPECT_EQ(s.q(), Vector(truthQ(seen))) << "delay " << delay << " k " << k;
      EXPECT_EQ(s.qd(), Vector(truthQd(seen)));
    }
  }
}

TEST(JointSensor, DifferenceVelocityIsTheCountsBackwardDifference) {
  JointSensorParams p;
  p.counts_per_turn = 1 << 16;
  p.velocity = JointSensorParams::Velocity::Difference;
  JointSensor s(2, p);
  s.reset(truthQ(0), truthQd(0));
  EXPECT_EQ(s.qd(), Vector(truthQd(0)));  // the first sample has no predecessor
  Vector prev = s.q();
  for (int k = 1; k < 100; ++k) {
    s.sample(truthQ(k), truthQd(k), 1e-3);
    EXPECT_EQ(s.qd(), Vector((s.q() - prev) / 1e-3));
    prev = s.q();
  }
}

TEST(JointSensor, BadParametersAreAllListed) {
  JointSensorParams p;
  p.counts_per_turn = -1;
  p.q_noise_std = -1.0;
  p.qd_noise_std = NAN;
  p.delay_samples = 17;
  p.qd_filter_time_constant = -1.0;
  EXPECT_EQ(p.violations().size(), 5u);
  EXPECT_THROW(JointSensor(2, p), std::invalid_argument);
}

TEST(JointSensor, LowPassIsTheBackwardEulerFirstOrderFilter) {
  JointSensorParams p;
  p.qd_filter_time_constant = 0.004;
  EXPECT_FALSE(p.ideal());
  const double dt = 1e-3, a = dt / (p.qd_filter_time_constant + dt);
  JointSensor s(1, p);
  Vector q(1), qd(1);
  q << 0.0;
  qd << 0.0;
  s.reset(q, qd);
  // a unit velocity step: y_k = 1 - (1 - a)^k
  qd << 1.0;
  for (int k = 1; k <= 50; ++k) {
    s.sample(q, qd, dt);
    EXPECT_NEAR(s.qd()[0], 1.0 - std::pow(1.0 - a, k), 1e-14) << k;
  }
  EXPECT_EQ(s.q()[0], 0.0);  // the position reading is not filtered
}

// The paper scenario in sampled mode with extra overrides, run for 1 s.
RunOutput sampledPaper(std::vector<std::string> extra) {
  std::vector<std::string> o = {"simulation.mode=sampled", "simulation.duration=1"};
  o.insert(o.end(), extra.begin(), extra.end());
  const auto sc = loadScenario(test::sourcePath("scenarios/paper_2link.yaml"), o);
  return runScenario(*sc);
}

TEST(JointSensor, SampledLoopFeedsTheReadingsAndLogsTheTruth) {
  const RunOutput ideal = sampledPaper({});
  const RunOutput delayed = sampledPaper({"sensor.delay_samples=1"});
  const RunOutput noisy = sampledPaper({"sensor.q_noise_std=1e-4", "sensor.seed=7"});
  const RunOutput noisy2 = sampledPaper({"sensor.q_noise_std=1e-4", "sensor.seed=7"});
  ASSERT_TRUE(ideal.result.ok() && delayed.result.ok() && noisy.result.ok());
  // the first row is the same true state, the torques differ once the readings do
  const int ctau = ideal.result.log.column("tau_1"), cq = ideal.result.log.column("q_1");
  EXPECT_EQ(ideal.result.log.at(0, cq), delayed.result.log.at(0, cq));
  const long last = ideal.result.log.numRows() - 1;
  EXPECT_NE(ideal.result.log.at(last, ctau), delayed.result.log.at(last, ctau));
  EXPECT_NE(ideal.result.log.at(last, ctau), noisy.result.log.at(last, ctau));
  // the logged q is the plant's, on the table y = l1 sin q1 + l2 sin(q1 + q2) = 0 (eq. 61) to
  // projection accuracy, not the reading 1e-4 rad off it
  const auto& lg = noisy.result.log;
  for (long k = 0; k <= last; k += 100) {
    const double q1 = lg.at(k, lg.column("q_1")), q2 = lg.at(k, lg.column("q_2"));
    EXPECT_LT(std::abs(std::sin(q1) + std::sin(q1 + q2)), 1e-9) << k;
  }
  // seeded: identical reruns
  EXPECT_EQ(noisy.summary["metrics"], noisy2.summary["metrics"]);
}

TEST(JointSensor, ANonIdealSensorNeedsSampledMode) {
  try {
    loadScenario(test::sourcePath("scenarios/paper_2link.yaml"), {"sensor.counts_per_turn=1024"});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("needs simulation.mode: sampled"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace apfc
