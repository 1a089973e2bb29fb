# The paper's section V example: a two-link arm on a frictionless horizontal worktable.
# Values the paper leaves open (p, theta_hat(0), rho_f, rho_lambda, eta, duration, integrator)
# are fixed here as the core issue prescribes; see docs/paper-notes.md.
name: paper_2link
description: "Two-link arm on a horizontal worktable, paper section V, Figs. 3-8"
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
  eps_min: 0.0
  rho_f: 1.0
  rho_lambda: 0.0
  eta: 0.0
  theta_hat0: [0.5, 0.5]
  taylor: {p: 2, T: 0.4, continuity: false}
simulation:
  mode: continuous
  duration: 20.0
  output_dt: 0.001
  integrator: rk4
  dt: 1.0e-4
  project: true
