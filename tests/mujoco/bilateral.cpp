// The bilateral MuJoCo two-link (two_link_bilateral.xml) against apfc's analytic plant
// (AnalyticPlant: ConstrainedDynamics of TwoLinkModel on PlanarWorktable, RK4 at 1e-4 s, projected)
// on the same torque sequence: the torques of the paper controller's 20 s closed-loop run on the
// analytic plant, replayed open loop on both.
//
// MuJoCo's constraint is soft: its constraint-space acceleration is J qacc = (1 - d) a0 + d aref,
// a0 the unconstrained one, aref = -b J qd - k r from solref (timeconst 2 ms, dampratio 1), d the
// impedance from solimp (0.9999 in the model). So its force is d times the hard one plus a spring
// on the residual r: the multiplier differs from the analytic by (1 - d) |lambda| = 1e-4 |lambda|
// (5e-3 N at the run's 54 N peak), and the tool leaves y = y0 by |r| ~ a few 1e-9 m (Jdot qd is not
// in MuJoCo's J qacc; k ~ 2.5e5 / s^2 holds it). Both plants integrate at 1e-4 s with RK4.
// A one-step comparison (MuJoCo restarted on the analytic state at every sample) bounds the
// per-sample model difference; open loop those differences accumulate along the manifold's free
// direction (the tangential motion integrates the force difference twice, with nothing pulling it
// back), so the bound widens with the horizon. Bounds: the measured values (printed) times 3-10.
#include <gtest/gtest.h>

#include <iostream>

#include "apfc/sim/analytic_plant.hpp"
#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

struct AnalyticRun {
  std::unique_ptr<Scenario> sc;
  SimulationResult analytic;  // one row per control sample: t, q, dq, ..., lambda, ..., tau
};

const AnalyticRun& reference() {
  static const AnalyticRun ref = [] {
    AnalyticRun r;
    r.sc = paperScenario();
    auto dyn = r.sc->makeDynamics();
    AnalyticPlant plant(*dyn, r.sc->sim.integrator, r.sc->sim.project);
    r.analytic = runPaper(*r.sc, plant);
    return r;
  }();
  return ref;
}

Vector row(const TrajectoryLog& log, long k, const std::string& base, int n) {
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = log.at(k, log.column(base + "_" + std::to_string(i + 1)));
  return v;
}

TEST(MujocoBilateral, OneStepAgreementWithTheAnalyticPlant) {
  const auto& ref = reference();
  ASSERT_TRUE(ref.analytic.ok()) << ref.analytic.message;
  const auto& log = ref.analytic.log;
  MujocoPlant bi(twoLinkOptions(true), ref.sc->constraint.get());
  double dq = 0.0, dqd = 0.0, dl = 0.0, lmax = 0.0;
  Vector lambda(1);
  for (long k = 0; k + 1 < log.numRows(); k += 7) {
    const Vector q = row(log, k, "q", 2), qd = row(log, k, "dq", 2), tau = row(log, k, "tau", 2);
    ASSERT_EQ(bi.reset(log.at(k, 0), q, qd), Status::Ok) << bi.lastError();
    ASSERT_EQ(bi.multipliers(tau, lambda), Status::Ok);
    dl = std::max(dl, std::abs(lambda[0] - log.at(k, log.column("lambda_1"))));
    lmax = std::max(lmax, std::abs(log.at(k, log.column("lambda_1"))));
    ASSERT_EQ(bi.advance(1e-3, tau), Status::Ok) << bi.lastError();
    dq = std::max(dq, (bi.q() - row(log, k + 1, "q", 2)).cwiseAbs().maxCoeff());
    dqd = std::max(dqd, (bi.qd() - row(log, k + 1, "dq", 2)).cwiseAbs().maxCoeff());
  }
  std::cout << "[ info ] bilateral vs analytic, one 1 ms step from the analytic state: max |dq| "
            << dq << " rad, |d qd| " << dqd << " rad/s; lambda at the sample " << dl
            << " N (max |lambda| " << lmax << " N)\n";
  EXPECT_LT(dq, 1e-8);
  EXPECT_LT(dqd, 1e-5);
  EXPECT_LT(dl, 2e-4 * lmax);  // (1 - d) |lambda| with d = 0.9999
}

TEST(MujocoBilateral, OpenLoopAgreementOnTheSameTorques) {
  const auto& ref = reference();
  ASSERT_TRUE(ref.analytic.ok()) << ref.analytic.message;
  const auto& log = ref.analytic.log;
  MujocoPlant bi(twoLinkOptions(true), ref.sc->constraint.get());
  ASSERT_EQ(bi.reset(0.0, row(log, 0, "q", 2), row(log, 0, "dq", 2)), Status::Ok);
  double dq1 = 0.0, dq5 = 0.0, dq20 = 0.0, dl1 = 0.0, dl20 = 0.0, phi = 0.0, lmax = 0.0;
  double dl_rms = 0.0;
  long n_rms = 0;
  Vector lambda(1);
  for (long k = 0; k < log.numRows(); ++k) {
    const double t = log.at(k, 0);
    const Vector tau = row(log, k, "tau", 2);
    ASSERT_EQ(bi.multipliers(tau, lambda), Status::Ok);
    const double el = std::abs(lambda[0] - log.at(k, log.column("lambda_1")));
    const double eq = (bi.q() - row(log, k, "q", 2)).cwiseAbs().maxCoeff();
    lmax = std::max(lmax, std::abs(log.at(k, log.column("lambda_1"))));
    if (t <= 1.0) {
      dq1 = std::max(dq1, eq);
      dl1 = std::max(dl1, el);
    }
    if (t <= 5.0) dq5 = std::max(dq5, eq);
    dq20 = std::max(dq20, eq);
    dl20 = std::max(dl20, el);
    if (t >= 1.0) {
      dl_rms += el * el;
      ++n_rms;
    }
    phi = std::max(phi, bi.constraintResidual());
    if (k + 1 < log.numRows()) {
      ASSERT_EQ(bi.advance(1e-3, tau), Status::Ok) << bi.lastError();
    }
  }
  dl_rms = std::sqrt(dl_rms / static_cast<double>(n_rms));
  std::cout << "[ info ] bilateral vs analytic, open loop on the same torques: max |dq| " << dq1
            << " rad (t <= 1 s), " << dq5 << " rad (t <= 5 s), " << dq20
            << " rad (20 s); max |d lambda| " << dl1 << " N (t <= 1 s), " << dl20
            << " N (20 s), RMS after 1 s " << dl_rms << " N (max |lambda| " << lmax
            << " N); max |Phi| " << phi << " m\n";
  EXPECT_LT(dq1, 5e-6);
  EXPECT_LT(dq5, 5e-5);
  EXPECT_LT(dq20, 1e-2);
  EXPECT_LT(dl1, 2e-4 * lmax);
  EXPECT_LT(dl20, 0.1);
  EXPECT_LT(phi, 1e-7);
}

}  // namespace
}  // namespace apfc::mujoco_test
