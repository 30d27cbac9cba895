<!-- Free flight far from any surface: one aircraft, no floor.  MuJoCo's fluid model is off
     (density 0): mjctl's force models own the aerodynamics. -->
<mujoco model="sky">
  <include file="../aerosonde/model.xml"/>
  <option timestep="0.001" integrator="implicitfast" density="0" viscosity="0" gravity="0 0 -9.81"/>
  <visual>
    <headlight ambient="0.5 0.5 0.5"/>
  </visual>
  <worldbody>
    <light pos="0 0 300" dir="0 0 -1" directional="true"/>
    <camera name="chase" mode="trackcom" pos="-8 -4 2" xyaxes="0.447 -0.894 0 0.2 0.1 1"/>
  </worldbody>
</mujoco>
