# The paper's section V example (scenarios/paper_2link.yaml: same arm, gains, trajectory,
# theta_hat(0) = [0.5, 0.5], lambda_d = 6 N, the paper's Taylor estimator and gradient law) on
# MuJoCo 2.2.2 instead of apfc's rigid bilateral plant: a compliant, unilateral, frictionless table
# (models/two_link.xml, soft contact solref [0.02, 1]), the controller sampled at 1 kHz on the
# joint readings, MuJoCo stepping at 0.1 ms with the torque held. lambda_1 in the outputs is the
# normal contact force MuJoCo measures between the tool and the table (docs/mujoco-plant.md).
name: paper_2link_mujoco
description: "Paper section V on MuJoCo's compliant unilateral table, paper's law, 1 kHz"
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
  eps_min: 0.0
  rho_f: 1.0
  rho_lambda: 0.0
  eta: 0.0
  theta_hat0: [0.5, 0.5]
  taylor: {p: 2, T: 0.4, continuity: false}
simulation:
  mode: sampled
  control_rate: 1000
  duration: 20.0
  output_dt: 0.001
report:
  compare_with: paper_2link_sensorless_mujoco.yaml
