# scenarios/iiwa14_table.yaml (the iiwa presses 10 N on a table while tracing a 0.1 m circle in
# 4 s, gravity on, every base parameter 20% low, the paper's law) on MuJoCo 2.2.2: the arm of
# models/iiwa14_table.xml (the URDF's numbers, plus its joint damping 0.5 N m s that the
# controller's model does not have), a compliant unilateral frictionless table whose top carries
# the tool centre on z = 0.30 m, the controller at 1 kHz on the joint readings, MuJoCo at 0.1 ms.
# lambda_1 is MuJoCo's normal contact force between the tool and the table.
name: iiwa14_table_mujoco
description: "iiwa14 pressing 10 N while tracing a circle, on MuJoCo's compliant table, 1 kHz"
plant: mujoco
mujoco:
  model: ../models/iiwa14_table.xml
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25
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
  mode: sampled
  control_rate: 1000
  duration: 8.0
  output_dt: 0.001
