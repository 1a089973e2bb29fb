// The sensorless configuration (docs/sensorless.md) on the paper's scenario meets the goals:
// over t >= 10 s, max |lambda - lambda_d| < 0.2 N and max |lambda - lambda_hat| < 0.1 N; theta_hat
// within 2 % of [1, 1] at 20 s; position tracking no worse than the paper's law. The asserted
// bounds are the measured values with a margin of about 2.5 (not the goals themselves), so a
// regression shows long before a goal is lost. Also pinned: with eps_min = 0 (the paper's eps ->
// 0) the robust term's normal component alone keeps |lambda - lambda_d| above the force goal.
#include <gtest/gtest.h>

#include "paper_scenario.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

// estimator model_multiplier, composite law, eps_min = 0.1; everything else the paper's (eq. 64)
PaperControllerParams sensorlessParams() {
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::ModelMultiplier;
  cp.adaptation = AdaptationLaw::Composite;
  cp.composite.gain = 1000.0;
  cp.composite.filter_bandwidth = 10.0;
  cp.eps_min = 0.1;
  return cp;
}

void print(const char* what, const RunSummary& s) {
  std::cout << what << ": max|lambda - lambda_d| = " << s.max_force_error
            << " N, max|lambda - lambda_hat| = " << s.max_estimate_error << " N, theta_hat(20) = ["
            << s.theta_hat_end.transpose() << "] (max rel. error " << s.theta_rel_error_end
            << "), max|q - q_d| = " << s.max_pos_error << " rad, rms " << s.rms_pos_error
            << " rad (t >= 10 s)\n";
}

// Goals of the issue, and bounds a run must meet (measured x ~2.5, never looser than the goal).
struct Bounds {
  double force, estimate, theta_rel;
};

void expectGoals(const RunSummary& s, const RunSummary& paper, const Bounds& b) {
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_LT(b.force, 0.2);
  EXPECT_LT(b.estimate, 0.1);
  EXPECT_LT(b.theta_rel, 0.02);
  EXPECT_LT(s.max_force_error, b.force);
  EXPECT_LT(s.max_estimate_error, b.estimate);
  EXPECT_LT(s.theta_rel_error_end, b.theta_rel);
  EXPECT_LE(s.max_pos_error, paper.max_pos_error);
  EXPECT_LE(s.rms_pos_error, paper.rms_pos_error);
}

}  // namespace

TEST(Sensorless, ContinuousMeetsTheGoals) {
  PaperScenario sc;
  const RunSummary paper = sc.summarize(sc.run(PaperScenario::paperParams()));
  const RunSummary s = sc.summarize(sc.run(sensorlessParams()));
  print("paper law   ", paper);
  print("sensorless  ", s);
  // measured: 2.05e-4 N, 2.06e-4 N, 7e-5; paper law: max|q - q_d| 2.2e-5, rms 1.2e-5
  expectGoals(s, paper, {5e-4, 5e-4, 2e-4});
}

TEST(Sensorless, SampledAt1kHzMeetsTheGoals) {
  ScenarioOptions so;
  so.sampled = true;
  PaperScenario sc(so);
  const RunSummary paper = sc.summarize(sc.run(PaperScenario::paperParams()));
  const RunSummary s = sc.summarize(sc.run(sensorlessParams()));
  print("paper law, 1 kHz ", paper);
  print("sensorless, 1 kHz", s);
  // measured: 1.9e-3 N, 2.8e-3 N, 9.7e-3 (the filters' O(h) discretisation bias)
  expectGoals(s, paper, {5e-3, 7e-3, 0.015});
}

TEST(Sensorless, MomentumObserverMeetsTheGoals) {
  PaperScenario sc;
  const RunSummary paper = sc.summarize(sc.run(PaperScenario::paperParams()));
  PaperControllerParams cp = sensorlessParams();
  cp.estimator = MultiplierEstimator::MomentumObserver;
  cp.momentum_observer.gain = 200.0;
  const RunSummary s = sc.summarize(sc.run(cp));
  print("observer K_O = 200", s);
  // measured: 9.5e-3 N, 1.9e-2 N (the lag 1 / K_O behind lambda_dot), 7e-5
  expectGoals(s, paper, {0.025, 0.05, 2e-4});
}

TEST(Sensorless, PaperEpsilonLeavesTheRobustTermsForceError) {
  // eps_min = 0: once rho |xb2| >> eps^2 (t > ~10 s) du = -rho_f xb2 / |xb2| has norm rho_f = 1
  // N m and switches with the sign of xb2; its component along M^-1 J^T moves lambda by
  // (J M^-1 (I + K_f) J^T)^-1 J M^-1 du. Even with exact parameters that exceeds the goal.
  PaperScenario sc;
  PaperControllerParams cp = sensorlessParams();
  cp.eps_min = 0.0;
  cp.theta_hat0 = Vector::Ones(2);
  const SimulationResult res = sc.run(cp);
  const RunSummary s = sc.summarize(res);
  print("eps_min = 0, exact theta", s);
  ASSERT_TRUE(s.ok) << s.message;
  // the bound of that term along the run: rho_f max_t |J M^-1 t_hat| / |J M^-1 (I + K_f) J^T|
  auto rd = sc.model().createData();
  auto cd = sc.table().createData();
  Matrix M(2, 2), J(1, 2);
  Vector q(2);
  double kappa = 0.0;
  const auto q1 = res.log.series("q_1"), q2 = res.log.series("q_2");
  for (size_t i = 0; i < q1.size(); ++i) {
    q << q1[i], q2[i];
    sc.model().mass(sc.model().parameters(), q, *rd, M);
    sc.table().jacobian(q, *cd, J);
    const Vector t_hat = Eigen::Vector2d(J(0, 1), -J(0, 0)).normalized();
    const Matrix Minv = M.inverse();
    const double num = std::abs((J * Minv * t_hat)(0));
    const double den = (J * Minv * (Matrix::Identity(2, 2) + cp.K_f) * J.transpose())(0, 0);
    kappa = std::max(kappa, cp.rho_f * num / den);
  }
  std::cout << "bound of the du term on lambda: " << kappa << " N\n";
  EXPECT_GT(s.max_force_error, 0.2);           // the goal is missed ...
  EXPECT_LT(s.max_force_error, kappa * 1.05);  // ... by the du term alone
  EXPECT_LT(s.max_estimate_error, 1e-3);       // while the estimate still follows lambda
}
