// The sample guard of the phased task (control/task_guard.hpp) on MuJoCo's two-link task: torque
// limits clamp every sample's torque and freeze theta_hat over the saturated samples; a non-finite
// reading gives the bounded safe torque and ends the run with NonFinite; late samples are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "task_support.hpp"

namespace apfc::contact_test {
namespace {

double peakTorque(const TaskRun& r, int joint) {
  double m = 0.0;
  for (const auto& s : r.log) m = std::max(m, std::abs(s.tau[joint]));
  return m;
}

TEST(TaskGuard, TorqueLimitsClampAndFreezeTheEstimate) {
  TaskOptions o;
  o.press_time = 2.0;
  const TaskRun free_run = runTwoLinkTask(o);
  ASSERT_EQ(free_run.status, Status::Ok);
  EXPECT_EQ(free_run.faults.saturated_samples, 0);
  const double peak = std::max(peakTorque(free_run, 0), peakTorque(free_run, 1));
  // limits at 80 % of the unlimited run's peak
  o.guard.torque_limit = Vector::Constant(2, 0.8 * peak);
  const TaskRun r = runTwoLinkTask(o);
  ASSERT_EQ(r.status, Status::Ok);
  std::cout << "[ info ] peak torque " << peak << " N m, limit " << 0.8 * peak
            << " N m: " << r.faults.saturated_samples << " saturated samples\n";
  EXPECT_GT(r.faults.saturated_samples, 0);
  EXPECT_LE(std::max(peakTorque(r, 0), peakTorque(r, 1)), 0.8 * peak + 1e-12);
  EXPECT_EQ(r.saturated_theta_moved, 0);  // anti-windup
  EXPECT_TRUE(r.done);
  EXPECT_EQ(r.faults.nonfinite_measurements, 0);
  EXPECT_EQ(r.faults.late_samples, 0);
}

TEST(TaskGuard, NonFiniteReadingGivesTheSafeTorque) {
  TaskOptions o;
  o.press_time = 2.0;
  o.nan_reading_at = 3.0;  // in the excitation
  o.guard.fault_damping = Vector::Constant(2, 2.0);
  const TaskRun r = runTwoLinkTask(o);
  EXPECT_EQ(r.status, Status::NonFinite);
  ASSERT_EQ(r.fault_tau.size(), 2);
  EXPECT_TRUE(r.fault_tau.allFinite());
  // tau = -D qd_last exp(-h / decay): bounded by |D qd_last|
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(std::abs(r.fault_tau[i]), 2.0 * std::abs(r.fault_qd[i]) + 1e-12);
    EXPECT_NEAR(r.fault_tau[i], -2.0 * std::exp(-1e-3 / 0.05) * r.fault_qd[i], 1e-12);
  }
  EXPECT_EQ(r.faults.nonfinite_measurements, 1);
  EXPECT_EQ(r.faults.law_failures, 0);
}

TEST(TaskGuard, CountsLateSamples) {
  TaskOptions o;
  o.press_time = 2.0;
  o.skip_samples_at = 5.0;  // the task's clock jumps two samples ahead once
  const TaskRun r = runTwoLinkTask(o);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.faults.late_samples, 1);
  EXPECT_EQ(r.faults.missed_samples, 2);
  EXPECT_NEAR(r.faults.max_gap, 3e-3, 1e-9);
}

}  // namespace
}  // namespace apfc::contact_test
