# A planar 3-link arm (models/planar3.urdf, out of gravity) on a worktable: redundant, n - r = 2.
# The tool slides back and forth along the table (y = 0.5 m) while the null-space posture
# resolves the redundancy; it presses 6 N on the table. The plane's normal (+y) points into the
# table, which lies beyond y = 0.5 m, so lambda > 0 is the tool pressing on it.
name: planar3_table
description: "Planar 3R arm on a worktable, tool sliding 0.6 m back and forth, 6 N"
robot:
  type: urdf
  urdf: ../models/planar3.urdf
  gravity: [0.0, 0.0, -9.81]      # the arm moves in the horizontal x-y plane: out of gravity
  parameterization: base
constraint:
  type: plane
  normal: [0.0, 1.0, 0.0]         # Phi = y - 0.5 (the table edge the tool presses up against)
  offset: 0.5
trajectory:
  type: task
  path: line
  center: [1.2, 0.5, 0.0]
  end: [1.8, 0.5, 0.0]
  period: 4.0
  posture: [0.3, 0.6, 0.6]
force:
  lambda_d: [6.0]
initial:
  q: [0.3, 0.6, 0.6]
  from_reference: true
controller:
  type: paper
  K_v: 30
  P: 3
  K_f: 1
  Gamma1: 10
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  eps_min: 0.0        # the default before controller.tuning: auto (results unchanged)
  rho_f: 1.0
  theta_hat0_scale: 0.8
  taylor: {p: 2, T: 0.4}
simulation:
  mode: continuous
  duration: 8.0
  output_dt: 0.001
  integrator: rk4
  dt: 1.0e-4
