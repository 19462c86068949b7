<!--
  Matched 4-DOF scene: the paper's degrees of freedom as MuJoCo joints. World slides x, y, z
  (qpos = eta[0:3], z up, depth = -z) and a yaw hinge about the world z axis (qpos[3] = psi).
  The glider (glider.xml) is welded to the massless carriage that carries the joints, so the
  carriage frame is the paper's body origin. Roll and pitch do not exist here.
  The hydrodynamic forces (added mass, added-mass Coriolis, damping D(nu), buoyancy) come from
  auv_mujoco.hydrodynamics through the passive callback; MuJoCo's own fluid model is off
  (density 0, viscosity 0). Gravity is on and buoyancy balances it (neutral glider).
-->
<mujoco model="glider_4dof">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81" density="0" viscosity="0">
    <flag contact="disable"/>
  </option>

  <asset>
    <model name="glider" file="glider.xml"/>
  </asset>

  <worldbody>
    <body name="carriage">
      <!-- armature: the rotation-invariant part of the added mass (README, "Added mass") -->
      <joint name="x" type="slide" axis="1 0 0" armature="6.83e-6"/>
      <joint name="y" type="slide" axis="0 1 0" armature="6.83e-6"/>
      <joint name="z" type="slide" axis="0 0 1" armature="3.2e-7"/>
      <joint name="yaw" type="hinge" axis="0 0 1" armature="2.15"/>
      <attach model="glider" body="body" prefix="glider/"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="rest" qpos="0 0 0 0" qvel="0 0 0 0" ctrl="0 0"/>
  </keyframe>
</mujoco>
