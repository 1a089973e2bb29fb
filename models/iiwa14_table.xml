<!-- KUKA LBR iiwa 14 with a tool sphere 5 cm beyond its flange pressing on a table, for
     apfc::MujocoPlant (docs/mujoco-plant.md).

     Source of every kinematic and inertial number: models/iiwa14.urdf (itself Drake's
     iiwa14_no_collision.urdf, BSD-3-Clause), written here by hand in MJCF with the same digits:
     each URDF joint origin (xyz, rpy) is the child body's pos and euler (eulerseq="XYZ": URDF's
     roll-pitch-yaw about the fixed axes), each URDF <inertial> (origin rpy 0, diagonal tensor) an
     <inertial> with pos, mass and diaginertia, the joint limits are the range and
     <dynamics damping> the joint damping. Armature 0 and frictionloss 0: a scenario replaces the
     joints' damping and frictionloss by the URDF's <dynamics damping friction> with
     mujoco.joint_dynamics: urdf, and the armature with mujoco.armature (docs/joint-dynamics.md;
     scenarios/iiwa14_table_sensorless_mujoco.yaml). The fixed joint iiwa_joint_ee is the site
     "flange" on link 7. tests/mujoco/iiwa.cpp checks this file against MuJoCo's own import of the
     URDF (mass matrix, bias forces and body poses at 100 random states).

     Added for the plant, to match scenarios/iiwa14_table.yaml (tool point 5 cm beyond the flange,
     table plane z = 0.30 m, circle centre (0.55, 0, 0.30) m): the tool sphere "tool" (radius
     0.01 m, no mass: inertiafromgeom="false") centred at that tool point, the table box "table"
     with its top face at z = 0.29 m so that the tool centre sits on z = 0.30 m in contact, one
     motor per joint (gear 1, no control or force limits: ctrl is the joint torque; the URDF's
     effort limits are not applied), gravity on. At the keyframe "touch" (found with MuJoCo from
     this file: q2, q4 by Newton, q6 = pi - q2 + q4 so the flange points straight down) the tool
     centre is at (0.55, 0, 0.30) m, the contact just closing. Only the tool and the table collide:
     one frictionless contact pair. -->
<mujoco model="iiwa14_table">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="false"/>
  <option timestep="1e-4" gravity="0 0 -9.81" integrator="Euler" solver="Newton" tolerance="1e-10"
          iterations="50" cone="pyramidal"/>
  <size njmax="60" nconmax="10"/>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0.5" armature="0" frictionloss="0" limited="true"/>
    <geom contype="0" conaffinity="0" rgba="0.85 0.55 0.2 1"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <!-- top face z = 0.29 = 0.30 - r: the tool centre on the plane z = 0.30 of the scenario -->
    <geom name="table" type="box" pos="0.55 0 0.24" size="0.3 0.3 0.05" rgba="0.6 0.45 0.3 1"/>
    <body name="iiwa_link_0" pos="0 0 0">
      <inertial pos="-0.1 0 0.07" mass="5.0" diaginertia="0.05 0.06 0.03"/>
      <geom name="link0_visual" type="cylinder" pos="0 0 0.075" size="0.09 0.075"/>
      <body name="iiwa_link_1" pos="0 0 0.1575">
        <joint name="iiwa_joint_1" range="-2.96705972839 2.96705972839"/>
        <inertial pos="0 -0.03 0.12" mass="5.76" diaginertia="0.033 0.0333 0.0123"/>
        <geom name="link1_visual" type="capsule" fromto="0 0 0 0 0 0.2025" size="0.07"/>
        <body name="iiwa_link_2" pos="0 0 0.2025" euler="1.570796326794897 0 3.141592653589793">
          <joint name="iiwa_joint_2" range="-2.09439510239 2.09439510239"/>
          <inertial pos="0.0003 0.059 0.042" mass="6.35" diaginertia="0.0305 0.0304 0.011"/>
          <geom name="link2_visual" type="capsule" fromto="0 0 0 0 0.2045 0" size="0.07"/>
          <body name="iiwa_link_3" pos="0 0.2045 0" euler="1.570796326794897 0 3.141592653589793">
            <joint name="iiwa_joint_3" range="-2.96705972839 2.96705972839"/>
            <inertial pos="0 0.03 0.13" mass="3.5" diaginertia="0.025 0.0238 0.0076"/>
            <geom name="link3_visual" type="capsule" fromto="0 0 0 0 0 0.2155" size="0.06"/>
            <body name="iiwa_link_4" pos="0 0 0.2155" euler="1.570796326794897 0 0">
              <joint name="iiwa_joint_4" range="-2.09439510239 2.09439510239"/>
              <inertial pos="0 0.067 0.034" mass="3.5" diaginertia="0.017 0.0164 0.006"/>
              <geom name="link4_visual" type="capsule" fromto="0 0 0 0 0.1845 0" size="0.06"/>
              <body name="iiwa_link_5" pos="0 0.1845 0"
                    euler="-1.570796326794897 3.141592653589793 0">
                <joint name="iiwa_joint_5" range="-2.96705972839 2.96705972839"/>
                <inertial pos="0.0001 0.021 0.076" mass="3.5" diaginertia="0.01 0.0087 0.00449"/>
                <geom name="link5_visual" type="capsule" fromto="0 0 0 0 0 0.2155" size="0.05"/>
                <body name="iiwa_link_6" pos="0 0 0.2155" euler="1.570796326794897 0 0">
                  <joint name="iiwa_joint_6" range="-2.09439510239 2.09439510239"/>
                  <inertial pos="0 0.0006 0.0004" mass="1.8" diaginertia="0.0049 0.0047 0.0036"/>
                  <geom name="link6_visual" type="capsule" fromto="0 0 0 0 0.081 0" size="0.05"/>
                  <body name="iiwa_link_7" pos="0 0.081 0"
                        euler="-1.570796326794897 3.141592653589793 0">
                    <joint name="iiwa_joint_7" range="-3.05432619099 3.05432619099"/>
                    <inertial pos="0 0 0.02" mass="1.2" diaginertia="0.001 0.001 0.001"/>
                    <geom name="link7_visual" type="cylinder" pos="0 0 0.0225" size="0.04 0.0225"/>
                    <site name="flange" pos="0 0 0.045"/>
                    <!-- the tool point of scenarios/iiwa14_table.yaml: 5 cm beyond the flange -->
                    <site name="tool_point" pos="0 0 0.095"/>
                    <geom name="tool" type="sphere" pos="0 0 0.095" size="0.01"
                          rgba="0.9 0.2 0.2 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <pair name="tool_table" geom1="tool" geom2="table" condim="1" solref="0.02 1"
          solimp="0.9 0.95 0.001 0.5 2" margin="0" gap="0"/>
  </contact>

  <keyframe>
    <key name="touch" qpos="0 0.5730105120360584 0 -1.6316791705355858 0 0.9369029710181489 0"/>
  </keyframe>

  <actuator>
    <motor name="tau1" joint="iiwa_joint_1"/>
    <motor name="tau2" joint="iiwa_joint_2"/>
    <motor name="tau3" joint="iiwa_joint_3"/>
    <motor name="tau4" joint="iiwa_joint_4"/>
    <motor name="tau5" joint="iiwa_joint_5"/>
    <motor name="tau6" joint="iiwa_joint_6"/>
    <motor name="tau7" joint="iiwa_joint_7"/>
  </actuator>
</mujoco>
