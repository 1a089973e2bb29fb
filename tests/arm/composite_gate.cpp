// The least-squares composite term held off during the start's transient
// (control/composite_gate.hpp): the gate's weight is 1 / (1 + (|x_b2| / s_0)^2); gate and settle
// time off give the ungated law's bits; with a large tracking error the term and the record's
// increment vanish, with a small one the law is the ungated one; and with a settle time the metric
// starts at the plain law's and after a few settle times is the one without. The gate confined to
// the start (composite.gate_time T_w): the gate's weight up to T_w, 1 exactly from 2 T_w.
#include "apfc/control/composite_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/composite_metric.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "arm_on_plane.hpp"

namespace apfc {
namespace {

TEST(CompositeGate, WeightIsOneOverOnePlusTheSquaredRatio) {
  CompositeGate gate(0.02);
  EXPECT_EQ(gate.last(), 1.0);
  Vector x(3);
  x << 0.01, -0.02, 0.0;  // |x|^2 / s_0^2 = 5e-4 / 4e-4
  EXPECT_NEAR(gate.weight(x), 1.0 / (1.0 + 1.25), 1e-15);
  EXPECT_EQ(gate.last(), gate.weight(x));
  EXPECT_EQ(gate.weight(Vector::Zero(3)), 1.0);
  EXPECT_LT(gate.weight(Vector::Constant(3, 10.0)), 1e-5);
}

TEST(CompositeGate, WindowIsTheGateThenATaperThenOneExactly) {
  const double T = 0.5;
  CompositeGate c1(0.02), d(0.02, T);
  d.reset(1.0);  // the window counts from t0 = 1 s
  Vector x(3);
  x << 0.01, -0.02, 0.0;
  const double ge = c1.weight(x);
  EXPECT_EQ(d.window(0.0), 1.0);
  EXPECT_EQ(d.window(T), 1.0);
  EXPECT_NEAR(d.window(1.5 * T), 0.5, 1e-15);
  EXPECT_EQ(d.window(2.0 * T), 0.0);
  EXPECT_EQ(c1.window(100.0), 1.0);  // T_w = 0: the whole run
  // inside the window the gate's weight, bit for bit
  for (double t : {1.0, 1.2, 1.0 + T}) EXPECT_EQ(d.weight(x, t), ge) << "t " << t;
  // in the taper between the gate's and 1, rising
  double last = ge;
  for (int k = 1; k < 20; ++k) {
    const double t = 1.0 + T + 0.05 * k * T;
    const double g = d.weight(x, t);
    EXPECT_GT(g, last) << "t " << t;
    EXPECT_LT(g, 1.0) << "t " << t;
    last = g;
  }
  // after it 1 exactly, whatever the error
  const Vector big = Vector::Constant(3, 1e3);
  for (double t : {1.0 + 2.0 * T, 3.0, 100.0}) {
    EXPECT_EQ(d.weight(big, t), 1.0) << "t " << t;
    EXPECT_EQ(d.last(), 1.0);
  }
  EXPECT_LT(c1.weight(big, 100.0), 1e-9);  // c1 gates at any time
}

CompositeAdaptationParams leastSquares() {
  CompositeAdaptationParams p;
  p.gain = 1.0;
  p.filter_bandwidth = 20.0;
  p.least_squares = true;
  return p;
}

// the two laws from the same state over 300 samples of a motion, b's state copied from a's at
// each sample; check(t, rate_a, rate_b, gate) on the parameter rates
template <class Check>
void compareLaws(const CompositeAdaptationParams& pa, const CompositeAdaptationParams& pb,
                 double xb2_size, Check check) {
  const test::ArmOnPlane s(2);  // the tracking term's Y = 0: the composite term alone
  const int n = s.model.nq(), l = s.model.numParameters();
  const Vector theta0 = 0.8 * s.model.parameters();
  NaturalAdaptationLaw a(s.model, s.plane, theta0, Vector::Ones(n), &pa);
  NaturalAdaptationLaw b(s.model, s.plane, theta0, Vector::Ones(n), &pb);
  Vector xa(a.stateSize()), xb(b.stateSize()), da(a.stateSize()), db(b.stateSize());
  Vector q = s.arm.q0, qd(n), sig(b.signalNames().size());
  auto data = s.model.createData();
  Matrix Y(n, l);
  const JointStart start{theta0, q, Vector::Zero(n), true};
  a.initialState(0.0, start, xa);
  b.initialState(0.0, start, xb);
  const Matrix Y0 = Matrix::Zero(n, l);
  const Vector xb2 = Vector::Constant(n, xb2_size);
  for (int k = 0; k < 300; ++k) {
    const double t = 1e-3 * k;
    s.motion(t, q, qd);
    s.model.regressor(q, qd, qd, qd, *data, Y);
    const Vector tau = Y * s.model.parameters();
    const VectorCRef qr(q), qdr(qd), taur(tau);
    const AdaptationPoint ap{t, qr, qdr, Y0, xb2, taur};
    xb = xa;
    ASSERT_EQ(a.rate(ap, xa, da), Status::Ok);
    ASSERT_EQ(b.rate(ap, xb, db), Status::Ok);
    b.signals(sig);
    check(t, Vector(da.head(l)), Vector(db.head(l)), sig(sig.size() - 1));
    a.advance(1e-3, da, xa);
  }
}

TEST(CompositeGate, OffGivesTheUngatedLawsBits) {
  CompositeAdaptationParams off = leastSquares();
  off.gate = 0.0;
  off.settle_time = 0.0;
  double largest = 0.0;
  compareLaws(leastSquares(), off, 0.5, [&](double, const Vector& ra, const Vector& rb, double) {
    EXPECT_EQ(ra, rb);
    largest = std::max(largest, ra.norm());
  });
  EXPECT_GT(largest, 0.0);
}

TEST(CompositeGate, LargeTrackingErrorHoldsTheTermOff) {
  // |x_b2| = 10 sqrt(n) rad/s against s_0 = 0.01: g < 1e-6; the gated rate is g times the ungated
  // one (up to the record, which the gate also holds off), so it nearly vanishes
  CompositeAdaptationParams on = leastSquares();
  on.gate = 0.01;
  double ungated = 0.0, gated = 0.0;
  compareLaws(leastSquares(), on, 10.0, [&](double, const Vector& ra, const Vector& rb, double g) {
    EXPECT_LT(g, 1e-6);
    ungated = std::max(ungated, ra.norm());
    gated = std::max(gated, rb.norm());
  });
  EXPECT_GT(ungated, 0.0);
  EXPECT_LT(gated, 1e-5 * ungated);
}

TEST(CompositeGate, SmallTrackingErrorGivesTheUngatedLaw) {
  // |x_b2| = 1e-5 sqrt(n) rad/s against s_0 = 0.01: g = 1 - O(1e-6), the rate the ungated one's
  CompositeAdaptationParams on = leastSquares();
  on.gate = 0.01;
  compareLaws(leastSquares(), on, 1e-5,
              [&](double t, const Vector& ra, const Vector& rb, double g) {
                EXPECT_GT(g, 1.0 - 1e-5);
                EXPECT_LE((rb - ra).norm(), 1e-4 * ra.norm() + 1e-300) << "t " << t;
              });
}

TEST(CompositeGate, WindowedGateIsTheGateInsideAndReleasesTheTermAfter) {
  // |x_b2| = 10 sqrt(n) rad/s against s_0 = 0.01 (g_e < 1e-6) on 0.3 s; the window T_w = 0.05 s:
  // up to T_w the windowed law is c1's bit for bit; from 2 T_w its weight is 1 exactly and its
  // rate the least-squares term's, which c1 keeps held off
  CompositeAdaptationParams c1 = leastSquares(), d = leastSquares();
  c1.gate = d.gate = 0.01;
  d.gate_time = 0.05;
  int inside = 0, after = 0;
  compareLaws(c1, d, 10.0, [&](double t, const Vector& ra, const Vector& rb, double g) {
    if (t <= 0.05) {
      EXPECT_EQ(ra, rb) << "t " << t;
      EXPECT_LT(g, 1e-6);
      ++inside;
    } else if (t >= 0.1) {
      EXPECT_EQ(g, 1.0) << "t " << t;
      EXPECT_GT(rb.norm(), 100.0 * ra.norm()) << "t " << t;
      ++after;
    }
  });
  EXPECT_GT(inside, 40);
  EXPECT_GT(after, 150);
}

TEST(CompositeGate, RecordWithWeightZeroLeavesThePlainMetric) {
  // the gate's zero weight on every record: P^-1 = (w_0 / (w + w_0) + rho) D_e, no data
  CompositeMetric metric(3, 10.0, 0.0, 1e-3);
  metric.reset(0.0);
  const Matrix De = Matrix::Identity(3, 3);
  Matrix W(1, 3);
  W << 1.0, 2.0, 3.0;
  for (int k = 0; k < 50; ++k) {
    metric.record(0.01 * k, W, 0.0);
    ASSERT_TRUE(metric.refresh(De));
  }
  const Matrix A = metric.inverseGain().triangularView<Eigen::Lower>();
  EXPECT_NEAR(A(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(A(2, 1), 0.0, 1e-15);
  EXPECT_NEAR(A(0, 0), A(2, 2), 1e-15);
}

TEST(CompositeGate, SettleTimeStartsPlainAndEndsAsTheMetricWithout) {
  // one direction recorded (column 1), a second never: along the unseen one P^-1 is the start
  // term's share plus rho. With a settle time of 0.5 s the share at 0.3 s is still large (the
  // plain law, P^-1 near D_e); after 10 settle times both metrics are the record's alone, to a
  // tenth of the cutoff
  const double rate = 25.0, rho = 1e-4, settle = 0.5;
  CompositeMetric main(2, rate, 0.05, rho), settled(2, rate, 0.05, rho, 0.0, 0.0, settle);
  main.reset(0.0);
  settled.reset(0.0);
  const Matrix De = Matrix::Identity(2, 2);
  Matrix W(1, 2);
  W << 1.0, 0.0;
  double at_03_main = 0.0, at_03_settled = 0.0;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    main.record(t, W);
    settled.record(t, W);
    ASSERT_TRUE(main.refresh(De));
    ASSERT_TRUE(settled.refresh(De));
    if (k == 30) {
      at_03_main = main.inverseGain()(1, 1);
      at_03_settled = settled.inverseGain()(1, 1);
    }
  }
  EXPECT_LT(at_03_main, 10.0 * rho);  // the start term forgotten at omega_a: P at D_e^-1 / rho
  EXPECT_GT(at_03_settled, 0.3);      // still near the plain law's D_e
  // at 10 settle times the prior's share (1 / omega_a + T) e^-10 / w is 5e-6, a twentieth of rho
  EXPECT_NEAR(settled.inverseGain()(1, 1), main.inverseGain()(1, 1), 0.1 * rho);
  EXPECT_NEAR(settled.inverseGain()(0, 0), main.inverseGain()(0, 0), 0.1 * rho);
}

}  // namespace
}  // namespace apfc
