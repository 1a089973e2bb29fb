// The whole contact task on MuJoCo's two-link with an unknown 0.5 kg payload and encoder noise:
// identify in free motion, approach, detect, ramp, press, release, retract; and a contact lost
// in the middle of pressing (the table moves away), handled by the Stop policy.
#include <gtest/gtest.h>

#include <iostream>

#include "task_support.hpp"

namespace apfc::contact_test {
namespace {

const TaskRun& nominal() {
  static const TaskRun run = runTwoLinkTask({});
  return run;
}

double relErr(const Vector& a, const Vector& b) {
  return (a.head(3) - b.head(3)).norm() / b.head(3).norm();
}

TEST(ContactTaskMujoco, TwoLinkFullSequence) {
  const TaskRun& r = nominal();
  ASSERT_EQ(r.status, Status::Ok);
  for (const auto& e : r.events)
    std::cout << "[ event ] " << e.t << " s " << toString(e.kind) << " phase " << e.phase << " ("
              << e.value << ")\n";
  std::cout << "[ info ] excitation cond " << r.excitation_condition << "; theta_hat error "
            << relErr(r.theta_start, r.theta_true) << " -> "
            << relErr(r.theta_after_excitation, r.theta_true) << " -> "
            << relErr(r.theta_end, r.theta_true) << "; detector bias " << r.bias << " N, sigma "
            << r.noise_std << " N, on " << r.threshold_on << " N, off " << r.threshold_off
            << " N; MuJoCo first contact " << r.first_contact << " s\n";
  const TaskMetrics m = measure(r);
  std::cout << "[ info ] detection latency " << m.detection_latency * 1e3
            << " ms, false detections " << m.false_detections << ", false releases "
            << m.false_releases << ", impact peak " << m.impact_peak
            << " N (first 50 ms: " << m.impact_spike << " N), press max |lambda_mj - lambda_d| "
            << m.press_max << " N (" << m.press_max_after1 << " N after 1 s), rms " << m.press_rms
            << " N; release detected " << m.release_detected << " s, MuJoCo loss " << m.release_mj
            << " s, force zero " << m.release_force_zero << " s; torque step at the switch "
            << m.max_step_switch << " N m, in the approach " << m.max_step_approach << " N m\n";
  EXPECT_TRUE(r.done);
  EXPECT_FALSE(r.aborted);
  // identification in free motion: the payload moves theta by 38 %; the excitation brings the
  // estimate within 5 % (measured 3.0 %) before any contact
  EXPECT_GT(relErr(r.theta_start, r.theta_true), 0.3);
  EXPECT_LT(relErr(r.theta_after_excitation, r.theta_true), 0.05);
  // the goals (set for the iiwa), here on the two-link with lambda_d = 6 N
  EXPECT_GE(m.detection_latency, 0.0);
  EXPECT_LE(m.detection_latency, 5e-3 + 1e-9);
  EXPECT_EQ(m.false_detections, 0);
  EXPECT_EQ(m.false_releases, 0);
  EXPECT_LT(m.impact_peak, 3.0 * 6.0);
  EXPECT_LT(m.press_max, 0.5);
  ASSERT_GT(m.release_mj, 0.0);
  ASSERT_GT(m.release_detected, 0.0);
  EXPECT_LE(std::abs(m.release_detected - m.release_mj), 10e-3);
  // bumpless: the switch adds no more to a sample's torque step than the approach itself has
  EXPECT_LT(m.max_step_switch, 2.0 * m.max_step_approach + 0.05);
  // the thresholds come from the rule: k_on sigma and k_off sigma with the defaults 6 and 3
  EXPECT_NEAR(r.threshold_on, 6.0 * r.noise_std, 1e-12);
  EXPECT_NEAR(r.threshold_off, 3.0 * r.noise_std, 1e-12);
}

TEST(ContactTaskMujoco, RerunIsIdentical) {
  const TaskRun again = runTwoLinkTask({});
  const TaskRun& r = nominal();
  ASSERT_EQ(again.log.size(), r.log.size());
  long differing = 0;
  for (size_t k = 0; k < r.log.size(); ++k)
    differing += again.log[k].lambda_mj != r.log[k].lambda_mj || again.log[k].tau != r.log[k].tau;
  EXPECT_EQ(differing, 0);
  ASSERT_EQ(again.events.size(), r.events.size());
  for (size_t i = 0; i < r.events.size(); ++i) EXPECT_EQ(again.events[i].t, r.events[i].t);
}

TEST(ContactTaskMujoco, ContactLostWhilePressingStopsSafely) {
  // the table moves 5 cm away (out of the tool's way) 3 s into pressing
  TaskOptions o;
  const double t_press = nominal().phaseStart(5);
  o.drop_table_at = t_press + 3.0;
  const TaskRun r = runTwoLinkTask(o);
  ASSERT_EQ(r.status, Status::Ok);
  const double t_lost = r.eventTime(TaskEvent::Kind::ContactLost);
  double mj_lost = -1.0;
  for (const auto& l : r.losses)
    if (l.lost_at >= o.drop_table_at - 1e-9) {
      mj_lost = l.lost_at;
      break;
    }
  double y_max = -1.0, y_end = 0.0;
  for (const auto& s : r.log)
    if (s.t >= o.drop_table_at) {
      y_max = std::max(y_max, s.y_tool);
      y_end = s.y_tool;
    }
  std::cout << "[ info ] table moved away at " << o.drop_table_at << " s: MuJoCo loss " << mj_lost
            << " s, contact lost detected " << t_lost << " s; tool overshoot past the old face "
            << y_max << " m, final y " << y_end << " m; aborted " << r.aborted << "\n";
  ASSERT_GT(mj_lost, 0.0);
  ASSERT_GT(t_lost, 0.0);
  EXPECT_LE(t_lost - mj_lost, 10e-3);
  EXPECT_GE(t_lost, mj_lost - 1e-9);
  EXPECT_TRUE(r.aborted);
  EXPECT_TRUE(r.done);
  // stopped safely: the arm does not run on into the space the table left, and ends retracted
  EXPECT_LT(y_max, 0.02);
  EXPECT_LT(y_end, -0.03);
  // the policy ran: no Release phase, the retract did
  EXPECT_LT(r.phaseStart(6), 0.0);
  EXPECT_GT(r.phaseStart(7), t_lost - 1e-9);
}

}  // namespace
}  // namespace apfc::contact_test
