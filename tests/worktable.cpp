// The worktable constraint (eq. 61, 63) for planar chains: J, Jdot qd and J_s against finite
// differences, and the projections onto the manifold.
#include "apfc/constraint/worktable.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "apfc/constraint/projection.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {
std::vector<PlanarWorktable> tables() {
  return {PlanarWorktable({1.0, 1.0}, 0.0), PlanarWorktable({1.0, 0.7}, 0.3),
          PlanarWorktable({1.0, 0.8, 0.6}, -0.2), PlanarWorktable({0.5, 0.4, 0.3, 0.2, 0.1}, 0.1)};
}
}  // namespace

TEST(Worktable, MatchesEquation63ForTwoLinks) {
  PlanarWorktable c({1.0, 1.0}, 0.0);
  auto d = c.createData();
  test::Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = rng.vec(2, M_PI);
    Eigen::MatrixXd J(1, 2), Js(2, 2);
    c.jacobian(q, *d, J);
    c.sensorJacobian(q, *d, Js);
    EXPECT_NEAR(J(0, 0), std::cos(q[0]) + std::cos(q[0] + q[1]), 1e-15);
    EXPECT_NEAR(J(0, 1), std::cos(q[0] + q[1]), 1e-15);
    EXPECT_NEAR(Js(0, 0), -std::sin(q[0]) - std::sin(q[0] + q[1]), 1e-15);
    EXPECT_NEAR(Js(0, 1), -std::sin(q[0] + q[1]), 1e-15);
    // J = D J_e with D = [0 1]
    EXPECT_EQ(J(0, 0), Js(1, 0));
    EXPECT_EQ(J(0, 1), Js(1, 1));
  }
}

TEST(Worktable, KeptAnglesGiveTheBitsOfAFreshWorkspace) {
  // the workspace keeps the sines and cosines of the last q: interleaved calls at two
  // configurations one bit apart equal those on a fresh workspace, bit for bit
  test::Rng rng(4);
  for (const PlanarWorktable& c : tables()) {
    const int n = c.nq();
    auto kept = c.createData();
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q1 = rng.vec(n, M_PI), qd = rng.vec(n, 1.0);
      Eigen::VectorXd q2 = q1;
      q2(trial % n) = std::nextafter(q2(trial % n), 10.0);
      for (const Eigen::VectorXd& q : {q1, q2, q1, q1}) {
        Eigen::VectorXd a(1), b(1), ja(1), jb(1);
        Eigen::MatrixXd Ja(1, n), Jb(1, n), Sa(2, n), Sb(2, n);
        c.jdotQd(q, qd, *kept, ja);
        c.phi(q, *kept, a);
        c.jacobian(q, *kept, Ja);
        c.sensorJacobian(q, *kept, Sa);
        c.phi(q, *c.createData(), b);
        c.jacobian(q, *c.createData(), Jb);
        c.jdotQd(q, qd, *c.createData(), jb);
        c.sensorJacobian(q, *c.createData(), Sb);
        EXPECT_TRUE(a == b && Ja == Jb && ja == jb && Sa == Sb) << "n = " << n;
      }
    }
  }
}

TEST(Worktable, JacobianAndJdotQdMatchFiniteDifferences) {
  // central differences: truncation O(h^2 |d3 Phi|), rounding O(eps / h); h = 1e-5 gives ~1e-10
  const double h = 1e-5, tol = 1e-8;
  test::Rng rng(2);
  for (const auto& c : tables()) {
    const int n = c.nq();
    auto d = c.createData();
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = rng.vec(n, M_PI), qd = rng.vec(n, 2.0);
      Eigen::MatrixXd J(1, n), Jp(1, n), Jm(1, n), Js(2, n);
      Eigen::VectorXd pp(1), pm(1), jd(1);
      c.jacobian(q, *d, J);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[i] = h;
        c.phi(q + e, *d, pp);
        c.phi(q - e, *d, pm);
        EXPECT_NEAR(J(0, i), (pp[0] - pm[0]) / (2 * h), tol);
      }
      // Jdot qd = d/ds [J(q + s qd)] qd at s = 0
      c.jacobian(q + h * qd, *d, Jp);
      c.jacobian(q - h * qd, *d, Jm);
      c.jdotQd(q, qd, *d, jd);
      EXPECT_NEAR(jd[0], ((Jp - Jm) / (2 * h) * qd)(0), tol * (1 + qd.squaredNorm()));
      // sensor Jacobian against the tip position
      c.sensorJacobian(q, *d, Js);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[i] = h;
        const Eigen::Vector2d fd = (c.tip(q + e) - c.tip(q - e)) / (2 * h);
        EXPECT_NEAR(Js(0, i), fd[0], tol);
        EXPECT_NEAR(Js(1, i), fd[1], tol);
      }
    }
  }
}

TEST(Worktable, ProjectionLandsOnTheManifold) {
  test::Rng rng(3);
  for (const auto& c : tables()) {
    const int n = c.nq();
    ManifoldProjector proj(c);
    auto d = c.createData();
    int projected = 0;
    for (int k = 0; k < 50; ++k) {
      Eigen::VectorXd q = rng.vec(n, 1.0), qd = rng.vec(n, 1.0);
      if (proj.projectConfiguration(q) != Status::Ok) continue;  // unreachable height
      ++projected;
      EXPECT_LE(proj.residual(q), 1e-12);
      ASSERT_EQ(proj.projectVelocity(q, qd), Status::Ok);
      Eigen::MatrixXd J(1, n);
      c.jacobian(q, *d, J);
      EXPECT_LT(std::abs((J * qd)(0)), 1e-13 * (1 + qd.norm()));
      // projecting twice changes nothing
      const Eigen::VectorXd qd1 = qd;
      proj.projectVelocity(q, qd);
      EXPECT_LT((qd - qd1).norm(), 1e-14 * (1 + qd.norm()));
    }
    EXPECT_GT(projected, 25);
  }
}

TEST(Worktable, DependentCoordinateCompletionHoldsTheIndependentOnes) {
  PlanarWorktable c({1.0, 1.0}, 0.0);
  ManifoldProjector proj(c);
  Eigen::Array<bool, Eigen::Dynamic, 1> fixed(2);
  fixed << true, false;
  for (double q1 : {-1.0, -0.3, 0.1, 0.8}) {
    Eigen::VectorXd q(2);
    q << q1, -0.5;  // one seed for all: the damped Newton keeps to the branch
    ASSERT_EQ(proj.solveDependent(fixed, q), Status::Ok);
    EXPECT_EQ(q[0], q1);
    EXPECT_NEAR(q[1], -2 * q1, 1e-12);  // the elbow branch of eq. 61 with l1 = l2
  }
}
