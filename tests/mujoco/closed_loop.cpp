// The paper's controller and gains (scenarios/paper_2link.yaml, sampled at 1 kHz) on the MuJoCo
// two-link pressing on its compliant table: the position converges as Theorem 1 says, the contact
// force stays within the bound measured here, the tool never leaves the table, and reruns are
// bit-identical. A table out of reach is refused at configuration, a reachable table the controller
// never touches ends the run with "no contact" instead of running on uncontrolled, and the loop
// still converges with quantised, noisy, delayed encoders (SimulationOptions::sensor).
#include <gtest/gtest.h>

#include <iostream>

#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

struct UnilateralRun {
  SimulationResult result;
};

// One paper run on two_link.xml, kept for the tests that read it.
const UnilateralRun& unilateral() {
  static const UnilateralRun run = [] {
    UnilateralRun r;
    auto sc = paperScenario();
    MujocoPlant plant(twoLinkOptions(false), sc->constraint.get());
    r.result = runPaper(*sc, plant);
    return r;
  }();
  return run;
}

double maxPositionError(const TrajectoryLog& log, double t_from) {
  return std::max(maxAbsDiff(log, "q_1", "qd_1", t_from), maxAbsDiff(log, "q_2", "qd_2", t_from));
}

TEST(MujocoClosedLoop, PaperControllerOnTheCompliantTable) {
  const auto& res = unilateral().result;
  ASSERT_TRUE(res.ok()) << res.message;
  const auto& log = res.log;
  ASSERT_EQ(log.numRows(), 20001);
  const double e_first = maxPositionError(log, 0.0);
  const double e_last = maxPositionError(log, 15.0);
  const double f_max = maxAbs(log, "lambda_1", 1.0);
  const double f_err = maxAbsDiff(log, "lambda_1", "lambda_d_1", 1.0);
  const double f_mean = mean(log, "lambda_1", 10.0);
  const double phi = maxAbs(log, "phi", 1.0);
  double f_min = 1e9;
  for (long k = 0; k < log.numRows(); ++k)
    if (log.at(k, 0) >= 1.0) f_min = std::min(f_min, log.at(k, log.column("lambda_1")));
  std::cout << "[ info ] paper controller on two_link.xml, 20 s at 1 kHz: max |q - q_d| " << e_first
            << " rad overall, " << e_last << " rad over t >= 15 s; lambda_1 in [" << f_min << ", "
            << f_max << "] N after 1 s, mean " << f_mean
            << " N over t >= 10 s, max |lambda - lambda_d| " << f_err << " N; max |Phi| " << phi
            << " m after 1 s; wall " << res.wall_time << " s\n";
  // Theorem 1: q -> q_d, to the analytic plant's bound (tests/paper_closed_loop.cpp); the soft
  // contact's ~1e-4 m offset of the tool costs ~1e-4 rad
  EXPECT_GT(e_first, 0.1);
  EXPECT_LT(e_last, 1e-3);
  // the force: in contact all along (measured 10.3..13.6 N after 1 s), near (1 + K_f) lambda_d =
  // 12 N as on the analytic plant, whose bound |lambda - lambda_d| < 8 N it keeps
  EXPECT_GT(f_min, 8.0);
  EXPECT_LT(f_max, 16.0);
  EXPECT_LT(f_err, 8.0);
  EXPECT_NEAR(f_mean, 12.0, 1.0);
  // the tool stays within the contact's compliance of the controller's table y = y0: the
  // penetration (Phi = y - y0 > 0 into the table) is 0.15 mm at most
  EXPECT_LT(phi, 3e-4);
}

TEST(MujocoClosedLoop, RerunsAreBitIdentical) {
  auto sc = paperScenario();
  MujocoPlant plant(twoLinkOptions(false), sc->constraint.get());
  const SimulationResult again = runPaper(*sc, plant);
  const auto& a = unilateral().result.log;
  const auto& b = again.log;
  ASSERT_TRUE(again.ok()) << again.message;
  ASSERT_EQ(a.numRows(), b.numRows());
  ASSERT_EQ(a.numColumns(), b.numColumns());
  long differing = 0;
  for (long k = 0; k < a.numRows(); ++k)
    for (int c = 0; c < a.numColumns(); ++c)
      if (!(a.at(k, c) == b.at(k, c))) ++differing;
  EXPECT_EQ(differing, 0);
  // and a second run on the same plant object (reset restores everything)
  const SimulationResult third = runPaper(*sc, plant, 2.0);
  ASSERT_TRUE(third.ok());
  for (long k = 0; k < third.log.numRows(); ++k)
    for (int c = 0; c < a.numColumns(); ++c) ASSERT_EQ(third.log.at(k, c), a.at(k, c));
}

TEST(MujocoClosedLoop, TableOutOfReachIsRefused) {
  auto sc = paperScenario();
  MujocoPlantOptions o = twoLinkOptions(false);
  o.table_shift = Eigen::Vector3d(0.0, 3.0, 0.0);  // contact face at y = 3.01 m, reach 2.01 m
  try {
    MujocoPlant plant(o, sc->constraint.get());
    FAIL() << "expected the plant to refuse an unreachable table";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("out of the tool's reach"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no contact is possible"), std::string::npos);
  }
  o.check_reachable = false;  // the check can be turned off; the run-time policy still catches it
  MujocoPlant unchecked(o, sc->constraint.get());
  EXPECT_FALSE(unchecked.reach().checked);
  const SimulationResult r = runPaper(*sc, unchecked, 2.0);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(std::string(unchecked.lastError()).find("no contact"), std::string::npos);
}

TEST(MujocoClosedLoop, ATableNeverTouchedEndsTheRunWithNoContact) {
  // reachable (0.51 m from the base, reach 2.01 m) but 0.5 m off the controller's y0 = 0
  auto sc = paperScenario();
  MujocoPlantOptions o = twoLinkOptions(false);
  o.table_shift = Eigen::Vector3d(0.0, 0.5, 0.0);
  MujocoPlant plant(o, sc->constraint.get());
  EXPECT_TRUE(plant.reach().checked);
  EXPECT_TRUE(plant.reach().reachable());
  const SimulationResult r = runPaper(*sc, plant, 5.0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status, Status::Diverged);
  EXPECT_NEAR(r.t_end, o.contact_loss_timeout, 2e-3);
  EXPECT_NE(std::string(plant.lastError()).find("no contact between the tool and the table"),
            std::string::npos)
      << plant.lastError();
}

TEST(MujocoClosedLoop, ConvergesWithQuantisedNoisyDelayedEncoders) {
  auto sc = paperScenario();
  // the one encoder path: simulateSampled's JointSensor, the MuJoCo plant reporting the truth
  JointSensorParams sensor;
  sensor.counts_per_turn = 1L << 18;  // 2^18 counts per turn: 24 urad steps
  sensor.q_noise_std = 1e-5;
  sensor.qd_noise_std = 1e-3;
  sensor.delay_samples = 1;
  sensor.seed = 7;
  MujocoPlant plant(twoLinkOptions(false), sc->constraint.get());
  const SimulationResult r = runPaper(*sc, plant, -1.0, sensor);
  ASSERT_TRUE(r.ok()) << r.message << ": " << plant.lastError();
  const double e_last = maxPositionError(r.log, 15.0);
  const double f_mean = mean(r.log, "lambda_1", 10.0);
  std::cout << "[ info ] with 2^18 counts/turn, noise 1e-5 rad / 1e-3 rad/s, 1-sample delay: max "
               "|q - q_d| over t >= 15 s "
            << e_last << " rad, mean lambda_1 " << f_mean << " N\n";
  // the log holds the true q (the controller alone sees the readings): on top of the 2e-3 rad
  // bound of the readings, the one-sample delay lets q travel |qd_d| T = 1 rad/s x 1 ms
  // (measured: 2.2e-3 rad)
  EXPECT_LT(e_last, 2e-3 + 1.0 * sc->sim.control_period);
  EXPECT_NEAR(f_mean, 12.0, 1.0);
}

}  // namespace
}  // namespace apfc::mujoco_test
