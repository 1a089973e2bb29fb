// The composite law's prediction in sampled mode (adaptation.hpp, TangentPredictionFilter::
// advance): at the true parameters the filtered tangent-space prediction error Y_f theta - tau_f
// must vanish up to the sampling's second order, whatever the arm's weight. Holding the filters'
// inputs over a sample delays them by h / 2; against the undelayed lambda_f N Phi of Y_f that left,
// on random arm 6 with gravity at 1 kHz, 0.0155 N m at the true parameters (0.0078 at 2 kHz:
// first order), which the law fitted into the force. With lambda_f N Phi delayed alike (the mean
// of its last two samples) but the torque held, 0.0054 N m (the plant's held torque straddles the
// delayed window); with the torque's input the mean of the last two torques as well (the step
// kept), 7.5e-5 N m at 1 kHz and 1.9e-5 N m at 2 kHz.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/scenario/run.hpp"

namespace apfc {
namespace {

// max pe_norm over t in [1, 2] s of random arm 6 (gravity on, full parameters, theta_hat0 =
// theta, adaptation frozen by a huge natural.gamma) sampled at rate [Hz]; and the same run's
// max |lambda - lambda_hat| over that window; filter_period [s] the composite filter's (0: the
// loop's)
void frozenRun(double rate, double& pe_max, double& lambda_err, double filter_period = 0.0) {
  const rbd::RandomArm arm = rbd::randomArm(6);
  const auto dir = std::filesystem::temp_directory_path() / "apfc_sampled_prediction";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "arm_6.urdf") << arm.urdf;
  const std::string file = (dir / "arm_6.yaml").string();
  std::ofstream(file) << arm.scenarioYaml("arm_6.urdf")
                      << "  adaptation: natural_composite\n  theta_hat0_scale: 1.0\n"
                         "  natural:\n    gamma: 1e12\ninitial:\n  from_reference: true\n"
                         "simulation:\n  mode: sampled\n  control_rate: "
                      << rate << "\n  duration: 2\n  output_dt: 0.002\n";
  std::vector<std::string> sets = {"robot.parameterization=full"};
  if (filter_period > 0.0)
    sets.push_back("controller.composite.filter_period=" + std::to_string(filter_period));
  const auto sc = loadScenario(file, sets);
  const RunOutput out = runScenario(*sc);
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const TrajectoryLog& log = out.result.log;
  const int ct = log.column("t"), cp = log.column("pe_norm");
  const int cl = log.column("lambda_1"), ch = log.column("lambda_hat_1");
  ASSERT_GE(cp, 0);
  pe_max = lambda_err = 0.0;
  for (long k = 0; k < log.numKeptRows(); ++k) {
    if (log.at(k, ct) < 1.0) continue;
    pe_max = std::max(pe_max, log.at(k, cp));
    lambda_err = std::max(lambda_err, std::abs(log.at(k, cl) - log.at(k, ch)));
  }
}

TEST(SampledPrediction, VanishesAtTheTrueParametersToSecondOrder) {
  double pe1 = 0.0, pe2 = 0.0, lam1 = 0.0, lam2 = 0.0;
  frozenRun(1000.0, pe1, lam1);
  frozenRun(2000.0, pe2, lam2);
  std::printf(
      "pe_norm at theta: %.3g N m (1 kHz), %.3g N m (2 kHz); |lambda - lambda_hat| %.3g N\n", pe1,
      pe2, lam1);
  // second order: halving h divides the error by ~4 (measured 0.25; a first-order error by 2)
  EXPECT_LT(pe1, 1e-3);
  EXPECT_LT(pe2, 0.3 * pe1) << "not second order in h";
  EXPECT_LT(lam1, 1e-2) << "the model multiplier at the true parameters";
}

TEST(SampledPrediction, DecimatedFilterResidualIsSecondOrderInItsPeriod) {
  // the filter at k h (tangent_prediction_filter.hpp): its consistent discretisation with h ->
  // k h, so the residual at the true parameters grows as (k h)^2
  double pe[4] = {0, 0, 0, 0}, lam = 0.0;
  const int ks[4] = {1, 2, 5, 10};
  for (int i = 0; i < 4; ++i) frozenRun(1000.0, pe[i], lam, ks[i] == 1 ? 0.0 : ks[i] * 1e-3);
  std::printf("pe_norm at theta, 1 kHz, k = 1, 2, 5, 10: %.3g %.3g %.3g %.3g N m\n", pe[0], pe[1],
              pe[2], pe[3]);
  // (k h)^2: from k = 5 to 10 a factor 4 (first order: 2)
  EXPECT_GT(pe[3], 3.0 * pe[2]) << "not second order in k h";
  EXPECT_LT(pe[3], 5.0 * pe[2]) << "not second order in k h";
  EXPECT_GT(pe[2], pe[1]);
}

TEST(SampledPrediction, TheDesignedIiwaFileHoldsTheFloorGoal) {
  // scenarios/iiwa14_table_sensorless.yaml (no gain named, sampled at 1 kHz): measured 0.43 N
  // against floor + 0.05 lambda_d = 0.586 N (0.63 N with the inputs as ramps over the coming
  // sample, 0.84 N held with lambda_f N Phi undelayed)
  const auto sc =
      loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  const RunOutput out = runScenario(*sc);
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const double floor = out.summary["metrics"]["force_error_floor"].get<double>();
  std::printf("iiwa14 designed, 1 kHz: force %.4g N, floor %.3g N, tracking %.3g rad\n",
              out.metrics.max_force_err_second_half, floor, out.metrics.max_pos_err_last_quarter);
  EXPECT_LE(out.metrics.max_force_err_second_half, floor + 0.05 * 10.0);
  EXPECT_LT(out.metrics.max_pos_err_last_quarter, 1e-3);
}

}  // namespace
}  // namespace apfc
