// MomentumObserver: with an exact model r_obs obeys r_obs_dot = K_O (-J^T lambda - r_obs) from
// r_obs(0) = 0 (a first-order lag with time constant 1 / K_O, no start-up spike), and
// lambda_hat = -(J J^T)^-1 J r_obs.
#include "apfc/estimation/momentum_observer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "apfc/sim/integrator.hpp"
#include "paper_scenario.hpp"
#include "toy_chain.hpp"

using namespace apfc;
using namespace apfc::test;

TEST(MomentumObserver, StepResponseIsAFirstOrderLag) {
  // the paper's arm at rest on the table pushed by tau = J^T mu: it does not move and lambda = mu,
  // so lambda_hat(t) = mu (1 - exp(-K_O t)) exactly
  TwoLinkModel model(TwoLinkParams{}, TwoLinkParameterization::Masses);
  PlanarWorktable table({1.0, 1.0}, 0.0);
  auto cd = table.createData();
  MomentumObserverParams op;
  op.gain = 50.0;
  MomentumObserver obs(model, table, op);
  Vector q(2), qd = Vector::Zero(2);
  q << 0.1, -0.2;
  Matrix J(1, 2);
  table.jacobian(q, *cd, J);
  const double mu = 6.0;
  const Vector tau = J.transpose() * Vector::Constant(1, mu);
  ConstrainedDynamics dyn(model, model.parameters(), table, nullptr, DynamicsOptions{});
  Vector qdd(2), lambda(1);
  ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
  ASSERT_NEAR(lambda[0], mu, 1e-12);
  ASSERT_LT(qdd.norm(), 1e-12);

  // RK4 on the observer state alone (q, qd constant); step 1e-4, K_O h = 5e-3: the RK4 error per
  // unit time is ~ (K_O h)^4 / 120 K_O ~ 3e-10, hence the 1e-8 tolerance on lambda_hat / mu
  Vector s(2), r(2), lam_hat(1), sdot(2), k1(2), k2(2), k3(2), k4(2), tmp(2);
  const Vector zero = Vector::Zero(2);
  obs.initialState(model.parameters(), q, qd, s);
  auto f = [&](const Vector& s_in, Vector& out) {
    obs.residual(model.parameters(), q, qd, s_in, r, lam_hat);
    obs.stateDerivative(model.parameters(), zero, q, qd, tau, r, out);
  };
  const double h = 1e-4;
  double t = 0.0, worst = 0.0, max_hat = 0.0;
  ASSERT_EQ(obs.residual(model.parameters(), q, qd, s, r, lam_hat), Status::Ok);
  EXPECT_EQ(lam_hat[0], 0.0);  // no start-up spike
  for (int k = 0; k < 4000; ++k) {
    f(s, k1);
    tmp = s + 0.5 * h * k1;
    f(tmp, k2);
    tmp = s + 0.5 * h * k2;
    f(tmp, k3);
    tmp = s + h * k3;
    f(tmp, k4);
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t += h;
    obs.residual(model.parameters(), q, qd, s, r, lam_hat);
    const double expected = mu * -std::expm1(-op.gain * t);
    worst = std::max(worst, std::abs(lam_hat[0] - expected));
    max_hat = std::max(max_hat, lam_hat[0]);
    if (k + 1 == 200) {
      // t = 1 / K_O: 1 - 1/e of the step
      EXPECT_NEAR(lam_hat[0] / mu, 1.0 - std::exp(-1.0), 1e-8);
    }
  }
  EXPECT_LT(worst, 1e-8 * mu);
  EXPECT_LE(max_hat, mu * (1.0 + 1e-12));  // monotone, no overshoot
}

namespace {

// Plant and observer integrated together under a smooth open-loop torque from a moving start,
// with a reference lag r_ref_dot = K_O (-J^T lambda - r_ref), r_ref(0) = 0. Returns
// max |r_obs - r_ref| / max |J^T lambda|, and the largest |lambda_hat| and |lambda| seen.
struct LagCheck {
  double rel_error = 0.0;
  double max_lambda_hat = 0.0;
  double max_lambda = 0.0;
  double r0 = 0.0;
};

LagCheck runLag(const RobotModel& model, const HolonomicConstraint& c, const Vector& q0,
                const Vector& qd0, double gain) {
  const int n = model.nq(), r = c.dim();
  MomentumObserverParams op;
  op.gain = gain;
  MomentumObserver obs(model, c, op);
  ConstrainedDynamics dyn(model, model.parameters(), c, nullptr, DynamicsOptions{});
  auto cd = c.createData();
  ManifoldProjector pr(c);
  // x = [q; qd; s; r_ref]
  OdeIntegrator::State x(static_cast<size_t>(4 * n));
  Eigen::Map<Vector> X(x.data(), 4 * n);
  X.segment(0, n) = q0;
  X.segment(n, n) = qd0;
  obs.initialState(model.parameters(), q0, qd0, X.segment(2 * n, n));
  X.segment(3 * n, n).setZero();
  Vector tau(n), qdd(n), lam(r), rob(n), lh(r), sd(n);
  Matrix J(r, n);
  const Vector zero = Vector::Zero(model.numParameters());
  auto torque = [&](double t, const VectorCRef& q) {
    for (int i = 0; i < n; ++i) tau[i] = 2.0 * std::sin(1.5 * t + i) + 0.5 * std::cos(q[i]);
  };
  OdeIntegrator::Rhs rhs = [&](const OdeIntegrator::State& s, OdeIntegrator::State& ds, double t) {
    Eigen::Map<const Vector> S(s.data(), 4 * n);
    Eigen::Map<Vector> D(ds.data(), 4 * n);
    const auto q = S.segment(0, n), qd = S.segment(n, n);
    torque(t, q);
    const Status st = dyn.solve(t, q, qd, tau, qdd, lam);
    D.segment(0, n) = qd;
    D.segment(n, n) = qdd;
    obs.residual(model.parameters(), q, qd, S.segment(2 * n, n), rob, lh);
    obs.stateDerivative(model.parameters(), zero, q, qd, tau, rob, sd);
    D.segment(2 * n, n) = sd;
    c.jacobian(q, *cd, J);
    D.segment(3 * n, n) = gain * (-(J.transpose() * lam) - S.segment(3 * n, n));
    return st;
  };
  OdeIntegrator::PostStep post = [&](OdeIntegrator::State& s, double) {
    Eigen::Map<Vector> S(s.data(), 4 * n);
    Status st = pr.projectConfiguration(S.segment(0, n));
    if (st != Status::Ok) return st;
    return pr.projectVelocity(S.segment(0, n), S.segment(n, n));
  };
  IntegratorOptions io;
  io.dt = 1e-4;
  OdeIntegrator integ(io);
  LagCheck out;
  double max_err = 0.0, max_force = 0.0;
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    if (k > 0) {
      EXPECT_EQ(integ.integrate(x, t - 0.01, t, rhs, post), Status::Ok);
    }
    const auto q = X.segment(0, n), qd = X.segment(n, n);
    torque(t, q);
    EXPECT_EQ(dyn.solve(t, q, qd, tau, qdd, lam), Status::Ok);
    obs.residual(model.parameters(), q, qd, X.segment(2 * n, n), rob, lh);
    if (k == 0) out.r0 = rob.norm();
    c.jacobian(q, *cd, J);
    max_err = std::max(max_err, (rob - X.segment(3 * n, n)).norm());
    max_force = std::max(max_force, (J.transpose() * lam).norm());
    out.max_lambda_hat = std::max(out.max_lambda_hat, lh.norm());
    out.max_lambda = std::max(out.max_lambda, lam.norm());
  }
  out.rel_error = max_err / max_force;
  return out;
}

}  // namespace

TEST(MomentumObserver, MovingStartFollowsTheLagWithoutSpike) {
  // 2-link on a curved table, and the n = 4, r = 2 chain; both start moving. The projection
  // after each step perturbs the state by ~1e-12, the RK4 error is ~1e-10: tolerance 1e-7.
  for (int which = 0; which < 2; ++which) {
    std::unique_ptr<RobotModel> model;
    std::unique_ptr<HolonomicConstraint> c;
    Vector qc;
    if (which == 0) {
      model = std::make_unique<TwoLinkModel>(TwoLinkParams{}, TwoLinkParameterization::Masses);
      c = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.1);
      qc = Vector(2);
      qc << 0.3, -0.5;
    } else {
      model = std::make_unique<ToyChainModel>();
      qc = Vector(4);
      qc << 0.4, -0.3, 0.2, 0.5;
      c = std::make_unique<ToyChainConstraint>(qc);
    }
    std::mt19937 rng(21 + which);
    Vector q0, qd0;
    randomConstrainedState(*c, qc, 0.1, 1.5, rng, q0, qd0);
    ASSERT_GT(qd0.norm(), 0.1);
    const LagCheck lc = runLag(*model, *c, q0, qd0, 50.0);
    EXPECT_EQ(lc.r0, 0.0) << "start-up spike, n = " << model->nq();
    EXPECT_LT(lc.rel_error, 1e-7) << "n = " << model->nq();
    EXPECT_LE(lc.max_lambda_hat, 1.05 * lc.max_lambda) << "n = " << model->nq();
  }
}

TEST(MomentumObserver, ControllerStateStartsWithoutSpike) {
  // in PaperController the observer state is part of z; from a moving start given by
  // setInitialJointState, the first lambda_hat is exactly 0 (s0 = M_hat(q0) qd0)
  PaperScenario sc;
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::MomentumObserver;
  PaperController ctrl(sc.model(), sc.table(), cp);
  Vector q0 = sc.q0(), qd0(2);
  qd0 << 0.7, 0.0;
  auto ref = sc.makeReference();
  ASSERT_EQ(ref->complete(q0, qd0), Status::Ok);
  ctrl.setInitialJointState(q0, qd0);
  Vector z(ctrl.stateSize()), zdot(ctrl.stateSize()), tau(2);
  ctrl.initialState(0.0, z);
  Reference r(2, 1, 2);
  r.lambda_d << 6.0;
  ASSERT_EQ(ref->evaluate(0.0, r), Status::Ok);
  ASSERT_EQ(ctrl.evaluate(0.0, q0, qd0, r, z, tau, zdot), Status::Ok);
  EXPECT_EQ(ctrl.lambdaHat()[0], 0.0);
  // without the initial joint state the observer assumes rest: r_obs(0) = K_O M_hat qd0
  PaperController naive(sc.model(), sc.table(), cp);
  naive.initialState(0.0, z);
  ASSERT_EQ(naive.evaluate(0.0, q0, qd0, r, z, tau, zdot), Status::Ok);
  std::cout << "start-up spike without the initial joint state: lambda_hat(0) = "
            << naive.lambdaHat()[0] << " N\n";
  EXPECT_GT(std::abs(naive.lambdaHat()[0]), 1.0);
}
