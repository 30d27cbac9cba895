<!-- A carrier under way with an angled landing deck and four arresting wires (P0 Sec. 2,
     Fig. 1; geometry approximate, from public Nimitz-class figures: 333 m long, 77 m flight
     deck, deck about 20 m above the sea, landing axis 9 deg to port of the ship's heading,
     four cross-deck pendants 12 m apart, the first 55 m from the ramp).  Ship frame = world
     frame at t = 0: x forward (the ship's heading), y to port, z up; the flight deck is at
     z = 20 m.  The ship is a rigid body of 1e8 kg on a slide joint along x, so it sails at its
     initial velocity and the deck's contact velocity is real (a mocap body's would not be).
     Vehicles are added by the task (MjSpec); the wires are drawn from CarrierGeometry and caught by the force
     model mjctl.arresting_gear (a thin capsule would tunnel through a hook at 70 m/s). -->
<mujoco model="carrier_deck">
  <option timestep="0.001" integrator="implicitfast" density="0" viscosity="0" gravity="0 0 -9.81"/>
  <visual>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5"/>
    <!-- znear and zfar are fractions of the model's extent (1200 m here): 2.4 m and 12 km -->
    <map znear="0.002" zfar="10"/>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.42 0.6 0.85" rgb2="0.85 0.9 0.97" width="256" height="256"/>
    <material name="deck" rgba="0.32 0.33 0.35 1"/>
    <material name="hull" rgba="0.45 0.47 0.5 1"/>
    <material name="sea" rgba="0.08 0.22 0.38 1"/>
    <material name="marking" rgba="0.95 0.95 0.95 1"/>
    <material name="wire" rgba="0.1 0.1 0.1 1"/>
  </asset>
  <worldbody>
    <light pos="0 0 500" dir="0.3 0.2 -1" directional="true"/>
    <geom name="sea" type="plane" size="6000 6000 1" material="sea" contype="0" conaffinity="0"/>
    <body name="ship" pos="0 0 0">
      <joint name="ship_surge" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 10" mass="1e8" diaginertia="1e12 1e13 1e13"/>
      <geom name="hull" type="box" size="150 20 9.5" pos="0 0 9.5" material="hull" group="2"/>
      <geom name="flight_deck" type="box" size="166 38 0.25" pos="0 0 19.75" material="deck" friction="0.7 0.005 0.0001"/>
      <!-- the landing area (centreline, wires, desired touchdown point) is placed by
           mjctl.arresting_gear.CarrierGeometry.add_to_spec from the deck angle and wire layout -->
    </body>
    <camera name="deck_view" pos="-260 -60 45" xyaxes="0.23 -0.97 0 0.25 0.06 1"/>
  </worldbody>
</mujoco>
