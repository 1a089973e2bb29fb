// The observability floor (estimation/observability_floor.hpp) against the law's own excursions
// (docs/tuning-history.md, "Eleventh round: the three runs that never passed"). The floor counts
// the force of the part of the initial parameter error along the directions the motion cannot
// identify within the run (singular values of the stacked tangent-space regressor below the noise
// cutoff), on the premise that the law leaves that part where it started. On random arm 28 with
// gravity (the suite's scenario, 20 % low, designed gains, sampled 1 kHz) the start's transient
// moves the estimate along those very directions: evaluated with the estimate at 0.5 s and the same
// cutoff, the same floor is many times its start value, so the run's excess over the floor is an
// excursion of the law, not a floor computed too low for the task.
#include <gtest/gtest.h>

#include <cstdio>

#include "apfc/estimation/observability_floor.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/tuning_problem.hpp"
#include "suite_file.hpp"

namespace apfc {
namespace {

TEST(FloorExcursion, StartTransientMovesTheUnidentifiedDirectionsOfArm28) {
  const std::string file = suiteFile(28, "apfc_floor_excursion");
  const std::vector<std::string> sets = {"robot.parameterization=full"};
  const auto sc = loadScenario(file, sets);
  // the floor as summary.json reports it (read_tuning.cpp: the 8 s reference every 10 ms)
  const TuningProblem p = scenarioTuningProblem(*sc);
  ObservabilityFloorOptions o;
  o.Ts = sc->sim.control_period;
  o.filter_bandwidth = sc->paper.composite.filter_bandwidth;
  const Vector& theta = sc->model->parameters();
  const ObservabilityFloor f0 =
      observabilityFloor(*sc->model, *sc->constraint, theta, sc->paper.theta_hat0, p.path, 0.01, o);

  // the estimate after the start's transient
  std::vector<std::string> short_run = sets;
  short_run.push_back("simulation.duration=0.5");
  short_run.push_back("report.t_transient=0.25");
  const RunOutput out = runScenario(*loadScenario(file, short_run));
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const auto& th = out.summary["metrics"]["final_theta_hat"];
  Vector theta_hat(theta.size());
  for (Eigen::Index j = 0; j < theta.size(); ++j) theta_hat(j) = th[j].get<double>();

  // the same directions: the cutoff sigma_tau sqrt(T_s) / delta kept by scaling the noise with
  // the new estimate's relative error delta
  const ObservabilityFloor probe =
      observabilityFloor(*sc->model, *sc->constraint, theta, theta_hat, p.path, 0.01, o);
  ObservabilityFloorOptions o1 = o;
  o1.encoder_noise = o.encoder_noise * probe.delta / f0.delta;
  const ObservabilityFloor f1 =
      observabilityFloor(*sc->model, *sc->constraint, theta, theta_hat, p.path, 0.01, o1);
  std::printf(
      "arm 28, gravity on: floor %.3f N at the start, %.3f N with the estimate at 0.5 s (cutoff "
      "%.4g, %d directions; whole error %.3f -> %.3f N)\n",
      f0.floor, f1.floor, f1.cutoff, f1.unidentified, f0.error_full, f1.error_full);
  EXPECT_NEAR(f1.cutoff, f0.cutoff, 1e-9 * f0.cutoff);
  EXPECT_EQ(f1.unidentified, f0.unidentified);
  EXPECT_GT(f0.floor, 0.05);                // 0.126 N (summary.json's force_error_floor)
  EXPECT_GT(f1.floor, 5.0 * f0.floor);      // the law moved the part the motion cannot identify
  EXPECT_LT(f1.error_full, f0.error_full);  // while it removed most of the identified part
}

}  // namespace
}  // namespace apfc
