# The hand-tuned configuration that scenarios/iiwa14_table_sensorless.yaml shipped before its gains
# were designed from the model (docs/tuning.md), kept for the tests that pin it
# (tests/estimation/iiwa_sensorless.cpp, tests/arm/natural_adaptation_law.cpp).
# scenarios/iiwa14_table.yaml (iiwa14, gravity, 10 N on a table, 0.1 m circle in 4 s, every base
# parameter 20% low) controlled without a force sensor: the model multiplier as lambda_hat and the
# composite adaptive law (docs/sensorless.md, section 9). Changes to iiwa14_table.yaml:
#  - Gamma1 diagonal, Gamma1_i = 2 / max(|theta_hat0_i|, 1e-3)^2: each parameter adapts at a rate
#    proportional to its own size (the base parameters span 1e-3 .. 6 in their units); with the
#    uniform Gamma1 = 10 the gradient law pushes M(theta_hat) indefinite at t = 1.0 s.
#  - inertia_floor 2e-4 kg m^2 (the plant's smallest inertia eigenvalue is 9.8e-4 here): the
#    adaptation is projected so that M(theta_hat) stays positive definite.
#  - composite.gain 10: k_e max eig(Gamma1^-1 Y_f^T Y_f) h stays below 2 at 1 kHz.
name: iiwa14_table_sensorless_hand
description: "iiwa14 on the table without a force sensor: model multiplier and composite adaptation, hand-tuned gains"
robot:
  type: urdf
  urdf: ../models/iiwa14.urdf
  base: base
  tip: iiwa_link_ee
  tip_offset: [0.0, 0.0, 0.05]    # tool point 5 cm beyond the flange
  gravity: [0.0, 0.0, -9.81]
  parameterization: base
constraint:
  type: plane
  normal: [0.0, 0.0, -1.0]        # Phi = -z + 0.30: the table top at z = 0.30 m
  offset: -0.30
trajectory:
  type: task
  path: circle
  center: [0.55, 0.0, 0.30]
  u: [1.0, 0.0, 0.0]
  v: [0.0, 1.0, 0.0]
  radius: 0.1
  period: 4.0
  posture: [0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0]
force:
  lambda_d: [10.0]
initial:
  q: [0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0]   # IK seed; the arm starts at rest at q_d(0)
  from_reference: true
controller:
  type: paper
  K_v: [40, 40, 20, 20, 4, 3, 0.2]  # scaled to the joints' inertias (M_77 = 0.001 kg m^2): a
                                    # uniform 30 makes the wrist loop unstable at 1 kHz
  P: 3
  K_f: 1
  Gamma1: [895.1, 8.611e+05, 0.09467, 0.6447, 2e+06, 2e+06, 1.262e+04, 0.6384, 2e+06, 1.594e+04,
           5083, 2e+06, 2e+06, 2.172e+04, 3211, 2e+06, 0.5677, 5.668, 2e+06, 2e+06, 4.916e+04,
           5.586, 2e+06, 590, 5.491e+04, 2e+06, 2e+06, 1.06e+05, 2.712e+04, 2e+06, 209, 1.73e+04,
           2e+06, 2e+06, 2e+06, 1.102e+04, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06]
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 1.0          # the wrist's 1 kHz loop needs rho^2 Ts / (eps^2 M_77) < 2: eps >= 0.7
  rho_f: 1.0
  theta_hat0_scale: 0.8
  taylor: {p: 2, T: 0.4}   # unused by the model multiplier
  estimator: model_multiplier
  adaptation: composite
  composite: {gain: 10, filter_bandwidth: 10}
  inertia_floor: 2.0e-4
simulation:
  mode: continuous
  duration: 8.0
  output_dt: 0.001
  integrator: rk4
  dt: 1.0e-4
