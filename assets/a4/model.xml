<!-- Douglas A-4 Skyhawk (JSBSim A4.xml data, params.toml): the rigid body, landing gear and
     tailhook.  Body frame FLU at the centre of mass: x forward, y left, z up.  Gear positions
     from A4.xml's BOGEY contacts relative to its CG (nose 5.97 m ahead, mains 0.30 m behind, all
     1.21 m below), except the main-gear track: A4.xml's 1.51 m (an Aeromatic estimate) is the
     real A-4's 2.37 m (7 ft 9.5 in, published dimensions), mains 1.185 m either side; with the
     estimate a 10 deg wing-low touchdown rolled the aircraft onto a wing.  Each wheel is a
     sphere that MuJoCo's contact touches down, on a strut: a 30 kg wheel body on a slide joint
     along body z with a spring and a damper [R: sized, not sourced], a static stroke of 0.15 m
     under its share of the weight (mains 45 %, nose 10 %) and damping ratio 0.7 for that share,
     0.35 m of travel.  Without struts the aircraft hopped on the deck during the arrest (a wheel
     in contact in 40 % of the samples after touchdown).
     Aerodynamics, thrust and surfaces are force models (mjctl.aero.fixedwing). -->
<mujoco model="a4">
  <default>
    <default class="a4_visual">
      <geom contype="0" conaffinity="0" group="2" mass="0"/>
    </default>
    <!-- the airframe collides (group 2, drawn): a fuselage or wing touching the ship is a crash -->
    <default class="a4_airframe">
      <geom contype="1" conaffinity="1" group="2" mass="0"/>
    </default>
    <!-- struts: k = share of 59 kN / 0.15 m, c = 1.4 sqrt(k share/g); compression is +z -->
    <default class="a4_main_strut">
      <joint type="slide" axis="0 0 1" range="-0.02 0.35" limited="true" stiffness="177000" damping="30700"/>
    </default>
    <default class="a4_nose_strut">
      <joint type="slide" axis="0 0 1" range="-0.02 0.35" limited="true" stiffness="39300" damping="6800"/>
    </default>
    <default class="a4_gear">
      <geom type="sphere" size="0.3" mass="0" group="3" friction="0.05 0.005 0.0001" priority="1"
            solref="0.03 1" solimp="0.9 0.95 0.01"/>
    </default>
  </default>
  <worldbody>
    <body name="a4" pos="0 0 200">
      <freejoint name="root"/>
      <!-- Iyy clipped to Ixx + Izz (A4.xml's 35116 exceeds it by 0.15 %, which no rigid body can) -->
      <!-- 5920 kg + three 30 kg wheels = A4.xml's 6010 kg; this body's own centre of mass is
           placed so that the whole aircraft's stays at the body origin, A4.xml's CG, about which
           the aerodynamic moments are computed (the force models apply their wrench there) -->
      <inertial pos="-0.02717 0 0.01837" mass="5920" diaginertia="7834 35062 27228"/>
      <geom name="fuselage" class="a4_airframe" type="capsule" fromto="-5.6 0 0.1 6.4 0 0.1" size="0.55" rgba="0.75 0.76 0.78 1"/>
      <geom name="wing" class="a4_airframe" type="box" pos="-0.6 0 -0.35" size="1.44 4.19 0.08" rgba="0.65 0.67 0.7 1"/>
      <geom name="fin" class="a4_visual" type="box" pos="-5.0 0 1.4" size="0.9 0.06 1.2" rgba="0.65 0.67 0.7 1"/>
      <geom name="htail" class="a4_visual" type="box" pos="-5.3 0 1.9" size="0.6 1.7 0.05" rgba="0.65 0.67 0.7 1"/>
      <body name="nose_strut" pos="5.97 0 -1.208">
        <joint name="nose_strut" class="a4_nose_strut"/>
        <inertial pos="0 0 0" mass="30" diaginertia="0.6 0.6 0.6"/>
        <geom name="nose_gear" class="a4_gear"/>
      </body>
      <body name="left_strut" pos="-0.305 1.185 -1.208">
        <joint name="left_strut" class="a4_main_strut"/>
        <inertial pos="0 0 0" mass="30" diaginertia="0.6 0.6 0.6"/>
        <geom name="left_main" class="a4_gear"/>
      </body>
      <body name="right_strut" pos="-0.305 -1.185 -1.208">
        <joint name="right_strut" class="a4_main_strut"/>
        <inertial pos="0 0 0" mass="30" diaginertia="0.6 0.6 0.6"/>
        <geom name="right_main" class="a4_gear"/>
      </body>
      <geom name="hook_bar" class="a4_visual" type="capsule" fromto="-4.2 0 -0.6 -5.08 0 -1.30" size="0.04" rgba="0.9 0.8 0.1 1"/>
      <site name="hook" pos="-5.08 0 -1.30" size="0.08"/>
      <site name="imu" pos="0 0 0"/>
      <!-- follows the aircraft from behind and to its left, world-aligned (mjctl render --camera chase) -->
      <camera name="chase" mode="trackcom" pos="-35 14 7" xyaxes="-0.371 -0.928 0 0.170 -0.068 0.983"/>
    </body>
  </worldbody>
  <sensor>
    <gyro name="gyro" site="imu"/>
    <accelerometer name="accelerometer" site="imu"/>
  </sensor>
</mujoco>
