<!-- Perching quadrotor: Crazyflie 2.0 class (Foerster 2015 parameters, see params.toml) with a
     light front support arm.  Body frame FLU: x forward, y left, z up (thrust).  Rotor order
     1..4 = front-right, back-right, back-left, front-left.  Positive pitch (rotation about +y)
     tilts the nose down and the thrust toward +x, i.e. toward the wall. -->
<mujoco model="perching_quadrotor">
  <compiler angle="radian"/>
  <default>
    <default class="quad_visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
    <default class="quad_collision">
      <geom group="1" density="0" friction="0.6 0.005 0.0001"/>
    </default>
    <default class="rotor">
      <!-- thrust along the rotor site's z, reaction torque about it; first-order motor lag -->
      <general dyntype="filterexact" dynprm="0.0125" gaintype="fixed" gainprm="1" biastype="none"
               ctrllimited="true" ctrlrange="0 0.148"/>
    </default>
  </default>

  <worldbody>
    <body name="quadrotor" pos="0 0 0.035">
      <freejoint name="root"/>
      <!-- Whole vehicle: 27 g Crazyflie (Foerster inertia) + 1 g arm, CoM at the rotor centroid
           (battery placed to balance the arm).  Arm adds about (1.6, 3.2, 1.6)e-6 kg m^2. -->
      <inertial pos="0 0 0" mass="0.028" diaginertia="1.82e-5 1.99e-5 3.09e-5"/>
      <site name="imu" pos="0 0 0"/>
      <geom name="hull" class="quad_collision" type="box" size="0.016 0.016 0.006" rgba="0.15 0.15 0.18 1"/>
      <geom name="boom1" class="quad_collision" type="capsule" size="0.003" fromto="0 0 0 0.0325 -0.0325 0"/>
      <geom name="boom2" class="quad_collision" type="capsule" size="0.003" fromto="0 0 0 -0.0325 -0.0325 0"/>
      <geom name="boom3" class="quad_collision" type="capsule" size="0.003" fromto="0 0 0 -0.0325 0.0325 0"/>
      <geom name="boom4" class="quad_collision" type="capsule" size="0.003" fromto="0 0 0 0.0325 0.0325 0"/>
      <geom name="prop1" class="quad_collision" type="cylinder" size="0.0231 0.002" pos="0.032527 -0.032527 0.012" rgba="0.9 0.3 0.2 0.6"/>
      <geom name="prop2" class="quad_collision" type="cylinder" size="0.0231 0.002" pos="-0.032527 -0.032527 0.012" rgba="0.2 0.2 0.2 0.6"/>
      <geom name="prop3" class="quad_collision" type="cylinder" size="0.0231 0.002" pos="-0.032527 0.032527 0.012" rgba="0.2 0.2 0.2 0.6"/>
      <geom name="prop4" class="quad_collision" type="cylinder" size="0.0231 0.002" pos="0.032527 0.032527 0.012" rgba="0.9 0.3 0.2 0.6"/>
      <site name="rotor1" pos="0.032527 -0.032527 0.012"/>
      <site name="rotor2" pos="-0.032527 -0.032527 0.012"/>
      <site name="rotor3" pos="-0.032527 0.032527 0.012"/>
      <site name="rotor4" pos="0.032527 0.032527 0.012"/>
      <camera name="track" mode="trackcom" pos="-0.30 -0.40 0.15" xyaxes="0.8 -0.6 0 0.172 0.23 0.958" fovy="50"/>
      <!-- support arm: welded child body (its mass is in the parent's inertial) so that contact
           sensors can tell the arm tip from the airframe -->
      <body name="arm">
        <geom name="arm_rod" class="quad_visual" type="capsule" size="0.0015" fromto="0.012 0 0.010 0.062 0 0.052" rgba="0.1 0.1 0.1 1"/>
        <!-- the tip is a 4 cm rubber crossbar (a box along body y): its edge meets the wall in
             several contact points, which resist yaw and roll about the tip; a single point
             (a sphere, or a capsule, which MuJoCo touches a box with once) would leave them free -->
        <geom name="arm_tip" type="box" size="0.004 0.02 0.004" pos="0.062 0 0.052" density="0"
              friction="1.0 0.005 0.0001" solref="0.004 1" condim="3" rgba="0.95 0.8 0.1 1"/>
      </body>
      <body name="legs">
        <geom name="leg1" class="quad_collision" type="capsule" size="0.002" fromto="0.02 -0.02 -0.006 0.02 -0.02 -0.03"/>
        <geom name="leg2" class="quad_collision" type="capsule" size="0.002" fromto="-0.02 -0.02 -0.006 -0.02 -0.02 -0.03"/>
        <geom name="leg3" class="quad_collision" type="capsule" size="0.002" fromto="-0.02 0.02 -0.006 -0.02 0.02 -0.03"/>
        <geom name="leg4" class="quad_collision" type="capsule" size="0.002" fromto="0.02 0.02 -0.006 0.02 0.02 -0.03"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="rotor1" class="rotor" site="rotor1" gear="0 0 1 0 0 0.005964552"/>
    <general name="rotor2" class="rotor" site="rotor2" gear="0 0 1 0 0 -0.005964552"/>
    <general name="rotor3" class="rotor" site="rotor3" gear="0 0 1 0 0 0.005964552"/>
    <general name="rotor4" class="rotor" site="rotor4" gear="0 0 1 0 0 -0.005964552"/>
  </actuator>

  <keyframe>
    <!-- hover at 1 m: each rotor carries a quarter of the weight, 0.028*9.81/4 N -->
    <key name="hover" qpos="0 0 1 1 0 0 0" qvel="0 0 0 0 0 0"
         act="0.06867 0.06867 0.06867 0.06867" ctrl="0.06867 0.06867 0.06867 0.06867"/>
  </keyframe>

  <sensor>
    <gyro name="gyro" site="imu" noise="0"/>
    <accelerometer name="accelerometer" site="imu"/>
    <framequat name="body_quat" objtype="site" objname="imu"/>
    <framepos name="body_pos" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
