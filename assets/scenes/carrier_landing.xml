<!-- P0's carrier landing: the carrier (carrier_deck.xml) and the A-4 (../a4/model.xml).  The
     landing area is drawn by mjctl.arresting_gear.CarrierGeometry.add_to_spec. -->
<mujoco model="carrier_landing">
  <include file="carrier_deck.xml"/>
  <include file="../a4/model.xml"/>
</mujoco>
