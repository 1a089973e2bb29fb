# The iiwa14 table task without a force sensor (scenarios/iiwa14_table_sensorless.yaml: 10 N, a
# 0.1 m circle in 4 s, gravity on) on MuJoCo's unilateral table (models/iiwa14_table.xml):
# lambda_1 is the contact force MuJoCo measures, lambda_hat is compared with it. No gain named.
# Joint dynamics (issue 11, items 3 and 7; docs/mujoco-plant.md, docs/sensorless.md 11):
#  - MuJoCo's joints take damping 0.5 N m s and frictionloss (dry friction) 0.1 N m on joints 1-4,
#    0.02 N m on joints 5-7 from models/iiwa14_joint_friction.urdf (mujoco.joint_dynamics: urdf),
#    armature 0.01 / 0.002 kg m^2 from mujoco.armature.
#  - The controller's model has the same terms (robot.joint_dynamics, robot.armature: viscous and
#    tanh-smoothed Coulomb friction and armature per joint, 21 parameters after the 70 links').
#    Without them the unmodelled damping costs 5.5 N of force error.
#  - theta_hat0_scale 0.8: every parameter 20 % low, the 21 joint terms included.
#  - Law: model multiplier, natural composite adaptation on the links' pseudo-inertias (full
#    parameters, no inertia floor). controller.tuning: auto designs K_v = omega_v M_hat(q0)
#    (armature included), P, eps_min, Gamma1 (natural.gamma) and the composite gain and filter;
#    each joint term's scale is 6 times its start (docs/tuning.md; `apfc tune` prints them).
#  - mujoco.solref: contact time constant 2 ms (20 MuJoCo steps). The estimate assumes the rigid
#    constraint (no normal acceleration); a softer table breaks it in proportion. Second-half max
#    error by time constant: 1 / 2 / 3 / 4 / 5 ms: 0.44 / 0.43 / 0.42 / 0.54 / 0.71 N (the MJCF's
#    20 ms, MuJoCo's default, is softer still), so 5 ms cost 0.28 N against 2 ms.
# Measured (tests/mujoco/joint_dynamics_task.cpp): second-half max |lambda_mj - lambda_d| 0.43 N;
# the same file on the analytic plant 0.44 N; floor 0.10 N, so floor + 0.05 lambda_d = 0.60 N: met
# on both plants. MuJoCo's dry friction costs 0.04 N (0.39 N with frictionloss 0). The hand gains
# this file named before reached 0.47 N with the joint terms at their URDF values, 1.60 N with them
# 20 % low as well (both with the 5 ms table).
# composite.metric: plain (a structural choice, not a gain). The designed default, the composite
# term normalised per direction (docs/tuning.md), gives 0.91 N here against 0.49 N for the same
# file on the analytic plant, a steady offset (mean -0.49 N): its cutoff 1e-3 speeds the weakly
# observable directions (the tool-axis weight acts like lambda) and the engine's plant-model
# mismatch goes into them. Not the contact's compliance (1 ms table 0.95 N, 5 ms 1.01 N); dry
# friction 0.13 N of it (0.78 N without); cutoff 1e-2 0.43 N (docs/sensorless.md, section 11).
# The plain term gives 0.43 N (analytic 0.44 N).
name: iiwa14_table_sensorless_mujoco
description: "iiwa14 without a force sensor on MuJoCo's table, joint friction and armature, 1 kHz"
plant: mujoco
mujoco:
  model: ../models/iiwa14_table.xml
  timestep: 1.0e-4
  integrator: euler
  contact_loss_timeout: 0.25
  solref: [0.002, 1.0]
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
  type: paper_model_multiplier
  adaptation: natural_composite
  theta_hat0_scale: 0.8
  composite:
    metric: plain
simulation:
  mode: sampled
  control_rate: 1000
  duration: 8.0
  output_dt: 0.001
