// The baseline controllers (docs/baselines.md) on the paper's section V scenario, loaded from
// scenarios/paper_2link.yaml with controller.type overridden, in both modes: each tracks q_d; the
// sensor-based ones hold lambda_d; the impedance controller produces the force its stiffness and
// offset determine; a sensor bias moves the reduced-state force by -K_F b / (1 + K_F); noisy runs
// repeat exactly; bad types and unstable sensor loops are refused at load.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <map>
#include <string>

#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

const std::string kPaper = test::sourcePath("scenarios/paper_2link.yaml");

const RunOutput& run(const std::string& type, bool sampled) {
  static std::map<std::string, RunOutput> cache;
  const std::string key = type + (sampled ? "/sampled" : "/continuous");
  auto it = cache.find(key);
  if (it == cache.end()) {
    std::vector<std::string> ov{"controller.type=" + type};
    if (sampled) ov.push_back("simulation.mode=sampled");
    it = cache.emplace(key, runScenario(*loadScenario(kPaper, ov))).first;
  }
  return it->second;
}

// max |lambda - lambda_d| and its mean over t >= t_from
struct ForceStats {
  double max_abs = 0.0, mean = 0.0;
};
ForceStats forceError(const TrajectoryLog& log, double t_from) {
  ForceStats s;
  const int cl = log.column("lambda_1"), cd = log.column("lambda_d_1");
  long count = 0;
  for (long k = 0; k < log.numRows(); ++k) {
    if (log.at(k, 0) < t_from) continue;
    const double e = log.at(k, cl) - log.at(k, cd);
    s.max_abs = std::max(s.max_abs, std::abs(e));
    s.mean += e;
    ++count;
  }
  if (count > 0) s.mean /= count;
  return s;
}

std::string loadError(const std::vector<std::string>& ov) {
  try {
    loadScenario(kPaper, ov);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Baselines, ReducedStateTracksAndHoldsTheForce) {
  // exact model, force sensor: the closed loop splits (reduced_state_controller.hpp); measured
  // (continuous / sampled 1 kHz): |q - q_d| 1.5e-14 / 1.8e-5 rad over the last quarter,
  // |lambda - lambda_d| 5e-15 / 1.5e-3 N (rms 1e-15 / 9.5e-4) over the second half
  const RunOutput& c = run("reduced_state", false);
  const RunOutput& s = run("reduced_state", true);
  ASSERT_TRUE(c.result.ok()) << c.result.message;
  ASSERT_TRUE(s.result.ok()) << s.result.message;
  EXPECT_LT(c.metrics.max_pos_err_last_quarter, 1e-10);
  EXPECT_LT(c.metrics.max_force_err_second_half, 1e-10);
  EXPECT_LT(s.metrics.max_pos_err_last_quarter, 1e-4);
  EXPECT_LT(s.metrics.max_force_err_second_half, 5e-3);
  EXPECT_LT(s.metrics.rms_force_err_second_half, 3e-3);
  // it started off the trajectory (q1(0) = 0.1, q1d(0) = 0)
  EXPECT_GT(c.metrics.rms_xb1, 0.0);
  for (const RunOutput* r : {&c, &s}) EXPECT_LT(r->metrics.max_phi, 1e-9);
}

TEST(Baselines, AdaptiveSensorTracksAndHoldsTheForce) {
  // the paper's law with the measured multiplier: position as the paper's law (1.5e-5 / 3.1e-4
  // rad), force near lambda_d instead of the paper's ~(1 + K_f) lambda_d = 12 N: measured max
  // 2.0 / 2.4 N, rms 0.63 / 1.3 N, mean 5.96 / 5.98 N over the second half
  for (bool sampled : {false, true}) {
    const RunOutput& r = run("adaptive_sensor", sampled);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    EXPECT_LT(r.metrics.max_pos_err_last_quarter, sampled ? 1e-3 : 1e-4);
    EXPECT_LT(r.metrics.max_force_err_second_half, 3.0);
    EXPECT_LT(r.metrics.rms_force_err_second_half, sampled ? 2.0 : 1.0);
    EXPECT_NEAR(r.metrics.mean_lambda_second_half, 6.0, 0.1);
    EXPECT_LT(r.metrics.max_phi, 1e-9);
    // lambda_hat is the sensor's 100 Hz reading; the force chatters with the robust term du once
    // eps ~ 0 (sampled: a two-sample cycle 5.0 / 7.2 N), faster than the filter: rms(lambda -
    // lambda_hat) measured 0.52 / 1.7 N
    EXPECT_LT(r.metrics.rms_est_err_second_half, sampled ? 2.5 : 0.8);
  }
}

TEST(Baselines, ImpedanceTracksWithTheForceItsStiffnessDetermines) {
  // joint PD K = 400, D = 40, no inertia compensation: measured |q - q_d| 2.1e-3 rad over the
  // last quarter in both modes. The force is not lambda_d: at rest lambda = (J K^-1 J^T)^-1 J
  // (q_r - q) ~ (J K^-1 J^T)^-1 lambda_d / k_env, here 6 / cos^2(q1) in [6, 21] N; measured
  // within 0.58 N of that prediction (the rest is the arm's own inertia along the normal)
  auto sc = loadScenario(kPaper, {"controller.type=impedance"});
  const int n = sc->model->nq();
  auto cdata = sc->constraint->createData();
  Matrix J(1, n);
  const Matrix Kinv = sc->impedance.K.inverse();
  for (bool sampled : {false, true}) {
    const RunOutput& r = run("impedance", sampled);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    EXPECT_LT(r.metrics.max_pos_err_last_quarter, 5e-3);
    EXPECT_GT(r.metrics.max_pos_err_last_quarter, 1e-4);  // a PD without feedforward lags
    const auto& log = r.result.log;
    double worst = 0.0, lo = 1e9, hi = 0.0;
    for (long k = 0; k < log.numRows(); ++k) {
      if (log.at(k, 0) < 10.0) continue;
      Vector qd(n);
      for (int i = 0; i < n; ++i) qd[i] = log.at(k, log.column("qd_" + std::to_string(i + 1)));
      sc->constraint->jacobian(qd, *cdata, J);
      const double k_normal = 1.0 / (J * Kinv * J.transpose())(0, 0);
      const double predicted = k_normal * 6.0 / sc->impedance.k_env;
      const double lam = log.at(k, log.column("lambda_1"));
      worst = std::max(worst, std::abs(lam - predicted));
      lo = std::min(lo, lam);
      hi = std::max(hi, lam);
    }
    EXPECT_LT(worst, 1.0);
    EXPECT_GT(hi - lo, 10.0);  // the force follows the pose, not lambda_d
    EXPECT_GT(r.metrics.max_force_err_second_half, 10.0);
  }
}

TEST(Baselines, SensorBiasShiftsTheReducedStateForceAsPredicted) {
  // lambda = lambda_d - K_F (lambda + b - lambda_d)  =>  lambda - lambda_d = -K_F b / (1 + K_F)
  const double b = 0.6, KF = 0.5;
  for (const char* mode : {"continuous", "sampled"}) {
    auto sc =
        loadScenario(kPaper, {"controller.type=reduced_state", "force_sensor.bias=0.6",
                              "simulation.duration=4", std::string("simulation.mode=") + mode});
    const RunOutput r = runScenario(*sc);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    const ForceStats f = forceError(r.result.log, 2.0);
    EXPECT_NEAR(f.mean, -KF * b / (1.0 + KF), 2e-3) << mode;
  }
}

TEST(Baselines, NoisySensorRunsRepeatExactly) {
  const std::vector<std::string> ov{"controller.type=reduced_state", "simulation.mode=sampled",
                                    "simulation.duration=3", "force_sensor.noise_std=0.5",
                                    "force_sensor.seed=42"};
  const RunOutput a = runScenario(*loadScenario(kPaper, ov));
  const RunOutput b = runScenario(*loadScenario(kPaper, ov));
  auto ov2 = ov;
  ov2.back() = "force_sensor.seed=43";
  const RunOutput c = runScenario(*loadScenario(kPaper, ov2));
  ASSERT_TRUE(a.result.ok() && b.result.ok() && c.result.ok());
  ASSERT_EQ(a.result.log.numRows(), b.result.log.numRows());
  double diff_ab = 0.0, diff_ac = 0.0;
  const int cl = a.result.log.column("lambda_1");
  for (long k = 0; k < a.result.log.numRows(); ++k)
    for (int col = 0; col < a.result.log.numColumns(); ++col) {
      diff_ab = std::max(diff_ab, std::abs(a.result.log.at(k, col) - b.result.log.at(k, col)));
      if (col == cl)
        diff_ac = std::max(diff_ac, std::abs(a.result.log.at(k, col) - c.result.log.at(k, col)));
    }
  EXPECT_EQ(diff_ab, 0.0);
  EXPECT_GT(diff_ac, 1e-3);  // the noise reaches the force
  // and the loop stays near the set-point: the noise, filtered at 100 Hz and fed back by K_F
  const ForceStats f = forceError(a.result.log, 1.5);
  EXPECT_LT(std::abs(f.mean), 0.05);
  EXPECT_LT(f.max_abs, 1.0);
}

TEST(Baselines, BadControllerTypeIsAClearError) {
  const std::string e = loadError({"controller.type=pid"});
  EXPECT_NE(e.find("paper_2link.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.type: expected one of paper, paper_model_multiplier, "
                   "paper_momentum_observer, reduced_state, adaptive_sensor, impedance, got 'pid'"),
            std::string::npos)
      << e;
}

TEST(Baselines, UnstableSensorLoopIsRefusedAtLoad) {
  // adaptive_sensor with K_f = 1 and an unfiltered sensor: e_k+1 = -K_f e_k, marginal
  std::string e = loadError({"controller.type=adaptive_sensor", "force_sensor.bandwidth=0"});
  EXPECT_NE(e.find("force_sensor.bandwidth:"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.K_f"), std::string::npos) << e;
  e = loadError({"controller.type=reduced_state", "controller.reduced_state.K_F=1.5",
                 "force_sensor.bandwidth=0"});
  EXPECT_NE(e.find("controller.reduced_state.K_F"), std::string::npos) << e;
  // stable ones load: K_F = 0.5 unfiltered, K_f = 1 with the 100 Hz default filter
  EXPECT_EQ(loadError({"controller.type=reduced_state", "force_sensor.bandwidth=0"}), "");
  EXPECT_EQ(loadError({"controller.type=adaptive_sensor"}), "");
  // the sensorless controllers do not read the sensor: no check
  EXPECT_EQ(loadError({"controller.type=impedance", "force_sensor.bandwidth=0"}), "");
  EXPECT_EQ(loadError({"controller.type=paper", "force_sensor.bandwidth=0"}), "");
  // bad gains name their key
  e = loadError({"controller.type=impedance", "controller.impedance.k_env=-1"});
  EXPECT_NE(e.find("controller.impedance.k_env"), std::string::npos) << e;
  e = loadError({"controller.reduced_state.K_p=[1, -1]"});
  EXPECT_NE(e.find("controller.reduced_state.K_p: expected a positive definite matrix"),
            std::string::npos)
      << e;
}
