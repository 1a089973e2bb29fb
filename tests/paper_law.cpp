// The paper law's two instantiations (paper_law.hpp): the fixed-size path of PaperController
// (PaperLawFixedData with the Taylor and gradient kernels called directly) against its dynamic-size
// parts, on the paper scenario, sample by sample: the same operations on the sizes of the two-link,
// so the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "apfc/control/paper_controller.hpp"
#include "apfc/scenario/scenario.hpp"

using namespace apfc;

namespace {

std::unique_ptr<Scenario> paperScenario(const std::vector<std::string>& sets = {}) {
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link.yaml", sets);
}

}  // namespace

TEST(PaperLaw, FixedSizePathIsChosenWhenTheSizesAndPartsFit) {
  auto sc = paperScenario();
  auto c = sc->makeController();
  auto* pc = dynamic_cast<PaperController*>(c.get());
  ASSERT_NE(pc, nullptr);
  EXPECT_TRUE(pc->fixedSize());
  pc->setFixedSize(false);
  EXPECT_FALSE(pc->fixedSize());
  // the model multiplier and the composite law have no fixed-size path
  auto sens = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link_sensorless.yaml");
  auto cs = sens->makeController();
  auto* ps = dynamic_cast<PaperController*>(cs.get());
  ASSERT_NE(ps, nullptr);
  EXPECT_FALSE(ps->fixedSize());
}

namespace {

// both paths on the same measured states: 2.5 s of samples off the reference (three Taylor
// intervals, the adaptation moving), states chosen so that the law's terms are all active
void expectTheSameBits(const std::vector<std::string>& sets) {
  auto sc = paperScenario(sets);
  auto cf = sc->makeController(), cd = sc->makeController();
  auto& pf = dynamic_cast<PaperController&>(*cf);
  auto& pd = dynamic_cast<PaperController&>(*cd);
  pd.setFixedSize(false);
  ASSERT_TRUE(pf.fixedSize());
  ASSERT_FALSE(pd.fixedSize());
  const double h = 1e-3;
  SampledController sf(pf, h), sd(pd, h);
  sf.reset(0.0);
  sd.reset(0.0);
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  Eigen::VectorXd q(2), qd(2), tf(2), td(2);
  Eigen::VectorXd sigf(pf.signalNames().size()), sigd(pd.signalNames().size());
  ASSERT_EQ(sigf.size(), sigd.size());
  int compared = 0;
  for (int k = 0; k < 2500; ++k) {
    const double t = k * h;
    refgen->evaluate(t, ref);
    q = ref.q + 0.01 * Eigen::Vector2d(std::sin(3.0 * t), std::cos(2.0 * t));
    qd = ref.qd + 0.05 * Eigen::Vector2d(std::cos(5.0 * t), -std::sin(4.0 * t));
    const Status a = sf.update(t, q, qd, ref, tf);
    const Status b = sd.update(t, q, qd, ref, td);
    ASSERT_EQ(a, Status::Ok);
    ASSERT_EQ(b, Status::Ok);
    ASSERT_EQ(tf, td) << "tau at sample " << k;
    ASSERT_EQ(sf.state(), sd.state()) << "z at sample " << k;
    ASSERT_EQ(pf.lambdaHat(), pd.lambdaHat()) << k;
    ASSERT_EQ(pf.actuatorTorque(), pd.actuatorTorque()) << k;
    pf.signals(sigf);
    pd.signals(sigd);
    ASSERT_EQ(sigf, sigd) << "signals at sample " << k;
    if (k % 250 == 0) {
      // the failure report from the fixed path's own copy of the last state, as the parts'
      std::string wf, wd;
      ASSERT_EQ(pf.explainFailure(h, wf), pd.explainFailure(h, wd)) << k;
      ASSERT_EQ(wf, wd) << k;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 2500);
  // the run moved the estimates: the comparison covered an adapting law
  EXPECT_GT((sf.state().head(pf.numParameters()) - sc->paper.theta_hat0).norm(), 1e-6);
}

}  // namespace

TEST(PaperLaw, FixedSizePathGivesTheDynamicSizeBits) {
  // the paper's scenario (the exact two-link sizes), with gravity (the cosines shared with the
  // gravity columns), and with the five base parameters (the bounded fixed sizes, the two-link's
  // terms in one call)
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"robot.gravity=9.81"},
      {"robot.parameterization=base", "robot.gravity=9.81",
       "controller.theta_hat0=[1.2, 0.2, 0.3, 1.1, 0.4]"}};
  for (const auto& sets : cases) {
    SCOPED_TRACE(sets.empty() ? "paper" : sets[0]);
    expectTheSameBits(sets);
    if (HasFatalFailure()) return;
  }
}

// SampledController's update in one call (Controller::evaluateAndAdvance: no torque limits, the
// fixed path's evaluate, advance and normalize in one function) against its three calls with the
// guard between them (torque limits far above any torque: the same law, never clamped), on both
// paths: tau and z equal bit for bit at every sample.
TEST(PaperLaw, SampledUpdateInOneCallGivesTheGuardedBits) {
  auto sc = paperScenario({"robot.gravity=9.81"});
  for (const bool fixed : {true, false}) {
    SCOPED_TRACE(fixed ? "fixed-size path" : "dynamic-size parts");
    auto c1 = sc->makeController(), c3 = sc->makeController();
    auto& p1 = dynamic_cast<PaperController&>(*c1);
    auto& p3 = dynamic_cast<PaperController&>(*c3);
    p1.setFixedSize(fixed);
    p3.setFixedSize(fixed);
    const double h = 1e-3;
    SampledController s1(p1, h), s3(p3, h);
    SampleGuardOptions guard;
    guard.torque_limit = Eigen::Vector2d::Constant(1e12);
    s3.setGuard(guard);
    auto refgen = sc->makeReference();
    Reference ref = sc->ref_template;
    Eigen::VectorXd q(2), qd(2), t1(2), t3(2);
    for (int k = 0; k < 1500; ++k) {
      const double t = k * h;
      refgen->evaluate(t, ref);
      q = ref.q + 0.01 * Eigen::Vector2d(std::sin(3.0 * t), std::cos(2.0 * t));
      qd = ref.qd + 0.05 * Eigen::Vector2d(std::cos(5.0 * t), -std::sin(4.0 * t));
      ASSERT_EQ(s1.update(t, q, qd, ref, t1), Status::Ok) << k;
      ASSERT_EQ(s3.update(t, q, qd, ref, t3), Status::Ok) << k;
      ASSERT_EQ(s3.faults().saturated_joints, 0) << k;
      ASSERT_EQ(t1, t3) << "tau at sample " << k;
      ASSERT_EQ(s1.state(), s3.state()) << "z at sample " << k;
    }
    EXPECT_GT((s1.state().head(p1.numParameters()) - sc->paper.theta_hat0).norm(), 1e-6);
  }
}

namespace {

// one evaluate() of each path at a state off the reference, after `bad` spoils an input
template <class Spoil>
void expectBothPathsFail(Spoil bad) {
  auto sc = paperScenario();
  for (const bool fixed : {true, false}) {
    SCOPED_TRACE(fixed ? "fixed-size path" : "dynamic-size parts");
    auto c = sc->makeController();
    auto& pc = dynamic_cast<PaperController&>(*c);
    pc.setFixedSize(fixed);
    ASSERT_EQ(pc.fixedSize(), fixed);
    EXPECT_TRUE(pc.checksFiniteOutputs());
    Eigen::VectorXd z(pc.stateSize()), zdot(pc.stateSize()), tau(2);
    pc.initialState(0.0, z);
    auto refgen = sc->makeReference();
    Reference ref = sc->ref_template;
    ASSERT_EQ(refgen->evaluate(0.5, ref), Status::Ok);
    Eigen::VectorXd q = ref.q + Eigen::Vector2d(0.01, -0.02), qd = ref.qd;
    z.head(pc.numParameters()) << 1.5, 0.8;
    ASSERT_EQ(pc.evaluate(0.5, q, qd, ref, z, tau, zdot), Status::Ok);
    ASSERT_GT(tau.norm(), 0.0);
    bad(q, ref, z, pc);
    tau.setConstant(7.0);
    zdot.setConstant(7.0);
    EXPECT_EQ(pc.evaluate(0.5, q, qd, ref, z, tau, zdot), Status::NonFinite);
    EXPECT_EQ(tau.norm(), 0.0) << "no torque on a failure";
    EXPECT_EQ(zdot.norm(), 0.0) << "no change of state on a failure";
    EXPECT_EQ(pc.actuatorTorque().norm(), 0.0);
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

// A NaN in q, in theta_hat, in the Taylor coefficients or in the torque (through the reference)
// named NonFinite by both paths, with the defined output of a failure (the fixed path checks its
// outputs once, on its fixed-size rates: PaperController::checksFiniteOutputs).
TEST(PaperLaw, BothPathsNameANonFiniteInput) {
  using V = Eigen::VectorXd;
  expectBothPathsFail([](V& q, Reference&, V&, PaperController&) { q[1] = kNaN; });
  expectBothPathsFail([](V&, Reference&, V& z, PaperController&) { z[1] = kNaN; });
  expectBothPathsFail([](V&, Reference&, V& z, PaperController& pc) {
    z[pc.numParameters()] = std::numeric_limits<double>::infinity();
  });
  expectBothPathsFail([](V&, Reference& ref, V&, PaperController&) { ref.qdd[0] = kNaN; });
  expectBothPathsFail([](V&, Reference& ref, V&, PaperController&) { ref.lambda_d[0] = kNaN; });
}

// Through the sampled controller: a NaN theta_hat is a law failure (the safe torque, z kept), a NaN
// q a measurement fault, on the fixed path as on the parts.
TEST(PaperLaw, SampledFixedPathReportsTheFault) {
  auto sc = paperScenario();
  for (const bool fixed : {true, false}) {
    SCOPED_TRACE(fixed ? "fixed-size path" : "dynamic-size parts");
    auto c = sc->makeController();
    auto& pc = dynamic_cast<PaperController&>(*c);
    pc.setFixedSize(fixed);
    SampledController s(pc, 1e-3);
    auto refgen = sc->makeReference();
    Reference ref = sc->ref_template;
    ASSERT_EQ(refgen->evaluate(0.0, ref), Status::Ok);
    Eigen::VectorXd q = ref.q, qd = ref.qd, tau(2);
    ASSERT_EQ(s.update(0.0, q, qd, ref, tau), Status::Ok);
    q[0] = kNaN;
    EXPECT_EQ(s.update(1e-3, q, qd, ref, tau), Status::NonFinite);
    EXPECT_TRUE(s.faults().nonfinite_measurement);
    EXPECT_FALSE(s.faults().law_failed);
    q = ref.q;
    ref.qd[1] = kNaN;  // xb2, hence tau and the rates, NaN
    const Eigen::VectorXd z = s.state();
    EXPECT_EQ(s.update(2e-3, q, qd, ref, tau), Status::NonFinite);
    EXPECT_TRUE(s.faults().law_failed);
    EXPECT_EQ(s.counters().law_failures, 1);
    EXPECT_TRUE(tau.allFinite());
    EXPECT_EQ(s.state(), z) << "the law's state must not move on a failed sample";
  }
}

// The law itself leaves tau zero on a failure, on both workspaces (it writes tau once, at the
// end): a torque-dependent estimate whose loop matrix I + B_tau Y2 has no usable pivot (NaN; for
// r = 1 the pivot test fails only at zero or NaN).
template <class Work>
void expectTheLawZeroesTauOnAFailure() {
  auto sc = paperScenario();
  const PaperLaw law(*sc->model, *sc->constraint, sc->paper);
  Work d(law);
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  ASSERT_EQ(refgen->evaluate(0.5, ref), Status::Ok);
  const Eigen::VectorXd q = ref.q + Eigen::Vector2d(0.01, -0.02), qd = ref.qd;
  const Eigen::VectorXd theta = sc->paper.theta_hat0;
  Eigen::VectorXd tau(2);
  ASSERT_EQ(law.update(q, qd, ref, theta, 0.1, false, d, tau), Status::Ok);
  ASSERT_GT(tau.norm(), 0.0);
  d.B_tau.setZero();
  d.B_tau(0, 1) = kNaN;
  tau.setConstant(7.0);
  EXPECT_EQ(law.update(q, qd, ref, theta, 0.1, true, d, tau), Status::SingularConstraint);
  EXPECT_EQ(tau.norm(), 0.0);
}

TEST(PaperLaw, TheLawZeroesTauOnAFailure) {
  expectTheLawZeroesTauOnAFailure<PaperLawData>();
  expectTheLawZeroesTauOnAFailure<PaperLawTwoLinkData>();
}
