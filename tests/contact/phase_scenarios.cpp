// The contact task from scenario files (issue 12): phases:, task.* and payload: through the loader
// and runScenario, the summary's phases and events blocks checked against the goals, the
// loss policy from a scenario (the table moves away mid-press), and the loader's refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"

namespace apfc {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(APFC_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

const nlohmann::json* phase(const nlohmann::json& s, const std::string& name) {
  for (const auto& p : s["phases"])
    if (p["name"] == name) return &p;
  return nullptr;
}

void print(const std::string& what, const nlohmann::json& s) {
  nlohmann::json ev = s["events"];
  ev.erase("log");
  std::cout << "[ info ] " << what << " events " << ev.dump() << "\n";
  for (const auto& p : s["phases"]) std::cout << "[ phase ] " << p.dump() << "\n";
}

const RunOutput& twoLink() {
  static const RunOutput out =
      runScenario(*loadScenario(scenarioPath("paper_2link_approach_mujoco")));
  return out;
}

TEST(PhaseScenarios, TwoLinkMeetsTheGoals) {
  const RunOutput& out = twoLink();
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const nlohmann::json& s = out.summary;
  print("paper_2link_approach_mujoco", s);
  const nlohmann::json& ev = s["events"];
  EXPECT_TRUE(ev["done"].get<bool>());
  EXPECT_FALSE(ev["aborted"].get<bool>());
  // MuJoCo's first contact is the plant's own, beside the detector's
  ASSERT_TRUE(ev["first_contact_at"].is_number());
  EXPECT_EQ(ev["first_contact_at"], s["plant"]["first_contact_at"]);
  // identification in free motion: the 0.5 kg payload moves theta by 38 %; after the excitation
  // the estimate is within 5 % before any contact
  EXPECT_GT(ev["theta_hat_relative_error_at_start"].get<double>(), 0.3);
  EXPECT_LT((*phase(s, "excite"))["theta_hat_relative_error_at_end"].get<double>(), 0.05);
  EXPECT_GT(ev["excitation_condition_number"].get<double>(), 1.0);
  // the goals, here with lambda_d = 6 N
  const double latency = ev["detection_latency"].get<double>();
  EXPECT_GE(latency, 0.0);
  EXPECT_LE(latency, 5e-3 + 1e-9);
  EXPECT_EQ(ev["false_detections"].get<int>(), 0);
  EXPECT_EQ(ev["false_releases"].get<int>(), 0);
  EXPECT_EQ(ev["missed_losses"].get<int>(), 0);
  EXPECT_LT(ev["impact_peak_lambda_mujoco"].get<double>(), 3.0 * 6.0);
  const nlohmann::json& press = *phase(s, "press");
  EXPECT_LT(press["max_abs_lambda_minus_lambda_d"].get<double>(), 0.5);
  EXPECT_LT(press["rms_lambda_minus_lambda_d"].get<double>(),
            press["max_abs_lambda_minus_lambda_d"].get<double>());
  ASSERT_TRUE(ev["release_latency"].is_number());
  EXPECT_LE(std::abs(ev["release_latency"].get<double>()), 10e-3);
  // phases in order, each ending where the next starts
  const auto& ph = s["phases"];
  for (size_t i = 1; i < ph.size(); ++i)
    EXPECT_NEAR(ph[i]["start"].get<double>(), ph[i - 1]["end"].get<double>(), 1e-9) << i;
  // the CSV's phase column follows the phases (the last row, the task's end: the phase count)
  const int col = out.result.log.column("phase");
  ASSERT_GE(col, 0);
  EXPECT_EQ(out.result.log.at(0, col), 0.0);
  EXPECT_EQ(out.result.log.at(out.result.log.numKeptRows() - 1, col),
            static_cast<double>(ph.size()));
  // the laws' signal columns, as in the unphased CSV: the constrained law's (eps, ...) while it
  // runs, NaN in free space; the free-space law's (free_s_norm) while it runs, NaN in contact
  const TrajectoryLog& lg = out.result.log;
  const int eps = lg.column("eps"), s_free = lg.column("free_s_norm"), beta = lg.column("beta");
  ASSERT_GE(eps, 0);
  ASSERT_GE(s_free, 0);
  long con_rows = 0, free_rows = 0;
  for (long k = 0; k < lg.numKeptRows(); ++k) {
    const double b = lg.at(k, beta);
    if (b == 1.0) {
      ++con_rows;
      EXPECT_TRUE(std::isfinite(lg.at(k, eps)) && std::isnan(lg.at(k, s_free))) << k;
    }
    // free space away from a switch (its first sample runs both laws at beta = 0)
    const bool settled =
        k > 0 && k + 1 < lg.numKeptRows() && lg.at(k - 1, beta) == 0.0 && lg.at(k + 1, beta) == 0.0;
    if (b == 0.0 && settled && lg.at(k, col) < static_cast<double>(ph.size())) {
      ++free_rows;
      EXPECT_TRUE(std::isnan(lg.at(k, eps)) && std::isfinite(lg.at(k, s_free))) << k;
    }
  }
  EXPECT_GT(con_rows, 8000);
  EXPECT_GT(free_rows, 15000);
}

TEST(PhaseScenarios, TwoLinkIsDeterministic) {
  const RunOutput again = runScenario(*loadScenario(scenarioPath("paper_2link_approach_mujoco")));
  EXPECT_EQ(again.summary["events"], twoLink().summary["events"]);
  EXPECT_EQ(again.summary["phases"], twoLink().summary["phases"]);
  ASSERT_EQ(again.result.log.numKeptRows(), twoLink().result.log.numKeptRows());
  const long cells = again.result.log.numKeptRows() * again.result.log.numColumns();
  long differing = 0;
  for (long i = 0; i < cells; ++i) {
    const double x = again.result.log.data()[i], y = twoLink().result.log.data()[i];
    differing += !(x == y || (std::isnan(x) && std::isnan(y)));  // NaN: a law that did not run
  }
  EXPECT_EQ(differing, 0);
}

TEST(PhaseScenarios, ContactLostMidPressStopsSafely) {
  // the table moves 5 cm away (out of the tool's way) 3 s into pressing: task.loss_policy stop
  const auto sc =
      loadScenario(scenarioPath("paper_2link_approach_mujoco"),
                   {"task.table_move.after_press=3.0", "task.table_move.shift=[0.0, 0.05, 0.0]"});
  const RunOutput out = runScenario(*sc);
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const nlohmann::json& s = out.summary;
  print("contact lost mid-press", s);
  const nlohmann::json& ev = s["events"];
  const double t_press = (*phase(s, "press"))["start"].get<double>();
  double mj_lost = -1.0;
  for (const auto& e : s["plant"]["contact_events"])
    if (e["t"].get<double>() >= t_press + 3.0 - 1e-9) {
      mj_lost = e["t"].get<double>();
      break;
    }
  ASSERT_GT(mj_lost, 0.0);
  ASSERT_TRUE(ev["contact_lost_at"].is_number());
  const double lost = ev["contact_lost_at"].get<double>();
  EXPECT_GE(lost, mj_lost - 1e-9);
  EXPECT_LE(lost - mj_lost, 10e-3);
  EXPECT_TRUE(ev["aborted"].get<bool>());
  EXPECT_TRUE(ev["done"].get<bool>());
  EXPECT_EQ(ev["missed_losses"].get<int>(), 0);
  // the policy ran: no release, the retract did, from the loss on
  EXPECT_FALSE((*phase(s, "release"))["ran"].get<bool>());
  EXPECT_GE((*phase(s, "retract"))["start"].get<double>(), lost - 1e-9);
  // stopped safely: the tool does not run on into the space the table left (y = 0 was its face)
  // and ends retracted below it
  const int y = out.result.log.column("q_1");
  ASSERT_GE(y, 0);
  double y_max = -1.0, y_end = 0.0;
  const TrajectoryLog& log = out.result.log;
  for (long k = 0; k < log.numKeptRows(); ++k) {
    if (log.at(k, 0) < lost) continue;
    const double q1 = log.at(k, log.column("q_1")), q2 = log.at(k, log.column("q_2"));
    const double tip_y = std::sin(q1) + std::sin(q1 + q2);
    y_max = std::max(y_max, tip_y);
    y_end = tip_y;
  }
  std::cout << "[ info ] MuJoCo loss " << mj_lost << " s, detected " << lost
            << " s; tool beyond the old face " << y_max << " m, at the end " << y_end << " m\n";
  EXPECT_LT(y_max, 0.02);
  EXPECT_LT(y_end, -0.03);
}

std::string withText(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(scenarioPath(name));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string file = scenarioPath("_phase_test_" + std::to_string(std::rand()));
  std::ofstream(file) << text;
  return file;
}

std::string loadError(const std::string& file) {
  std::string what;
  try {
    loadScenario(file);
  } catch (const ScenarioError& e) {
    what = e.what();
  }
  std::remove(file.c_str());
  return what;
}

TEST(PhaseScenarios, TheLoaderRefusesBadPhases) {
  // the analytic plant is refused, naming the key
  const std::string analytic =
      withText("paper_2link_approach_mujoco",
               "plant: mujoco\nmujoco:\n  model: ../models/two_link.xml   # table face y = 0 on "
               "the +y side\n  timestep: 1.0e-4\n  integrator: euler\n  contact_loss_timeout: 0.25 "
               "     # inside ramp and press only\n",
               "plant: analytic\n");
  const std::string a = loadError(analytic);
  EXPECT_NE(a.find(": phases: expected plant: mujoco"), std::string::npos) << a;
  // an entry's bad key at its line, one line
  const std::string e1 = loadError(withText("paper_2link_approach_mujoco",
                                            "{kind: approach, name: approach, speed: 0.05",
                                            "{kind: approach, name: approach, speed: -0.05"));
  EXPECT_NE(e1.find("_phase_test_"), std::string::npos);
  EXPECT_NE(e1.find(":78: phases[4].speed: expected a number > 0"), std::string::npos) << e1;
  EXPECT_EQ(e1.find('\n'), std::string::npos);
  const std::string e2 =
      loadError(withText("paper_2link_approach_mujoco", "{kind: ramp,", "{kind: rampp,"));
  EXPECT_NE(e2.find("phases[5].kind: expected move, excite"), std::string::npos) << e2;
  const std::string e3 =
      loadError(withText("paper_2link_approach_mujoco", "  mass: 0.5 ", "  mass: -0.5 "));
  EXPECT_NE(e3.find(": payload.mass: expected a number >= 0"), std::string::npos) << e3;
  const std::string e4 =
      loadError(withText("paper_2link_approach_mujoco", "clearance: 0.1}", "clearance: 0.5}"));
  EXPECT_NE(e4.find(": task.excitation.clearance: "), std::string::npos) << e4;
}

}  // namespace
}  // namespace apfc

namespace apfc {
namespace {

TEST(PhaseScenarios, PayloadShiftsTheAnalyticPlantOnly) {
  // payload: on the analytic plant the true parameters move (the plant's), the controller's do not
  const auto sc = loadScenario(scenarioPath("paper_2link_sensorless"),
                               {"robot.parameterization=base", "payload.mass=0.5",
                                "controller.theta_hat0=[1.3333333333333333, 0.5, "
                                "0.3333333333333333, 1.5, 0.5]"});
  ASSERT_NE(sc->payload, nullptr);
  const Vector theta_plant = sc->makeDynamics()->theta();
  // m = 0.5 kg at the tip (l1 = l2 = 1, centre on the tip): theta gains m l1^2, m l1 l2, m l2^2,
  // m l1, m l2
  const Vector shift = theta_plant - sc->model->parameters();
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(shift[i], 0.5, 1e-12) << i;
  const auto bare = loadScenario(scenarioPath("paper_2link_sensorless"),
                                 {"robot.parameterization=base",
                                  "controller.theta_hat0=[1.3333333333333333, 0.5, "
                                  "0.3333333333333333, 1.5, 0.5]"});
  EXPECT_EQ(sc->model->parameters(), bare->model->parameters());  // the controller's model
  EXPECT_EQ(bare->makeDynamics()->theta(), bare->model->parameters());
  // phases refuse the analytic plant; a payload alone on the masses parameterisation too
  std::string what;
  try {
    loadScenario(scenarioPath("paper_2link_sensorless"), {"payload.mass=0.5"});
  } catch (const ScenarioError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find(": payload: "), std::string::npos) << what;
}

TEST(PhaseScenarios, IiwaWithTwoKilogramPayload) {
  const RunOutput out = runScenario(*loadScenario(scenarioPath("iiwa14_approach_press_mujoco")));
  ASSERT_TRUE(out.result.ok()) << out.result.message;
  const nlohmann::json& s = out.summary;
  print("iiwa14_approach_press_mujoco", s);
  const nlohmann::json& ev = s["events"];
  const nlohmann::json& press = *phase(s, "press");
  // the goals (lambda_d = 10 N): the sequence runs through, the estimate improves in free
  // motion, contact detected 0..5 ms after MuJoCo's, no detection while MuJoCo has no contact
  // (encoder model on; before the contact and after the release alike), the impact peak below
  // 3 lambda_d, max |lambda_mj - lambda_d| < 0.5 N over at least 8 s of pressing, the release
  // within 10 ms, a deterministic rerun
  EXPECT_TRUE(ev["done"].get<bool>());
  EXPECT_FALSE(ev["aborted"].get<bool>());
  ASSERT_TRUE(ev["identification"]["done"].get<bool>());
  const double th_start = ev["theta_hat_relative_error_at_start"].get<double>();
  const double th_excite = (*phase(s, "excite"))["theta_hat_relative_error_at_end"].get<double>();
  EXPECT_GT(th_start, 0.1);  // the unknown 2 kg
  EXPECT_LT(th_excite, 0.5 * th_start);
  // the least-squares estimate, blended in after the excitation: before the approach
  const double th_hover =
      (*phase(s, "hold_calibrate"))["theta_hat_relative_error_at_end"].get<double>();
  EXPECT_LT(th_hover, 0.05);
  EXPECT_LT((*phase(s, "hold_calibrate"))["theta_hat_torque_error_at_end"].get<double>(),
            0.1 * ev["theta_hat_torque_error_at_start"].get<double>());
  const double latency = ev["detection_latency"].get<double>();
  EXPECT_GE(latency, 0.0);
  EXPECT_LE(latency, 5e-3 + 1e-9);
  EXPECT_EQ(ev["false_detections"].get<int>(), 0);
  EXPECT_EQ(ev["false_releases"].get<int>(), 0);
  EXPECT_EQ(ev["missed_losses"].get<int>(), 0);
  EXPECT_LT(ev["impact_peak_lambda_mujoco"].get<double>(), 3.0 * 10.0);
  EXPECT_GE(press["end"].get<double>() - press["start"].get<double>(), 8.0);
  EXPECT_LT(press["max_abs_lambda_minus_lambda_d"].get<double>(), 0.5);
  ASSERT_TRUE(ev["release_latency"].is_number());
  EXPECT_LE(std::abs(ev["release_latency"].get<double>()), 10e-3);
  // the whole-run windows of simulation.duration are not a phased run's: null, the phases' instead
  EXPECT_TRUE(s["metrics"]["max_abs_lambda_minus_lambda_d_second_half"].is_null());
  EXPECT_TRUE(s["mujoco"]["rms_lambda_mujoco_minus_lambda_d_second_half"].is_null());
  EXPECT_TRUE(s["metrics"]["max_abs_tau"].is_number());
  // the URDF's effort limits guard the phased loop too (none reached here)
  EXPECT_TRUE(s["run"]["faults"]["torque_limits"].get<bool>());
  EXPECT_EQ(s["run"]["faults"]["saturated_samples"].get<long>(), 0);
  EXPECT_EQ(s["run"]["faults"]["late_samples"].get<long>(), 0);
  // the run is deterministic
  const RunOutput again = runScenario(*loadScenario(scenarioPath("iiwa14_approach_press_mujoco")));
  EXPECT_EQ(again.summary["events"], s["events"]);
  EXPECT_EQ(again.summary["phases"], s["phases"]);
}

}  // namespace
}  // namespace apfc
