# The whole contact task on MuJoCo's iiwa14 (issue 12, docs/contact-tasks.md): the arm starts at
# rest 5 cm above the table, rises to 15 cm, identifies in free motion (a Fourier excitation),
# comes back to 5 cm above the circle's start while the detector calibrates, approaches at 3 cm/s,
# detects the contact without a force sensor, ramps to 10 N, presses 9 s along the circle (from
# rest over its first second), releases and retracts. A 2 kg payload 2 cm beyond the tool point is
# known to MuJoCo only. The law in contact is scenarios/iiwa14_table_sensorless_mujoco.yaml's with
# the momentum observer as its force estimate, started from the arm's nominal parameters and held
# in contact. Encoders of 2^20 counts per turn, the velocity from the counts through a 2 ms filter.
# theta_hat is identified by least squares over the excitation and held from then on. The joints
# have the any-arm issue's damping, Coulomb friction and armature, in MuJoCo and in the model.
name: iiwa14_approach_press_mujoco
description: "iiwa14: identify, approach, detect, press 10 N along the circle, release, retract; unknown 2 kg payload"
plant: mujoco
mujoco:
  model: ../models/iiwa14_table.xml
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25      # inside ramp and press only
  joint_dynamics: urdf            # MuJoCo's damping and frictionloss from robot.urdf
  armature: [0.01, 0.01, 0.01, 0.01, 0.002, 0.002, 0.002]
robot:
  type: urdf
  urdf: ../models/iiwa14_joint_friction.urdf   # damping 0.5 N m s, Coulomb 0.1 / 0.02 N m
  base: base
  tip: iiwa_link_ee
  tip_offset: [0.0, 0.0, 0.05]    # tool point 5 cm beyond the flange
  gravity: [0.0, 0.0, -9.81]
  parameterization: base
  joint_dynamics: true            # the controller's model: fv, fc, ia per joint appended to theta
  armature: [0.01, 0.01, 0.01, 0.01, 0.002, 0.002, 0.002]   # kg m^2, the any-arm issue's
payload:
  mass: 2.0                       # known to MuJoCo only
  com: [0.0, 0.0, 0.02]           # 2 cm beyond the tool point, tool frame
  inertia: [2.0e-3, 2.0e-3, 1.0e-3]
constraint:
  type: plane
  normal: [0.0, 0.0, -1.0]        # Phi = -z + 0.30: the table top at z = 0.30 m
  offset: -0.30
trajectory:
  type: task
  path: circle
  center: [0.45, 0.0, 0.30]       # the circle starts at (0.55, 0, 0.30)
  u: [1.0, 0.0, 0.0]
  v: [0.0, 1.0, 0.0]
  radius: 0.1
  period: 4.0
  posture: [0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0]
force:
  lambda_d: [10.0]
initial:
  q: [0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0]   # IK seed of the path (the run starts at task.start_height)
  from_reference: true
controller:
  type: paper
  K_v: [40, 40, 20, 20, 4, 3, 0.2]  # scaled to the joints' inertias (M_77 = 0.001 kg m^2): a
                                    # uniform 30 makes the wrist loop unstable at 1 kHz
  P: 3
  K_f: 0.1             # lambda - lambda_d = (e_law + K_f e_obs) / (1 + K_f), e_obs (the observer's
                       # model error) the larger: press max error 0.80 N at K_f = 1, 0.33 N at
                       # 0.3, 0.26 N at 0.1 (docs/contact-tasks.md)
  Gamma1: [895.1, 8.611e+05, 0.09467, 0.6447, 2e+06, 2e+06, 1.262e+04, 0.6384, 2e+06, 1.594e+04,
           5083, 2e+06, 2e+06, 2.172e+04, 3211, 2e+06, 0.5677, 5.668, 2e+06, 2e+06, 4.916e+04,
           5.586, 2e+06, 590, 5.491e+04, 2e+06, 2e+06, 1.06e+05, 2.712e+04, 2e+06, 209, 1.73e+04,
           2e+06, 2e+06, 2e+06, 1.102e+04, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06,
           2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06,
           2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06]   # 43 base, then
           # fv, fc, ia of each joint (identified by the least squares, held in contact)
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 1.0          # the wrist's 1 kHz loop needs rho^2 Ts / (eps^2 M_77) < 2: eps >= 0.7
  rho_f: 1.0
  theta_hat0_scale: 1.0     # the bare arm's nominal parameters: the payload is the unknown
  taylor: {p: 2, T: 0.4}   # unused by the model multiplier
  estimator: momentum_observer   # the residual at the theta_hat of free space: the model multiplier
                                 # reads 7.2 N for MuJoCo's 13.6 N (press max error 5.0 N, 1.7 N here)
  adaptation: composite
  composite: {gain: 10, filter_bandwidth: 10}
  inertia_floor: 2.0e-4
sensor:
  counts_per_turn: 1048576
  velocity: difference
  velocity_filter: 0.002
task:
  normal: [0.0, 0.0, -1.0]        # from the tool into the table
  start_height: 0.05              # at rest 5 cm above the circle's start
  path_start_time: 1.0            # the circle from rest over its first second
  observer_gain: 100.0
  adapt_in_contact: false         # theta_hat held from the switch on: adapting in contact moved it
                                  # along the unobservable weight (press max error 9.6 N, 5.1 N held)
  free: {Lambda: 10, Gamma_scale: 0.1}   # K_v: controller.K_v
  identification: {method: least_squares, adapt_after: false}   # theta_hat error 5.4 % -> 2.7 %
  excitation: {amplitude: 0.3, period: 4.0, cycles: 3, clearance: 0.06}
  approach: {accel_time: 0.2}
  retract: {accel_time: 0.2, stop_time: 0.3}   # 0.02 s: the arm rings, 5 false detections
phases:
  - {kind: move, name: move_up, height: 0.15, duration: 2.0}
  - {kind: excite, name: excite}
  - {kind: move, name: move_to_hover, height: 0.05, duration: 2.0, calibrate: true, settle: 0.2}
  - {kind: hold, name: hold_calibrate, duration: 1.0, calibrate: true}
  - {kind: approach, name: approach, speed: 0.03, duration: 6.0}   # 0.05 m/s: impact 31 N
  - {kind: ramp, name: ramp, lambda_d: 10.0, duration: 0.5}
  - {kind: press, name: press, duration: 9.0}
  - {kind: release, name: release, lambda_d: 3.0, duration: 0.3}
  - {kind: retract, name: retract, speed: 0.1, distance: 0.05}
  - {kind: hold, name: hold, duration: 0.5}
simulation:
  mode: sampled
  control_rate: 1000
  duration: 36.0
  output_dt: 0.001
