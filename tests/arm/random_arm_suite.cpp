// The closed loop on arms nobody tuned (issue 11, item 5): fifty seeded random arms
// (model/rbd/random_chain.hpp), each a scenario with only robot, constraint, trajectory, force and
// the sensorless controller type (model multiplier, composite adaptation; every gain designed by
// controller.tuning: auto), every parameter 20 % low, on the analytic plant at 1 kHz sampled.
// Each must stay stable, track to max |q - q_d| < 1e-3 rad over the last quarter and hold the
// force: with gravity off max |lambda - lambda_d| < 5 % of lambda_d after 2 s, with gravity on
// max |lambda - lambda_d| <= floor + 0.05 lambda_d over the second half (floor:
// metrics.force_error_floor). One line per arm is printed (the table of docs/tuning.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/scenario/run.hpp"

namespace apfc {
namespace {

constexpr double kDuration = 8.0;  // two laps of the circle [s]

struct ArmRun {
  bool ok = false;
  std::string status;
  int n = 0;
  double tracking = 0.0, force = 0.0, force_after_2s = 0.0, floor = 0.0, lambda_d = 0.0;
  double bound = 0.0;
};

ArmRun runArm(std::uint64_t seed, bool gravity) {
  const rbd::RandomArm arm = rbd::randomArm(seed);
  const auto dir = std::filesystem::temp_directory_path() / "apfc_random_arm_suite";
  std::filesystem::create_directories(dir);
  const std::string stem = "arm_" + std::to_string(seed);
  std::ofstream(dir / (stem + ".urdf")) << arm.urdf;
  const std::string file = (dir / (stem + (gravity ? "_g" : "_0") + ".yaml")).string();
  std::ofstream(file) << arm.scenarioYaml(stem + ".urdf")
                      << "  theta_hat0_scale: 0.8\ninitial:\n  from_reference: true\n"
                         "simulation:\n  mode: sampled\n  control_rate: 1000\n  duration: "
                      << kDuration << "\n  output_dt: 0.002\nreport:\n  t_transient: 2.0\n";
  std::vector<std::string> sets;
  if (!gravity) sets.push_back("robot.gravity=[0, 0, 0]");
  ArmRun r;
  const auto sc = loadScenario(file, sets);
  const RunOutput out = runScenario(*sc);
  r.n = sc->model->nq();
  r.lambda_d = arm.lambda_d;
  r.ok = out.result.ok();
  r.status = r.ok ? "ok" : out.result.message;
  r.tracking = out.metrics.max_pos_err_last_quarter;
  r.force = out.metrics.max_force_err_second_half;
  r.force_after_2s = out.metrics.max_force_err_after_transient;
  const auto& m = out.summary["metrics"];
  r.floor = m["force_error_floor"].is_number() ? m["force_error_floor"].get<double>() : 0.0;
  if (out.summary.contains("tuning"))
    r.bound = out.summary["tuning"]["margins"]["sampled_loop_bound"].get<double>();
  return r;
}

class RandomArmSuite : public ::testing::TestWithParam<int> {};

TEST_P(RandomArmSuite, StableTracksAndHoldsTheForce) {
  const auto seed = static_cast<std::uint64_t>(GetParam());
  for (bool gravity : {false, true}) {
    const ArmRun r = runArm(seed, gravity);
    std::printf(
        "arm %2d n %d gravity %s: %s; tracking %.3g rad, force %.3g N (after 2 s %.3g N), floor "
        "%.3g N, lambda_d %.3g N, bound %.3f\n",
        GetParam(), r.n, gravity ? "on " : "off", r.status.c_str(), r.tracking, r.force,
        r.force_after_2s, r.floor, r.lambda_d, r.bound);
    ASSERT_TRUE(r.ok) << "gravity " << gravity << ": " << r.status;
    EXPECT_LT(r.tracking, 1e-3) << "gravity " << gravity;
    if (gravity)
      EXPECT_LE(r.force, r.floor + 0.05 * r.lambda_d);
    else
      EXPECT_LT(r.force_after_2s, 0.05 * r.lambda_d);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomArmSuite, ::testing::Range(1, 51));

}  // namespace
}  // namespace apfc
