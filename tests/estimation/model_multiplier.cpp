// ModelMultiplierEstimator and the model_multiplier estimator of PaperController: with exact
// parameters the estimate is the plant's multiplier (ConstrainedDynamics::solve), in closed form
// through the -K_f J^T lambda_hat loop, in continuous mode to rounding and in sampled mode within
// the one-sample lag bound of the held torque.
#include "apfc/estimation/model_multiplier.hpp"

#include <gtest/gtest.h>

#include <random>

#include "paper_scenario.hpp"
#include "toy_chain.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

// Tolerance of an exact identity: the two computations differ by rounding in an r x r solve,
// ~ cond(S) eps |lambda|; 1e-9 relative leaves a wide margin for cond(S) up to ~1e5.
double tol(double scale) { return 1e-9 * (1.0 + scale); }

struct Case {
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  Vector q_c;  // centre of the sampled configurations
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    // the paper's arm on a table at y0 = 0.1 (curved manifold)
    Case c;
    c.model = std::make_unique<TwoLinkModel>(TwoLinkParams{}, TwoLinkParameterization::Masses);
    c.constraint = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.1);
    c.q_c = Vector(2);
    c.q_c << 0.3, -0.5;
    out.push_back(std::move(c));
  }
  {
    // n = 4, r = 2
    Case c;
    c.q_c = Vector(4);
    c.q_c << 0.4, -0.3, 0.2, 0.5;
    c.model = std::make_unique<ToyChainModel>();
    c.constraint = std::make_unique<ToyChainConstraint>(c.q_c);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

TEST(ModelMultiplier, ToyModelIsChristoffelConsistent) {
  // the n = 4 test model must satisfy Property 2 for the estimator identities to hold:
  // Mdot = C + C^T, with Mdot by central differences along qd (error O(h^2) ~ 1e-10)
  ToyChainModel m;
  auto d = m.createData();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector q(4), qd(4);
    for (int i = 0; i < 4; ++i) {
      q[i] = U(rng);
      qd[i] = U(rng);
    }
    Matrix Mp(4, 4), Mm(4, 4), C(4, 4);
    const double h = 1e-5;
    m.mass(m.parameters(), q + h * qd, *d, Mp);
    m.mass(m.parameters(), q - h * qd, *d, Mm);
    m.coriolis(m.parameters(), q, qd, *d, C);
    const Matrix Mdot = (Mp - Mm) / (2.0 * h);
    EXPECT_LT((Mdot - C - C.transpose()).norm(), 1e-8 * (1.0 + Mdot.norm()));
  }
}

TEST(ModelMultiplier, ExactParametersGiveThePlantMultiplier) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& c : cases()) {
    const int n = c.model->nq(), r = c.constraint->dim();
    ModelMultiplierEstimator est(*c.model, *c.constraint);
    ConstrainedDynamics dyn(*c.model, c.model->parameters(), *c.constraint, nullptr,
                            DynamicsOptions{});
    for (int trial = 0; trial < 50; ++trial) {
      Vector q, qd;
      randomConstrainedState(*c.constraint, c.q_c, 0.3, 2.0, rng, q, qd);
      Vector tau(n), qdd(n), lambda(r), lambda_hat(r);
      for (int i = 0; i < n; ++i) tau[i] = 10.0 * U(rng);
      ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
      ASSERT_EQ(est.estimate(c.model->parameters(), q, qd, tau, lambda_hat), Status::Ok);
      EXPECT_LT((lambda_hat - lambda).norm(), tol(lambda.norm())) << "n = " << n;
      // the torque map is d lambda / d tau
      const Matrix L = est.torqueMap();
      Vector dtau(n);
      for (int i = 0; i < n; ++i) dtau[i] = U(rng);
      Vector qdd2(n), lambda2(r);
      ASSERT_EQ(dyn.solve(0.0, q, qd, tau + dtau, qdd2, lambda2), Status::Ok);
      EXPECT_LT((lambda2 - lambda - L * dtau).norm(), tol(lambda.norm()));
    }
  }
}

TEST(ModelMultiplier, OneConstraintClosedFormIsTheGeneralRoute) {
  // r = 1 (the two-link's table): affine() and estimate() in closed form against affineGeneral()
  // (M_hat^-1 J^T and S_hat's factor), at parameters off the true ones, to rounding
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& c : cases()) {
    const int n = c.model->nq(), r = c.constraint->dim();
    if (r != 1) continue;
    ModelMultiplierEstimator est(*c.model, *c.constraint);
    const Vector theta = 1.3 * c.model->parameters();
    for (int trial = 0; trial < 50; ++trial) {
      Vector q, qd;
      randomConstrainedState(*c.constraint, c.q_c, 0.3, 2.0, rng, q, qd);
      Vector a(1), a_ref(1), tau(n), lam(1);
      Matrix L(1, n), L_ref(1, n);
      for (int i = 0; i < n; ++i) tau[i] = 10.0 * U(rng);
      ASSERT_EQ(est.affineGeneral(theta, q, qd, a_ref, L_ref), Status::Ok);
      ASSERT_EQ(est.affine(theta, q, qd, a, L), Status::Ok);
      EXPECT_LT(std::abs(a(0) - a_ref(0)), tol(std::abs(a_ref(0))));
      EXPECT_LT((L - L_ref).norm(), tol(L_ref.norm()));
      // the current torque's estimate is the affine map at tau, and the torque map after it is L
      ASSERT_EQ(est.estimate(theta, q, qd, tau, lam), Status::Ok);
      EXPECT_LT(std::abs(lam(0) - (a_ref + L_ref * tau)(0)), tol(std::abs(lam(0))));
      EXPECT_LT((est.torqueMap() - L_ref).norm(), tol(L_ref.norm()));
    }
  }
}

TEST(ModelMultiplier, FixedPointResolvesTheForceFeedbackLoop) {
  // tau = tau0 - K_f J^T lambda_hat with a non-scalar diagonal K_f: the closed-form fixed point is
  // the plant's multiplier under the torque it implies
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& c : cases()) {
    const int n = c.model->nq(), r = c.constraint->dim();
    auto cd = c.constraint->createData();
    ModelMultiplierEstimator est(*c.model, *c.constraint);
    ConstrainedDynamics dyn(*c.model, c.model->parameters(), *c.constraint, nullptr,
                            DynamicsOptions{});
    for (int trial = 0; trial < 50; ++trial) {
      Vector q, qd;
      randomConstrainedState(*c.constraint, c.q_c, 0.3, 2.0, rng, q, qd);
      Vector tau0(n), Kf(n);
      for (int i = 0; i < n; ++i) {
        tau0[i] = 10.0 * U(rng);
        Kf[i] = 0.5 + 0.5 * (1.0 + U(rng));  // in [0.5, 1.5]
      }
      Matrix J(r, n);
      c.constraint->jacobian(q, *cd, J);
      const Matrix F = Kf.asDiagonal() * J.transpose();
      Vector lambda_hat(r), qdd(n), lambda(r);
      ASSERT_EQ(est.estimateFixedPoint(c.model->parameters(), q, qd, tau0, F, lambda_hat),
                Status::Ok);
      const Vector tau = tau0 - F * lambda_hat;
      ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
      EXPECT_LT((lambda_hat - lambda).norm(), tol(lambda.norm()));
    }
  }
}

namespace {

// the paper's gains, estimator model_multiplier, theta_hat fixed at the truth (Gamma1 so large
// that theta_hat moves by < 1e-12 over the run)
PaperControllerParams exactModelParams() {
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::ModelMultiplier;
  cp.theta_hat0 = Vector::Ones(2);
  cp.Gamma1 = 1e14 * Matrix::Identity(2, 2);
  cp.eps_min = 0.1;
  return cp;
}

}  // namespace

TEST(ModelMultiplier, ContinuousClosedLoopEqualsPlantMultiplier) {
  // each log row evaluates the law and the plant at the same state and torque, so lambda_hat
  // (the fixed point) and lambda (ConstrainedDynamics::solve) agree to rounding
  for (double y0 : {0.0, 0.1}) {
    ScenarioOptions so;
    so.y0 = y0;
    so.duration = 5.0;
    PaperScenario sc(so);
    const SimulationResult res = sc.run(exactModelParams());
    ASSERT_TRUE(res.ok()) << res.message;
    const auto lam = res.log.series("lambda_1"), hat = res.log.series("lambda_hat_1");
    double worst = 0.0;
    for (size_t i = 0; i < lam.size(); ++i)
      worst = std::max(worst, std::abs(lam[i] - hat[i]) / (1.0 + std::abs(lam[i])));
    EXPECT_LT(worst, 1e-9) << "y0 = " << y0;
  }
}

TEST(ModelMultiplier, SampledCurrentTorqueEqualsPlantMultiplier) {
  // sampled mode, torque current: lambda_hat_k is the multiplier of the torque held over
  // [t_k, t_k + h), which is what the log's lambda_k is
  ScenarioOptions so;
  so.sampled = true;
  so.duration = 5.0;
  PaperScenario sc(so);
  const SimulationResult res = sc.run(exactModelParams());
  ASSERT_TRUE(res.ok()) << res.message;
  const auto lam = res.log.series("lambda_1"), hat = res.log.series("lambda_hat_1");
  double worst = 0.0;
  for (size_t i = 0; i < lam.size(); ++i)
    worst = std::max(worst, std::abs(lam[i] - hat[i]) / (1.0 + std::abs(lam[i])));
  EXPECT_LT(worst, 1e-9);
}

TEST(ModelMultiplier, SampledHeldTorqueIsWithinTheOneSampleLag) {
  // torque held: lambda_hat_k = lambda(q_k, qd_k, tau_{k-1}) exactly, so it misses the plant's
  // lambda(q_k, qd_k, tau_k) by L (tau_k - tau_{k-1}), |.| <= |L| |tau_k - tau_{k-1}|. Without
  // a filter the one-sample loop lambda_k = lambda0 - K_f lambda_{k-1} needs K_f < 1: K_f = 0.5.
  ScenarioOptions so;
  so.sampled = true;
  so.duration = 5.0;
  PaperScenario sc(so);
  PaperControllerParams cp = exactModelParams();
  cp.model_multiplier.torque = MultiplierTorque::Held;
  cp.K_f = 0.5 * Matrix::Identity(2, 2);
  const SimulationResult res = sc.run(cp);
  ASSERT_TRUE(res.ok()) << res.message;
  const TrajectoryLog& L = res.log;
  ModelMultiplierEstimator est(sc.model(), sc.table());
  const int cq = L.column("q_1"), cdq = L.column("dq_1"), ct = L.column("tau_1");
  const int cl = L.column("lambda_1"), ch = L.column("lambda_hat_1");
  double worst_exact = 0.0, worst_lag = 0.0, worst_ratio = 0.0;
  Vector q(2), qd(2), tau(2), tau_prev(2), lam_prev_torque(1);
  for (long k = 1; k < L.numRows(); ++k) {
    for (int i = 0; i < 2; ++i) {
      q[i] = L.at(k, cq + i);
      qd[i] = L.at(k, cdq + i);
      tau[i] = L.at(k, ct + i);
      tau_prev[i] = L.at(k - 1, ct + i);
    }
    ASSERT_EQ(est.estimate(sc.model().parameters(), q, qd, tau_prev, lam_prev_torque), Status::Ok);
    const double bound = est.torqueMap().norm() * (tau - tau_prev).norm();
    const double lag = std::abs(L.at(k, ch) - L.at(k, cl));
    worst_exact = std::max(worst_exact, std::abs(L.at(k, ch) - lam_prev_torque[0]));
    worst_lag = std::max(worst_lag, lag);
    EXPECT_LE(lag, bound + tol(std::abs(L.at(k, cl)))) << "sample " << k;
    if (k * 1e-3 >= 1.0) worst_ratio = std::max(worst_ratio, lag);
  }
  EXPECT_LT(worst_exact, 1e-9);
  RecordProperty("max_lag_error_N", std::to_string(worst_lag));
  std::cout << "held torque, 1 kHz: max |lambda_hat - lambda| = " << worst_lag
            << " N over the run, " << worst_ratio << " N for t >= 1 s\n";
}

TEST(ModelMultiplier, FilteredEstimateConvergesToTheFixedPoint) {
  // with a filter lambda_hat is a state; its equilibrium is the fixed point, reached with the
  // loop's rate (1 + K_f) / T: after 20 T at most e^-40 of the start-up error remains, and the
  // tracking of a slowly varying lambda lags by ~ T / (1 + K_f) |lambda_dot|
  ScenarioOptions so;
  so.duration = 5.0;
  PaperScenario sc(so);
  PaperControllerParams cp = exactModelParams();
  cp.model_multiplier.time_constant = 0.005;
  const SimulationResult res = sc.run(cp);
  ASSERT_TRUE(res.ok()) << res.message;
  const auto t = res.log.series("t"), lam = res.log.series("lambda_1"),
             hat = res.log.series("lambda_hat_1");
  double worst = 0.0;
  for (size_t i = 0; i < lam.size(); ++i)
    if (t[i] >= 1.0) worst = std::max(worst, std::abs(lam[i] - hat[i]));
  EXPECT_LT(worst, 0.01);
}

TEST(ModelMultiplier, HeldWithoutFilterAtUnitGainIsRejected) {
  TwoLinkModel m(TwoLinkParams{}, TwoLinkParameterization::Masses);
  PlanarWorktable table({1.0, 1.0}, 0.0);
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::ModelMultiplier;
  cp.model_multiplier.torque = MultiplierTorque::Held;
  EXPECT_THROW(PaperController(m, table, cp), std::invalid_argument);
  cp.model_multiplier.time_constant = 0.01;
  EXPECT_NO_THROW(PaperController(m, table, cp));
}
