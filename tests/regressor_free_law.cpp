// The paper controller's regressor-free route (PaperController::setRegressorFree; the products of
// RobotModel::regressorProducts, rbd/slotine_li_products.hpp): chosen for the gradient law without
// projections, not for a law that reads Y; on the iiwa's table scenario its torque and rates
// (the same z, the same measured states) equal the regressor route's to rounding, sample by
// sample, and the estimates moved.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "apfc/control/paper_controller.hpp"
#include "apfc/scenario/scenario.hpp"

using namespace apfc;

namespace {

std::unique_ptr<Scenario> scenario(const std::string& name) {
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

}  // namespace

TEST(RegressorFreeLaw, ChosenOnlyWhereNoPartReadsTheRegressor) {
  auto sc = scenario("iiwa14_table");
  auto c = sc->makeController();
  auto& pc = dynamic_cast<PaperController&>(*c);
  EXPECT_TRUE(pc.regressorFree());
  pc.setRegressorFree(false);
  EXPECT_FALSE(pc.regressorFree());
  pc.setRegressorFree(true);
  EXPECT_TRUE(pc.regressorFree());
  // the composite and natural laws read Y: the regressor route, whatever is asked
  for (const char* name : {"iiwa14_table_sensorless", "iiwa14_table_sensorless_hand"}) {
    auto ss = scenario(name);
    auto cs = ss->makeController();
    auto& ps = dynamic_cast<PaperController&>(*cs);
    EXPECT_FALSE(ps.regressorFree()) << name;
    ps.setRegressorFree(true);
    EXPECT_FALSE(ps.regressorFree()) << name;
  }
}

TEST(RegressorFreeLaw, TorqueAndRatesEqualTheRegressorRouteToRounding) {
  auto sc = scenario("iiwa14_table");
  auto cf = sc->makeController(), cr = sc->makeController();
  auto& pf = dynamic_cast<PaperController&>(*cf);
  auto& pr = dynamic_cast<PaperController&>(*cr);
  pr.setRegressorFree(false);
  ASSERT_TRUE(pf.regressorFree());
  ASSERT_FALSE(pr.regressorFree());
  const int n = pf.nq();
  const double h = 1e-3;
  // one state z for both (advanced by the regressor route's rates), so each sample compares the
  // two evaluations at the same point
  Vector z(pr.stateSize()), zdot_f(pr.stateSize()), zdot_r(pr.stateSize());
  pr.initialState(0.0, z);
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  Vector q(n), qd(n), tau_f(n), tau_r(n);
  const int l = pr.numParameters();
  double worst_tau = 0.0, worst_rate = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * h;
    refgen->evaluate(t, ref);
    for (int i = 0; i < n; ++i) {
      q[i] = ref.q[i] + 0.01 * std::sin(3.0 * t + i);
      qd[i] = ref.qd[i] + 0.05 * std::cos(5.0 * t + 2 * i);
    }
    ASSERT_EQ(pf.evaluate(t, q, qd, ref, z, tau_f, zdot_f), Status::Ok) << k;
    ASSERT_EQ(pr.evaluate(t, q, qd, ref, z, tau_r, zdot_r), Status::Ok) << k;
    // relative to the torque's size; the rates relative to the largest entry of theta_hat_dot
    const double e_tau = (tau_f - tau_r).cwiseAbs().maxCoeff() / tau_r.cwiseAbs().maxCoeff();
    const double e_rate = (zdot_f.head(l) - zdot_r.head(l)).cwiseAbs().maxCoeff() /
                          zdot_r.head(l).cwiseAbs().maxCoeff();
    EXPECT_LT(e_tau, 1e-12) << k;
    EXPECT_LT(e_rate, 1e-12) << k;
    // the other states' rates (the Taylor source, eps) see only the torque
    EXPECT_LT((zdot_f.tail(zdot_f.size() - l) - zdot_r.tail(zdot_r.size() - l)).norm(),
              1e-10 * (1.0 + zdot_r.tail(zdot_r.size() - l).norm()))
        << k;
    worst_tau = std::max(worst_tau, e_tau);
    worst_rate = std::max(worst_rate, e_rate);
    pr.advance(h, zdot_r, z);
    pr.normalize(z);
  }
  std::cout << "[ info ] max rel. diff. tau " << worst_tau << ", theta_hat_dot " << worst_rate
            << "\n";
  // the run moved the estimates: the comparison covered an adapting law
  EXPECT_GT((z.head(l) - sc->paper.theta_hat0).norm(), 1e-6);
}
