<!--
  The 4-DOF glider of Vu et al. 2021 (Electronics 10(18) 2316), Table 2, preset paper-corrected.

  This file is the vehicle only: one body without joints. The scenes attach it below a joint
  carriage (scene_4dof.xml: world slides x, y, z and a yaw hinge; scene_6dof.xml: a free joint).
  Every number is derived in models/README.md. The Python builder (auv_mujoco.mujoco_model)
  overwrites the vehicle numbers from any VehicleParams through MjSpec; the values here are
  those of paper-corrected, so that the file on its own is a valid model of it.

  Frames: the body frame is the paper's body origin (x forward, y starboard-ish as in eq. 3,
  z up as in MuJoCo's world). Surge and sway thrust act at the origin (sites "surge_thrust", "sway_thrust"), as the
  paper's tau enters the surge/sway rows without a yaw moment.
-->
<mujoco model="glider">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="glider">
      <geom contype="0" conaffinity="0" group="1" rgba="0.9 0.75 0.2 1"/>
      <site group="2" size="0.01"/>
      <motor ctrlrange="-5000 5000"/>
    </default>
  </default>

  <worldbody>
    <body name="body" childclass="glider">
      <!-- mass 18.5 kg at the centre of gravity (x_g, y_g, 0) = (0.5, 0.5, 0) m; principal
           inertia about the centre of gravity: roll from the hull's solid ellipsoid,
           pitch = yaw = I_z - m (x_g^2 + y_g^2) = 3.07 kg m^2 (README, "Inertia") -->
      <inertial pos="0.5 0.5 0" mass="18.5" diaginertia="0.0535475 3.07 3.07"/>
      <!-- hull: prolate ellipsoid of the displaced volume m / rho = 0.0180488 m^3, fineness
           ratio 7, centred on the centre of buoyancy (x_g, y_g, BG) with BG = 0.02 m. It has no
           mass (the inertial above is the vehicle's) and does not collide. -->
      <geom name="hull" type="ellipsoid" size="0.595459 0.0850656 0.0850656" pos="0.5 0.5 0.02"
            mass="0"/>
      <site name="surge_thrust" pos="0 0 0"/>
      <site name="sway_thrust" pos="0 0 0"/>
      <site name="imu" pos="0 0 0"/>
      <site name="cob" pos="0.5 0.5 0.02"/>
    </body>
  </worldbody>

  <actuator>
    <!-- body-frame surge force X and sway force Y (N) at the body origin, eq. (2) -->
    <motor name="surge" class="glider" site="surge_thrust" gear="1 0 0 0 0 0"/>
    <motor name="sway" class="glider" site="sway_thrust" gear="0 1 0 0 0 0"/>
  </actuator>

  <sensor>
    <framepos name="imu_pos" objtype="site" objname="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <velocimeter name="imu_vel" site="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
  </sensor>
</mujoco>
