// controller.tuning: auto in the loader (src/scenario/read_tuning.cpp): the gains a file leaves out
// are the design's (control/tuning.hpp), explicit gains win, explicit gains that violate the
// sampled loop's margin are warned about with the number, tuning: off keeps the table's defaults,
// and summary.json carries the tuning block and the observability floor. The shipped iiwa
// sensorless file, which names no gain, does better than the hand-tuned file it replaced.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/tuning_problem.hpp"
#include "tune_command.hpp"

namespace apfc {
namespace {

// The scenario file of random arm seed (its URDF beside it), sampled at 1 kHz, 20 % low.
std::string writeArm(std::uint64_t seed) {
  const rbd::RandomArm arm = rbd::randomArm(seed);
  const auto dir = std::filesystem::temp_directory_path() / "apfc_tuning_auto";
  std::filesystem::create_directories(dir);
  const std::string stem = "arm_" + std::to_string(seed);
  std::ofstream(dir / (stem + ".urdf")) << arm.urdf;
  std::ofstream(dir / (stem + ".yaml"))
      << arm.scenarioYaml(stem + ".urdf")
      << "  theta_hat0_scale: 0.8\ninitial:\n  from_reference: true\nsimulation:\n  mode: "
         "sampled\n  control_rate: 1000\n"
         "  duration: 1.0\n  output_dt: 0.01\n";
  return (dir / (stem + ".yaml")).string();
}

TEST(TuningAuto, FillsTheGainsTheFileLeavesOut) {
  const std::string file = writeArm(1);
  const auto sc = loadScenario(file);
  const TuningResult g = designGains(scenarioTuningProblem(*sc));
  const int n = sc->model->nq();
  EXPECT_LT((sc->paper.K_v - g.K_v).norm(), 1e-12 * g.K_v.norm());
  EXPECT_LT((Vector(sc->paper.P.diagonal()) - g.P).norm(), 1e-12 * g.P.norm());
  EXPECT_EQ(sc->paper.eps_min, g.eps_min);
  EXPECT_LT((Vector(sc->paper.Gamma1.diagonal()) - g.Gamma1).norm(), 1e-12 * g.Gamma1.norm());
  EXPECT_EQ(sc->paper.composite.gain, g.composite_gain);
  EXPECT_EQ(sc->paper.composite.filter_bandwidth, g.filter_bandwidth);
  const auto& block = sc->values["controller"]["tuning_design"];
  EXPECT_EQ(block["designed"].size(), 6u);
  EXPECT_TRUE(block["margins"]["stable"].get<bool>());
  EXPECT_LT(block["margins"]["sampled_loop_bound"].get<double>(), 2.0);
  EXPECT_TRUE(sc->warnings.empty()) << sc->warnings.front();
  EXPECT_GT(n, 2);
}

TEST(TuningAuto, ExplicitGainsWinAndAViolationIsWarnedWithItsNumber) {
  const std::string file = writeArm(1);
  const auto sc = loadScenario(file, {"controller.K_v=2000", "controller.eps_min=0.01"});
  EXPECT_EQ(sc->paper.K_v(0, 0), 2000.0);
  EXPECT_EQ(sc->paper.eps_min, 0.01);
  // the rest designed
  const TuningResult g = designGains(scenarioTuningProblem(*sc));
  EXPECT_LT((Vector(sc->paper.P.diagonal()) - g.P).norm(), 1e-12 * g.P.norm());
  ASSERT_EQ(sc->warnings.size(), 1u);
  const std::string& w = sc->warnings[0];
  EXPECT_NE(w.find("K_v, eps_min"), std::string::npos) << w;
  EXPECT_NE(w.find("sampled loop"), std::string::npos) << w;
  const double bound =
      sc->values["controller"]["tuning_design"]["margins"]["sampled_loop_bound"].get<double>();
  EXPECT_GT(bound, 2.0);
  std::printf("warning: %s\n", w.c_str());
}

TEST(TuningAuto, OffKeepsTheTablesDefaults) {
  const auto sc = loadScenario(writeArm(1), {"controller.tuning=off"});
  EXPECT_EQ(sc->paper.K_v(0, 0), 30.0);
  EXPECT_EQ(sc->paper.P(0, 0), 3.0);
  EXPECT_EQ(sc->paper.eps_min, 0.0);
  EXPECT_EQ(sc->paper.Gamma1(0, 0), 10.0);
  EXPECT_EQ(sc->paper.composite.gain, 1000.0);
  EXPECT_FALSE(sc->values["controller"].contains("tuning_design"));
}

TEST(TuningAuto, SummaryHasTheTuningBlockAndTheFloor) {
  const auto sc = loadScenario(writeArm(2), {"simulation.duration=0.2"});
  const RunOutput out = runScenario(*sc);
  ASSERT_TRUE(out.summary.contains("tuning"));
  EXPECT_TRUE(out.summary["tuning"]["margins"].contains("sampled_loop_bound"));
  const auto& m = out.summary["metrics"];
  ASSERT_TRUE(m.contains("force_error_floor"));
  EXPECT_GE(m["force_error_floor"].get<double>(), 0.0);
  EXPECT_GT(m["force_error_floor_cutoff"].get<double>(), 0.0);
}

TEST(TuningAuto, TunesOutputPastedBackReproducesTheRunsGains) {
  // `apfc tune` on a file without gains (natural composite law, the least-squares metric), its
  // YAML pasted into the controller block: every gain explicit, the same doubles as designed,
  // and the metric with its forgetting and cutoff schedule kept (a named composite.gain alone
  // selects the plain metric)
  const rbd::RandomArm arm = rbd::randomArm(3);
  const auto dir = std::filesystem::temp_directory_path() / "apfc_tuning_auto";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "arm_3.urdf") << arm.urdf;
  const std::string head =
      arm.scenarioYaml("arm_3.urdf") + "  adaptation: natural_composite\n  theta_hat0_scale: 0.8\n";
  const std::string tail =
      "initial:\n  from_reference: true\nsimulation:\n  mode: sampled\n  control_rate: 1000\n"
      "  duration: 2.0\n";
  const std::vector<std::string> sets = {"robot.parameterization=full"};
  std::ofstream(dir / "tune_0.yaml") << head << tail;
  const auto a = loadScenario((dir / "tune_0.yaml").string(), sets);
  std::ostringstream yaml;
  ASSERT_EQ(cli::tuneCommand(*a, yaml), 0);
  EXPECT_NE(yaml.str().find("metric: least_squares"), std::string::npos) << yaml.str();
  EXPECT_NE(yaml.str().find("cutoff: "), std::string::npos);
  EXPECT_NE(yaml.str().find("forgetting: "), std::string::npos);
  EXPECT_NE(yaml.str().find("cutoff_time: "), std::string::npos);
  std::ofstream(dir / "tune_1.yaml") << head << yaml.str() << tail;
  const auto b = loadScenario((dir / "tune_1.yaml").string(), sets);
  EXPECT_EQ(b->values["controller"]["tuning_design"]["designed"].size(), 0u);
  EXPECT_EQ(b->values["controller"]["tuning_design"]["explicit"].size(), 6u);
  EXPECT_EQ(a->paper.K_v, b->paper.K_v);
  EXPECT_EQ(a->paper.P, b->paper.P);
  EXPECT_EQ(a->paper.eps_min, b->paper.eps_min);
  EXPECT_EQ(a->paper.Gamma1, b->paper.Gamma1);
  EXPECT_EQ(a->paper.composite.gain, b->paper.composite.gain);
  EXPECT_EQ(a->paper.composite.filter_bandwidth, b->paper.composite.filter_bandwidth);
  EXPECT_TRUE(b->paper.composite.least_squares);
  EXPECT_EQ(a->paper.composite.least_squares, b->paper.composite.least_squares);
  EXPECT_EQ(a->paper.composite.forgetting, b->paper.composite.forgetting);
  EXPECT_EQ(a->paper.composite.cutoff, b->paper.composite.cutoff);
  EXPECT_EQ(a->paper.composite.cutoff_start, b->paper.composite.cutoff_start);
  EXPECT_EQ(a->paper.composite.cutoff_time, b->paper.composite.cutoff_time);
  EXPECT_TRUE(b->warnings.empty()) << b->warnings.front();
}

TEST(TuningAuto, TheIiwaFileWithoutGainsBeatsTheHandTunedOne) {
  // scenarios/iiwa14_table_sensorless.yaml: every gain designed, natural composite law, 8 s. The
  // hand-tuned file (iiwa14_table_sensorless_hand.yaml) reaches 1.275 N and 6.6e-4 rad
  const auto sc =
      loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  const auto& block = sc->values["controller"]["tuning_design"];
  EXPECT_EQ(block["designed"].size(), 6u);
  EXPECT_TRUE(block["explicit"].empty());
  const RunOutput out = runScenario(*sc);
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  std::printf("iiwa14 designed: force %.4g N (floor %.3g N), tracking %.3g rad\n",
              out.metrics.max_force_err_second_half,
              out.summary["metrics"]["force_error_floor"].get<double>(),
              out.metrics.max_pos_err_last_quarter);
  EXPECT_LT(out.metrics.max_force_err_second_half, 1.275);
  EXPECT_LT(out.metrics.max_pos_err_last_quarter, 6.6e-4);
}

}  // namespace
}  // namespace apfc
