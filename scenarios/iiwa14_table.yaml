# KUKA LBR iiwa 14 (models/iiwa14.urdf) with gravity: its tool point presses 10 N on a horizontal
# table while tracing a circle of radius 0.1 m on it in 4 s; the controller starts with every
# (base) inertial parameter 20% low. The plane's normal points down, into the table, so that
# lambda > 0 is the tool pressing on it (f = J^T lambda is the force on the environment, eq. 19).
name: iiwa14_table
description: "iiwa14 pressing 10 N on a table while tracing a 0.1 m-radius circle in 4 s"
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
  Gamma1: 10
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 1.0          # the wrist's 1 kHz loop needs rho^2 Ts / (eps^2 M_77) < 2: eps >= 0.7
  rho_f: 1.0
  theta_hat0_scale: 0.8
  taylor: {p: 2, T: 0.4}
simulation:
  mode: continuous
  duration: 8.0
  output_dt: 0.001
  integrator: rk4
  dt: 1.0e-4
