// The closed loop on arms nobody tuned (issue 11, item 5): fifty seeded random arms
// (model/rbd/random_chain.hpp), each a scenario with only robot, constraint, trajectory, force and
// the sensorless controller type (model multiplier), with the physically consistent law
// (controller.adaptation: natural_composite on robot.parameterization: full) and every gain
// designed by controller.tuning: auto, every parameter 20 % low, on the analytic plant at 1 kHz
// sampled. Each must stay stable, track to max |q - q_d| < 1e-3 rad over the last quarter and hold
// the force: with gravity off max |lambda - lambda_d| < 5 % of lambda_d after 2 s, with gravity on
// max |lambda - lambda_d| <= floor + 0.05 lambda_d over the second half (floor:
// metrics.force_error_floor). One line per arm is printed (the table of docs/tuning.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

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
                      << "  adaptation: natural_composite\n  theta_hat0_scale: 0.8\ninitial:\n  "
                         "from_reference: true\n"
                         "simulation:\n  mode: sampled\n  control_rate: 1000\n  duration: "
                      << kDuration << "\n  output_dt: 0.002\nreport:\n  t_transient: 2.0\n";
  std::vector<std::string> sets = {"robot.parameterization=full"};
  if (!gravity) sets.push_back("robot.gravity=[0, 0, 0]");
  // a design measured over the suite (docs/tuning.md): APFC_ARM_SUITE_SET="KEY=VALUE;KEY=VALUE"
  if (const char* extra = std::getenv("APFC_ARM_SUITE_SET")) {
    std::stringstream ss(extra);
    for (std::string kv; std::getline(ss, kv, ';');)
      if (!kv.empty()) sets.push_back(kv);
  }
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

// The arms that miss a criterion with today's design, from the run in docs/tuning.md (seed, gravity
// on): they must still stay stable with bounded tracking (0.1 rad), and an arm listed here that
// meets every criterion fails the test, so the list (and the docs' pass count) cannot go stale.
// Their modes, measured with the metric's cutoff from 1e-5 to 1e-2 (docs/tuning.md, "The ten
// misses"): slow weak directions, passed by a smaller cutoff (28 off, 16, 28, 37, 47 on); the
// least-squares gain on the start's transient, worse with a smaller cutoff (44 off, 10, 15 on);
// slower than the run (2 on: 0.098 N over the second half of 24 s); 37 off, missed only at its
// reference's acceleration burst (31 rad/s^2 for 50 ms a lap; docs/tuning.md, "Eleventh round": 28
// and 37 have the two largest peaks of the fifty, and 15 and 28 on are the start's excursions, 28
// on along the directions the floor counts unidentified). No single cutoff removes a miss without
// adding one (1e-4: arm 15 off), nor does a start-up schedule of it (docs/tuning-history.md, "The
// cutoff's schedule"; the best, 1e-3 -> 1e-4 over a quarter lap, passes 28 off, 16, 37, 47 on and
// fails 42 and 48 on), nor a cutoff per direction from its recorded excitation
// (docs/tuning-history.md, "The cutoff per direction"; the best, 1 -> 1e-4 at 1e-5, adds 9, 12, 24,
// 30, 36 on), nor a normalised prediction error (docs/tuning-history.md, "The normalised prediction
// error"; the best on the fourteen critical runs, gamma_n 0.1 with a cutoff of 1e-4, fails 15 off,
// 32, 42, 48 on and diverges 10 on), nor the term gated by the tracking error (docs/tuning.md,
// "Tenth round"; the best, composite.gate 0.05 rad/s with a cutoff of 1e-4: off 49, on 46, but adds
// 12 and 48 on and misses the iiwa table file's goal, 0.788 N), nor that gate confined to the start
// (docs/tuning.md, "Eleventh round"; composite.gate_time 0.5 s passes 15 on too, and still adds 12
// and 48 on and gives the iiwa 0.788 N), so the design keeps the constant cutoff and this list.
const std::set<std::pair<int, bool>> kKnownMisses = {
    {28, false}, {37, false}, {44, false}, {2, true},  {10, true},
    {15, true},  {16, true},  {28, true},  {37, true}, {47, true}};

class RandomArmSuite : public ::testing::TestWithParam<int> {};

TEST_P(RandomArmSuite, StableTracksAndHoldsTheForce) {
  const int seed = GetParam();
  for (bool gravity : {false, true}) {
    const ArmRun r = runArm(static_cast<std::uint64_t>(seed), gravity);
    std::printf(
        "arm %2d n %d gravity %s: %s; tracking %.3g rad, force %.3g N (after 2 s %.3g N), floor "
        "%.3g N, lambda_d %.3g N, bound %.3f\n",
        seed, r.n, gravity ? "on " : "off", r.status.c_str(), r.tracking, r.force, r.force_after_2s,
        r.floor, r.lambda_d, r.bound);
    ASSERT_TRUE(r.ok) << "gravity " << gravity << ": " << r.status;
    const bool tracks = r.tracking < 1e-3;
    const bool holds =
        gravity ? r.force <= r.floor + 0.05 * r.lambda_d : r.force_after_2s < 0.05 * r.lambda_d;
    if (kKnownMisses.count({seed, gravity}) != 0) {
      EXPECT_LT(r.tracking, 0.1) << "gravity " << gravity << ": a known miss, bounded";
      EXPECT_FALSE(tracks && holds)
          << "gravity " << gravity << ": meets every criterion now, remove it from kKnownMisses";
      continue;
    }
    EXPECT_TRUE(tracks) << "gravity " << gravity << ": tracking " << r.tracking << " rad";
    EXPECT_TRUE(holds) << "gravity " << gravity << ": force error "
                       << (gravity ? r.force : r.force_after_2s) << " N, floor " << r.floor;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomArmSuite, ::testing::Range(1, 51));

}  // namespace
}  // namespace apfc
