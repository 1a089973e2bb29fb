// The constrained plant (eq. 15, 17, 19): the KKT solve against the closed form, the constraint
// acceleration identity, energy conservation, and singularity detection.
#include "apfc/sim/constrained_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "apfc/constraint/projection.hpp"
#include "apfc/constraint/worktable.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/sim/analytic_plant.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

TwoLinkParams gravityArm() {
  TwoLinkParams p;
  p.m1 = 1.2, p.m2 = 0.7, p.l2 = 0.8, p.lc2 = 0.35, p.g = 9.81;
  return p;
}

}  // namespace

TEST(ConstrainedDynamics, MultiplierMatchesClosedForm) {
  // lambda = (J M^-1 J^T)^-1 (J M^-1 (tau - C qd - G - T_d) + Jdot qd), with dense inverses
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  DisturbanceParams dp;
  dp.kind = DisturbanceParams::Kind::Constant;
  dp.amplitude = Eigen::Vector2d(0.3, -0.2);
  Disturbance dist(dp);
  ConstrainedDynamics dyn(model, model.parameters(), table, &dist, DynamicsOptions{});
  ManifoldProjector proj(table);
  auto md = model.createData();
  auto cd = table.createData();
  test::Rng rng(1);
  int checked = 0;
  for (int k = 0; k < 100; ++k) {
    Eigen::VectorXd q = rng.vec(2, 1.5), qd = rng.vec(2, 2.0), tau = rng.vec(2, 20.0);
    if (proj.projectConfiguration(q) != Status::Ok) continue;
    proj.projectVelocity(q, qd);
    Eigen::VectorXd qdd(2), lambda(1);
    ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
    Eigen::MatrixXd M(2, 2), C(2, 2), J(1, 2);
    Eigen::VectorXd G(2), jd(1);
    model.mass(model.parameters(), q, *md, M);
    model.coriolis(model.parameters(), q, qd, *md, C);
    model.gravity(model.parameters(), q, *md, G);
    table.jacobian(q, *cd, J);
    table.jdotQd(q, qd, *cd, jd);
    const Eigen::MatrixXd Minv = M.inverse();
    const Eigen::VectorXd rhs = tau - C * qd - G - dp.amplitude;
    const double lam = ((J * Minv * rhs)(0) + jd[0]) / (J * Minv * J.transpose())(0, 0);
    EXPECT_NEAR(lambda[0], lam, 1e-9 * (1 + std::abs(lam)));
    // the equations of motion and the acceleration-level constraint hold
    EXPECT_LT((M * qdd + C * qd + G + dp.amplitude + J.transpose() * lambda - tau).norm(),
              1e-10 * (1 + tau.norm()));
    EXPECT_LT(std::abs((J * qdd)(0) + jd[0]), 1e-10 * (1 + qdd.norm()));
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(ConstrainedDynamics, EnergyIsConservedWithoutTorqueOnAFrictionlessTable) {
  // no gravity, no torque, no disturbance: the kinetic energy is a constant of the motion
  TwoLinkParams p;
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({1.0, 1.0}, 0.0);
  ConstrainedDynamics dyn(model, model.parameters(), table, nullptr, DynamicsOptions{});
  IntegratorOptions io;
  io.dt = 1e-3;
  AnalyticPlant plant(dyn, io);
  Eigen::VectorXd q(2), qd(2);
  q << 0.3, -0.6;
  qd << 1.0, -2.0;  // tangent to q2 = -2 q1
  plant.reset(0.0, q, qd);
  auto md = model.createData();
  auto energy = [&]() {
    Eigen::MatrixXd M(2, 2);
    model.mass(model.parameters(), plant.q(), *md, M);
    return 0.5 * plant.qd().dot(M * plant.qd());
  };
  const double E0 = energy();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(plant.advance(0.01, zero), Status::Ok);
    worst = std::max(worst, std::abs(energy() - E0));
    EXPECT_LE(plant.constraintResidual(), 1e-12);
  }
  // RK4 at 1 ms: local error O(h^5); the projection removes drift from the manifold, not energy.
  EXPECT_LT(worst / E0, 1e-8);
  // and the arm moved: this is not a trivially static check
  EXPECT_GT(std::abs(plant.q()[0] - q[0]), 0.5);
}

TEST(ConstrainedDynamics, SingularConstraintIsReported) {
  // tip straight up at its reach, q = (pi/2, 0): J = [cos q1 + cos q12, cos q12] = 0
  TwoLinkParams p;
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({1.0, 1.0}, 2.0);
  ConstrainedDynamics dyn(model, model.parameters(), table, nullptr, DynamicsOptions{});
  Eigen::VectorXd q(2), qd = Eigen::VectorXd::Zero(2), tau = Eigen::VectorXd::Ones(2), qdd(2),
                        lambda(1);
  q << M_PI / 2, 0.0;
  EXPECT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::SingularConstraint);
}

TEST(ConstrainedDynamics, NonFiniteInputIsReported) {
  TwoLinkParams p;
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({1.0, 1.0}, 0.0);
  ConstrainedDynamics dyn(model, model.parameters(), table, nullptr, DynamicsOptions{});
  Eigen::VectorXd q(2), qd = Eigen::VectorXd::Zero(2), tau(2), qdd(2), lambda(1);
  q << 0.1, -0.2;
  tau << std::nan(""), 0.0;
  EXPECT_NE(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
}

TEST(ConstrainedDynamics, ClosedFormForOneConstraintEqualsGeneralPathBitForBit) {
  // r = 1: lambda = (b / sqrt S) / sqrt S against S's Cholesky solve, with Baumgarte terms and a
  // disturbance; bit for bit, so that the paper's chattering run does not drift after 10 s
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  DisturbanceParams dp;
  dp.kind = DisturbanceParams::Kind::Constant;
  dp.amplitude = Eigen::Vector2d(0.3, -0.2);
  Disturbance dist(dp);
  DynamicsOptions opt;
  opt.baumgarte_alpha = 5.0;
  opt.baumgarte_beta = 3.0;
  ConstrainedDynamics dyn(model, model.parameters(), table, &dist, opt);
  test::Rng rng(2);
  for (int k = 0; k < 200; ++k) {
    // off the manifold too: the Baumgarte terms then matter
    const Eigen::VectorXd q = rng.vec(2, 1.5), qd = rng.vec(2, 2.0), tau = rng.vec(2, 20.0);
    Eigen::VectorXd qdd(2), lambda(1), qdd_g(2), lambda_g(1);
    const Status s = dyn.solve(0.0, q, qd, tau, qdd, lambda);
    ASSERT_EQ(s, dyn.solveGeneral(0.0, q, qd, tau, qdd_g, lambda_g));
    if (s != Status::Ok) continue;
    EXPECT_EQ(lambda[0], lambda_g[0]);
    EXPECT_EQ(qdd, qdd_g);
  }
  // the singular configuration is refused by both
  PlanarWorktable top({1.0, 1.0}, 2.0);
  TwoLinkModel unit(TwoLinkParams{}, TwoLinkParameterization::Masses);
  ConstrainedDynamics sing(unit, unit.parameters(), top, nullptr, DynamicsOptions{});
  Eigen::VectorXd q(2), qd = Eigen::VectorXd::Zero(2), tau = Eigen::VectorXd::Ones(2), qdd(2),
                        lambda(1);
  q << M_PI / 2, 0.0;
  EXPECT_EQ(sing.solve(0.0, q, qd, tau, qdd, lambda), Status::SingularConstraint);
  EXPECT_EQ(sing.solveGeneral(0.0, q, qd, tau, qdd, lambda), Status::SingularConstraint);
}

TEST(ConstrainedDynamics, FixedSizeWorkspaceAndTwoJointFactorGiveTheDynamicSizeBits) {
  // the fixed-maximum-size workspace (with the written-out 2 x 2 factor) against Eigen's LLT on
  // dynamic sizes: the same operations in the same order, so the same bits; both paths, r = 1
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  DynamicsOptions fixed, dynamic;
  fixed.baumgarte_alpha = dynamic.baumgarte_alpha = 5.0;
  fixed.baumgarte_beta = dynamic.baumgarte_beta = 3.0;
  dynamic.fixed_size = false;
  ConstrainedDynamics a(model, model.parameters(), table, nullptr, fixed);
  ConstrainedDynamics b(model, model.parameters(), table, nullptr, dynamic);
  ASSERT_TRUE(a.fixedSize());
  ASSERT_FALSE(b.fixedSize());
  test::Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = rng.vec(2, 1.5), qd = rng.vec(2, 2.0), tau = rng.vec(2, 20.0);
    Eigen::VectorXd qdd_a(2), lambda_a(1), qdd_b(2), lambda_b(1);
    const Status s = a.solve(0.0, q, qd, tau, qdd_a, lambda_a);
    ASSERT_EQ(s, b.solve(0.0, q, qd, tau, qdd_b, lambda_b));
    if (s == Status::Ok) {
      EXPECT_EQ(qdd_a, qdd_b);
      EXPECT_EQ(lambda_a, lambda_b);
    }
    ASSERT_EQ(a.solveGeneral(0.0, q, qd, tau, qdd_a, lambda_a),
              b.solveGeneral(0.0, q, qd, tau, qdd_b, lambda_b));
    if (s == Status::Ok) {
      EXPECT_EQ(qdd_a, qdd_b);
      EXPECT_EQ(lambda_a, lambda_b);
    }
  }
}

TEST(ConstrainedDynamics, TwoLinkTableKernelGivesTheSizedKernelBits) {
  // the paper's arm on its table in scalars against the fixed-size workspace, with gravity, a
  // disturbance and each Baumgarte term: the same operations, so the same bits
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  DisturbanceParams dp;
  dp.kind = DisturbanceParams::Kind::Sinusoidal;
  dp.amplitude = Eigen::Vector2d(0.3, -0.2);
  Disturbance dist(dp);
  for (int stab = 0; stab < 3; ++stab) {
    DynamicsOptions closed, sized;
    closed.baumgarte_alpha = sized.baumgarte_alpha = stab == 1 ? 5.0 : 0.0;
    closed.baumgarte_beta = sized.baumgarte_beta = stab == 2 ? 3.0 : 0.0;
    sized.closed_form_two_link = false;
    ConstrainedDynamics a(model, model.parameters(), table, &dist, closed);
    ConstrainedDynamics b(model, model.parameters(), table, &dist, sized);
    ConstrainedDynamics c(model, model.parameters(), table, &dist, closed);  // given the angles
    ASSERT_TRUE(a.twoLinkTable());
    ASSERT_FALSE(b.twoLinkTable());
    test::Rng rng(7 + stab);
    for (int k = 0; k < 300; ++k) {
      const Eigen::VectorXd q = rng.vec(2, 1.5), qd = rng.vec(2, 2.0), tau = rng.vec(2, 20.0);
      const double t = 0.01 * k;
      Eigen::VectorXd qdd_a(2), lambda_a(1), qdd_b(2), lambda_b(1);
      const Status s = a.solve(t, q, qd, tau, qdd_a, lambda_a);
      ASSERT_EQ(s, b.solve(t, q, qd, tau, qdd_b, lambda_b));
      if (s != Status::Ok) continue;
      EXPECT_EQ(qdd_a, qdd_b) << "stab " << stab << " k " << k;
      EXPECT_EQ(lambda_a, lambda_b) << "stab " << stab << " k " << k;
      // solveAtAngles with PlanarWorktable's angles' sines and cosines: the same bits
      double th = 0.0;
      th += q[0];
      const double th1 = th;
      th += q[1];
      const double trig[4] = {std::cos(th1), std::sin(th1), std::cos(th), std::sin(th)};
      Eigen::VectorXd qdd_c(2), lambda_c(1);
      ASSERT_EQ(c.solveAtAngles(t, q, qd, tau, qdd_c, lambda_c, trig), s);
      EXPECT_EQ(qdd_c, qdd_b) << "stab " << stab << " k " << k;
      EXPECT_EQ(lambda_c, lambda_b) << "stab " << stab << " k " << k;
    }
  }
}

TEST(ConstrainedDynamics, LastSolveIsReusedOnlyForTheSameInputs) {
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  ConstrainedDynamics dyn(model, model.parameters(), table, nullptr, DynamicsOptions{});
  ConstrainedDynamics fresh(model, model.parameters(), table, nullptr, DynamicsOptions{});
  Eigen::VectorXd q(2), qd(2), tau(2), qdd(2), lambda(1), qdd2(2), lambda2(1);
  q << 0.3, -0.6;
  qd << 0.2, 0.1;
  tau << 1.0, -2.0;
  ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
  // the same inputs: the same outputs; one input changed: a new solve, as from a fresh object
  ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd2, lambda2), Status::Ok);
  EXPECT_EQ(qdd2, qdd);
  EXPECT_EQ(lambda2, lambda);
  tau[1] = -2.5;
  ASSERT_EQ(dyn.solve(0.0, q, qd, tau, qdd2, lambda2), Status::Ok);
  EXPECT_NE(lambda2, lambda);
  ASSERT_EQ(fresh.solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
  EXPECT_EQ(qdd2, qdd);
  EXPECT_EQ(lambda2, lambda);
}

TEST(AnalyticPlant, TwoLinkTableProjectionGivesTheProjectorBits) {
  // the plant's scalar solve and projection for the arm on its table against the sized kernel and
  // ManifoldProjector: started off the manifold, under a varying torque, the same bits each step
  const TwoLinkParams p = gravityArm();
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  PlanarWorktable table({p.l1, p.l2}, 0.2);
  DynamicsOptions closed, sized;
  sized.closed_form_two_link = false;
  ConstrainedDynamics da(model, model.parameters(), table, nullptr, closed);
  ConstrainedDynamics db(model, model.parameters(), table, nullptr, sized);
  ASSERT_TRUE(da.twoLinkTable());
  IntegratorOptions io;
  io.dt = 1e-3;
  AnalyticPlant a(da, io), b(db, io);
  Eigen::VectorXd q(2), qd(2), tau(2);
  q << 0.6, -0.1;  // off the table: the first projection iterates
  qd << 0.5, -0.3;
  a.reset(0.0, q, qd);
  b.reset(0.0, q, qd);
  Eigen::VectorXd lambda_a(1), lambda_b(1);
  for (int k = 0; k < 400; ++k) {
    tau << 3.0 * std::sin(0.05 * k), -2.0 + std::cos(0.03 * k);
    ASSERT_EQ(a.advance(1e-3, tau), b.advance(1e-3, tau));
    ASSERT_EQ(a.q(), b.q()) << "step " << k;
    ASSERT_EQ(a.qd(), b.qd()) << "step " << k;
    ASSERT_EQ(a.multipliers(tau, lambda_a), b.multipliers(tau, lambda_b));
    ASSERT_EQ(lambda_a, lambda_b) << "step " << k;
    // a's residual is its projection's Phi, b's the constraint's
    ASSERT_EQ(a.constraintResidual(), b.constraintResidual()) << "step " << k;
  }
  EXPECT_LE(a.constraintResidual(), 1e-12);
  EXPECT_GT(std::abs(a.q()[0] - q[0]), 0.01);  // the arm moved
}
