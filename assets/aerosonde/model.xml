<!-- Aerosonde small UAV (Beard & McLain, "Small Unmanned Aircraft", 2nd ed.): rigid body only.
     Aerodynamics, propulsion and surfaces are force models in mjctl (params.toml); MuJoCo's
     fluid model stays off in the scenes (density 0).  Body frame FLU: x forward (nose), y left
     wing, z up.  Mass and inertia from params.toml; the geoms are visual, massless. -->
<mujoco model="aerosonde">
  <default>
    <default class="aerosonde_visual">
      <geom contype="0" conaffinity="0" group="2" mass="0"/>
    </default>
  </default>
  <worldbody>
    <body name="aerosonde" pos="0 0 100">
      <freejoint name="root"/>
      <!-- FRD inertia [[Jx,0,-Jxz],[0,Jy,0],[-Jxz,0,Jz]], Jxz = 0.1204: in FLU the xz entry is +Jxz -->
      <inertial pos="0 0 0" mass="11.0" fullinertia="0.8244 1.135 1.759 0 0.1204 0"/>
      <geom name="fuselage" class="aerosonde_visual" type="capsule" fromto="-0.95 0 0 0.55 0 0" size="0.07" rgba="0.85 0.85 0.9 1"/>
      <geom name="wing" class="aerosonde_visual" type="box" pos="0.05 0 0.04" size="0.095 1.4478 0.012" rgba="0.3 0.45 0.75 1"/>
      <geom name="htail" class="aerosonde_visual" type="box" pos="-0.9 0 0.02" size="0.07 0.35 0.008" rgba="0.3 0.45 0.75 1"/>
      <geom name="vtail" class="aerosonde_visual" type="box" pos="-0.9 0 0.16" size="0.07 0.008 0.14" rgba="0.3 0.45 0.75 1"/>
      <geom name="prop" class="aerosonde_visual" type="cylinder" pos="0.6 0 0" euler="0 1.5708 0" size="0.254 0.004" rgba="0.2 0.2 0.2 0.5"/>
      <site name="imu" pos="0 0 0"/>
    </body>
  </worldbody>
  <sensor>
    <gyro name="gyro" site="imu"/>
    <accelerometer name="accelerometer" site="imu"/>
  </sensor>
</mujoco>
