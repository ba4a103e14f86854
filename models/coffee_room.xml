<!-- The coffee task's floor and table (both scenes: coffee.xml through coffee_objects.xml, and
     coffee_task.xml). Sizes: models/README.md, "The coffee scene". Frames: W of models/README.md. -->
<mujoco>
  <worldbody>
    <geom name="floor" class="coffee_static" type="plane" size="4 4 0.1" rgba="0.35 0.35 0.38 1"/>
    <body name="coffee_table" pos="0 -1.25 0.75">
      <!-- Working surface = top face, z = 0.75 m. -->
      <geom name="coffee_table_top" class="coffee_static" type="box" size="0.65 0.45 0.02" pos="0 0 -0.02" rgba="0.55 0.42 0.3 1"/>
      <!-- The A2 sheet (59.4 x 42 cm) with the target area, centred at (0, -1.11) in W. -->
      <geom class="visual" type="box" size="0.297 0.21 0.0005" pos="0 0.14 0.0005" rgba="0.95 0.95 0.95 1"/>
      <geom class="visual" type="box" size="0.03 0.03 0.365" pos="-0.6 -0.4 -0.385" rgba="0.2 0.2 0.2 1"/>
      <geom class="visual" type="box" size="0.03 0.03 0.365" pos="0.6 -0.4 -0.385" rgba="0.2 0.2 0.2 1"/>
      <geom class="visual" type="box" size="0.03 0.03 0.365" pos="-0.6 0.4 -0.385" rgba="0.2 0.2 0.2 1"/>
      <geom class="visual" type="box" size="0.03 0.03 0.365" pos="0.6 0.4 -0.385" rgba="0.2 0.2 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
