// The paper-literal default of PaperController is unchanged by the sensorless extensions: same
// state layout, log signals and numbers (golden values from the controller before the extensions,
// commit 67a9d88), and the new parameters are validated by name.
#include <gtest/gtest.h>

#include "paper_scenario.hpp"

using namespace apfc;
using namespace apfc::test;

TEST(PaperDefault, StateLayoutAndSignalsAreThePapers) {
  PaperScenario sc;
  PaperController ctrl(sc.model(), sc.table(), PaperScenario::paperParams());
  EXPECT_EQ(ctrl.stateSize(), 2 + 2 + 1);  // theta_hat (l), psi_hat (r p), eps
  const std::vector<std::string> names = {"eps", "rho", "xb2_norm", "du_norm", "J_xb2_1"};
  EXPECT_EQ(ctrl.signalNames(), names);
  Vector z(ctrl.stateSize());
  ctrl.initialState(0.0, z);
  EXPECT_DOUBLE_EQ(ctrl.nextEventTime(), 0.4);  // Taylor intervals of T = 0.4 s
}

TEST(PaperDefault, NumbersMatchTheControllerBeforeTheExtensions) {
  // golden values at t = 1 s and 5 s, before eps is small enough for du to chatter (from ~7 s on
  // the switching amplifies rounding differences between builds by orders of magnitude): a smooth
  // solution, so only rounding differs between builds; 1e-9 relative
  struct Golden {
    bool sampled;
    double q1_1, lam_1, tau1_1, th1_5, th2_5;
  };
  const Golden golden[] = {
      {false, 0.84668527817607608, 12.211500146872973, 15.383460315354601, 0.5006440838341657,
       0.50223800122116169},
      {true, 0.84670554888702421, 12.211855700960035, 15.382889897465439, 0.50065829720908239,
       0.50225070152563467},
  };
  for (const Golden& g : golden) {
    ScenarioOptions so;
    so.sampled = g.sampled;
    PaperScenario sc(so);
    const SimulationResult res = sc.run(PaperScenario::paperParams());
    ASSERT_TRUE(res.ok()) << res.message;
    const TrajectoryLog& L = res.log;
    const long r1 = 1000, r5 = 5000;
    ASSERT_NEAR(L.at(r1, L.column("t")), 1.0, 1e-12);
    EXPECT_NEAR(L.at(r1, L.column("q_1")), g.q1_1, 1e-9 * std::abs(g.q1_1));
    EXPECT_NEAR(L.at(r1, L.column("lambda_1")), g.lam_1, 1e-9 * std::abs(g.lam_1));
    EXPECT_NEAR(L.at(r1, L.column("tau_1")), g.tau1_1, 1e-9 * std::abs(g.tau1_1));
    ASSERT_NEAR(L.at(r5, L.column("t")), 5.0, 1e-12);
    EXPECT_NEAR(L.at(r5, L.column("theta_hat_1")), g.th1_5, 1e-9);
    EXPECT_NEAR(L.at(r5, L.column("theta_hat_2")), g.th2_5, 1e-9);
  }
}

TEST(PaperDefault, NewFieldsAreValidatedByName) {
  PaperScenario sc;
  auto expectInvalid = [&](const PaperControllerParams& cp, const std::string& key) {
    try {
      PaperController c(sc.model(), sc.table(), cp);
      ADD_FAILURE() << "accepted an invalid " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  PaperControllerParams cp = PaperScenario::paperParams();
  cp.estimator = MultiplierEstimator::Blend;
  cp.blend.weight = 1.5;
  expectInvalid(cp, "blend.weight");
  cp.blend.weight = 0.5;
  cp.blend.source = MultiplierEstimator::Taylor;
  expectInvalid(cp, "blend.source");

  cp = PaperScenario::paperParams();
  cp.model_multiplier.time_constant = -1.0;
  expectInvalid(cp, "model_multiplier.time_constant");
  cp = PaperScenario::paperParams();
  cp.momentum_observer.gain = 0.0;
  expectInvalid(cp, "momentum_observer.gain");
  cp = PaperScenario::paperParams();
  cp.composite.gain = -1.0;
  expectInvalid(cp, "composite.gain");
  cp = PaperScenario::paperParams();
  cp.composite.filter_bandwidth = 0.0;
  expectInvalid(cp, "composite.filter_bandwidth");

  cp = PaperScenario::paperParams();
  cp.theta_min = Vector::Constant(2, 0.1);
  expectInvalid(cp, "theta_max");
  cp.theta_max = Vector::Constant(2, 0.4);
  expectInvalid(cp, "theta_hat0");  // 0.5 outside [0.1, 0.4]
  cp.theta_max = Vector::Constant(2, 2.0);
  cp.Gamma1(0, 1) = cp.Gamma1(1, 0) = 1.0;
  expectInvalid(cp, "Gamma1");

  EXPECT_EQ(parseMultiplierEstimator("model_multiplier"), MultiplierEstimator::ModelMultiplier);
  EXPECT_EQ(parseAdaptationLaw("composite"), AdaptationLaw::Composite);
  EXPECT_EQ(parseMultiplierTorque("held"), MultiplierTorque::Held);
  EXPECT_THROW(parseMultiplierEstimator("kalman"), std::invalid_argument);
  EXPECT_STREQ(toString(MultiplierEstimator::MomentumObserver), "momentum_observer");
}
