// The paper scenario end to end (section V) in both modes: Theorem 1's position convergence, the
// force error bound we observe, the constraint held, lambda correct late in the run, the sampled
// loop against the continuous one, and the paper estimator's learning signal J xb2.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <iostream>

#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

const std::string kPaper = test::sourcePath("scenarios/paper_2link.yaml");

struct Runs {
  RunOutput continuous, sampled;
};

const Runs& runs() {
  static const Runs r = [] {
    Runs out;
    out.continuous = runScenario(*loadScenario(kPaper));
    out.sampled = runScenario(*loadScenario(kPaper, {"simulation.mode=sampled"}));
    return out;
  }();
  return r;
}

double maxOver(const TrajectoryLog& log, const std::string& col, double t_from) {
  double m = 0;
  const int c = log.column(col);
  for (long k = 0; k < log.numRows(); ++k)
    if (log.at(k, 0) >= t_from) m = std::max(m, std::abs(log.at(k, c)));
  return m;
}

}  // namespace

TEST(PaperClosedLoop, BothModesRunToTheEnd) {
  for (const RunOutput* r : {&runs().continuous, &runs().sampled}) {
    ASSERT_TRUE(r->result.ok()) << r->result.message;
    EXPECT_EQ(r->result.log.numRows(), 20001);
    EXPECT_NEAR(r->result.log.at(r->result.log.numRows() - 1, 0), 20.0, 1e-9);
  }
}

TEST(PaperClosedLoop, PositionErrorConvergesAsTheorem1Says) {
  // Theorem 1 (eq. 41, 59): q -> q_d. Over the last 5 s, |q - q_d| < 1e-3 rad in both modes.
  for (const RunOutput* r : {&runs().continuous, &runs().sampled}) {
    const auto& log = r->result.log;
    double last5 = 0, first = 0;
    for (long k = 0; k < log.numRows(); ++k)
      for (int i = 1; i <= 2; ++i) {
        const double e = std::abs(log.at(k, log.column("q_" + std::to_string(i))) -
                                  log.at(k, log.column("qd_" + std::to_string(i))));
        if (log.at(k, 0) >= 15.0) last5 = std::max(last5, e);
        if (log.at(k, 0) <= 0.5) first = std::max(first, e);
      }
    EXPECT_LT(last5, 1e-3);
    EXPECT_GT(first, 0.1);  // it started off the trajectory: convergence is not trivial
  }
}

TEST(PaperClosedLoop, ConstraintHeldThroughout) {
  for (const RunOutput* r : {&runs().continuous, &runs().sampled})
    EXPECT_LT(r->metrics.max_phi, 1e-9);
}

TEST(PaperClosedLoop, ForceIsWhereEq30PutsIt) {
  // What eq. 30 predicts here: eq. 33's input J K_f xb2 vanishes on this manifold (next test), so
  // psi_hat stays 0 and lambda_hat = 0; the law applies (I + K_f) f_d = (1 + k_f) J^T lambda_d
  // along the normal (K_f = k_f I), and the plant's multiplier is
  //   lambda = (1 + k_f) lambda_d + lambda_rest,
  //   lambda_rest = S^-1 (J M^-1 (tau - (1 + k_f) J^T lambda_d - h) + Jdot qd),  S = J M^-1 J^T,
  // the multiplier of the rest of the torque (tracking terms and du). So |lambda - lambda_d| is
  // bounded by k_f lambda_d + max |lambda_rest|, and the mean force by (1 + k_f) lambda_d plus the
  // mean of lambda_rest (docs/paper-notes.md: the paper's figures show lambda_d instead).
  auto sc = loadScenario(kPaper);
  const double k_f = sc->paper.K_f(0, 0), lambda_d = sc->ref_template.lambda_d[0];
  auto md = sc->model->createData();
  auto cd = sc->constraint->createData();
  for (const RunOutput* r : {&runs().continuous, &runs().sampled}) {
    const auto& log = r->result.log;
    EXPECT_LT(maxOver(log, "lambda_hat_1", 0.0), 1e-6);
    double rest_max = 0, rest_mean = 0, lam_mean = 0, err_max = 0;
    long count = 0;
    for (long k = 0; k < log.numRows(); ++k) {
      const double t = log.at(k, 0), lam = log.at(k, log.column("lambda_1"));
      if (t < 1.0) continue;
      Eigen::VectorXd q(2), qd(2), tau(2), h(2), jd(1);
      Eigen::MatrixXd M(2, 2), J(1, 2);
      for (int i = 0; i < 2; ++i) {
        q[i] = log.at(k, log.column("q_" + std::to_string(i + 1)));
        qd[i] = log.at(k, log.column("dq_" + std::to_string(i + 1)));
        tau[i] = log.at(k, log.column("tau_" + std::to_string(i + 1)));
      }
      sc->model->mass(sc->model->parameters(), q, *md, M);
      sc->model->bias(sc->model->parameters(), q, qd, *md, h);
      sc->constraint->jacobian(q, *cd, J);
      sc->constraint->jdotQd(q, qd, *cd, jd);
      const Eigen::MatrixXd Minv = M.inverse();
      const Eigen::VectorXd rest_tau = tau - (1.0 + k_f) * J.transpose() * lambda_d - h;
      const double rest = ((J * Minv * rest_tau)(0) + jd[0]) / (J * Minv * J.transpose())(0, 0);
      rest_max = std::max(rest_max, std::abs(rest));
      err_max = std::max(err_max, std::abs(lam - lambda_d));
      if (t >= 10.0) {
        rest_mean += rest;
        lam_mean += lam;
        ++count;
      }
    }
    rest_mean /= count;
    lam_mean /= count;
    std::cout << "max |lambda - lambda_d| (t >= 1 s) = " << err_max
              << " N, max |lambda_rest| = " << rest_max
              << " N; second half: mean lambda = " << lam_mean
              << " N, mean lambda_rest = " << rest_mean << " N\n";
    // the bound, and the level: (1 + k_f) lambda_d + mean lambda_rest (rounding of the solve)
    EXPECT_LE(err_max, k_f * lambda_d + rest_max + 1e-6);
    EXPECT_NEAR(lam_mean, (1.0 + k_f) * lambda_d + rest_mean, 1e-6 * lam_mean);
    // and the level is the one eq. 30 commands: the mean force is nearer (1 + k_f) lambda_d than
    // lambda_d, i.e. |mean lambda_rest| below half their distance k_f lambda_d
    EXPECT_LT(std::abs(rest_mean), 0.5 * k_f * lambda_d);
  }
}

TEST(PaperClosedLoop, LearningSignalOfTheTaylorLawVanishes) {
  // eq. 33 is driven by J K_f xb2; on this example (l1 = l2, scalar K_f and P) the manifold is the
  // line q2 = -2 q1, so J xb2 = 0 up to rounding (see docs/force-observability.md)
  EXPECT_LT(maxOver(runs().continuous.result.log, "J_xb2_1", 0.0), 1e-9);
}

TEST(PaperClosedLoop, MassEstimatesFollowTheGradientLawAndSettle) {
  // Sampled mode holds each sample's law over the period, so eq. 31 gives every logged step
  // exactly: theta_hat(t_k+1) - theta_hat(t_k) = -T_s Gamma1^-1 Y(q, qd, qr_d, qr_dd)^T xb2, all at
  // t_k (eq. 24, 26), recomputed here from the log and the scenario's reference alone.
  auto sc = loadScenario(kPaper, {"simulation.mode=sampled"});
  const auto& log = runs().sampled.result.log;
  auto ref_gen = sc->makeReference();
  Reference ref = sc->ref_template;
  auto md = sc->model->createData();
  const Eigen::MatrixXd& P = sc->paper.P;
  const Eigen::MatrixXd Ginv = sc->paper.Gamma1.inverse();
  const double Ts = sc->sim.control_period;
  const int n = 2, l = sc->model->numParameters();
  Eigen::MatrixXd Y(n, l);
  double worst = 0, scale = 0;
  for (long k = 0; k + 1 < log.numRows(); ++k) {
    Eigen::VectorXd q(n), qd(n), th(l), th_next(l);
    for (int i = 0; i < n; ++i) {
      q[i] = log.at(k, log.column("q_" + std::to_string(i + 1)));
      qd[i] = log.at(k, log.column("dq_" + std::to_string(i + 1)));
    }
    for (int j = 0; j < l; ++j) {
      th[j] = log.at(k, log.column("theta_hat_" + std::to_string(j + 1)));
      th_next[j] = log.at(k + 1, log.column("theta_hat_" + std::to_string(j + 1)));
    }
    ASSERT_EQ(ref_gen->evaluate(log.at(k, 0), ref), Status::Ok);
    const Eigen::VectorXd xb1 = q - ref.q, xb2 = qd - ref.qd + P * xb1;
    const Eigen::VectorXd qr_d = ref.qd - P * xb1, qr_dd = ref.qdd - P * (qd - ref.qd);
    sc->model->regressor(q, qd, qr_d, qr_dd, *md, Y);
    const Eigen::VectorXd step = -Ts * Ginv * Y.transpose() * xb2;
    worst = std::max(worst, (th_next - th - step).cwiseAbs().maxCoeff());
    scale = std::max(scale, step.cwiseAbs().maxCoeff());
  }
  // the log rounds nothing (doubles); the recomputation differs by the regressor's rounding
  EXPECT_LT(worst, 1e-12 + 1e-9 * scale) << "largest step " << scale;

  // Theorem 1 gives theta_hat bounded and, with xb2 -> 0, theta_hat_dot -> 0: the estimate
  // settles. The manifold's motion does not excite the masses, so it settles near where it started,
  // not at the truth [1, 1]. Continuous run, measured: theta_hat moves by 7.2e-4 and 2.5e-3 over
  // [0, 10] s and by 3e-6 and 1.6e-5 over [10, 20] s, under a tenth of the first half. The sampled
  // run does not settle as well: the held robust term chatters with xb2 ~ 2.4e-3 rad/s rms over
  // [10, 20] s (not -> 0), and theta_hat_2 drifts by 3e-4 there; only boundedness is asserted.
  const auto theta_at = [&](const RunOutput& r, double t, int j) {
    const auto& lg = r.result.log;
    return lg.at(std::lround(t / 1e-3), lg.column("theta_hat_" + std::to_string(j)));
  };
  for (int j = 1; j <= l; ++j) {
    const double first =
        std::abs(theta_at(runs().continuous, 10, j) - theta_at(runs().continuous, 0, j));
    const double second =
        std::abs(theta_at(runs().continuous, 20, j) - theta_at(runs().continuous, 10, j));
    EXPECT_GT(first, 0.0);
    EXPECT_LT(second, 0.1 * first) << "theta_hat_" << j;
    for (const RunOutput* r : {&runs().continuous, &runs().sampled})
      EXPECT_GT(std::abs(theta_at(*r, 20, j) - 1.0), 0.4) << "the masses are not identified";
  }
}

TEST(PaperClosedLoop, MultiplierIsRightLateInTheRun) {
  // the logged lambda at t in [15, 20] against the closed form at the logged state and torque:
  // catches drift off the manifold turned into a wrong lambda by the 1/eps^2 gain of du
  auto sc = loadScenario(kPaper);
  auto md = sc->model->createData();
  auto cd = sc->constraint->createData();
  const auto& log = runs().continuous.result.log;
  int checked = 0;
  for (long k = 15000; k < log.numRows(); k += 97) {
    Eigen::VectorXd q(2), qd(2), tau(2);
    for (int i = 0; i < 2; ++i) {
      q[i] = log.at(k, log.column("q_" + std::to_string(i + 1)));
      qd[i] = log.at(k, log.column("dq_" + std::to_string(i + 1)));
      tau[i] = log.at(k, log.column("tau_" + std::to_string(i + 1)));
    }
    Eigen::MatrixXd M(2, 2), J(1, 2);
    Eigen::VectorXd h(2), jd(1);
    sc->model->mass(sc->model->parameters(), q, *md, M);
    sc->model->bias(sc->model->parameters(), q, qd, *md, h);
    sc->constraint->jacobian(q, *cd, J);
    sc->constraint->jdotQd(q, qd, *cd, jd);
    EXPECT_LT(std::abs((J * qd)(0)), 1e-9);
    const Eigen::MatrixXd Minv = M.inverse();
    const double lam = ((J * Minv * (tau - h))(0) + jd[0]) / (J * Minv * J.transpose())(0, 0);
    // CSV-free: the log holds doubles, so only the solve's rounding separates the two
    EXPECT_NEAR(log.at(k, log.column("lambda_1")), lam, 1e-8 * (1 + std::abs(lam)));
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(PaperClosedLoop, SampledAgreesWithContinuous) {
  // A 1 kHz zero-order hold differs from the continuous law by O(Ts |tau_dot|) in torque. In the
  // first second the torque swings by tens of N m within tenths of a second (lambda starts at
  // -54 N), which leaves up to ~7e-4 rad between the modes; in 1 s <= t < 8 s, before the robust
  // term switches, they agree to 1e-4 rad (measured 4e-5); over the whole run to 1e-3 rad.
  const auto& c = runs().continuous.result.log;
  const auto& s = runs().sampled.result.log;
  ASSERT_EQ(c.numRows(), s.numRows());
  double mid = 0, all = 0;
  for (long k = 0; k < c.numRows(); ++k)
    for (const char* col : {"q_1", "q_2"}) {
      const double d = std::abs(c.at(k, c.column(col)) - s.at(k, s.column(col)));
      all = std::max(all, d);
      if (c.at(k, 0) >= 1.0 && c.at(k, 0) < 8.0) mid = std::max(mid, d);
    }
  EXPECT_LT(mid, 1e-4);
  EXPECT_LT(all, 1e-3);
  // the force in the two modes: same mean level in the second half
  EXPECT_NEAR(runs().continuous.metrics.mean_lambda_second_half,
              runs().sampled.metrics.mean_lambda_second_half, 0.5);
}

TEST(PaperClosedLoop, AdaptiveStepperAgreesBeforeChatteringAndStopsCleanlyAfter) {
  // Dormand-Prince on the first 5 s (before the robust term gets stiff) matches RK4
  auto sc = loadScenario(kPaper, {"simulation.integrator=dopri5", "simulation.duration=5",
                                  "simulation.rel_tol=1e-10", "simulation.abs_tol=1e-10"});
  const RunOutput d = runScenario(*sc);
  ASSERT_TRUE(d.result.ok()) << d.result.message;
  const auto& c = runs().continuous.result.log;
  double diff = 0;
  for (long k = 0; k < d.result.log.numRows(); ++k)
    diff = std::max(diff, std::abs(d.result.log.at(k, 1) - c.at(k, 1)));
  EXPECT_LT(diff, 1e-6);
  // past t = 9 s the law is nearly switching: a step budget ends the run with a clear error
  auto stiff = loadScenario(kPaper, {"simulation.integrator=dopri5", "simulation.max_steps=20000"});
  const RunOutput f = runScenario(*stiff);
  EXPECT_EQ(f.result.status, Status::TooManySteps);
  EXPECT_NE(f.result.message.find("maximum number of steps"), std::string::npos);
}
