<!-- Perching scene (P4): the quadrotor, a floor and a wall.  The wall's distance and inclination
     are task parameters: mjctl.tasks.perch moves and tilts the geom named "wall" with MjSpec. -->
<mujoco model="perch_wall">
  <include file="../quadrotor/model.xml"/>
  <!-- 1 kHz physics; our force models own aerodynamics, so MuJoCo's fluid model is off -->
  <option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="10" density="0" viscosity="0"
          gravity="0 0 -9.81"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.36 0.40" rgb2="0.26 0.29 0.33"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="wall" rgba="0.78 0.74 0.66 1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 -2 4" dir="0.2 0.5 -1" directional="true" castshadow="true"/>
    <light name="fill" pos="-2 2 3" dir="0.5 -0.5 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="floor" type="plane" size="6 6 0.1" material="grid" friction="0.8 0.005 0.0001"/>
    <!-- wall: a thick box whose face toward -x is the perching surface (placed by the task) -->
    <geom name="wall" type="box" size="0.05 1.5 1.5" pos="1.55 0 1.0" material="wall"
          friction="1.0 0.005 0.0001" solref="0.004 1"/>
    <camera name="side" pos="0.8 -2.4 1.1" xyaxes="1 0 0 0 0.2 1" fovy="45"/>
    <camera name="overview" pos="-1.2 -1.6 2.2" xyaxes="0.8 -0.6 0 0.35 0.47 0.81" fovy="55"/>
  </worldbody>
  <sensor>
    <!-- true contact state and force of the arm tip on the wall (netforce in the contact frame:
         normal first) -->
    <contact name="tip_wall" geom1="arm_tip" geom2="wall" data="found force" reduce="netforce"/>
    <contact name="body_wall" body1="quadrotor" geom2="wall" data="found"/>
    <contact name="legs_wall" body1="legs" geom2="wall" data="found"/>
    <contact name="body_floor" body1="quadrotor" geom2="floor" data="found"/>
    <contact name="tip_floor" geom1="arm_tip" geom2="floor" data="found"/>
  </sensor>
</mujoco>
