<!--
  Independent 6-DOF scene: the glider (glider.xml) free-floating on a free joint. qpos =
  [x, y, z, qw, qx, qy, qz] of the body origin (world, z up), qvel = [world linear velocity of
  the origin, body-frame angular velocity]. Roll and pitch are free; the restoring moment comes
  from buoyancy applied at the centre of buoyancy (site "glider/cob"), BG above the centre of
  gravity, by auv_mujoco.hydrodynamics. MuJoCo's fluid model is off here (density 0); the
  builder switches on its ellipsoid model (fluidshape="ellipsoid" on the hull, water density
  and viscosity) when the plant is asked for fluid="mujoco".
-->
<mujoco model="glider_6dof">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81" density="0" viscosity="0">
    <flag contact="disable"/>
  </option>

  <asset>
    <model name="glider" file="glider.xml"/>
  </asset>

  <worldbody>
    <body name="carriage">
      <freejoint name="root"/>
      <attach model="glider" body="body" prefix="glider/"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="rest" qpos="0 0 0 1 0 0 0" qvel="0 0 0 0 0 0" ctrl="0 0"/>
  </keyframe>
</mujoco>
