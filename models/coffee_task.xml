<!-- The whole coffee task of thesis section 2.4.2 (fig. 2.8): pour the beans into the grinder, hold the
     scoop under its spout while the grounds come out, pour the grounds into the brewing chamber.
     The same arm, spoon, room, machine, beans, cameras and defaults as coffee.xml (table 2.2's
     scene), with coffee_task_grinder.xml (an open hopper and a spout over the table) instead of
     coffee_grinder.xml, and the grounds (coffee_grounds.xml). sim/coffee_world.cc loads it when its
     config's scene_file says so. World frame and units: models/README.md. -->
<mujoco model="ttlab coffee task">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <size nconmax="400" njmax="2000"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <include file="coffee_defaults.xml"/>

  <worldbody>
    <light name="ceiling" pos="0 -1 3.5" dir="0 0 -1" directional="true" castshadow="false"/>
  </worldbody>

  <include file="coffee_room.xml"/>
  <include file="coffee_task_grinder.xml"/>
  <include file="coffee_machine.xml"/>
  <include file="coffee_beans.xml"/>
  <include file="coffee_grounds.xml"/>
  <include file="wam_a.xml"/>
  <include file="coffee_spoon.xml"/>
  <include file="cameras.xml"/>
</mujoco>
