#include "apfc/scenario/phase_keys.hpp"

namespace apfc {

// phases, task.*, payload.*: the contact task of issue 12 (docs/contact-tasks.md)
const std::vector<ParamSpec>& phaseTaskKeys() {
  static const std::vector<ParamSpec> keys = {
      {"phases", "list", "", "", "",
       "mujoco: the contact task, a list of phases run in order instead of one law "
       "(docs/contact-tasks.md); the analytic plant refuses it. Each entry is a map with kind "
       "(below), name (default: the kind) and the kind's keys of phases[].*."},
      {"phases[].kind", "string", "", "", "",
       "move (free law, quintic to a pose; leaves on time), excite (the Fourier excitation, "
       "task.excitation.*), hold (at rest), approach (the tool along task.normal at speed; "
       "leaves on contact detected, aborts after duration), ramp (constrained law at the path's "
       "start, lambda_d rising to the phase's), press (the trajectory at the time since press "
       "began; contact lost: task.loss_policy), release (lambda_d ramped down to the phase's), "
       "retract (the tool back along -task.normal by distance at speed)."},
      {"phases[].duration", "number", "", "s", "> 0",
       "move, hold, ramp, press, release: its length; approach: its timeout."},
      {"phases[].q_target", "vector", "", "rad", "", "move: the joint target (n)."},
      {"phases[].height", "number", "", "m", "",
       "move: the target pose puts the tool this far above the path's start (along "
       "-task.normal; IK from the path's start pose)."},
      {"phases[].calibrate", "bool", "false", "", "",
       "move, hold: the detector's noise window; consecutive calibrating phases form one."},
      {"phases[].settle", "number", "0", "s", ">= 0",
       "move, hold: the first seconds left out of the calibration window."},
      {"phases[].speed", "number", "", "m/s", "> 0", "approach, retract: the tool's speed."},
      {"phases[].distance", "number", "", "m", "> 0", "retract: its length."},
      {"phases[].lambda_d", "number", "", "N", "",
       "ramp: the force reached (> 0); release: the force ramped down to (>= 0)."},
      {"task.normal", "vector", "", "", "",
       "phases: the approach direction from the tool into the surface, tool-point space (m)."},
      {"task.q_start", "vector", "", "rad", "", "phases: the run's start pose at rest (n)."},
      {"task.start_height", "number", "", "m", "",
       "phases: instead of q_start, the start pose puts the tool this far above the path's "
       "start."},
      {"task.path_start_time", "number", "1", "s", ">= 0",
       "phases: the pressing path runs from rest over this time (s' = (1 - cos(pi t / T)) / 2), "
       "0: as given."},
      {"task.table_move.after_press", "number", "", "s", ">= 0",
       "phases: MuJoCo's table geom moves by task.table_move.shift this long after press "
       "starts: a contact loss in the middle of pressing, to exercise task.loss_policy."},
      {"task.table_move.shift", "vector", "", "m", "",
       "phases: the table's move in the world (3), with task.table_move.after_press."},
      {"task.blend_time", "number", "0.02", "s", "> 0",
       "phases: the bumpless crossfade of a switch of laws, >= one control period."},
      {"task.observer_gain", "number", "100", "1/s", "> 0",
       "phases: K_O of the detector's momentum observer."},
      {"task.loss_fraction", "number", "0.7", "", "[0, 1)",
       "phases: press: a contact loss when the detected force falls below this x lambda_d."},
      {"task.force_reached_fraction", "number", "0.95", "", "(0, 1]",
       "phases: ramp: force reached (logged) at this x lambda_d."},
      {"task.loss_policy", "string", "stop", "", "",
       "phases: a contact loss while pressing: stop (switch to the free law at once, run the "
       "first retract after press, end the task)."},
      {"task.identification.method", "string", "adaptive", "", "",
       "phases: excite: adaptive (the free-space law's gradient adaptation only) or "
       "least_squares (the filtered momentum regressor's least squares over the phase, written "
       "into theta_hat at its end; estimation/free_identification.hpp)."},
      {"task.identification.filter_bandwidth", "number", "10", "1/s", "> 0",
       "phases: least_squares: bandwidth a of the filter a / (s + a)."},
      {"task.identification.skip", "number", "0.5", "s", ">= 0",
       "phases: least_squares: the filter's start left out of the sums."},
      {"task.identification.prior_weight", "number", "1e-6", "", ">= 0",
       "phases: least_squares: ridge weight mu towards the law's theta_hat (column-scaled)."},
      {"task.identification.blend_time", "number", "0.2", "s", "> 0",
       "phases: least_squares: theta_hat moves to the estimate smoothly over this time."},
      {"task.identification.adapt_after", "bool", "true", "", "",
       "phases: least_squares: false holds the free-space law's theta_hat after the "
       "identification."},
      {"task.adapt_in_contact", "bool", "true", "", "",
       "phases: false holds theta_hat in ramp, press and release at its value at the switch "
       "(the weight along the normal is not observable in contact)."},
      {"task.detector.k_on", "number", "6", "", "> 0",
       "phases: contact threshold max(k_on sigma, on_floor) over the calibration window's "
       "bias."},
      {"task.detector.k_off", "number", "3", "", "> 0",
       "phases: release threshold max(k_off sigma, off_floor), k_off < k_on."},
      {"task.detector.on_floor", "number", "0.05", "N", ">= 0",
       "phases: smallest contact threshold."},
      {"task.detector.off_floor", "number", "0.02", "N", ">= 0",
       "phases: smallest release threshold, <= on_floor."},
      {"task.detector.on_samples", "integer", "1", "", ">= 1",
       "phases: consecutive samples over the threshold for a contact."},
      {"task.detector.off_samples", "integer", "1", "", ">= 1",
       "phases: consecutive samples under the threshold for a release."},
      {"task.approach.accel_time", "number", "0.2", "s", "> 0",
       "phases: approach: the smooth start to its speed."},
      {"task.retract.accel_time", "number", "0.02", "s", "> 0",
       "phases: retract: the start to its speed."},
      {"task.retract.stop_time", "number", "0.3", "s", "> 0", "phases: retract: the smooth stop."},
      {"task.free.K_v", "vector", "(controller.K_v's diagonal)", "N m s/rad", "> 0",
       "phases: the free-space law's (Slotine-Li) velocity gain (n)."},
      {"task.free.Lambda", "number", "10", "1/s", "> 0",
       "phases: the free-space law's position-error bandwidth."},
      {"task.free.Gamma_scale", "number", "1", "", "> 0",
       "phases: the free-space law's adaptation metric, this x controller.Gamma1's diagonal."},
      {"task.excitation.amplitude", "number|vector", "0.3", "rad", ">= 0",
       "phases: excite: max |q_i - q0_i| per joint (a number: every joint)."},
      {"task.excitation.period", "number", "4", "s", "> 0", "phases: excite: base period."},
      {"task.excitation.harmonics", "integer", "3", "", ">= 1", "phases: excite: K."},
      {"task.excitation.cycles", "integer", "3", "", ">= 1", "phases: excite: periods run."},
      {"task.excitation.candidates", "integer", "40", "", ">= 1",
       "phases: excite: seeded random draws; the admissible one with the smallest regressor "
       "condition number is run."},
      {"task.excitation.seed", "integer", "1", "", ">= 0", "phases: excite: the draws' seed."},
      {"task.excitation.clearance", "number", "0.05", "m", ">= 0",
       "phases: excite: admissible when the tool stays this far above the surface."},
      {"payload.mass", "number", "", "kg", ">= 0",
       "A payload on the tool, known to the plant only (MuJoCo: added to the tool geom's body; "
       "analytic: the true parameters shifted): its mass."},
      {"payload.com", "vector", "[0, 0, 0]", "m", "",
       "payload: centre of mass in the tool frame (3)."},
      {"payload.inertia", "matrix", "0", "kg m^2", "PSD",
       "payload: inertia about its centre of mass, tool axes (3 x 3)."},
  };
  return keys;
}

}  // namespace apfc
