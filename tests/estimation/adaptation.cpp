// The composite adaptation (control/adaptation.hpp): the tangent-space filtered regressor is exact
// (Y_f theta = tau_f whatever lambda is), its pieces (Jdot by polarization, Ndot, the momentum and
// bias regressors) match their definitions, the law's Lyapunov-like function does not increase,
// box bounds hold, and the identifiability record sees the excitation.
#include "apfc/control/adaptation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "apfc/model/joint_friction_model.hpp"
#include "apfc/sim/integrator.hpp"
#include "paper_scenario.hpp"
#include "toy_chain.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

struct Case {
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  Vector q_c;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    Case c;
    c.model = std::make_unique<TwoLinkModel>(TwoLinkParams{}, TwoLinkParameterization::Masses);
    c.constraint = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.1);
    c.q_c = Vector(2);
    c.q_c << 0.3, -0.5;
    out.push_back(std::move(c));
  }
  {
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

TEST(TangentPredictionFilter, PiecesMatchTheirDefinitions) {
  // Jdot and Ndot against central differences along qd (truncation ~ h^2 |d3 J| ~ 1e-10,
  // rounding ~ eps / h ~ 1e-11: tolerance 1e-7); Phi theta = M qd; Xi theta = G - C^T qd
  std::mt19937 rng(5);
  for (auto& c : cases()) {
    const int n = c.model->nq(), r = c.constraint->dim(), l = c.model->numParameters();
    TangentPredictionFilter f(*c.model, *c.constraint, 10.0);
    auto cd = c.constraint->createData();
    auto rd = c.model->createData();
    for (int trial = 0; trial < 20; ++trial) {
      Vector q, qd;
      randomConstrainedState(*c.constraint, c.q_c, 0.3, 2.0, rng, q, qd);
      Vector x = Vector::Zero(f.stateSize()), xdot(f.stateSize()), tau = Vector::Zero(n), tf(n);
      Matrix Yf(n, l);
      ASSERT_EQ(f.evaluate(q, qd, tau, x, Yf, tf, xdot), Status::Ok);
      const double h = 1e-5;
      Matrix Jp(r, n), Jm(r, n);
      c.constraint->jacobian(q + h * qd, *cd, Jp);
      c.constraint->jacobian(q - h * qd, *cd, Jm);
      const Matrix Jd_fd = (Jp - Jm) / (2.0 * h);
      EXPECT_LT((f.jacobianRate() - Jd_fd).norm(), 1e-7 * (1.0 + Jd_fd.norm()));
      auto N = [&](const Matrix& J) {
        return Matrix(Matrix::Identity(n, n) - J.transpose() * (J * J.transpose()).inverse() * J);
      };
      const Matrix Nd_fd = (N(Jp) - N(Jm)) / (2.0 * h);
      EXPECT_LT((f.projectorRate() - Nd_fd).norm(), 1e-7 * (1.0 + Nd_fd.norm()));
      Matrix J(r, n);
      c.constraint->jacobian(q, *cd, J);
      EXPECT_LT((f.projector() * J.transpose()).norm(), 1e-12);
      const Vector& th = c.model->parameters();
      Matrix M(n, n), C(n, n);
      Vector G(n);
      c.model->mass(th, q, *rd, M);
      c.model->coriolis(th, q, qd, *rd, C);
      c.model->gravity(th, q, *rd, G);
      EXPECT_LT((f.momentumRegressor() * th - M * qd).norm(), 1e-12 * (1.0 + (M * qd).norm()));
      const Vector xi = G - C.transpose() * qd;
      EXPECT_LT((f.biasRegressor() * th - xi).norm(), 1e-12 * (1.0 + xi.norm()));
    }
  }
}

TEST(TangentPredictionFilter, PredictionIsExactWhateverTheMultiplier) {
  // open loop: smooth torque with a large normal component (|lambda| up to ~20 N), plant and
  // filter integrated together by RK4 (h = 1e-4). Y_f theta - tau_f stays at the integration
  // error (~1e-11 measured): tolerance 1e-8 (1 + |tau_f|)
  std::mt19937 rng(9);
  for (auto& c : cases()) {
    const int n = c.model->nq(), r = c.constraint->dim(), l = c.model->numParameters();
    const double lf = 10.0;
    TangentPredictionFilter f(*c.model, *c.constraint, lf);
    ConstrainedDynamics dyn(*c.model, c.model->parameters(), *c.constraint, nullptr,
                            DynamicsOptions{});
    ManifoldProjector pr(*c.constraint);
    auto cd = c.constraint->createData();
    Vector q0, qd0;
    randomConstrainedState(*c.constraint, c.q_c, 0.1, 1.0, rng, q0, qd0);
    const int nx = f.stateSize();
    OdeIntegrator::State xs(static_cast<size_t>(2 * n + nx));
    Eigen::Map<Vector> X(xs.data(), 2 * n + nx);
    X.head(n) = q0;
    X.segment(n, n) = qd0;
    ASSERT_EQ(f.initialState(q0, qd0, X.tail(nx)), Status::Ok);
    Vector tau(n), qdd(n), lam(r), tf(n), xd(nx);
    Matrix Yf(n, l), J(r, n);
    auto torque = [&](double t, const VectorCRef& q) {
      // tangential excitation plus a normal push J^T [15 + 5 sin 2t]
      for (int i = 0; i < n; ++i) tau[i] = 1.5 * std::sin((1.0 + 0.3 * i) * t);
      c.constraint->jacobian(q, *cd, J);
      tau.noalias() += J.transpose() * Vector::Constant(r, 15.0 + 5.0 * std::sin(2.0 * t));
    };
    OdeIntegrator::Rhs rhs = [&](const OdeIntegrator::State& s, OdeIntegrator::State& ds,
                                 double t) {
      Eigen::Map<const Vector> S(s.data(), 2 * n + nx);
      Eigen::Map<Vector> D(ds.data(), 2 * n + nx);
      torque(t, S.head(n));
      const Status st = dyn.solve(t, S.head(n), S.segment(n, n), tau, qdd, lam);
      D.head(n) = S.segment(n, n);
      D.segment(n, n) = qdd;
      f.evaluate(S.head(n), S.segment(n, n), tau, S.tail(nx), Yf, tf, xd);
      D.tail(nx) = xd;
      return st;
    };
    OdeIntegrator::PostStep post = [&](OdeIntegrator::State& s, double) {
      Eigen::Map<Vector> S(s.data(), 2 * n + nx);
      const Status st = pr.projectConfiguration(S.head(n));
      if (st != Status::Ok) return st;
      return pr.projectVelocity(S.head(n), S.segment(n, n));
    };
    IntegratorOptions io;
    io.dt = 1e-4;
    OdeIntegrator integ(io);
    double worst = 0.0, max_lambda = 0.0;
    for (int k = 1; k <= 30; ++k) {
      ASSERT_EQ(integ.integrate(xs, 0.1 * (k - 1), 0.1 * k, rhs, post), Status::Ok);
      torque(0.1 * k, X.head(n));
      ASSERT_EQ(dyn.solve(0.1 * k, X.head(n), X.segment(n, n), tau, qdd, lam), Status::Ok);
      ASSERT_EQ(f.evaluate(X.head(n), X.segment(n, n), tau, X.tail(nx), Yf, tf, xd), Status::Ok);
      worst = std::max(worst, (Yf * c.model->parameters() - tf).norm() / (1.0 + tf.norm()));
      max_lambda = std::max(max_lambda, lam.norm());
    }
    EXPECT_GT(max_lambda, 5.0);
    EXPECT_LT(worst, 1e-8) << "n = " << n;
  }
}

namespace {

// The sensorless configuration of docs/sensorless.md on the paper scenario.
PaperControllerParams sensorlessParams() {
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::ModelMultiplier;
  cp.adaptation = AdaptationLaw::Composite;
  cp.composite.gain = 1000.0;
  cp.composite.filter_bandwidth = 10.0;
  cp.eps_min = 0.1;
  return cp;
}

}  // namespace

TEST(CompositeAdaptation, LyapunovFunctionDoesNotIncrease) {
  // V = 1/2 |xb1|^2 + 1/2 xb2^T M xb2 + 1/2 theta_tilde^T Gamma1 theta_tilde. Along the closed
  // loop, with e = -Y_f theta_tilde exactly,
  //   Vdot = -[xb1; xb2]^T [[P, -I/2], [-I/2, K_v]] [xb1; xb2] + xb2^T du - k_e |Y_f theta_tilde|^2
  //          + (J xb2)^T ((I + K_f) lambda_d - K_f lambda_hat - lambda)    (scalar K_f)
  // and J xb2 = 0 on the paper's manifold (a line in joint space), so Vdot <= 0. Checked between
  // log rows (1 ms) with the RK4 error as slack: 1e-9 V(0).
  PaperScenario sc;
  const PaperControllerParams cp = sensorlessParams();
  const SimulationResult res = sc.run(cp);
  ASSERT_TRUE(res.ok()) << res.message;
  const TrajectoryLog& L = res.log;
  auto rd = sc.model().createData();
  const Vector& theta = sc.model().parameters();
  Matrix M(2, 2);
  Vector q(2), qdes(2), dq(2), dqdes(2), th(2);
  double V_prev = 0.0, V0 = 0.0, worst_rise = 0.0;
  for (long i = 0; i < L.numRows(); ++i) {
    for (int k = 0; k < 2; ++k) {
      q[k] = L.at(i, L.column("q_1") + k);
      dq[k] = L.at(i, L.column("dq_1") + k);
      qdes[k] = L.at(i, L.column("qd_1") + k);
      dqdes[k] = L.at(i, L.column("dqd_1") + k);
      th[k] = L.at(i, L.column("theta_hat_1") + k);
    }
    const Vector xb1 = q - qdes;
    const Vector xb2 = dq - dqdes + cp.P * xb1;
    const Vector tt = theta - th;
    sc.model().mass(theta, q, *rd, M);
    const double V =
        0.5 * xb1.squaredNorm() + 0.5 * xb2.dot(M * xb2) + 0.5 * tt.dot(cp.Gamma1 * tt);
    if (i == 0) V0 = V;
    if (i > 0) worst_rise = std::max(worst_rise, V - V_prev);
    V_prev = V;
  }
  std::cout << "V(0) = " << V0 << ", V(20) = " << V_prev << ", largest rise " << worst_rise << "\n";
  EXPECT_LE(worst_rise, 1e-9 * V0);
  EXPECT_LT(V_prev, 1e-6 * V0);
}

TEST(CompositeAdaptation, BoxBoundsHold) {
  // theta_hat in [0.45, 1.2]^2 from 0.5: the projection keeps every sample inside and the law
  // still converges (the truth, 1, is inside the box)
  PaperScenario sc;
  PaperControllerParams cp = sensorlessParams();
  cp.theta_min = Vector::Constant(2, 0.45);
  cp.theta_max = Vector::Constant(2, 1.2);
  const SimulationResult res = sc.run(cp);
  ASSERT_TRUE(res.ok()) << res.message;
  for (const char* col : {"theta_hat_1", "theta_hat_2"}) {
    const auto s = res.log.series(col);
    for (double v : s) {
      EXPECT_GE(v, 0.45);
      EXPECT_LE(v, 1.2);
    }
    EXPECT_NEAR(s.back(), 1.0, 0.01);
  }
}

TEST(CompositeAdaptation, ProjectRateStopsOutwardMotionOnly) {
  Vector th(3), lo(3), hi(3), rate(3);
  th << 0.0, 1.0, 0.5;
  lo << 0.0, 0.0, 0.0;
  hi << 1.0, 1.0, 1.0;
  rate << -1.0, 2.0, -3.0;
  projectRate(th, lo, hi, rate);
  EXPECT_EQ(rate[0], 0.0);   // at the lower bound, moving down
  EXPECT_EQ(rate[1], 0.0);   // at the upper bound, moving up
  EXPECT_EQ(rate[2], -3.0);  // inside
  rate << 1.0, -2.0, 0.0;
  projectRate(th, lo, hi, rate);
  EXPECT_EQ(rate[0], 1.0);  // leaving the bound inwards
  EXPECT_EQ(rate[1], -2.0);
}

TEST(CompositeAdaptation, IdentifiabilityRecord) {
  // sampled controller driven by hand: the Gram of the paper's motion has full rank 2; an arm
  // resting at its target (q1d = 0, q1(0) = 0) excites nothing and leaves it at zero
  for (double amplitude : {1.0, 0.0}) {
    ScenarioOptions so;
    so.amplitude = amplitude;
    so.q1_0 = amplitude > 0.0 ? 0.1 : 0.0;
    PaperScenario sc(so);
    PaperController ctrl(sc.model(), sc.table(), sensorlessParams());
    ctrl.setInitialJointState(sc.q0(), sc.qd0());
    SampledController sampled(ctrl, 1e-3);
    sampled.reset(0.0);
    AnalyticPlant plant(sc.dynamics(), IntegratorOptions{});
    ASSERT_EQ(plant.reset(0.0, sc.q0(), sc.qd0()), Status::Ok);
    auto refgen = sc.makeReference();
    Reference ref(2, 1, 2);
    ref.lambda_d << 6.0;
    Vector tau(2);
    for (int k = 0; k < 5000; ++k) {
      const double t = 1e-3 * k;
      ASSERT_EQ(refgen->evaluate(t, ref), Status::Ok);
      ASSERT_EQ(sampled.update(t, plant.q(), plant.qd(), ref, tau), Status::Ok);
      ASSERT_EQ(plant.advance(1e-3, tau), Status::Ok);
    }
    const Identifiability id = ctrl.identifiability();
    std::cout << "amplitude " << amplitude << ": rank " << id.rank << ", sigma_min " << id.sigma_min
              << ", sigma_max " << id.sigma_max << "\n";
    if (amplitude > 0.0) {
      EXPECT_EQ(id.rank, 2);
      EXPECT_GT(id.sigma_min, 0.05);
    } else {
      EXPECT_EQ(id.rank, 0);
      EXPECT_LT(id.sigma_max, 1e-12);
    }
  }
}

TEST(TangentPredictionFilter, JointFrictionEntersTheBiasRegressorAtQd) {
  // JointFrictionModel's friction is not part of C: Xi theta = G - C^T qd + tau_f(qd), Phi theta
  // = M qd with the armature in M (a probe of C with unit velocities would read tau_f(e_i) instead)
  Vector q_c(4);
  q_c << 0.4, -0.3, 0.2, 0.5;
  const int n = 4;
  JointFrictionParams fp;
  fp.damping = Vector::LinSpaced(n, 0.5, 0.2);
  fp.friction = Vector::LinSpaced(n, 0.1, 0.02);
  fp.armature = Vector::LinSpaced(n, 0.01, 0.002);
  fp.coulomb_velocity = 0.05;
  JointFrictionModel model(std::make_shared<ToyChainModel>(), fp);
  ToyChainConstraint constraint(q_c);
  TangentPredictionFilter f(model, constraint, 10.0);
  auto rd = model.createData();
  std::mt19937 rng(8);
  const int l = model.numParameters();
  const Vector& th = model.parameters();
  for (int trial = 0; trial < 20; ++trial) {
    Vector q, qd;
    randomConstrainedState(constraint, q_c, 0.3, 2.0, rng, q, qd);
    Vector x = Vector::Zero(f.stateSize()), xdot(f.stateSize()), tau = Vector::Zero(n), tf(n);
    Matrix Yf(n, l);
    ASSERT_EQ(f.evaluate(q, qd, tau, x, Yf, tf, xdot), Status::Ok);
    Matrix M(n, n), C(n, n);
    Vector G(n), tau_f(n);
    model.mass(th, q, *rd, M);
    model.coriolis(th, q, qd, *rd, C);
    model.gravity(th, q, *rd, G);
    model.frictionTorque(th, qd, tau_f);
    EXPECT_LT((f.momentumRegressor() * th - M * qd).norm(), 1e-12 * (1.0 + (M * qd).norm()));
    const Vector xi = G - C.transpose() * qd + tau_f;
    EXPECT_LT((f.biasRegressor() * th - xi).norm(), 1e-12 * (1.0 + xi.norm()));
    EXPECT_GT(tau_f.norm(), 0.05);  // the friction is there to be got right
  }
}

TEST(TangentPredictionFilter, FusedColumnsGiveTheProjectedRegressorsRoute) {
  // r = 1 in one pass over the columns against projectedRegressors() and whole-matrix updates,
  // continuous (h_s = 0) and after a sampled step (h_s > 0), from a random filter state
  std::mt19937 rng(9);
  std::normal_distribution<double> nd;
  for (auto& c : cases()) {
    const int n = c.model->nq(), l = c.model->numParameters();
    TangentPredictionFilter fused(*c.model, *c.constraint, 10.0),
        plain(*c.model, *c.constraint, 10.0);
    plain.setFusedColumns(false);
    for (int trial = 0; trial < 6; ++trial) {
      Vector q, qd;
      randomConstrainedState(*c.constraint, c.q_c, 0.3, 2.0, rng, q, qd);
      Vector x = Vector::NullaryExpr(fused.stateSize(), [&] { return nd(rng); });
      x[x.size() - 1] = trial % 2 ? 1e-3 : 0.0;
      const Vector tau = Vector::NullaryExpr(n, [&] { return nd(rng); });
      Vector xa(x.size()), xb(x.size()), ta(n), tb(n);
      Matrix Ya(n, l), Yb(n, l);
      ASSERT_EQ(fused.evaluate(q, qd, tau, x, Ya, ta, xa), Status::Ok);
      ASSERT_EQ(plain.evaluate(q, qd, tau, x, Yb, tb, xb), Status::Ok);
      EXPECT_LT((Ya - Yb).norm(), 1e-13 * Yb.norm()) << "trial " << trial;
      EXPECT_LT((xa - xb).norm(), 1e-13 * xb.norm()) << "trial " << trial;
      EXPECT_EQ(ta, tb);
    }
  }
}
