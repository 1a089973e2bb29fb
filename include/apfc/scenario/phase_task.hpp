// A scenario's contact task (issue 12, docs/contact-tasks.md): the `phases:` list, the `task:`
// settings and the `payload:` section as loaded, and the sampled MuJoCo run that drives
// TaskPhases with them.
//
// The loader (src/scenario/read_phases.cpp) resolves every pose: the run starts at rest at
// task.q_start (or task.start_height above the pressing path's start, by inverse kinematics), a
// Move with `height` goes to the pose that far above the path's start, and the one Excite phase
// runs the Fourier excitation about the pose reached before it, designed when the scenario loads
// (its condition number is in the summary). The pressing path is the scenario's trajectory, run
// from rest over task.path_start_time (a time warp, so a circle starts smoothly).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "apfc/control/free_space_controller.hpp"
#include "apfc/control/task_phases.hpp"
#include "apfc/model/payload.hpp"
#include "apfc/scenario/smooth_start_reference.hpp"
#include "apfc/sim/simulation.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"

namespace apfc {

struct Scenario;
class MujocoPlant;

struct PhaseTaskSpec {
  TaskPhasesParams params;         // the phases (Move targets resolved) and the task's settings
  FreeSpaceControllerParams free;  // the free-space law (theta_hat0: controller.theta_hat0)
  bool excite = false;             // an Excite phase is present
  FourierExcitationParams excitation;
  FourierExcitationDesign design;     // the chosen coefficients and their condition number
  double excitation_clearance = 0.0;  // [m] above the surface all along the excitation
  double path_start_time = 1.0;       // [s] the pressing path's smooth start (0: none)
  Vector q_start;                     // the run's start pose, at rest (n)
  // task.table_move: MuJoCo's table geom moves by table_shift (world, 3) this long after press
  // starts (< 0: never), a contact loss that exercises the loss policy
  double table_move_after = -1.0;
  Vector table_shift;
};

// The payload on the tool, known to the plant only (payload.*).
struct ScenarioPayload {
  Payload payload;
  Vector theta_shift;  // true theta = model theta + this (l); empty when the model cannot say
};

struct PhaseRunOutput {
  SimulationResult result;
  nlohmann::json phases;  // [{name, kind, start, end, ...metrics}]
  nlohmann::json events;  // contact_detected_at, release_detected_at, false_detections, ...
};

// The task on MuJoCo (the plant built from the scenario, with its payload if any): the encoder
// model of options.sensor, rows to options.log_sink every output_dt, until the task is done or
// options.duration. The plant's contact_loss_timeout applies inside Ramp and Press only.
PhaseRunOutput runPhaseTask(const Scenario& sc, MujocoPlant& plant,
                            const SimulationOptions& options);

}  // namespace apfc
