// A scenario file (YAML) turned into the objects of one closed-loop run.
//
// Loading validates every key against the key table (keys.hpp): unknown or missing keys, wrong
// types, non-finite numbers, out-of-range values, dimension mismatches and an initial state off
// the constraint all raise ScenarioError with one line "FILE:LINE: KEY: what was expected".
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/impedance_controller.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/control/reduced_state_controller.hpp"
#include "apfc/model/robot_model.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/disturbance.hpp"
#include "apfc/sim/simulation.hpp"
#include "apfc/trajectory/constrained_reference.hpp"
#include "apfc/trajectory/force_schedule.hpp"
#include "apfc/trajectory/task_space_reference.hpp"

namespace apfc {

struct MujocoPlantOptions;  // apfc/mujoco/mujoco_plant.hpp (builds with MuJoCo)
struct PhaseTaskSpec;       // apfc/scenario/phase_task.hpp
struct ScenarioPayload;     // apfc/scenario/phase_task.hpp

// Bad scenario input; what() is the one-line message.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::string file;  // the file it came from
  std::string name;
  nlohmann::json values;              // every value in effect, defaults included (for summary.json)
  std::vector<std::string> warnings;  // e.g. gains violating Theorem 1's condition (46)

  std::unique_ptr<RobotModel> model;  // structure + the true parameters
  std::unique_ptr<HolonomicConstraint> constraint;
  std::unique_ptr<Disturbance> disturbance;
  DynamicsOptions dynamics;
  SimulationOptions sim;
  Reference ref_template;  // sized, with the force set-point filled in
  Vector q0, qd0;          // initial state on the manifold

  // The plant: "analytic" (ConstrainedDynamics, makeDynamics) or "mujoco" (MujocoPlant built
  // from these options, validated when the scenario loaded; sampled mode).
  std::string plant = "analytic";
  std::shared_ptr<const MujocoPlantOptions> mujoco;
  // phases: and task.* (MuJoCo only): the contact task run instead of one law (null: none);
  // payload.*: the payload on the tool, known to the plant only (null: none)
  std::shared_ptr<const PhaseTaskSpec> phase_task;
  std::shared_ptr<const ScenarioPayload> payload;

  // paper | reduced_state | adaptive_sensor (paper with estimator measured) | impedance
  std::string controller_type = "paper";
  std::string compare_with;          // report.compare_with, resolved against the scenario's folder
  double t_transient = -1.0;         // report.t_transient [s]; < 0: half the duration
  PaperControllerParams paper;       // paper, adaptive_sensor
  ReducedStateParams reduced_state;  // reduced_state (theta: the true parameters)
  ImpedanceParams impedance;         // impedance (theta_hat0: controller.theta_hat0)

  // Trajectory description, kept so each run gets a fresh generator.
  std::string trajectory_type = "joint";
  std::vector<int> independent;  // joint: independent joints (0-based)
  std::vector<SineLaw> laws;     // joint: their time laws
  Vector q_guess;                // joint: branch seed; task: IK seed at t0
  TaskPathParams task_path;      // task
  Vector posture;                // task
  TaskReferenceOptions task_options;
  std::vector<ForceStep> force_steps;  // force.schedule (empty: lambda_d constant)
  // The tool point of the constraint (task trajectories).
  std::function<void(const VectorCRef&, ConstraintData&, VectorRef)> tool_point;

  // Fresh per-run objects (a run mutates them). makeReference may solve the IK (allocates).
  std::unique_ptr<ReferenceGenerator> makeReference() const;
  // The motion alone (no force schedule).
  std::unique_ptr<ReferenceGenerator> makeMotionReference() const;
  std::unique_ptr<Controller> makeController() const;
  std::unique_ptr<ConstrainedDynamics> makeDynamics() const;
};

// Loads and validates a scenario. overrides: "key.path=yaml-value" entries applied on top of the
// file (as if written there). Throws ScenarioError.
std::unique_ptr<Scenario> loadScenario(const std::string& file,
                                       const std::vector<std::string>& overrides = {});

}  // namespace apfc
