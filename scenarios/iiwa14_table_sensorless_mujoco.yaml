# The iiwa14 table task without a force sensor (scenarios/iiwa14_table_sensorless.yaml: 10 N, a
# 0.1 m circle in 4 s, gravity on, link parameters 20 % low) on MuJoCo's unilateral table
# (models/iiwa14_table.xml): lambda_1 is the contact force MuJoCo measures, lambda_hat is compared
# with it. Joint dynamics (issue 11, items 3 and 7; docs/mujoco-plant.md, docs/sensorless.md 11):
#  - MuJoCo's joints take damping 0.5 N m s and frictionloss (dry friction) 0.1 N m on joints 1-4,
#    0.02 N m on joints 5-7 from models/iiwa14_joint_friction.urdf (mujoco.joint_dynamics: urdf),
#    armature 0.01 / 0.002 kg m^2 from mujoco.armature.
#  - The controller's model has the same terms (robot.joint_dynamics, robot.armature: viscous and
#    tanh-smoothed Coulomb friction and armature per joint, 21 parameters after the 70 links').
#    Without them the unmodelled damping costs 5.5 N of force error.
#  - theta_hat0: every link parameter 0.8 times its URDF value, the joint terms at their URDF
#    values (with them 20 % low as well: 0.80 N on MuJoCo, 0.70 N on the analytic plant).
#  - Law: model multiplier, natural composite adaptation on the links' pseudo-inertias (full
#    parameters, no inertia floor). K_v, P and eps_min are the values controller.tuning: auto
#    designed for this task without joint dynamics, written in; gamma 2, k_e 10, lambda_f 10.
#  - mujoco.solref: contact time constant 5 ms (the MJCF's 20 ms is MuJoCo's default, a soft
#    table: with it the second-half error is 0.98 N instead of 0.47 N, the rigid-constraint model
#    of the estimate no longer holding; 5 ms is 50 MuJoCo steps).
# Measured (tests/mujoco/joint_dynamics_task.cpp): second-half max |lambda_mj - lambda_d| 0.47 N;
# the same file on the analytic plant 0.45 N; with frictionloss 0 (and fc ~ 0 in the model) 0.42 N.
name: iiwa14_table_sensorless_mujoco
description: "iiwa14 without a force sensor on MuJoCo's table, joint friction and armature, 1 kHz"
plant: mujoco
mujoco:
  model: ../models/iiwa14_table.xml
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25
  solref: [0.005, 1.0]
  joint_dynamics: urdf            # damping and frictionloss from robot.urdf's <dynamics>
  armature: [0.01, 0.01, 0.01, 0.01, 0.002, 0.002, 0.002]
robot:
  type: urdf
  urdf: ../models/iiwa14_joint_friction.urdf
  base: base
  tip: iiwa_link_ee
  tip_offset: [0.0, 0.0, 0.05]    # tool point 5 cm beyond the flange
  gravity: [0.0, 0.0, -9.81]
  parameterization: full
  joint_dynamics: true
  armature: [0.01, 0.01, 0.01, 0.01, 0.002, 0.002, 0.002]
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
  estimator: model_multiplier
  adaptation: natural_composite
  K_v: [67.98, 80.51, 18.23, 18.61, 0.4886, 0.3861, 0.02293]
  P: 21.81
  eps_min: 1.749
  K_f: 1
  Gamma3: 10
  k_eps: 1.0
  eps0: 100.0
  rho_f: 1.0
  natural: {gamma: 2}
  composite: {gain: 10, filter_bandwidth: 10}
  # per link m, m c (3), I (xx xy xz yy yz zz), 0.8 x the URDF's; then fv, fc, ia per joint
  theta_hat0: [
      4.608, 0, -0.13824, 0.55296,   # link 1: m, m c
      0.0969024, 0, 0, 0.0929952, 0.0165888, 0.0139872,
      5.08, 0.001524, 0.29972, 0.21336,   # link 2: m, m c
      0.0510446, -8.9916e-05, -6.4008e-05, 0.0332815772, -0.01258824, 0.0264839372,
      2.8, 0, 0.084, 0.364,   # link 3: m, m c
      0.06984, 0, 0, 0.06636, -0.01092, 0.0086,
      2.8, 0, 0.1876, 0.0952,   # link 4: m, m c
      0.029406, 0, 0, 0.0163568, -0.0063784, 0.0173692,
      2.8, 0.00028, 0.0588, 0.2128,   # link 5: m, m c
      0.0254076, -5.88e-06, -2.128e-05, 0.023132828, -0.0044688, 0.004826828,
      1.44, 0, 0.000864, 0.000576,   # link 6: m, m c
      0.0039207488, 0, 0, 0.0037602304, -3.456e-07, 0.0028805184,
      0.96, 0, 0, 0.0192,   # link 7: m, m c
      0.001184, 0, 0, 0.001184, 0, 0.0008,
      0.5, 0.1, 0.01,   # joint 1
      0.5, 0.1, 0.01,   # joint 2
      0.5, 0.1, 0.01,   # joint 3
      0.5, 0.1, 0.01,   # joint 4
      0.5, 0.02, 0.002,   # joint 5
      0.5, 0.02, 0.002,   # joint 6
      0.5, 0.02, 0.002   # joint 7
    ]
simulation:
  mode: sampled
  control_rate: 1000
  duration: 8.0
  output_dt: 0.001
