// The sensorless configuration on the 7-DoF iiwa14 with gravity (scenarios/
// iiwa14_table_sensorless_hand.yaml, docs/sensorless.md section 9): model multiplier, composite law,
// parameter-scaled Gamma1 and the inertia floor. Runs cover the transient and one lap (6 s); the
// statistics are over t >= 2 s. The force goal of 0.5 N is NOT reached: the bounds below are the
// measured values with a margin of ~1.25 (what the configuration does reach). Also pinned: the
// paper's gradient law with Gamma1 = 10 drives M(theta_hat) indefinite at t = 1.0 s, which stops
// the model multiplier, and the inertia floor prevents it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "../test_support.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"

using namespace apfc;

namespace {

const char* kSensorless = "scenarios/iiwa14_table_sensorless_hand.yaml";
const char* kPaper = "scenarios/iiwa14_table.yaml";
constexpr double kAfter = 2.0;  // end of the transient [s]

struct Stats {
  double force_max = 0, force_rms = 0, est_max = 0, est_rms = 0, pos_max = 0;
  double mhat_min = INFINITY;
  double rank = 0;
};

Stats stats(const TrajectoryLog& log, int n) {
  Stats s;
  const int cl = log.column("lambda_1"), ch = log.column("lambda_hat_1"),
            cd = log.column("lambda_d_1"), cm = log.column("mhat_min"), cr = log.column("id_rank");
  long count = 0;
  for (long k = 0; k < log.numRows(); ++k) {
    if (cm >= 0) s.mhat_min = std::min(s.mhat_min, log.at(k, cm));
    if (log.at(k, 0) < kAfter) continue;
    const double fe = std::abs(log.at(k, cl) - log.at(k, cd));
    const double ee = std::abs(log.at(k, cl) - log.at(k, ch));
    s.force_max = std::max(s.force_max, fe);
    s.est_max = std::max(s.est_max, ee);
    s.force_rms += fe * fe;
    s.est_rms += ee * ee;
    for (int i = 1; i <= n; ++i)
      s.pos_max = std::max(s.pos_max, std::abs(log.at(k, log.column("q_" + std::to_string(i))) -
                                               log.at(k, log.column("qd_" + std::to_string(i)))));
    ++count;
  }
  s.force_rms = std::sqrt(s.force_rms / count);
  s.est_rms = std::sqrt(s.est_rms / count);
  if (cr >= 0) s.rank = log.at(log.numRows() - 1, cr);
  return s;
}

RunOutput run(const char* file, std::vector<std::string> overrides) {
  auto sc = loadScenario(test::sourcePath(file), overrides);
  return runScenario(*sc);
}

void print(const char* what, const Stats& s) {
  std::cout << what << ": max|lambda - lambda_d| = " << s.force_max << " N (rms " << s.force_rms
            << "), max|lambda - lambda_hat| = " << s.est_max << " N (rms " << s.est_rms
            << "), max|q - q_d| = " << s.pos_max
            << " rad (t >= 2 s); min lambda(M_hat) = " << s.mhat_min << "; id_rank " << s.rank
            << "\n";
}

void expectReached(const RunOutput& out) {
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const Stats s = stats(out.result.log, 7);
  print("iiwa sensorless", s);
  // measured over 6 s (continuous / sampled current / held): 1.27 / 1.28 / 1.28 N (rms 1.21 / 1.22
  // / 1.22), 1.29 / 1.30 / 1.30 N, 5.7e-4 / 6.0e-4 / 6.0e-4 rad
  EXPECT_LT(s.force_max, 1.6);
  EXPECT_LT(s.force_rms, 1.5);
  EXPECT_LT(s.est_max, 1.6);
  EXPECT_LT(s.pos_max, 1.0e-3);
  EXPECT_GT(s.mhat_min, 2.0e-4);  // the floor never engages on this run
  EXPECT_EQ(s.rank, 43.0);        // every base parameter excited, if weakly (docs)
}

}  // namespace

TEST(IiwaSensorless, ContinuousReachesAboutOneNewton) {
  expectReached(run(kSensorless, {"simulation.duration=6"}));
}

TEST(IiwaSensorless, SampledCurrentAndHeldReachAboutOneNewton) {
  expectReached(run(kSensorless, {"simulation.duration=6", "simulation.mode=sampled"}));
  expectReached(run(kSensorless, {"simulation.duration=6", "simulation.mode=sampled",
                                  "controller.model_multiplier.torque=held",
                                  "controller.model_multiplier.time_constant=0.005"}));
}

TEST(IiwaSensorless, InertiaFloorKeepsTheModelMultiplierAlive) {
  // the paper's gains (gradient law, Gamma1 = 10) with the model multiplier: M(theta_hat) loses
  // positive definiteness at t = 1.0015 s and the estimate's Cholesky factorisation fails
  const RunOutput bare =
      run(kPaper, {"simulation.duration=1.5", "controller.estimator=model_multiplier"});
  EXPECT_FALSE(bare.result.ok());
  EXPECT_EQ(bare.result.status, Status::IndefiniteInertia)
      << toString(bare.result.status);  // the indefinite M_hat
  EXPECT_NEAR(bare.result.t_end, 1.0, 0.01);
  // with the floor the same run goes on, lambda_min(M_hat) held at the floor
  const RunOutput floored =
      run(kPaper, {"simulation.duration=2", "controller.estimator=model_multiplier",
                   "controller.inertia_floor=2e-4"});
  ASSERT_TRUE(floored.result.ok()) << floored.result.message;
  const Stats s = stats(floored.result.log, 7);
  std::cout << "gradient law with the inertia floor: min lambda(M_hat) = " << s.mhat_min << "\n";
  EXPECT_GT(s.mhat_min, 0.9 * 2e-4);
  EXPECT_LT(s.mhat_min, 2e-4);  // it did engage
}

// The tangent filter's r = 1 column pass at n = 7 (column pairs in SSE2 lanes; the last column of
// an odd l alone, as the controller's l = 77 in the scenario runs) against the
// projectedRegressors() route, on the designed scenario's plant model, continuous and after a
// sampled step, from random filter states at states of the reference
TEST(TangentPredictionFilter, IiwaColumnPairsGiveTheProjectedRegressorsRoute) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  const int n = sc->model->nq(), l = sc->model->numParameters();
  ASSERT_EQ(n, 7);
  TangentPredictionFilter fused(*sc->model, *sc->constraint, 10.0),
      plain(*sc->model, *sc->constraint, 10.0);
  plain.setFusedColumns(false);
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  std::mt19937 rng(11);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 6; ++trial) {
    refgen->evaluate(0.3 + 0.7 * trial, ref);
    Vector x = Vector::NullaryExpr(fused.stateSize(), [&] { return nd(rng); });
    x[x.size() - 1] = trial % 2 ? 1e-3 : 0.0;
    const Vector tau = Vector::NullaryExpr(n, [&] { return nd(rng); });
    Vector xa(x.size()), xb(x.size()), ta(n), tb(n);
    Matrix Ya(n, l), Yb(n, l);
    ASSERT_EQ(fused.evaluate(ref.q, ref.qd, tau, x, Ya, ta, xa), Status::Ok);
    ASSERT_EQ(plain.evaluate(ref.q, ref.qd, tau, x, Yb, tb, xb), Status::Ok);
    EXPECT_LT((Ya - Yb).norm(), 1e-13 * Yb.norm()) << "trial " << trial;
    EXPECT_LT((xa - xb).norm(), 1e-13 * xb.norm()) << "trial " << trial;
  }
}
