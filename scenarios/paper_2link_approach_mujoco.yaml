# The whole contact task on MuJoCo's two-link (issue 12, docs/contact-tasks.md): from free space,
# identify an unknown 0.5 kg payload in free motion, approach the table, detect the contact without
# a force sensor, ramp to 6 N, press 8 s along the path, release and retract. The controller's
# model is the bare arm (base parameters); only MuJoCo carries the payload. Encoders of 2^20
# counts per turn, the velocity from the counts through a 2 ms filter.
name: paper_2link_approach_mujoco
description: "Approach, detect, press, release and retract with an unknown payload, on MuJoCo"
plant: mujoco
mujoco:
  model: ../models/two_link.xml   # table face y = 0 on the +y side
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25      # inside ramp and press only
robot:
  type: two_link
  masses: [1.0, 1.0]
  lengths: [1.0, 1.0]
  com: [0.5, 0.5]
  inertias: rod
  gravity: 0.0
  parameterization: base          # the payload is absorbed by the five base parameters
payload:
  mass: 0.5                       # known to MuJoCo only (theta moves by 38 %)
  com: [0.0, 0.0, 0.0]
  inertia: [1.0e-4, 1.0e-4, 1.0e-4]
constraint:
  type: worktable
  y0: 0.0
trajectory:                       # the pressing path: q1 = 0.1 + 0.3 (1 - cos(pi t / 2)), at rest at its start
  independent: [1]
  laws:
    - {amplitude: -0.3, omega: 1.5707963267948966, phase: 1.5707963267948966, offset: 0.4}
  q_guess: [0.0, -0.5]
force:
  lambda_d: [6.0]
initial:
  q: [0.1, -0.5]                  # the path's start on the table (the run starts at task.q_start)
  complete: true
sensor:
  counts_per_turn: 1048576
  velocity: difference
  velocity_filter: 0.002
controller:                       # the constrained law: as scenarios/paper_2link_sensorless_mujoco.yaml
  type: paper
  K_v: [30, 30]
  P: [3, 3]
  K_f: 1
  Gamma1: 10
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 0.1
  rho_f: 1.0
  rho_lambda: 0.0
  eta: 0.0
  theta_hat0: [1.3333333333333333, 0.5, 0.3333333333333333, 1.5, 0.5]   # the bare arm
  estimator: model_multiplier
  adaptation: composite
  composite: {gain: 1000, filter_bandwidth: 10}
  model_multiplier: {torque: current}
task:
  normal: [0.0, 1.0]              # from the tool into the table
  q_start: [-0.6, 0.9]            # tool 0.16 m below the table, at rest
  path_start_time: 0.0            # the path starts at rest already
  observer_gain: 100.0
  free: {K_v: [20, 20], Lambda: 10, Gamma_scale: 0.02}   # Gamma = 0.2 I
  excitation: {amplitude: 0.35, period: 4.0, cycles: 3, clearance: 0.1}
  approach: {accel_time: 0.2}
  retract: {accel_time: 0.02, stop_time: 0.3}
  # two samples above the threshold for a contact: with one, the retract's 0.02 s acceleration
  # right after the release crossed it for a single sample (0.894 against 0.879 N at 24.927 s, a
  # false detection); two cost 1 ms of latency (4.9 ms against 3.9 ms, goal 5 ms)
  detector: {on_samples: 2}
phases:
  - {kind: excite, name: excite}
  - {kind: move, name: move_to_hover, height: 0.05, duration: 2.0, calibrate: true, settle: 0.2}
  - {kind: hold, name: hold_calibrate, duration: 1.0, calibrate: true}
  - {kind: approach, name: approach, speed: 0.05, duration: 6.0}
  - {kind: ramp, name: ramp, lambda_d: 6.0, duration: 0.5}
  - {kind: press, name: press, duration: 8.0}
  - {kind: release, name: release, lambda_d: 1.8, duration: 0.3}
  - {kind: retract, name: retract, speed: 0.1, distance: 0.05}
  - {kind: hold, name: hold, duration: 0.5}
simulation:
  mode: sampled
  control_rate: 1000
  duration: 30.0
  output_dt: 0.001
