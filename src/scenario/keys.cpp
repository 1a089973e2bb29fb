#include "apfc/scenario/keys.hpp"

#include <sstream>

#include "apfc/control/paper_params.hpp"
#include "apfc/core/default_text.hpp"
#include "apfc/scenario/phase_keys.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/simulation.hpp"

namespace apfc {

namespace {

// The defaults, written once: in the components' structs (the tables below read them; a function
// keeps their construction before any table's, whatever the order of static initialisation).
const SimulationOptions& simDefaults() {
  static const SimulationOptions s;
  return s;
}

const std::vector<KeySpec>& generalKeys() {
  static const std::vector<KeySpec> keys = {
      {"name", "string", "(file stem)", "", "", "Scenario name, used in outputs."},
      {"description", "string", "\"\"", "", "", "Free text."},
      {"plant", "string", "analytic", "", "",
       "The plant the controller acts on: analytic (apfc's constrained dynamics, eq. 15, "
       "rigid and bilateral) or mujoco (MuJoCo 2.2.2, the mujoco.* keys; sampled mode only)."},
  };
  return keys;
}

const std::vector<KeySpec>& robotKeys() {
  static const std::vector<KeySpec> keys = {
      {"robot.type", "string", "two_link", "", "",
       "Robot model: two_link (paper eq. 60) or urdf (any serial chain of a URDF file)."},
      {"robot.masses", "vector", "[1, 1]", "kg", "> 0", "two_link: link masses m1, m2."},
      {"robot.lengths", "vector", "[1, 1]", "m", "> 0", "two_link: link lengths l1, l2."},
      {"robot.com", "vector", "[0.5, 0.5]", "m", ">= 0",
       "two_link: joint-to-centre-of-mass distances lc1, lc2."},
      {"robot.inertias", "string|vector", "rod", "kg m^2", "",
       "two_link: link inertias about the centre of mass: `rod` (I_i = m_i l_i^2 / 12, the "
       "paper scenario) or [I1, I2] >= 0."},
      {"robot.gravity", "number|vector", "0 (two_link), [0, 0, -9.81] (urdf)", "m/s^2", "",
       "two_link: gravity along -y of the arm's plane (0: the paper's horizontal table); "
       "urdf: gravity vector in the base frame [m/s^2]."},
      {"robot.parameterization", "string", "masses (two_link), base (urdf)", "", "",
       "two_link: theta = [m1, m2] (`masses`, inertias scale with the masses) or the five "
       "base parameters (`base`); urdf: `full` (10 per link) or `base` (identifiable, "
       "QR-reduced)."},
      {"robot.urdf", "string", "", "", "", "urdf: the URDF file, relative to the scenario file."},
      {"robot.base", "string", "(root link)", "", "", "urdf: base link of the chain."},
      {"robot.tip", "string", "(single leaf)", "", "", "urdf: tip link of the chain."},
      {"robot.tip_offset", "vector", "[0, 0, 0]", "m", "",
       "urdf: tool point in the tip link's frame (3)."},
      {"robot.friction", "bool", "false", "", "",
       "urdf: add viscous and Coulomb friction parameters per joint to theta."},
      {"robot.joint_dynamics", "bool", "false", "", "",
       "urdf: joint friction and armature in the plant and the controller's model "
       "(model/joint_friction_model.hpp): viscous and tanh-smoothed Coulomb friction from the "
       "URDF's <dynamics damping friction>, armature from robot.armature; each joint's fv, fc, "
       "ia appended to theta. Needs robot.friction false."},
      {"robot.armature", "vector", "[0, ...]", "kg m^2", ">= 0",
       "urdf, joint_dynamics: armature (reflected rotor inertia) per joint (n; a scalar: all)."},
      {"robot.coulomb_velocity", "number", "0.01", "rad/s", "> 0",
       "urdf, joint_dynamics: smoothing velocity v_s of fc tanh(qd / v_s)."},
  };
  return keys;
}

const std::vector<KeySpec>& constraintKeys() {
  static const std::vector<KeySpec> keys = {
      {"constraint.type", "string", "worktable", "", "",
       "worktable: a planar arm's tip height y(q) = y0 (paper eq. 61, 63); plane, sphere, "
       "line: the URDF arm's tool point on a plane (r = 1), a sphere (r = 1) or a line (r = "
       "2)."},
      {"constraint.y0", "number", "0", "m", "", "worktable: table height in the base frame."},
      {"constraint.normal", "vector", "[0, 0, 1]", "", "",
       "plane: normal n (3), base frame, nonzero."},
      {"constraint.offset", "number", "0", "m", "", "plane: n . p = offset."},
      {"constraint.center", "vector", "", "m", "", "sphere: centre (3)."},
      {"constraint.radius", "number", "", "m", "> 0", "sphere: radius."},
      {"constraint.point", "vector", "", "m", "", "line: a point on the line (3)."},
      {"constraint.direction", "vector", "[1, 0, 0]", "", "", "line: direction (3), nonzero."},
  };
  return keys;
}

const std::vector<KeySpec>& trajectoryKeys() {
  static const std::vector<KeySpec> keys = {
      {"trajectory.type", "string", "joint", "", "",
       "joint: time laws of the independent joints, the rest completed by Phi(q) = 0; task: "
       "a tool-point path on the surface turned into joint motion by inverse kinematics."},
      {"trajectory.independent", "vector", "[1]", "", "",
       "joint: the n - r independent joints (1-based); the others follow from Phi(q) = 0."},
      {"trajectory.laws", "list", "[{amplitude: 1, omega: 1}]", "", "",
       "joint: one time law per independent joint: x(t) = offset + rate t + amplitude "
       "sin(omega t + phase); keys amplitude, omega [rad/s], phase [rad], offset [rad], "
       "rate [rad/s]."},
      {"trajectory.q_guess", "vector", "(initial.q)", "", "",
       "joint: seed (n) selecting the branch of the dependent coordinates of q_d (e.g. the "
       "elbow branch)."},
      {"trajectory.path", "string", "circle", "", "", "task: circle, figure_eight or line."},
      {"trajectory.center", "vector", "", "m", "",
       "task: path centre (circle, figure eight) or start (line); 3 entries (2 for a planar "
       "arm), on the surface."},
      {"trajectory.u", "vector", "([1, 0, 0]; planar: [1, 0])", "", "",
       "task: first in-plane unit direction."},
      {"trajectory.v", "vector", "([0, 1, 0]; planar: [0, 1])", "", "",
       "task: second in-plane unit direction."},
      {"trajectory.end", "vector", "", "m", "", "task, line: the far end of the segment."},
      {"trajectory.radius", "number", "0.1", "m", "> 0", "task: circle or figure-eight size."},
      {"trajectory.period", "number", "4", "s", "> 0", "task: time of one lap or back-and-forth."},
      {"trajectory.posture", "vector", "(initial.q)", "rad", "",
       "task: posture q_posture (n) that the null space is pulled to."},
      {"trajectory.grid_dt", "number", "0.001", "s", "> 0", "task: inverse-kinematics grid step."},
  };
  return keys;
}

const std::vector<KeySpec>& forceKeys() {
  static const std::vector<KeySpec> keys = {
      {"force.lambda_d", "vector", "", "N", "",
       "Desired multipliers lambda_d (r); f_d = J^T lambda_d (eq. 37). Give this or F_sd."},
      {"force.F_sd", "vector", "", "N", "",
       "Desired Cartesian force at the sensor frame (eq. 37, Remark 1); f_d = J_s^T F_sd. "
       "For the worktable: [F_x, F_y] (the paper's [0, 6])."},
      {"force.schedule", "list", "[]", "", "",
       "Steps of lambda_d: a list of {t: time, lambda_d: [r values]}, times increasing; "
       "lambda_d(t) is the last step's value due at t (force.lambda_d before the first). "
       "With lambda_d only."},
  };
  return keys;
}

const std::vector<KeySpec>& initialKeys() {
  static const std::vector<KeySpec> keys = {
      {"initial.q", "vector", "(required unless from_reference)", "rad", "",
       "Initial joint position (n); with a task trajectory also the IK seed."},
      {"initial.from_reference", "bool", "false", "", "",
       "Start at rest at the desired position q_d(t0) (task trajectories)."},
      {"initial.qd", "vector", "[0, ...]", "rad/s", "", "Initial joint velocity (n)."},
      {"initial.complete", "bool", "true", "", "",
       "true: the dependent entries of q and qd are completed from Phi = 0 and J qd = 0 "
       "(the paper's q2(0), qd2(0)), the given ones seeding Newton; false: q, qd are used "
       "as given."},
      {"initial.project", "bool", "false", "", "",
       "With complete: false, project an off-manifold initial state onto it instead of "
       "failing."},
      {"initial.tolerance", "number", "1e-9", "rad", "> 0",
       "With complete: false and project: false, the largest accepted |Phi(q0)| and |J qd0|."},
  };
  return keys;
}

const std::vector<KeySpec>& controllerKeys() {
  static const std::vector<KeySpec> keys = {
      {"controller.type", "string", "paper", "", "",
       "A name of the controller registry (`apfc compare --controllers`, the same names): paper "
       "(eq. 30-35: Taylor estimate, gradient law), paper_model_multiplier and "
       "paper_momentum_observer (the paper's law with that multiplier source and the composite "
       "law, docs/sensorless.md), reduced_state (McClamroch & Wang, exact model, force sensor), "
       "adaptive_sensor (the paper's law with the measured multiplier) or impedance "
       "(docs/baselines.md). The name sets controller.estimator and controller.adaptation; "
       "either key given in the file overrides it."},
      {"controller.reduced_state.K_p", "matrix", "100", "1/s^2", "SPD",
       "reduced_state: position gain K_p (n x n)."},
      {"controller.reduced_state.K_d", "matrix", "20", "1/s", "SPD",
       "reduced_state: velocity gain K_d (n x n)."},
      {"controller.reduced_state.K_F", "matrix", "0.5", "", "PSD",
       "reduced_state: gain K_F (r x r) on the measured force error, symmetric positive "
       "semidefinite; the sensor loop needs a (1 + K_F) < 2 (a: the sensor filter's gain "
       "per reading, 1 unfiltered)."},
      {"controller.impedance.K", "matrix", "400", "N m/rad", "SPD",
       "impedance: joint stiffness K (n x n)."},
      {"controller.impedance.D", "matrix", "40", "N m s/rad", "SPD",
       "impedance: joint damping D (n x n)."},
      {"controller.impedance.k_env", "number", "80", "N/m", "> 0",
       "impedance: assumed environment stiffness along Phi; the reference is pushed "
       "lambda_d / k_env into the surface. The default is the paper arm's normal stiffness "
       "(J K^-1 J^T)^-1 = 400 / |J|^2 at q = 0 (docs/baselines.md)."},
  };
  return keys;
}

const std::vector<KeySpec>& forceSensorKeys() {
  const SimulationOptions& sim = simDefaults();
  static const std::vector<KeySpec> keys = {
      {"force_sensor.bandwidth", "number", defaultText(sim.force_sensor.bandwidth), "Hz", ">= 0",
       "Simulated force sensor (reduced_state, adaptive_sensor): first-order low-pass "
       "cut-off (0: unfiltered)."},
      {"force_sensor.noise_std", "number", defaultText(sim.force_sensor.noise_std), "N", ">= 0",
       "Force sensor white-noise standard deviation per reading."},
      {"force_sensor.bias", "number", defaultText(sim.force_sensor.bias), "N", "",
       "Force sensor constant bias."},
      {"force_sensor.seed", "integer", defaultText(static_cast<long>(sim.force_sensor.seed)), "",
       ">= 0", "Force sensor noise seed (deterministic runs)."},
  };
  return keys;
}

const std::vector<KeySpec>& simulationKeys() {
  const SimulationOptions& sim = simDefaults();
  static const DynamicsOptions dyn;
  static const std::vector<KeySpec> keys = {
      {"simulation.mode", "string", "continuous", "", "",
       "continuous (plant and controller states in one ODE, the paper) or sampled "
       "(controller at control_rate, torque held)."},
      {"simulation.duration", "number", defaultText(sim.duration), "s", "> 0", "Run length."},
      {"simulation.output_dt", "number", defaultText(sim.output_dt), "s", "> 0", "Output period."},
      {"simulation.control_rate", "number", defaultText(1.0 / sim.control_period), "Hz", "(0, 1e7]",
       "Sampled mode's controller rate."},
      {"simulation.integrator", "string", "rk4", "", "", "rk4 (fixed step) or dopri5 (adaptive)."},
      {"simulation.dt", "number", defaultText(sim.integrator.dt), "s", "[1e-9, 1]",
       "rk4 step; dopri5 initial step (see docs/paper-notes.md for the choice)."},
      {"simulation.abs_tol", "number", defaultText(sim.integrator.abs_tol), "", "> 0",
       "dopri5 absolute tolerance."},
      {"simulation.rel_tol", "number", defaultText(sim.integrator.rel_tol), "", "> 0",
       "dopri5 relative tolerance."},
      {"simulation.dt_min", "number", defaultText(sim.integrator.dt_min), "s", "> 0",
       "dopri5 minimum step: a smaller one ends the run with an error."},
      {"simulation.dt_max", "number", defaultText(sim.integrator.dt_max), "s", "> 0",
       "dopri5 maximum step, >= dt_min."},
      {"simulation.max_steps", "integer", defaultText(sim.integrator.max_steps), "", ">= 1",
       "dopri5 step budget (attempts): reaching it ends the run with an error."},
      {"simulation.project", "bool", "true", "", "",
       "Project (q, qd) onto Phi = 0, J qd = 0 after every integrator step."},
      {"simulation.baumgarte_alpha", "number", defaultText(dyn.baumgarte_alpha), "1/s", ">= 0",
       "Baumgarte velocity gain."},
      {"simulation.baumgarte_beta", "number", defaultText(dyn.baumgarte_beta), "1/s", ">= 0",
       "Baumgarte position gain."},
      {"simulation.limits.max_steps", "number", "1e10", "", "> 0",
       "Largest accepted estimate of integration steps (plant steps and controller samples); a "
       "run over it is refused when the scenario loads."},
      {"simulation.limits.max_csv_bytes", "number", "2e10", "B", "> 0",
       "Largest accepted estimate of trajectory.csv's size (rows x columns x 20 bytes)."},
      {"simulation.limits.max_memory_bytes", "number", "1.6e10", "B", "> 0",
       "Largest accepted estimate of the run's memory (the log's rows x columns x 8 bytes, "
       "the controller's gain matrices and a task trajectory's IK grid, 16 n bytes per node)."},
  };
  return keys;
}

const std::vector<KeySpec>& mujocoKeys() {
  static const std::vector<KeySpec> keys = {
      {"mujoco.model", "string", "", "", "",
       "mujoco: the MJCF (or URDF) file, relative to the scenario file; the tool and table "
       "geoms and one motor per controlled joint (docs/mujoco-plant.md)."},
      {"mujoco.joints", "list", "(every motor-driven joint)", "", "",
       "mujoco: the controlled joints, in the order of q (n names)."},
      {"mujoco.actuation", "string", "motors", "", "",
       "mujoco: motors (ctrl of the MJCF motors) or applied (qfrc_applied); the same tau."},
      {"mujoco.joint_dynamics", "string", "model", "", "",
       "mujoco: the controlled joints' damping and frictionloss (MuJoCo's dry friction): model "
       "(the MJCF's own) or urdf (each joint's <dynamics damping friction> of robot.urdf, matched "
       "by joint name; robot.type urdf)."},
      {"mujoco.armature", "vector", "(the model's)", "kg m^2", ">= 0",
       "mujoco: armature (reflected rotor inertia) of the controlled joints (n; a scalar: all)."},
      {"mujoco.timestep", "number", "(the model's)", "s", "> 0",
       "mujoco: MuJoCo's step, dividing 1 / simulation.control_rate."},
      {"mujoco.integrator", "string", "(the model's)", "", "", "mujoco: euler, rk4 or implicit."},
      {"mujoco.solver_tolerance", "number", "(the model's)", "", "> 0",
       "mujoco: solver tolerance."},
      {"mujoco.solver_iterations", "integer", "(the model's)", "", ">= 1",
       "mujoco: solver iterations."},
      {"mujoco.tool_geom", "string", "tool", "", "", "mujoco: the tool geom."},
      {"mujoco.table_geom", "string", "table", "", "",
       "mujoco: the table geom (unilateral contact)."},
      {"mujoco.equality", "string", "\"\"", "", "",
       "mujoco: \"\" for the unilateral table contact, or the name of the connect equality "
       "that holds the tool on the plane (bilateral, models/two_link_bilateral.xml)."},
      {"mujoco.normal", "vector", "[0, 1, 0]", "", "",
       "mujoco, bilateral: unit world direction from the tool into the table (3)."},
      {"mujoco.table_shift", "vector", "[0, 0, 0]", "m", "",
       "mujoco: moves the table geom (or the bilateral follower) in the world (3)."},
      {"mujoco.solref", "vector", "(the model's)", "", "",
       "mujoco: contact (or equality) solref: [timeconst > 0, dampratio > 0] or "
       "[-stiffness, -damping]."},
      {"mujoco.solimp", "vector", "(the model's)", "", "",
       "mujoco: solimp [dmin, dmax, width, midpoint, power], 0 < dmin <= dmax < 1."},
      {"mujoco.friction", "vector", "(the model's)", "", "",
       "mujoco: contact friction [sliding, torsional, rolling] >= 0."},
      {"mujoco.condim", "integer", "(the model's)", "", "",
       "mujoco: contact dimension, 1 (frictionless), 3, 4 or 6."},
      {"mujoco.check_reachable", "bool", "true", "", "",
       "mujoco: refuse a table the tool can never reach (checked when the scenario loads)."},
      {"mujoco.contact_loss_timeout", "number", "0.25", "s", "> 0",
       "mujoco: end the run after this long without tool-table contact (.inf: never); "
       "shorter losses are events in summary.json."},
      {"mujoco.bilateral_tolerance", "number", "1e-6", "m", "> 0",
       "mujoco, bilateral: the largest accepted distance of the tool from the plane at "
       "reset."},
  };
  return keys;
}

const std::vector<KeySpec>& sensorKeys() {
  const SimulationOptions& sim = simDefaults();
  static const std::vector<KeySpec> keys = {
      {"sensor.counts_per_turn", "integer", defaultText(sim.sensor.counts_per_turn), "", ">= 0",
       "Sampled mode: encoder counts per revolution the controller reads q through (0: no "
       "quantisation)."},
      {"sensor.q_noise_std", "number", defaultText(sim.sensor.q_noise_std), "rad", ">= 0",
       "Sampled mode: white noise on the q reading."},
      {"sensor.qd_noise_std", "number", defaultText(sim.sensor.qd_noise_std), "rad/s", ">= 0",
       "Sampled mode: white noise on the qd reading (direct velocity)."},
      {"sensor.velocity", "string", "direct", "", "",
       "Sampled mode: qd reading, direct (true qd + noise) or difference (backward "
       "difference of the q readings)."},
      {"sensor.velocity_filter", "number", defaultText(sim.sensor.qd_filter_time_constant), "s",
       ">= 0",
       "Sampled mode: time constant of a first-order low-pass on the qd reading (0: none)."},
      {"sensor.delay_samples", "integer", defaultText(sim.sensor.delay_samples), "control samples",
       "0..16", "Sampled mode: pure delay of the readings."},
      {"sensor.seed", "integer", defaultText(static_cast<long>(sim.sensor.seed)), "", ">= 0",
       "Sampled mode: noise seed (same seed, same readings)."},
  };
  return keys;
}

const std::vector<KeySpec>& reportKeys() {
  static const std::vector<KeySpec> keys = {
      {"report.t_transient", "number", "(half the duration)", "s", ">= 0",
       "Metrics `*_after_transient` use t >= t0 + t_transient; in [0, duration)."},
      {"report.compare_with", "string", "", "", "",
       "Another scenario file (relative to this one) run alongside; its force and estimate "
       "are overlaid on this run's in fig_compare.png (results in OUT/compare/)."},
  };
  return keys;
}

const std::vector<KeySpec>& disturbanceKeys() {
  static const std::vector<KeySpec> keys = {
      {"disturbance.type", "string", "none", "", "",
       "Joint disturbance T_d (eq. 15): none, constant, sinusoidal or friction."},
      {"disturbance.amplitude", "vector", "[0, ...]", "N m", "",
       "constant: T_d; sinusoidal: amplitude (n)."},
      {"disturbance.omega", "number", "1", "rad/s", "", "sinusoidal: angular frequency."},
      {"disturbance.viscous", "vector", "[0, ...]", "N m s", "",
       "friction: viscous coefficients (n)."},
      {"disturbance.coulomb", "vector", "[0, ...]", "N m", "", "friction: Coulomb levels (n)."},
      {"disturbance.coulomb_velocity", "number", "0.001", "rad/s", "> 0",
       "friction: tanh smoothing velocity."},
  };
  return keys;
}

}  // namespace

const std::vector<KeySpec>& scenarioKeys() {
  static const std::vector<KeySpec> keys = [] {
    std::vector<KeySpec> all;
    auto add = [&](const std::vector<KeySpec>& part) {
      all.insert(all.end(), part.begin(), part.end());
    };
    add(generalKeys());
    add(robotKeys());
    add(constraintKeys());
    add(trajectoryKeys());
    add(forceKeys());
    add(initialKeys());
    // controller.type, the paper law's parameters, then the baselines'
    const auto& ctrl = controllerKeys();
    all.push_back(ctrl.front());
    add(prefixed(paperControllerParamSpecs(), "controller."));
    all.insert(all.end(), ctrl.begin() + 1, ctrl.end());
    add(forceSensorKeys());
    add(simulationKeys());
    add(mujocoKeys());
    add(phaseTaskKeys());
    add(sensorKeys());
    add(reportKeys());
    add(disturbanceKeys());
    return all;
  }();
  return keys;
}

const KeySpec* findKey(const std::string& path) { return findSpec(scenarioKeys(), path); }

std::string scenarioReferenceMarkdown() {
  std::ostringstream out;
  out << "# Scenario file reference\n\n"
      << "Generated by `apfc keys` from the parameter tables (src/scenario/keys.cpp and\n"
      << "src/control/paper_params.cpp); do not edit.\n"
      << "A scenario is a YAML map of sections. Unknown keys, repeated keys and empty values are\n"
      << "errors. Matrices are given as a scalar (s I), a list (diagonal) or a list of rows.\n\n"
      << "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : scenarioKeys()) {
    out << "| `" << k.path << "` | " << k.type << " | " << (k.fallback[0] ? k.fallback : "—")
        << " | " << k.unit << " | " << k.range << " | " << k.doc << " |\n";
  }
  return out.str();
}

}  // namespace apfc
