// The contact task of issue 12 on MuJoCo's two-link (models/two_link.xml): a run harness that
// drives TaskPhases on a MujocoPlant through the encoder model and records what the tests measure
// against MuJoCo's contact list (docs/contact-tasks.md).
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apfc/constraint/worktable.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/control/task_phases.hpp"
#include "apfc/model/payload.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/mujoco/mujoco_plant.hpp"
#include "apfc/mujoco/payload.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/trajectory/constrained_reference.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"

namespace apfc::contact_test {

struct TaskOptions {
  double payload_mass = 0.5;         // [kg] at the tool, unknown to the controller
  bool encoder_noise = true;         // 2^20 counts per turn, velocity from the counts, 2 ms filter
  double approach_speed = 0.05;      // [m/s]
  double approach_accel_time = 0.2;  // smooth start of the approach [s]
  double gamma = 0.2;                // free-space adaptation metric (Gamma = gamma I)
  int excitation_cycles = 3;
  double excitation_amplitude = 0.3;  // [rad] per joint (iiwa)
  double release_fraction = 0.3;      // Release ramps lambda_d down to this * lambda_d
  double lambda_d = 6.0;              // [N]
  double press_time = 8.0;            // [s]
  double observer_gain = 100.0;       // K_O [1/s]
  bool identify = false;              // least squares over the excitation, theta_hat held after it
  SampleGuardOptions guard;           // the task's sample guard (control/task_guard.hpp)
  double nan_reading_at = -1.0;       // > 0: q reads NaN at this sample
  double skip_samples_at = -1.0;      // > 0: the task's clock jumps 2 samples ahead here
  Eigen::Vector3d drop_shift{0.0, 0.05, 0.0};  // how the table moves then [m]
  double drop_table_at = -1.0;  // > 0: the table moves 5 cm away at this time (contact loss)
  // called with true just before and false just after each TaskPhases::update (after the first
  // second), e.g. to count allocations
  std::function<void(bool)> around_update;
};

struct Sample {
  double t, lambda_mj, lambda_d, lambda_det, beta, y_tool;
  bool mj_contact;
  int phase;
  Vector tau;
};

struct TaskRun {
  Status status = Status::Ok;
  std::vector<Sample> log;
  std::vector<TaskEvent> events;
  double first_contact = -1.0;                   // MuJoCo's first contact [s]
  std::vector<MujocoPlant::ContactLoss> losses;  // MuJoCo's contact losses
  Vector theta_true, theta_start, theta_after_excitation, theta_end;
  double excitation_condition = 0.0;
  double threshold_on = 0.0, threshold_off = 0.0, noise_std = 0.0, bias = 0.0;
  bool aborted = false, done = false;
  FaultCounters faults;            // the guard's
  Vector fault_tau;                // the torque of the sample that ended the run with a fault
  Vector fault_qd;                 // the last finite velocity read before it
  long saturated_theta_moved = 0;  // saturated samples over which theta_hat changed
  std::vector<TaskPhase> phases;
  // the first event of a kind (-1: none)
  double eventTime(TaskEvent::Kind k, double after = -1.0) const {
    for (const auto& e : events)
      if (e.kind == k && e.t > after) return e.t;
    return -1.0;
  }
  double phaseStart(int phase) const {
    for (const auto& e : events)
      if (e.kind == TaskEvent::Kind::PhaseStart && e.phase == phase) return e.t;
    return -1.0;
  }
};

// 2R inverse kinematics of the tool centre (l1 = l2 = 1), elbow branch of the sign of `elbow`
// A phase of kind k (the other fields as TaskPhase's defaults).
inline TaskPhase makePhase(TaskPhase::Kind k, const std::string& name, double duration = 0.0) {
  TaskPhase p;
  p.kind = k;
  p.name = name;
  p.duration = duration;
  return p;
}

inline Vector ik2(double x, double y, double elbow) {
  const double c2 = (x * x + y * y - 2.0) / 2.0;
  const double q2 = std::copysign(std::acos(std::max(-1.0, std::min(1.0, c2))), elbow);
  Vector q(2);
  q << std::atan2(y, x) - std::atan2(std::sin(q2), 1.0 + std::cos(q2)), q2;
  return q;
}

TaskRun runTwoLinkTask(const TaskOptions& o);

// The loop: readings, task, torque held over the sample, from q0 at rest to t_end or the task's
// end; height(q): the tool's signed distance along the approach direction (logged as y_tool).
void simulate(TaskPhases& task, MujocoPlant& plant, const Vector& q0,
              const std::function<double(const Vector&)>& height, const TaskOptions& o,
              double t_end, TaskRun& run);

// What the issue measures, from a run (times in s, forces in N)
struct TaskMetrics {
  double detection_latency = 0.0;  // first ContactDetected - MuJoCo's first contact
  int false_detections = 0;        // ContactDetected while MuJoCo has no contact
  int false_releases = 0;          // ContactReleased while MuJoCo has contact, before Release
  double impact_peak = 0.0;        // max lambda_mj from the first contact to the end of Ramp
  double impact_spike = 0.0;       // max lambda_mj over the first 50 ms of contact
  double press_max = 0.0, press_rms = 0.0;            // |lambda_mj - lambda_d| over Press
  double press_max_after1 = 0.0;                      // the same after Press's first second
  double release_detected = -1.0, release_mj = -1.0;  // after Release started: the detector's
                                                      // release and MuJoCo's contact loss
  double release_force_zero = -1.0;                   // first sample with lambda_mj = 0 after that
  double max_step_switch = 0.0, max_step_approach = 0.0;  // max |tau_k - tau_k-1|_inf
};

inline TaskMetrics measure(const TaskRun& r, int press = 5, int ramp = 4, int release = 6) {
  TaskMetrics m;
  const double t_det = r.eventTime(TaskEvent::Kind::ContactDetected);
  m.detection_latency = t_det - r.first_contact;
  const double t_rel = r.phaseStart(release), t_ramp = r.phaseStart(ramp),
               t_press = r.phaseStart(press);
  for (size_t k = 0; k < r.log.size(); ++k) {
    const Sample& s = r.log[k];
    if (s.t >= r.first_contact && s.t < t_press)
      m.impact_peak = std::max(m.impact_peak, s.lambda_mj);
    if (s.t >= r.first_contact && s.t < r.first_contact + 0.05)
      m.impact_spike = std::max(m.impact_spike, s.lambda_mj);
    if (s.phase == press) {
      const double e = std::abs(s.lambda_mj - s.lambda_d);
      m.press_max = std::max(m.press_max, e);
      if (s.t >= t_press + 1.0) m.press_max_after1 = std::max(m.press_max_after1, e);
      m.press_rms += e * e;
    }
    if (t_rel > 0.0 && s.t >= t_rel && m.release_force_zero < 0.0 && s.lambda_mj == 0.0)
      m.release_force_zero = s.t;
    if (k > 0) {
      const double step = (s.tau - r.log[k - 1].tau).cwiseAbs().maxCoeff();
      if (s.t >= t_ramp - 0.05 && s.t < t_ramp + 0.1)
        m.max_step_switch = std::max(m.max_step_switch, step);
      if (s.phase == 3 && s.t < t_ramp - 0.05)
        m.max_step_approach = std::max(m.max_step_approach, step);
    }
  }
  long np = 0;
  for (const Sample& s : r.log) np += s.phase == press;
  m.press_rms = np > 0 ? std::sqrt(m.press_rms / static_cast<double>(np)) : 0.0;
  // contact state of MuJoCo at each event's sample
  auto contactAt = [&](double t) {
    for (const Sample& s : r.log)
      if (std::abs(s.t - t) < 1e-9) return s.mj_contact;
    return false;
  };
  for (const auto& e : r.events) {
    if (e.kind == TaskEvent::Kind::ContactDetected && !contactAt(e.t)) ++m.false_detections;
    if (e.kind == TaskEvent::Kind::ContactReleased && (t_rel < 0.0 || e.t < t_rel) &&
        contactAt(e.t))
      ++m.false_releases;
  }
  if (t_rel > 0.0) {
    m.release_detected = r.eventTime(TaskEvent::Kind::ContactReleased, t_rel);
    for (const auto& l : r.losses)
      if (l.lost_at >= t_rel) {
        m.release_mj = l.lost_at;
        break;
      }
  }
  return m;
}

}  // namespace apfc::contact_test
