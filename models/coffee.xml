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

  <default>
    <joint limited="true"/>
    <default class="wam">
      <joint type="hinge" axis="0 0 1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
      <default class="arm_visual">
        <geom rgba="0.85 0.85 0.87 1"/>
      </default>
    </default>
    <!-- Collision bits: 1 beans, 2 static world (floor, table, grinder, machine), 4 arm and spoon.
         Beans meet everything; the arm meets beans and the static world (judged dangerous). -->
    <default class="collision">
      <geom group="3" rgba="0.5 0.5 0.5 0.3"/>
      <default class="arm_collision">
        <geom contype="4" conaffinity="1"/>
        <!-- No racket blade in this scene: the spoon replaces it. -->
        <default class="racket_collision">
          <geom contype="0" conaffinity="0"/>
        </default>
      </default>
    </default>
    <!-- Seen and touched (group 1, rendered). Contact time constant 2 ms (= 2 physics steps,
         MuJoCo's safe minimum) instead of the default 20 ms: a 6 mm bean dropping into the chamber
         at ~2 m/s would otherwise sink ~2 cm into a surface, through the 4 mm walls. -->
    <default class="coffee_static">
      <geom contype="2" conaffinity="5" group="1" friction="0.4 0.005 0.0001" solref="0.002 1"/>
    </default>
    <default class="spoon">
      <geom contype="4" conaffinity="1" group="1" friction="0.35 0.005 0.0001" solref="0.002 1" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="bean">
      <geom contype="1" conaffinity="1" group="1" condim="6" friction="0.4 0.01 0.002" solref="0.002 1" mass="0.00015" rgba="0.3 0.17 0.08 1"/>
    </default>
  </default>

  <worldbody>
    <light name="ceiling" pos="0 -1 3.5" dir="0 0 -1" directional="true" castshadow="false"/>
  </worldbody>

  <include file="coffee_objects.xml"/>
  <include file="wam_a.xml"/>
  <include file="coffee_spoon.xml"/>
  <include file="cameras.xml"/>
</mujoco>
