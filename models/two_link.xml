<!-- The paper's two-link arm (section V, eq. 60) pressing on a compliant worktable, for
     apfc::MujocoPlant (docs/mujoco-plant.md).

     Arm: m1 = m2 = 1 kg, l1 = l2 = 1 m, lc1 = lc2 = 0.5 m, each link a uniform rod with
     I_i = m_i l_i^2 / 12 about the axis through its centre of mass parallel to the joint axis.
     Explicit <inertial> elements (inertiafromgeom="false"): no geom adds mass. Gravity off, joint
     damping and armature 0, no joint limits. The arm moves in the x-y plane with both joint axes
     along z, so MuJoCo's qpos equals the paper's (q1, q2) and the tool centre is at
     x = l1 c1 + l2 c12, y = l1 s1 + l2 s12 (the same kinematics as apfc::PlanarWorktable).

     Table: the box "table". The paper's lambda_d = +6 with J = dy/dq means the arm pushes the
     environment towards +y (eq. 15, 19: tau = ... + J^T lambda), so the table lies on the +y side
     of the tool and the arm presses up into it: its contact face is the plane y = y0 + r, with
     r = 0.01 m the tool radius, so the tool centre sits on y = y0 (here y0 = 0;
     MujocoPlantOptions::table_shift moves it) when the contact closes. The controller and the
     scenario's lambda_d are unchanged.

     Only the tool and the table collide (one explicit contact pair, frictionless: condim 1); every
     other geom is visual (contype = conaffinity = 0). The links pass through the table's volume in
     the paper's motion (the elbow swings to both sides of y = 0); they do not collide with it.
     Actuation: one motor per joint, gear 1, no control or force limits: ctrl is the joint
     torque. -->
<mujoco model="two_link">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="1e-4" gravity="0 0 0" integrator="Euler" solver="Newton" tolerance="1e-10"
          iterations="50" cone="pyramidal"/>
  <size njmax="20" nconmax="5"/>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0" armature="0" frictionloss="0" limited="false"/>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <worldbody>
    <light pos="1 -1 4" dir="0 0.3 -1"/>
    <!-- contact face y = 0.01 (= y0 + r); spans x in [0.75, 2.25], the tool's x = 2 cos q1 -->
    <geom name="table" type="box" pos="1.5 0.06 0" size="0.75 0.05 0.1" rgba="0.6 0.45 0.3 1"/>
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
  </worldbody>

  <contact>
    <pair name="tool_table" geom1="tool" geom2="table" condim="1" solref="0.02 1"
          solimp="0.9 0.95 0.001 0.5 2" margin="0" gap="0"/>
  </contact>

  <actuator>
    <motor name="tau1" joint="q1"/>
    <motor name="tau2" joint="q2"/>
  </actuator>
</mujoco>
