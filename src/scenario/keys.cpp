#include "apfc/scenario/keys.hpp"

#include <sstream>

namespace apfc {

const std::vector<KeySpec>& scenarioKeys() {
  static const std::vector<KeySpec> keys = {
      {"name", "string", "(file stem)", "Scenario name, used in outputs."},
      {"description", "string", "\"\"", "Free text."},

      {"plant", "string", "analytic",
       "The plant the controller acts on: analytic (apfc's constrained dynamics, eq. 15, "
       "rigid and bilateral) or mujoco (MuJoCo 2.2.2, the mujoco.* keys; sampled mode only)."},

      {"robot.type", "string", "two_link",
       "Robot model: two_link (paper eq. 60) or urdf (any serial chain of a URDF file)."},
      {"robot.masses", "vector", "[1, 1]", "two_link: link masses m1, m2 [kg], > 0."},
      {"robot.lengths", "vector", "[1, 1]", "two_link: link lengths l1, l2 [m], > 0."},
      {"robot.com", "vector", "[0.5, 0.5]",
       "two_link: joint-to-centre-of-mass distances lc1, lc2 [m], >= 0."},
      {"robot.inertias", "string|vector", "rod",
       "two_link: link inertias about the centre of mass [kg m^2]: `rod` (I_i = m_i l_i^2 / 12, "
       "the "
       "paper scenario) or [I1, I2] >= 0."},
      {"robot.gravity", "number|vector", "0 (two_link), [0, 0, -9.81] (urdf)",
       "two_link: gravity along -y of the arm's plane [m/s^2] (0: the paper's horizontal table); "
       "urdf: gravity vector in the base frame [m/s^2]."},
      {"robot.parameterization", "string", "masses (two_link), base (urdf)",
       "two_link: theta = [m1, m2] (`masses`, inertias scale with the masses) or the five base "
       "parameters (`base`); urdf: `full` (10 per link) or `base` (identifiable, QR-reduced)."},
      {"robot.urdf", "string", "", "urdf: the URDF file, relative to the scenario file."},
      {"robot.base", "string", "(root link)", "urdf: base link of the chain."},
      {"robot.tip", "string", "(single leaf)", "urdf: tip link of the chain."},
      {"robot.tip_offset", "vector", "[0, 0, 0]",
       "urdf: tool point in the tip link's frame [m] (3)."},
      {"robot.friction", "bool", "false",
       "urdf: add viscous and Coulomb friction parameters per joint to theta."},

      {"constraint.type", "string", "worktable",
       "worktable: a planar arm's tip height y(q) = y0 (paper eq. 61, 63); plane, sphere, line: "
       "the URDF arm's tool point on a plane (r = 1), a sphere (r = 1) or a line (r = 2)."},
      {"constraint.y0", "number", "0", "worktable: table height in the base frame [m]."},
      {"constraint.normal", "vector", "[0, 0, 1]", "plane: normal n (3), base frame."},
      {"constraint.offset", "number", "0", "plane: n . p = offset [m]."},
      {"constraint.center", "vector", "", "sphere: centre (3) [m]."},
      {"constraint.radius", "number", "", "sphere: radius [m], > 0."},
      {"constraint.point", "vector", "", "line: a point on the line (3) [m]."},
      {"constraint.direction", "vector", "", "line: direction (3)."},

      {"trajectory.type", "string", "joint",
       "joint: time laws of the independent joints, the rest completed by Phi(q) = 0; task: a "
       "tool-point path on the surface turned into joint motion by inverse kinematics."},
      {"trajectory.independent", "vector", "[1]",
       "joint: the n - r independent joints (1-based); the others follow from Phi(q) = 0."},
      {"trajectory.laws", "list", "[{amplitude: 1, omega: 1}]",
       "joint: one time law per independent joint: x(t) = offset + rate t + amplitude sin(omega t "
       "+ phase); keys amplitude [rad], omega [rad/s], phase [rad], offset [rad], rate [rad/s]."},
      {"trajectory.q_guess", "vector", "(initial.q)",
       "joint: seed (n) selecting the branch of the dependent coordinates of q_d (e.g. the elbow "
       "branch)."},
      {"trajectory.path", "string", "circle", "task: circle, figure_eight or line."},
      {"trajectory.center", "vector", "",
       "task: path centre (circle, figure eight) or start (line) [m]; 3 entries (2 for a planar "
       "arm), on the surface."},
      {"trajectory.u", "vector", "[1, 0, 0]", "task: first in-plane unit direction."},
      {"trajectory.v", "vector", "[0, 1, 0]", "task: second in-plane unit direction."},
      {"trajectory.end", "vector", "", "task, line: the far end of the segment [m]."},
      {"trajectory.radius", "number", "0.1", "task: circle or figure-eight size [m], > 0."},
      {"trajectory.period", "number", "4", "task: time of one lap or back-and-forth [s], > 0."},
      {"trajectory.posture", "vector", "(initial.q)",
       "task: posture q_posture (n) that the null space is pulled to [rad]."},
      {"trajectory.grid_dt", "number", "0.001", "task: inverse-kinematics grid step [s], > 0."},

      {"force.lambda_d", "vector", "",
       "Desired multipliers lambda_d (r) [N]; f_d = J^T lambda_d (eq. 37). Give this or F_sd."},
      {"force.F_sd", "vector", "",
       "Desired Cartesian force at the sensor frame (eq. 37, Remark 1) [N]; f_d = J_s^T F_sd. For "
       "the worktable: [F_x, F_y] (the paper's [0, 6])."},

      {"force.schedule", "list", "[]",
       "Steps of lambda_d: a list of {t: time [s], lambda_d: [r values]}, times increasing; "
       "lambda_d(t) is the last step's value due at t (force.lambda_d before the first). With "
       "lambda_d only."},

      {"initial.q", "vector", "(required unless from_reference)",
       "Initial joint position (n) [rad]; with a task trajectory also the IK seed."},
      {"initial.from_reference", "bool", "false",
       "Start at rest at the desired position q_d(t0) (task trajectories)."},
      {"initial.qd", "vector", "[0, ...]", "Initial joint velocity (n) [rad/s]."},
      {"initial.complete", "bool", "true",
       "true: the dependent entries of q and qd are completed from Phi = 0 and J qd = 0 (the "
       "paper's q2(0), qd2(0)), the given ones seeding Newton; false: q, qd are used as given."},
      {"initial.project", "bool", "false",
       "With complete: false, project an off-manifold initial state onto it instead of failing."},
      {"initial.tolerance", "number", "1e-9",
       "With complete: false and project: false, the largest accepted |Phi(q0)| and |J qd0|."},

      {"controller.type", "string", "paper",
       "Control law: paper (eq. 30-35, sensorless), or a baseline (docs/baselines.md): "
       "reduced_state (McClamroch & Wang computed torque on the manifold, exact model, force "
       "sensor), adaptive_sensor (the paper's law with the measured multiplier in place of the "
       "Taylor estimate: controller.estimator = measured) or impedance (joint impedance, force "
       "set-point by an assumed environment stiffness, sensorless)."},
      {"controller.K_v", "matrix", "30",
       "Velocity-error gain K_v (n x n), SPD; eq. 46 wants its "
       "smallest eigenvalue > 1/2. Scalar, diagonal list or full rows."},
      {"controller.P", "matrix", "3",
       "Position-error gain P in xb2 (n x n), SPD; eq. 46 wants "
       "its smallest eigenvalue > 1/2."},
      {"controller.K_f", "matrix", "1", "Force gain K_f (n x n), diagonal positive (eq. 20)."},
      {"controller.Gamma1", "matrix", "10",
       "Parameter adaptation gain Gamma1 (l x l), SPD; the law uses Gamma1^-1 (eq. 31)."},
      {"controller.Gamma3", "matrix", "10",
       "Taylor-coefficient adaptation gain Gamma3 (r p x r p), SPD; the law uses Gamma3^-1 "
       "(eq. 33)."},
      {"controller.B", "matrix", "1", "Input matrix B of tau = B Gamma (n x n), nonsingular."},
      {"controller.rho_f", "number", "1", "rho_f of eq. 34 [N m], >= 0."},
      {"controller.rho_lambda", "number", "0",
       "rho_lambda of eq. 13-14 [N], >= 0. Ignored when lambda_p_bound is given."},
      {"controller.lambda_p_bound", "vector", "",
       "Bounds G_k on |lambda_k^(p)| (r); if given, rho_lambda comes from eq. 14 with m = 1."},
      {"controller.eta", "number", "0", "Disturbance bound eta of eq. 16 [N m], >= 0."},
      {"controller.k_eps", "number", "1", "k_eps of eq. 35 [s], > 0."},
      {"controller.eps0", "number", "100", "eps(0) of eq. 35, > 0."},
      {"controller.eps_min", "number", "0", "Floor of eps, >= 0 (0: the paper)."},
      {"controller.theta_hat0", "vector", "",
       "Initial parameter estimate (l). Give this or theta_hat0_scale."},
      {"controller.theta_hat0_scale", "number", "",
       "Initial estimate as a multiple of the true parameters (e.g. 0.8: every one 20% low)."},
      {"controller.estimator", "string", "taylor",
       "Multiplier estimate in eq. 30: taylor (the paper, eq. 33), model_multiplier, "
       "momentum_observer, blend (docs/sensorless.md), or measured (a force sensor's reading, "
       "see force_sensor; what controller.type adaptive_sensor sets)."},
      {"controller.model_multiplier.torque", "string", "current",
       "model_multiplier: the torque it uses, current (this evaluation, algebraic loop solved in "
       "closed form) or held (the previous sample's, sampled mode)."},
      {"controller.model_multiplier.time_constant", "number", "0",
       "model_multiplier: first-order filter time constant [s], >= 0 (0: no filter)."},
      {"controller.momentum_observer.gain", "number", "50",
       "momentum_observer: observer gain K_O [1/s], > 0 (first-order lag 1 / K_O)."},
      {"controller.blend.weight", "number", "0.5",
       "blend: w in lambda_hat = (1 - w) taylor + w observable, in [0, 1]."},
      {"controller.blend.source", "string", "model_multiplier",
       "blend: the observable estimate, model_multiplier or momentum_observer."},
      {"controller.adaptation", "string", "gradient",
       "Parameter law: gradient (eq. 31, the paper) or composite (tracking + tangent-space "
       "prediction error, docs/sensorless.md)."},
      {"controller.composite.gain", "number", "1000",
       "composite: prediction-error weight k_e [(rad/s)/(N m)], >= 0."},
      {"controller.composite.filter_bandwidth", "number", "10",
       "composite: bandwidth of the torque/regressor filter [1/s], > 0."},
      {"controller.theta_min", "vector", "", "Lower bounds of theta_hat (l), with theta_max."},
      {"controller.theta_max", "vector", "", "Upper bounds of theta_hat (l), with theta_min."},
      {"controller.inertia_floor", "number", "0",
       "Floor delta of lambda_min(M(theta_hat, q)) [kg m^2], >= 0 (0: off): the adaptation is "
       "projected so that the estimated inertia stays positive definite (docs/sensorless.md)."},
      {"controller.taylor.p", "integer", "2", "Taylor terms per multiplier (section II), >= 1."},
      {"controller.taylor.T", "number", "0.4", "Taylor interval length T [s], > 0."},
      {"controller.taylor.continuity", "bool", "false",
       "false: each interval's coefficients start at 0 (the paper); true: from the previous "
       "interval's polynomial re-expanded at t_j."},

      {"controller.reduced_state.K_p", "matrix", "100",
       "reduced_state: position gain K_p (n x n) [1/s^2], SPD."},
      {"controller.reduced_state.K_d", "matrix", "20",
       "reduced_state: velocity gain K_d (n x n) [1/s], SPD."},
      {"controller.reduced_state.K_F", "matrix", "0.5",
       "reduced_state: gain K_F (r x r) on the measured force error, symmetric positive "
       "semidefinite; the sensor loop needs a (1 + K_F) < 2 (a: the sensor filter's gain per "
       "reading, 1 unfiltered)."},
      {"controller.impedance.K", "matrix", "400",
       "impedance: joint stiffness K (n x n) [N m/rad], SPD."},
      {"controller.impedance.D", "matrix", "40",
       "impedance: joint damping D (n x n) [N m s/rad], SPD."},
      {"controller.impedance.k_env", "number", "80",
       "impedance: assumed environment stiffness along Phi [N/m], > 0; the reference is pushed "
       "lambda_d / k_env into the surface. The default is the paper arm's normal stiffness "
       "(J K^-1 J^T)^-1 = 400 / |J|^2 at q = 0 (docs/baselines.md)."},

      {"force_sensor.bandwidth", "number", "100",
       "Simulated force sensor (reduced_state, adaptive_sensor): first-order low-pass cut-off "
       "[Hz], >= 0 (0: unfiltered)."},
      {"force_sensor.noise_std", "number", "0",
       "Force sensor white-noise standard deviation per reading [N], >= 0."},
      {"force_sensor.bias", "number", "0", "Force sensor constant bias [N]."},
      {"force_sensor.seed", "integer", "1", "Force sensor noise seed, >= 0 (deterministic runs)."},

      {"simulation.mode", "string", "continuous",
       "continuous (plant and controller states in one ODE, the paper) or sampled (controller "
       "at control_rate, torque held)."},
      {"simulation.duration", "number", "20", "Run length [s], > 0."},
      {"simulation.output_dt", "number", "0.001", "Output period [s], > 0."},
      {"simulation.control_rate", "number", "1000", "Sampled mode's controller rate [Hz], > 0."},
      {"simulation.integrator", "string", "rk4", "rk4 (fixed step) or dopri5 (adaptive)."},
      {"simulation.dt", "number", "1e-4",
       "rk4 step; dopri5 initial step [s], > 0 (see docs/paper-notes.md for the choice)."},
      {"simulation.abs_tol", "number", "1e-9", "dopri5 absolute tolerance, > 0."},
      {"simulation.rel_tol", "number", "1e-9", "dopri5 relative tolerance, > 0."},
      {"simulation.dt_min", "number", "1e-10",
       "dopri5 minimum step [s]: a smaller one ends the run with an error."},
      {"simulation.dt_max", "number", "0.001", "dopri5 maximum step [s]."},
      {"simulation.max_steps", "integer", "20000000",
       "dopri5 step budget (attempts): reaching it ends the run with an error."},
      {"simulation.project", "bool", "true",
       "Project (q, qd) onto Phi = 0, J qd = 0 after every integrator step."},
      {"simulation.baumgarte_alpha", "number", "0", "Baumgarte velocity gain [1/s], >= 0."},
      {"simulation.baumgarte_beta", "number", "0", "Baumgarte position gain [1/s], >= 0."},

      {"mujoco.model", "string", "",
       "mujoco: the MJCF (or URDF) file, relative to the scenario file; the tool and table geoms "
       "and one motor per controlled joint (docs/mujoco-plant.md)."},
      {"mujoco.joints", "list", "(every motor-driven joint)",
       "mujoco: the controlled joints, in the order of q (n names)."},
      {"mujoco.actuation", "string", "motors",
       "mujoco: motors (ctrl of the MJCF motors) or applied (qfrc_applied); the same tau."},
      {"mujoco.timestep", "number", "(the model's)",
       "mujoco: MuJoCo's step [s], > 0, dividing 1 / simulation.control_rate."},
      {"mujoco.integrator", "string", "(the model's)", "mujoco: euler, rk4 or implicit."},
      {"mujoco.solver_tolerance", "number", "(the model's)", "mujoco: solver tolerance, > 0."},
      {"mujoco.solver_iterations", "integer", "(the model's)", "mujoco: solver iterations, >= 1."},
      {"mujoco.tool_geom", "string", "tool", "mujoco: the tool geom."},
      {"mujoco.table_geom", "string", "table", "mujoco: the table geom (unilateral contact)."},
      {"mujoco.equality", "string", "\"\"",
       "mujoco: \"\" for the unilateral table contact, or the name of the connect equality that "
       "holds the tool on the plane (bilateral, models/two_link_bilateral.xml)."},
      {"mujoco.normal", "vector", "[0, 1, 0]",
       "mujoco, bilateral: unit world direction from the tool into the table (3)."},
      {"mujoco.table_shift", "vector", "[0, 0, 0]",
       "mujoco: moves the table geom (or the bilateral follower) in the world [m] (3)."},
      {"mujoco.solref", "vector", "(the model's)",
       "mujoco: contact (or equality) solref: [timeconst > 0, dampratio > 0] or [-stiffness, "
       "-damping]."},
      {"mujoco.solimp", "vector", "(the model's)",
       "mujoco: solimp [dmin, dmax, width, midpoint, power], 0 < dmin <= dmax < 1."},
      {"mujoco.friction", "vector", "(the model's)",
       "mujoco: contact friction [sliding, torsional, rolling] >= 0."},
      {"mujoco.condim", "integer", "(the model's)",
       "mujoco: contact dimension 1 (frictionless), 3, 4 or 6."},
      {"mujoco.check_reachable", "bool", "true",
       "mujoco: refuse a table the tool can never reach (checked when the scenario loads)."},
      {"mujoco.contact_loss_timeout", "number", "0.25",
       "mujoco: end the run after this long without tool-table contact [s], > 0 (.inf: never); "
       "shorter losses are events in summary.json."},
      {"mujoco.bilateral_tolerance", "number", "1e-6",
       "mujoco, bilateral: the largest accepted distance of the tool from the plane at reset [m]."},

      {"sensor.counts_per_turn", "integer", "0",
       "Sampled mode: encoder counts per revolution the controller reads q through, >= 0 (0: no "
       "quantisation)."},
      {"sensor.q_noise_std", "number", "0",
       "Sampled mode: white noise on the q reading [rad], >= 0."},
      {"sensor.qd_noise_std", "number", "0",
       "Sampled mode: white noise on the qd reading [rad/s], >= 0 (direct velocity)."},
      {"sensor.velocity", "string", "direct",
       "Sampled mode: qd reading, direct (true qd + noise) or difference (backward difference of "
       "the q readings)."},
      {"sensor.velocity_filter", "number", "0",
       "Sampled mode: time constant of a first-order low-pass on the qd reading [s], >= 0 (0: "
       "none)."},
      {"sensor.delay_samples", "integer", "0",
       "Sampled mode: pure delay of the readings [control samples], 0..16."},
      {"sensor.seed", "integer", "1", "Sampled mode: noise seed (same seed, same readings)."},

      {"report.t_transient", "number", "(half the duration)",
       "Metrics `*_after_transient` use t >= t0 + t_transient [s], in [0, duration)."},
      {"report.compare_with", "string", "",
       "Another scenario file (relative to this one) run alongside; its force and estimate are "
       "overlaid on this run's in fig_compare.png (results in OUT/compare/)."},

      {"disturbance.type", "string", "none",
       "Joint disturbance T_d (eq. 15): none, constant, sinusoidal or friction."},
      {"disturbance.amplitude", "vector", "[0, ...]",
       "constant: T_d; sinusoidal: amplitude (n) [N m]."},
      {"disturbance.omega", "number", "1", "sinusoidal: angular frequency [rad/s]."},
      {"disturbance.viscous", "vector", "[0, ...]", "friction: viscous coefficients (n) [N m s]."},
      {"disturbance.coulomb", "vector", "[0, ...]", "friction: Coulomb levels (n) [N m]."},
      {"disturbance.coulomb_velocity", "number", "0.001",
       "friction: tanh smoothing velocity [rad/s], > 0."},
  };
  return keys;
}

const KeySpec* findKey(const std::string& path) {
  for (const auto& k : scenarioKeys())
    if (path == k.path) return &k;
  return nullptr;
}

std::string scenarioReferenceMarkdown() {
  std::ostringstream out;
  out << "# Scenario file reference\n\n"
      << "Generated by `apfc keys` from the key table in src/scenario/keys.cpp; do not edit.\n"
      << "A scenario is a YAML map of sections. Unknown keys are errors. Matrices are given as a\n"
      << "scalar (s I), a list (diagonal) or a list of rows.\n\n"
      << "| key | type | default | meaning |\n|---|---|---|---|\n";
  for (const auto& k : scenarioKeys()) {
    out << "| `" << k.path << "` | " << k.type << " | " << (k.fallback[0] ? k.fallback : "—")
        << " | " << k.doc << " |\n";
  }
  return out.str();
}

}  // namespace apfc
