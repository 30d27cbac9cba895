<!-- P0's carrier landing: the carrier (carrier_deck.xml) and the A-4 (../a4/model.xml).  The
     landing area is drawn by mjctl.arresting_gear.CarrierGeometry.add_to_spec. -->
<mujoco model="carrier_landing">
  <include file="carrier_deck.xml"/>
  <include file="../a4/model.xml"/>
  <sensor>
    <!-- touchdown: each wheel on the flight deck; a crash: the airframe on any part of the ship -->
    <contact name="nose_deck" geom1="nose_gear" geom2="flight_deck" data="found"/>
    <contact name="left_deck" geom1="left_main" geom2="flight_deck" data="found"/>
    <contact name="right_deck" geom1="right_main" geom2="flight_deck" data="found"/>
    <contact name="fuselage_ship" geom1="fuselage" body2="ship" data="found"/>
    <contact name="wing_ship" geom1="wing" body2="ship" data="found"/>
  </sensor>
</mujoco>
