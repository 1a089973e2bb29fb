# scenarios/paper_2link_sensorless.yaml (the model-based multiplier estimate and the composite
# law, docs/sensorless.md) on MuJoCo's compliant unilateral table: the estimate lambda_hat is
# compared with the contact force MuJoCo measures, not with a multiplier of apfc's own model.
# Everything else as scenarios/paper_2link_mujoco.yaml.
name: paper_2link_sensorless_mujoco
description: "Sensorless law (model multiplier, composite adaptation) on MuJoCo's compliant table"
plant: mujoco
mujoco:
  model: ../models/two_link.xml   # table on the +y side: lambda_d = +6 presses into it
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25      # a longer loss ends the run; shorter ones are events
robot:
  type: two_link
  masses: [1.0, 1.0]
  lengths: [1.0, 1.0]
  com: [0.5, 0.5]
  inertias: rod
  gravity: 0.0
  parameterization: masses
constraint:
  type: worktable
  y0: 0.0                         # the tool centre on the table face y = 0 (radius 0.01 m)
trajectory:
  independent: [1]
  laws:
    - {amplitude: 1.0, omega: 1.0}
  q_guess: [0.0, -0.5]
force:
  lambda_d: [6.0]
initial:
  q: [0.1, -0.5]
  qd: [0.0, 0.0]
  complete: true                  # starts on the table face, in contact
controller:
  type: paper
  K_v: [30, 30]
  P: [3, 3]
  K_f: 1
  Gamma1: 10
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 0.1                    # as scenarios/paper_2link_sensorless.yaml
  rho_f: 1.0
  rho_lambda: 0.0
  eta: 0.0
  theta_hat0: [0.5, 0.5]
  taylor: {p: 2, T: 0.4, continuity: false}   # unused by the model multiplier
  estimator: model_multiplier
  adaptation: composite
  composite: {gain: 1000, filter_bandwidth: 10}
  model_multiplier: {torque: current}   # this sample's torque (eq. 30 solved with it in closed form)
simulation:
  mode: sampled
  control_rate: 1000
  duration: 20.0
  output_dt: 0.001
report:
  compare_with: paper_2link_mujoco.yaml   # the paper's law on the same MuJoCo table
