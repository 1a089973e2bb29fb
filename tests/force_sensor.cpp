// The simulated force sensor: a first-order lag (step response 1 - exp(-t / tau) with
// tau = 1 / (2 pi f_c), exact at every reading), a constant bias, seeded white noise that repeats
// with the seed and has the configured spread, and validation of its parameters.
#include "apfc/sim/force_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace apfc;

TEST(ForceSensor, FilterIsAFirstOrderLag) {
  ForceSensorParams p;
  p.bandwidth = 5.0;  // tau = 1 / (2 pi 5) = 31.8 ms
  ForceSensor s(1, p);
  s.reset(Vector::Zero(1));
  const double tau = 1.0 / (2.0 * M_PI * p.bandwidth), dt = 1e-4;
  const Vector one = Vector::Ones(1);
  double t = 0.0, t_cross = -1.0, prev = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double y = s.measure(dt, one)[0];
    t = k * dt;
    // exact discretisation of the lag for a held input: y(t_k) = 1 - exp(-t_k / tau)
    ASSERT_NEAR(y, -std::expm1(-t / tau), 1e-12) << "t = " << t;
    if (t_cross < 0 && y >= 1.0 - std::exp(-1.0) && prev < 1.0 - std::exp(-1.0)) t_cross = t;
    prev = y;
  }
  // 63.2% reached at t = tau, to within one reading
  EXPECT_NEAR(t_cross, tau, dt);
}

TEST(ForceSensor, NoFilterAndBias) {
  ForceSensorParams p;
  p.bandwidth = 0.0;
  p.bias = 0.25;
  ForceSensor s(2, p);
  s.reset(Vector::Zero(2));
  Vector lam(2);
  lam << 6.0, -1.5;
  const Vector& m = s.measure(1e-3, lam);
  EXPECT_DOUBLE_EQ(m[0], 6.25);
  EXPECT_DOUBLE_EQ(m[1], -1.25);
  EXPECT_DOUBLE_EQ(ForceSensor::filterGain(0.0, 1e-3), 1.0);
  EXPECT_NEAR(ForceSensor::filterGain(100.0, 1e-3), 1.0 - std::exp(-2.0 * M_PI * 0.1), 1e-15);
}

TEST(ForceSensor, NoiseRepeatsWithTheSeedAndHasItsSpread) {
  ForceSensorParams p;
  p.bandwidth = 0.0;
  p.noise_std = 0.3;
  p.seed = 7;
  const int N = 20000;
  auto sequence = [&](const ForceSensorParams& q) {
    ForceSensor s(1, q);
    s.reset(Vector::Zero(1));
    Vector out(N);
    const Vector six = Vector::Constant(1, 6.0);
    for (int k = 0; k < N; ++k) out[k] = s.measure(1e-3, six)[0];
    return out;
  };
  const Vector a = sequence(p), b = sequence(p);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);  // identical, bit for bit
  ForceSensorParams p2 = p;
  p2.seed = 8;
  EXPECT_GT((a - sequence(p2)).cwiseAbs().maxCoeff(), 0.1);
  // mean 6 and standard deviation 0.3: sampling errors 0.3 / sqrt(N) = 0.002 and ~0.5%
  const double mean = a.mean();
  const double sd = std::sqrt((a.array() - mean).square().sum() / (N - 1));
  EXPECT_NEAR(mean, 6.0, 0.01);
  EXPECT_NEAR(sd, 0.3, 0.3 * 0.03);
  // reset restarts the sequence
  ForceSensor s(1, p);
  s.reset(Vector::Zero(1));
  const Vector six = Vector::Constant(1, 6.0);
  const double first = s.measure(1e-3, six)[0];
  s.measure(1e-3, six);
  s.reset(Vector::Zero(1));
  EXPECT_EQ(s.measure(1e-3, six)[0], first);
}

TEST(ForceSensor, ValidatesItsParameters) {
  auto bad = [](auto edit, const char* key) {
    ForceSensorParams p;
    edit(p);
    try {
      ForceSensor s(1, p);
      ADD_FAILURE() << "accepted a bad " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  bad([](ForceSensorParams& p) { p.bandwidth = -1.0; }, "force_sensor.bandwidth");
  bad([](ForceSensorParams& p) { p.noise_std = -0.1; }, "force_sensor.noise_std");
  bad([](ForceSensorParams& p) { p.bias = std::nan(""); }, "force_sensor.bias");
}
