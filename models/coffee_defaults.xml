<!-- Defaults (collision bits, contact time constants, bean class) shared by both coffee scenes,
     coffee.xml and coffee_task.xml. Values and sources: models/README.md, "The coffee scene". -->
<mujoco>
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
</mujoco>
