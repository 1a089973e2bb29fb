<!-- The paper's two-link arm (section V) held on its worktable by a bilateral constraint, for
     apfc::MujocoPlant in bilateral mode (docs/mujoco-plant.md). The arm is the one of two_link.xml
     (same bodies, inertias and motors); only the table differs.

     MuJoCo 2.2.2 has no point-on-plane equality (connect pins a point in 3-D, weld also fixes the
     orientation), so the plane y = y0 is built from a follower: a nearly massless body that slides
     freely along the table's x and z on two slide joints and cannot move in y, pinned to the tool
     centre by a connect equality. Of the connect's three rows (world x, y, z of the follower point
     minus the tool point) the x and z rows only drag the follower along (their force is the
     follower's m a, below 1e-4 N); the y row is the constraint tool_y = y0 with J = dy/dq (eq. 63),
     and its efc_force is the paper's multiplier lambda. The follower starts at the tool centre in
     the reference configuration (qpos0 = 0: tool at (2, 0, 0)); the compiler stores the tool-side
     anchor as (1, 0, 0) in link2's frame. y0 = 0 here; MujocoPlantOptions::table_shift moves the
     follower (and the visual table) to another height.

     This model is the one compared with apfc's analytic plant, so it is set up to be close to it:
     the equality is much stiffer than MuJoCo's defaults (solref time constant 2 ms, solimp
     impedance d = 0.9999 flat: MuJoCo's soft constraint keeps d of the hard constraint force, here
     1e-4 off)
     and the integrator is RK4 (semi-implicit Euler at 1e-4 s drifts by h qdd T / 2, ~1.5e-5 rad
     per 1 ms sample at the paper's start). apfc::MujocoPlant zeroes the follower's body_invweight0,
     which MuJoCo would otherwise use to scale the connect's regularisation ~1000 times softer.
     Measured compliance in docs/mujoco-plant.md. The follower's two slide joints have no motors and
     are not among the controlled joints. -->
<mujoco model="two_link_bilateral">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="1e-4" gravity="0 0 0" integrator="RK4" solver="Newton" tolerance="1e-10"
          iterations="50" cone="pyramidal"/>
  <size njmax="20" nconmax="5"/>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0" armature="0" frictionloss="0" limited="false"/>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <worldbody>
    <light pos="1 -1 4" dir="0 0.3 -1"/>
    <!-- visual only: no contact pair; the plane is the follower's -->
    <geom name="table" type="box" pos="1.5 0.06 0" size="0.75 0.05 0.1" rgba="0.6 0.45 0.3 0.4"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1e-6 0.08333333333333333 0.08333333333333333"/>
      <geom name="link1_visual" type="capsule" fromto="0 0 0 1 0 0" size="0.02"/>
      <body name="link2" pos="1 0 0">
        <joint name="q2"/>
        <inertial pos="0.5 0 0" mass="1"
                  diaginertia="1e-6 0.08333333333333333 0.08333333333333333"/>
        <geom name="link2_visual" type="capsule" fromto="0 0 0 1 0 0" size="0.015"/>
        <site name="tool_site" pos="1 0 0"/>
        <geom name="tool" type="sphere" pos="1 0 0" size="0.01" rgba="0.9 0.2 0.2 1"/>
      </body>
    </body>
    <body name="follower" pos="2 0 0">
      <joint name="follower_x" type="slide" axis="1 0 0"/>
      <joint name="follower_z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1e-6" diaginertia="1e-12 1e-12 1e-12"/>
      <geom name="follower_visual" type="box" size="0.02 0.002 0.02" rgba="0.2 0.5 0.9 1"/>
    </body>
  </worldbody>

  <equality>
    <connect name="plane" body1="follower" body2="link2" anchor="0 0 0" solref="0.002 1"
             solimp="0.9999 0.9999 0.001 0.5 2"/>
  </equality>

  <actuator>
    <motor name="tau1" joint="q1"/>
    <motor name="tau2" joint="q2"/>
  </actuator>
</mujoco>
