// The MuJoCo scenarios end to end: scenarios/paper_2link_mujoco.yaml (the paper's law),
// paper_2link_sensorless_mujoco.yaml (model multiplier + composite law) and
// iiwa14_table_mujoco.yaml
// load and run through runScenario like any scenario; the force is MuJoCo's measured contact force.
// Checked: the sensorless estimate converges onto MuJoCo's force and the force onto lambda_d (the
// bounds measured here); reruns are identical; a release of the contact (a pulling set-point) is an
// event in the summary and the loop recovers; a table out of reach, a continuous-mode request and a
// contact lost for too long fail with a clear message; the bilateral MuJoCo plane agrees with the
// analytic plant.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apfc/scenario/run.hpp"
#include "mujoco_test_support.hpp"

namespace fs = std::filesystem;

namespace apfc::mujoco_test {
namespace {

std::string scenario(const std::string& name) {
  return std::string(APFC_SOURCE_DIR) + "/scenarios/" + name;
}

RunOutput run(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.push_back("report.compare_with=null");
  auto sc = loadScenario(scenario(name), overrides);
  return runScenario(*sc);
}

// The error message of loading a scenario ("" if it loads).
std::string loadError(const std::string& name, const std::vector<std::string>& overrides) {
  try {
    loadScenario(scenario(name), overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(MujocoScenarios, SensorlessEstimateMatchesTheMeasuredContactForce) {
  const RunOutput o = run("paper_2link_sensorless_mujoco.yaml");
  ASSERT_TRUE(o.result.ok()) << o.result.message;
  const auto& m = o.summary["mujoco"];
  const double est = m["max_abs_lambda_mujoco_minus_lambda_hat_after_1s"];
  const double est_rms = m["rms_lambda_mujoco_minus_lambda_hat_second_half"];
  const double err = m["max_abs_lambda_mujoco_minus_lambda_d_after_1s"];
  const double err_rms = m["rms_lambda_mujoco_minus_lambda_d_second_half"];
  const auto theta = o.metrics.final_theta_hat;
  std::cout << "[ info ] sensorless law on MuJoCo's table, after 1 s: max |lambda_mj - lambda_hat| "
            << est << " N (RMS 2nd half " << est_rms << "), max |lambda_mj - lambda_d| " << err
            << " N (RMS " << err_rms << "); theta_hat [" << theta[0] << ", " << theta[1]
            << "]; max |q - q_d| last quarter " << o.metrics.max_pos_err_last_quarter << " rad\n";
  // measured: 1.3e-2 N and 1.5e-2 N; theta_hat [1.0002, 0.9998] (the soft contact is not the
  // rigid model the estimate assumes, and MuJoCo's arm is not apfc's: still within 1%)
  EXPECT_LT(est, 0.02);
  EXPECT_LT(err, 0.05);
  EXPECT_NEAR(theta[0], 1.0, 0.02);
  EXPECT_NEAR(theta[1], 1.0, 0.02);
  EXPECT_LT(o.metrics.max_pos_err_last_quarter, 2e-4);
  EXPECT_EQ(o.summary["plant"]["contact_losses"], 0);
}

TEST(MujocoScenarios, PaperLawOnMujocoLeavesTheForceAtOnePlusKfTimesLambdaD) {
  // the paper's Taylor estimate does not learn on MuJoCo either (docs/force-observability.md)
  const RunOutput o = run("paper_2link_mujoco.yaml");
  ASSERT_TRUE(o.result.ok()) << o.result.message;
  EXPECT_NEAR(o.metrics.mean_lambda_second_half, 12.0, 0.5);
  EXPECT_LT(o.metrics.max_pos_err_last_quarter, 1e-3);
  EXPECT_GT(o.metrics.max_est_err_second_half, 10.0);
}

TEST(MujocoScenarios, RerunsAreIdentical) {
  const std::vector<std::string> shorter{"simulation.duration=2"};
  const RunOutput a = run("paper_2link_sensorless_mujoco.yaml", shorter);
  const RunOutput b = run("paper_2link_sensorless_mujoco.yaml", shorter);
  ASSERT_TRUE(a.result.ok());
  ASSERT_EQ(a.result.log.numRows(), b.result.log.numRows());
  for (long k = 0; k < a.result.log.numRows(); ++k)
    for (int c = 0; c < a.result.log.numColumns(); ++c)
      ASSERT_EQ(a.result.log.at(k, c), b.result.log.at(k, c)) << "row " << k << " column " << c;
  EXPECT_EQ(a.summary["metrics"], b.summary["metrics"]);
  EXPECT_EQ(a.summary["plant"], b.summary["plant"]);
}

TEST(MujocoScenarios, ContactReleaseIsAnEventAndTheLoopRecovers) {
  // press 6 N, pull 3 N off the table during [8, 9) s, press again
  for (const char* name : {"paper_2link_mujoco.yaml", "paper_2link_sensorless_mujoco.yaml"}) {
    const RunOutput o = run(name, {"force.schedule=[{t: 8, lambda_d: [-3]}, {t: 9, lambda_d: [6]}]",
                                   "mujoco.contact_loss_timeout=2"});
    ASSERT_TRUE(o.result.ok()) << name << ": " << o.result.message;
    const auto& p = o.summary["plant"];
    ASSERT_EQ(p["contact_losses"], 1) << name << ": " << p.dump();
    const auto& ev = p["contact_events"][0];
    const double lost = ev["t"], back = ev["regained_at"];
    std::cout << "[ info ] " << name << ": contact lost at " << lost << " s, regained at " << back
              << " s; max |Phi| " << o.metrics.max_phi << " m; max |q - q_d| last quarter "
              << o.metrics.max_pos_err_last_quarter << " rad; max |lambda - lambda_d| 2nd half "
              << o.metrics.max_force_err_second_half << " N\n";
    // measured: lost 6 ms after the pull, back ~0.2 s after the push; the tool lifts ~0.19 m
    EXPECT_GT(lost, 8.0);
    EXPECT_LT(lost, 8.05);
    EXPECT_GT(back, 9.0);
    EXPECT_LT(back, 9.5);
    EXPECT_LT(o.metrics.max_phi, 0.3);
    // the loop is back on the table and tracking (last quarter: t >= 15 s)
    EXPECT_LT(o.metrics.max_pos_err_last_quarter, 1e-3);
  }
}

TEST(MujocoScenarios, IiwaRunsOnMujoco) {
  const RunOutput o = run("iiwa14_table_mujoco.yaml", {"simulation.duration=4"});
  ASSERT_TRUE(o.result.ok()) << o.result.message;
  const double f = o.metrics.mean_lambda_second_half;
  std::cout << "[ info ] iiwa14 on MuJoCo, 4 s: mean lambda_mj " << f << " N (lambda_d 10), max "
            << "|q - q_d| last quarter " << o.metrics.max_pos_err_last_quarter << " rad, contact "
            << "losses " << o.summary["plant"]["contact_losses"] << "\n";
  EXPECT_EQ(o.summary["plant"]["contact_losses"], 0);
  EXPECT_GT(f, 5.0);
  EXPECT_LT(o.metrics.max_pos_err_last_quarter, 0.05);
}

TEST(MujocoScenarios, BilateralPlaneAgreesWithTheAnalyticPlant) {
  // the same controller and reference on MuJoCo's bilateral plane and on apfc's sampled analytic
  // plant (RK4 0.1 ms): one step from the same state agrees to 1e-8 rad in q and 2e-4 relative in
  // lambda (the equality's impedance d = 0.9999 of solimp; tests/mujoco/bilateral.cpp). In closed
  // loop the controller pulls both onto the same trajectory, so the one-step relative bound holds
  // for lambda over the whole run (measured 6.7e-5 N of 54 N) and q stays within 2e-4 rad
  // (measured 6.9e-5 rad over 5 s)
  const std::vector<std::string> common{"simulation.duration=5", "report.compare_with=null"};
  std::vector<std::string> bi = common;
  bi.push_back("mujoco.model=../models/two_link_bilateral.xml");
  bi.push_back("mujoco.equality=plane");
  auto scb = loadScenario(scenario("paper_2link_mujoco.yaml"), bi);
  const RunOutput ob = runScenario(*scb);
  std::vector<std::string> an = common;
  an.push_back("simulation.mode=sampled");
  auto sca = loadScenario(scenario("paper_2link.yaml"), an);
  const RunOutput oa = runScenario(*sca);
  ASSERT_TRUE(ob.result.ok()) << ob.result.message;
  ASSERT_TRUE(oa.result.ok()) << oa.result.message;
  const auto& la = oa.result.log;
  const auto& lb = ob.result.log;
  ASSERT_EQ(la.numRows(), lb.numRows());
  double dq = 0.0, dl = 0.0, lmax = 0.0;
  for (long k = 0; k < la.numRows(); ++k) {
    for (const char* c : {"q_1", "q_2"})
      dq = std::max(dq, std::abs(la.at(k, la.column(c)) - lb.at(k, lb.column(c))));
    const double a = la.at(k, la.column("lambda_1")), b = lb.at(k, lb.column("lambda_1"));
    if (la.at(k, 0) >= 0.1) dl = std::max(dl, std::abs(a - b));
    lmax = std::max(lmax, std::abs(a));
  }
  std::cout << "[ info ] bilateral MuJoCo vs analytic, 5 s closed loop: max |dq| " << dq
            << " rad, max |d lambda| after 0.1 s " << dl << " N (max |lambda| " << lmax << ")\n";
  EXPECT_LT(dq, 2e-4);
  EXPECT_LT(dl, 2e-4 * lmax);
}

TEST(MujocoScenarios, BadMujocoInputIsRefusedWhenTheScenarioLoads) {
  // a table out of the arm's reach (contact face at y = 3.01 m, reach 2.01 m)
  std::string e = loadError("paper_2link_mujoco.yaml", {"mujoco.table_shift=[0, 3, 0]"});
  EXPECT_NE(e.find("paper_2link_mujoco.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("mujoco.table_shift"), std::string::npos) << e;
  EXPECT_NE(e.find("out of the tool's reach"), std::string::npos) << e;
  // continuous mode
  e = loadError("paper_2link_mujoco.yaml", {"simulation.mode=continuous"});
  EXPECT_NE(e.find("simulation.mode: plant: mujoco runs in sampled mode only"), std::string::npos)
      << e;
  // a MuJoCo step that does not divide the control period
  e = loadError("paper_2link_mujoco.yaml", {"mujoco.timestep=3e-4"});
  EXPECT_NE(e.find("mujoco.timestep"), std::string::npos) << e;
  // a missing model file, a missing geom, a bad solimp
  e = loadError("paper_2link_mujoco.yaml", {"mujoco.model=nope.xml"});
  EXPECT_NE(e.find("mujoco.model"), std::string::npos) << e;
  e = loadError("paper_2link_mujoco.yaml", {"mujoco.tool_geom=wrench"});
  EXPECT_NE(e.find("wrench"), std::string::npos) << e;
  e = loadError("paper_2link_mujoco.yaml", {"mujoco.solimp=[0.9, 0.5, 0.001, 0.5, 2]"});
  EXPECT_NE(e.find("mujoco.solimp"), std::string::npos) << e;
  // a joint disturbance, which only the analytic plant applies
  e = loadError("paper_2link_mujoco.yaml", {"disturbance.type=constant"});
  EXPECT_NE(e.find("disturbance.type: the joint disturbance T_d is applied by the analytic"),
            std::string::npos)
      << e;
  // mujoco keys on the analytic plant
  e = loadError("paper_2link.yaml", {"mujoco.timestep=1e-4"});
  EXPECT_NE(e.find("mujoco: given, but plant is analytic"), std::string::npos) << e;
}

#ifdef APFC_CLI
TEST(MujocoScenarios, ContactLostForTooLongFailsTheRunWithNoOutput) {
  const fs::path out = fs::temp_directory_path() / ("apfc-mj-loss-" + std::to_string(getpid()));
  fs::remove_all(out);
  const fs::path err = out.string() + ".err";
  const std::string cmd =
      std::string(APFC_CLI) + " run " + scenario("paper_2link_mujoco.yaml") + " --out " +
      out.string() + " --quiet --set 'force.schedule=[{t: 1, lambda_d: [-3]}]' 2> " + err.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("no contact between the tool and the table for 0.25"), std::string::npos)
      << ss.str();
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  fs::remove(err);
}
#endif

}  // namespace
}  // namespace apfc::mujoco_test
