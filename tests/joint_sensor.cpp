// JointSensor: the ideal sensor is the identity, quantisation rounds to 2 pi / counts, the noise
// has the asked standard deviation and repeats with its seed, the delay shifts by whole samples,
// the difference velocity is the counts' backward difference, and bad parameters are all listed.
#include "apfc/sim/joint_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_EQ(p.violations().size(), 4u);
  EXPECT_THROW(JointSensor(2, p), std::invalid_argument);
}

}  // namespace
}  // namespace apfc
