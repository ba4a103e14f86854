<!-- The coffee task of thesis section 2.4.2: Barrett WAM "a" (wam_a.xml, shared with the table tennis
     scene) with a spoon (coffee_spoon.xml), a table, a grinder, the AeroPress "coffee machine" with its
     tracking ball and 8 beans (coffee_objects.xml), and the table tennis lab's ceiling cameras
     (cameras.xml). sim/coffee_world.cc loads this file. World frame and units: models/README.md. -->
<mujoco model="ttlab coffee">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <!-- Room for the contacts of an arm pushed into the machine (the dangerous case is judged). -->
  <size nconmax="300" njmax="1500"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <include file="coffee_defaults.xml"/>

  <worldbody>
    <light name="ceiling" pos="0 -1 3.5" dir="0 0 -1" directional="true" castshadow="false"/>
  </worldbody>

  <include file="coffee_objects.xml"/>
  <include file="wam_a.xml"/>
  <include file="coffee_spoon.xml"/>
  <include file="cameras.xml"/>
</mujoco>
