<!-- P0's carrier landing: the carrier (carrier_deck.xml) and the A-4 (../a4/model.xml).  The
     landing area is drawn by mjctl.arresting_gear.CarrierGeometry.add_to_spec. -->
<mujoco model="carrier_landing">
  <include file="carrier_deck.xml"/>
  <include file="../a4/model.xml"/>
  <worldbody>
    <!-- the landing signal officer's view: beside the landing area where the ship is at the
         end of a 30 s approach, turned toward the aircraft (mjctl render --camera lso) -->
    <camera name="lso" pos="225 45 24" mode="targetbody" target="a4"/>
  </worldbody>
  <sensor>
    <!-- touchdown: each wheel on the flight deck; a crash: the airframe on any part of the ship -->
    <contact name="nose_deck" geom1="nose_gear" geom2="flight_deck" data="found"/>
    <contact name="left_deck" geom1="left_main" geom2="flight_deck" data="found"/>
    <contact name="right_deck" geom1="right_main" geom2="flight_deck" data="found"/>
    <contact name="fuselage_ship" geom1="fuselage" body2="ship" data="found"/>
    <contact name="wing_ship" geom1="wing" body2="ship" data="found"/>
  </sensor>
</mujoco>
