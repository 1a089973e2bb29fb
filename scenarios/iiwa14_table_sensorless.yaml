# scenarios/iiwa14_table.yaml (iiwa14, gravity, 10 N on a table, 0.1 m circle in 4 s, every
# parameter 20% low) controlled without a force sensor: the model multiplier as lambda_hat and the
# natural composite law (docs/sensorless.md, section 9), with no gain named: controller.tuning:
# auto designs K_v, P, eps_min, Gamma1 and the composite gain and filter from the model
# (docs/tuning.md; `apfc tune` prints them). The hand-tuned file it replaces is
# iiwa14_table_sensorless_hand.yaml.
#  - Full parameters (10 per link) and the natural (log-det) law: every link's pseudo-inertia,
#    and with them M(theta_hat), stay positive definite at any step, so no inertia floor.
#  - The wrist: M_77 = 0.001 kg m^2, so the 1 kHz loop holds at most T_s k / M_77 < 2 on it. The
#    design's K_v = omega_v M_hat(q0) (omega_v = 60 rad/s) gives the wrist K_v,77 = 0.048, and
#    eps_min = rho / sqrt(kappa) leaves the robust term's damping rho^2 / eps^2 the rest of the
#    budget: (1 + delta) T_s lambda_max(M_hat^-1 (K_v + rho^2/eps^2 I)) <= 1 along the path
#    (reported 0.92, worst on joint 7). A uniform K_v = 30 breaks it there (46.8 of the limit 2,
#    sampled at 1 kHz, joint 7), and so does eps_min = 0.1 (153).
#  - Sampled at 1 kHz, the rate the gains are designed for (issue 11, item 5) and the MuJoCo
#    file's: second-half max |lambda - lambda_d| 0.43 N, floor 0.086 N, so floor + 0.05 lambda_d =
#    0.586 N is met (tests/arm/sampled_prediction.cpp). The same file in continuous mode (rk4,
#    1e-4 s; the composite filter then needs no discretisation) reaches 0.64 N.
name: iiwa14_table_sensorless
description: "iiwa14 on the table without a force sensor: model multiplier and natural composite adaptation, designed gains"
robot:
  type: urdf
  urdf: ../models/iiwa14.urdf
  base: base
  tip: iiwa_link_ee
  tip_offset: [0.0, 0.0, 0.05]    # tool point 5 cm beyond the flange
  gravity: [0.0, 0.0, -9.81]
  parameterization: full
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
  type: paper_model_multiplier
  adaptation: natural_composite
  theta_hat0_scale: 0.8
simulation:
  mode: sampled
  control_rate: 1000
  duration: 8.0
  output_dt: 0.001
