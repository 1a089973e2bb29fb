# The paper's section V scenario (same plant, gains, theta_hat(0) = [0.5, 0.5], lambda_d = 6 N),
# controlled without a force sensor by an observable multiplier estimate and a composite
# adaptive law instead of the Taylor law (docs/sensorless.md, docs/force-observability.md).
# The one change to the paper's gains is eps_min = 0.1: with eps -> 0 the robust term switches
# and its normal component moves the force by ~0.7 N (docs/sensorless.md, section 6).
name: paper_2link_sensorless
description: "Paper scenario with the model-based multiplier estimate and composite adaptation"
robot:
  type: two_link
  masses: [1.0, 1.0]        # m1, m2 [kg]
  lengths: [1.0, 1.0]       # l1, l2 [m]
  com: [0.5, 0.5]           # lc1, lc2 [m]
  inertias: rod             # I_i = m_i l_i^2 / 12: dynamics linear in theta = [m1, m2]
  gravity: 0.0              # out of gravity (horizontal table)
  parameterization: masses
constraint:
  type: worktable
  y0: 0.0                   # eq. 61: l1 sin q1 + l2 sin(q1 + q2) = 0
trajectory:
  independent: [1]          # q1 is independent, q2 follows from eq. 61
  laws:
    - {amplitude: 1.0, omega: 1.0}   # q1d = sin t
  q_guess: [0.0, -0.5]      # seeds the elbow branch q2 = -2 q1
force:
  lambda_d: [6.0]           # eq. 62 (F_sd = [0, 6] is the same set-point)
initial:
  q: [0.1, -0.5]            # q1(0) = 0.1 rad; q2(0) completed from eq. 61 (elbow branch)
  qd: [0.0, 0.0]            # qd1(0) = 0; qd2(0) completed from J qd = 0
  complete: true
controller:
  type: paper
  K_v: [30, 30]             # eq. 64
  P: [3, 3]
  K_f: 1
  Gamma1: 10
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 0.1             # the one departure from the paper's gains (see the header)
  rho_f: 1.0
  rho_lambda: 0.0
  eta: 0.0
  theta_hat0: [0.5, 0.5]
  taylor: {p: 2, T: 0.4, continuity: false}   # unused by the model multiplier
  estimator: model_multiplier
  adaptation: composite
  composite: {gain: 1000, filter_bandwidth: 10}
simulation:
  mode: continuous
  duration: 20.0
  output_dt: 0.001
  integrator: rk4
  dt: 1.0e-4
  project: true
report:
  compare_with: paper_2link.yaml   # the paper's law on the same scenario, in fig_compare.png
