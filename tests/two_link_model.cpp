// Properties of the paper's two-link model (eq. 60) in both parameterisations.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "apfc/model/two_link.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

struct Case {
  TwoLinkParams p;
  TwoLinkParameterization kind;
};

std::vector<Case> cases() {
  TwoLinkParams paper;  // defaults: the paper's arm
  TwoLinkParams other;
  other.m1 = 1.7, other.m2 = 0.6, other.l1 = 0.9, other.l2 = 0.7, other.lc1 = 0.3, other.lc2 = 0.4;
  other.I1 = 0.05, other.I2 = 0.02, other.g = 9.81;
  return {{paper, TwoLinkParameterization::Masses},
          {paper, TwoLinkParameterization::Base},
          {other, TwoLinkParameterization::Masses},
          {other, TwoLinkParameterization::Base}};
}

}  // namespace

TEST(TwoLinkModel, MatchesEquation60Literally) {
  // the paper's formulas, written out independently of the model's base-parameter form
  TwoLinkParams p;
  p.m1 = 1.3, p.m2 = 0.8, p.l1 = 1.1, p.lc1 = 0.4, p.lc2 = 0.6, p.I1 = 0.07, p.I2 = 0.03;
  TwoLinkModel model(p, TwoLinkParameterization::Masses);
  auto data = model.createData();
  test::Rng rng(1);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = rng.vec(2, 3.0), qd = rng.vec(2, 2.0);
    Eigen::MatrixXd M(2, 2), C(2, 2);
    model.mass(model.parameters(), q, *data, M);
    model.coriolis(model.parameters(), q, qd, *data, C);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double M11 = p.m1 * p.lc1 * p.lc1 + p.I1 +
                       p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) + p.I2;
    const double M12 = p.m2 * p.l1 * p.lc2 * c2 + p.m2 * p.lc2 * p.lc2 + p.I2;
    const double M22 = p.m2 * p.lc2 * p.lc2 + p.I2;
    const double h = p.m2 * p.l1 * p.lc2 * s2;
    EXPECT_NEAR(M(0, 0), M11, 1e-14);
    EXPECT_NEAR(M(0, 1), M12, 1e-14);
    EXPECT_NEAR(M(1, 0), M12, 1e-14);
    EXPECT_NEAR(M(1, 1), M22, 1e-14);
    EXPECT_NEAR(C(0, 0), -h * qd[1], 1e-14);
    EXPECT_NEAR(C(0, 1), -h * (qd[0] + qd[1]), 1e-14);
    EXPECT_NEAR(C(1, 0), h * qd[0], 1e-14);
    EXPECT_EQ(C(1, 1), 0.0);
  }
}

TEST(TwoLinkModel, MassMatrixSymmetricPositiveDefinite) {
  test::Rng rng(2);
  for (const auto& c : cases()) {
    TwoLinkModel model(c.p, c.kind);
    auto data = model.createData();
    for (int k = 0; k < 100; ++k) {
      Eigen::MatrixXd M(2, 2);
      model.mass(model.parameters(), rng.vec(2, M_PI), *data, M);
      EXPECT_EQ(M(0, 1), M(1, 0));
      Eigen::LLT<Eigen::MatrixXd> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success);
    }
  }
}

TEST(TwoLinkModel, MdotMinusTwoCIsSkewSymmetric) {
  // Property 2: Mdot - 2C skew; Mdot by central differences along qd, error O(h^2)
  test::Rng rng(3);
  const double h = 1e-5;
  for (const auto& c : cases()) {
    TwoLinkModel model(c.p, c.kind);
    auto data = model.createData();
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd q = rng.vec(2, M_PI), qd = rng.vec(2, 3.0);
      Eigen::MatrixXd Mp(2, 2), Mm(2, 2), C(2, 2);
      model.mass(model.parameters(), q + h * qd, *data, Mp);
      model.mass(model.parameters(), q - h * qd, *data, Mm);
      model.coriolis(model.parameters(), q, qd, *data, C);
      const Eigen::MatrixXd N = (Mp - Mm) / (2 * h) - 2 * C;
      const double scale = 1.0 + C.norm();
      EXPECT_LT((N + N.transpose()).norm(), 1e-8 * scale);
      // and a nontrivial check: N itself is not zero when qd is not
      if (std::abs(std::sin(q[1])) > 0.1 && qd.norm() > 0.1) EXPECT_GT(N.norm(), 1e-6);
    }
  }
}

TEST(TwoLinkModel, RegressorIdentity) {
  // M qr_dd + C(q, qd) qr_d + G = Y theta for random states and random theta
  test::Rng rng(4);
  for (const auto& c : cases()) {
    TwoLinkModel model(c.p, c.kind);
    auto data = model.createData();
    const int l = model.numParameters();
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd q = rng.vec(2, M_PI), qd = rng.vec(2, 2), v = rng.vec(2, 2),
                            a = rng.vec(2, 5);
      const Eigen::VectorXd theta =
          model.parameters() + 0.5 * rng.vec(l).cwiseProduct(model.parameters());
      Eigen::MatrixXd M(2, 2), C(2, 2), Y(2, l);
      Eigen::VectorXd G(2);
      model.mass(theta, q, *data, M);
      model.coriolis(theta, q, qd, *data, C);
      model.gravity(theta, q, *data, G);
      model.regressor(q, qd, v, a, *data, Y);
      const Eigen::VectorXd lhs = M * a + C * v + G;
      EXPECT_LT((Y * theta - lhs).norm(), 1e-12 * (1 + lhs.norm()));
    }
  }
}

TEST(TwoLinkModel, BiasIsCoriolisTimesVelocityPlusGravity) {
  test::Rng rng(5);
  for (const auto& c : cases()) {
    TwoLinkModel model(c.p, c.kind);
    auto data = model.createData();
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = rng.vec(2, M_PI), qd = rng.vec(2, 2);
      Eigen::MatrixXd C(2, 2);
      Eigen::VectorXd G(2), h(2);
      model.coriolis(model.parameters(), q, qd, *data, C);
      model.gravity(model.parameters(), q, *data, G);
      model.bias(model.parameters(), q, qd, *data, h);
      EXPECT_LT((h - C * qd - G).norm(), 1e-13 * (1 + h.norm()));
    }
  }
}

TEST(TwoLinkModel, ParameterisationsAgree) {
  // the masses and base parameterisations describe the same dynamics
  TwoLinkParams p;
  p.g = 9.81;
  TwoLinkModel masses(p, TwoLinkParameterization::Masses), base(p, TwoLinkParameterization::Base);
  auto dm = masses.createData();
  auto db = base.createData();
  test::Rng rng(6);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = rng.vec(2, M_PI), qd = rng.vec(2), v = rng.vec(2), a = rng.vec(2);
    Eigen::MatrixXd Ym(2, 2), Yb(2, 5);
    masses.regressor(q, qd, v, a, *dm, Ym);
    base.regressor(q, qd, v, a, *db, Yb);
    EXPECT_LT((Ym * masses.parameters() - Yb * base.parameters()).norm(), 1e-12);
  }
}

TEST(TwoLinkModel, MassAndBiasInOneCallGiveTheBitsOfMassAndBias) {
  test::Rng rng(11);
  for (const auto& c : cases()) {
    TwoLinkModel model(c.p, c.kind);
    auto data = model.createData();
    for (int k = 0; k < 200; ++k) {
      const Eigen::VectorXd q = rng.vec(2, M_PI), qd = rng.vec(2, 2);
      const Eigen::VectorXd theta = model.parameters() + rng.vec(model.numParameters(), 0.1);
      Eigen::MatrixXd M(2, 2), M1(2, 2);
      Eigen::VectorXd h(2), h1(2);
      model.mass(theta, q, *data, M);
      model.bias(theta, q, qd, *data, h);
      model.massAndBias(theta, q, qd, M1, h1);
      EXPECT_EQ(M1, M);
      EXPECT_EQ(h1, h);
    }
  }
}
