// The least-squares composite term's normalised prediction error
// (control/prediction_normalisation.hpp): m^2 = 1 + gamma_n tr(Y_f P Y_f^T) is the trace computed
// densely; the normalised rate omega_a P Y_f^T Y_f / m^2 stays below omega_a / gamma_n for any
// regressor however large, while the unnormalised one grows with it; a regressor along a
// direction the record has not seen gets a larger m^2 than one along a seen direction; and in the
// natural law the composite rate is the unnormalised one divided by m^2.
#include "apfc/control/prediction_normalisation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/composite_metric.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "arm_on_plane.hpp"

namespace apfc {
namespace {

constexpr double kRate = 5.0;  // omega_a [1/s]

// a metric over l = 6 parameters whose record has seen only the first three directions (a
// second's samples of a 2 x 6 regressor with zeros in the last three columns), cutoff 1e-3
CompositeMetric seenMetric(Matrix& De) {
  CompositeMetric metric(6, kRate, 0.05, 1e-3);
  De = Matrix::Identity(6, 6);
  metric.reset(0.0);
  Matrix W = Matrix::Zero(2, 6);
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    W(0, 0) = std::sin(7.0 * t);
    W(0, 1) = std::cos(11.0 * t);
    W(1, 1) = 0.5 * std::sin(5.0 * t + 0.3);
    W(1, 2) = std::cos(3.0 * t + 1.0);
    metric.record(t, W);
    EXPECT_TRUE(metric.refresh(De));
  }
  return metric;
}

TEST(PredictionNormalisation, SquaredIsOnePlusGammaTimesTheWeightedTrace) {
  Matrix De;
  const CompositeMetric metric = seenMetric(De);
  const Matrix A = metric.inverseGain().selfadjointView<Eigen::Lower>();
  const Matrix P = A.inverse();
  std::mt19937 gen(7);
  std::normal_distribution<double> g(0.0, 1.0);
  PredictionNormalisation norm(2, 6, 0.3, false);
  for (int trial = 0; trial < 20; ++trial) {
    Matrix Yf(2, 6);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 6; ++j) Yf(i, j) = g(gen) * std::pow(10.0, trial % 5 - 2);
    const double tr = (Yf * P * Yf.transpose()).trace();
    EXPECT_NEAR(norm.update(metric, Yf), 1.0 + 0.3 * tr, 1e-9 * (1.0 + 0.3 * tr));
    EXPECT_EQ(norm.squared(), norm.update(metric, Yf));
  }
}

TEST(PredictionNormalisation, RateIsBoundedByRateOverGammaForAnyRegressor) {
  Matrix De;
  const CompositeMetric metric = seenMetric(De);
  const Matrix A = metric.inverseGain().selfadjointView<Eigen::Lower>();
  const Matrix P = A.inverse();
  std::mt19937 gen(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double gamma_n : {1e-3, 1e-1, 1.0, 10.0}) {
    PredictionNormalisation norm(2, 6, gamma_n, false);
    double largest_unnormalised = 0.0;
    for (double scale : {1e-3, 1.0, 1e3, 1e6}) {
      Matrix Yf(2, 6);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 6; ++j) Yf(i, j) = scale * g(gen);
      const double m2 = norm.update(metric, Yf);
      // theta_tilde's rate omega_a P Y_f^T Y_f / m^2: its eigenvalues are real (similar to
      // omega_a P^1/2 Y_f^T Y_f P^1/2 / m^2 >= 0)
      const Matrix rate = kRate * P * Yf.transpose() * Yf;
      const double lmax = rate.eigenvalues().real().maxCoeff();
      EXPECT_LE(lmax / m2, kRate / gamma_n * (1.0 + 1e-9))
          << "gamma_n " << gamma_n << " scale " << scale;
      largest_unnormalised = std::max(largest_unnormalised, lmax);
    }
    // without the normalisation the rate grows with the regressor's square
    EXPECT_GT(largest_unnormalised, 1e6 * kRate / gamma_n);
  }
}

TEST(PredictionNormalisation, UnseenDirectionGetsTheSmallerStep) {
  // the same size of regressor along a seen direction (column 1) and an unseen one (column 5):
  // P is about 1 / rho larger along the unseen one, so m^2 is much larger there
  Matrix De;
  const CompositeMetric metric = seenMetric(De);
  PredictionNormalisation norm(2, 6, 1.0, false);
  Matrix seen = Matrix::Zero(2, 6), unseen = Matrix::Zero(2, 6);
  seen(0, 0) = 1.0;
  unseen(0, 4) = 1.0;
  const double m2_seen = norm.update(metric, seen), m2_unseen = norm.update(metric, unseen);
  EXPECT_LT(m2_seen, 5.0);
  EXPECT_GT(m2_unseen, 100.0 * m2_seen);
}

TEST(PredictionNormalisation, NaturalLawsCompositeRateIsDividedByM2) {
  // random arm 2, full parameters, xb2 = 0 (no tracking term): the parameter rate is the composite
  // term's alone, and with normalisation it is the unnormalised rate / m^2 (pe_m2) at every sample
  const test::ArmOnPlane a2(2);
  const rbd::RandomArm& arm = a2.arm;
  const rbd::ChainRobotModel& model = a2.model;
  const TaskPlaneConstraint& plane = a2.plane;
  const int n = a2.n, l = a2.l;
  CompositeAdaptationParams off;
  off.gain = 1.0;
  off.filter_bandwidth = 20.0;
  off.least_squares = true;
  CompositeAdaptationParams on = off;
  on.normalisation = 0.5;
  const Vector theta0 = 0.8 * model.parameters();
  NaturalAdaptationLaw a(model, plane, theta0, Vector::Ones(n), &off);
  NaturalAdaptationLaw b(model, plane, theta0, Vector::Ones(n), &on);
  ASSERT_EQ(b.signalNames().back(), "pe_m2");
  Vector xa(a.stateSize()), xb(b.stateSize()), da(a.stateSize()), db(b.stateSize());
  Vector q = arm.q0, qd(n), sig(b.signalNames().size());
  auto data = model.createData();
  Matrix Y(n, l);
  const JointStart start{theta0, q, Vector::Zero(n), true};
  a.initialState(0.0, start, xa);
  b.initialState(0.0, start, xb);
  const Vector xb2 = Vector::Zero(n);
  double m2_max = 1.0;
  for (int k = 0; k < 300; ++k) {
    const double t = 1e-3 * k;
    a2.motion(t, q, qd);
    model.regressor(q, qd, qd, qd, *data, Y);
    const Vector tau = Y * model.parameters();
    const VectorCRef qr(q), qdr(qd), taur(tau);
    const AdaptationPoint ap{t, qr, qdr, Y, xb2, taur};
    // both laws at the same state (b's filters and estimate copied from a's), so that only the
    // normalisation differs
    xb = xa;
    ASSERT_EQ(a.rate(ap, xa, da), Status::Ok);
    ASSERT_EQ(b.rate(ap, xb, db), Status::Ok);
    b.signals(sig);
    const double m2 = sig(sig.size() - 1);
    ASSERT_GE(m2, 1.0);
    m2_max = std::max(m2_max, m2);
    const Vector expected = da.head(l) / m2;
    EXPECT_LE((db.head(l) - expected).norm(), 1e-9 * expected.norm() + 1e-300) << "t " << t;
    // the filters are not normalised
    EXPECT_EQ(db.tail(db.size() - l), da.tail(da.size() - l));
    a.advance(1e-3, da, xa);
  }
  EXPECT_GT(m2_max, 1.0 + 1e-6);
}

}  // namespace
}  // namespace apfc
