<!-- The grinder of coffee.xml (table 2.2's scene, where it is only an obstacle): a closed block.
     coffee_task.xml uses coffee_task_grinder.xml instead, whose hopper is open. A mocap body placed
     per trial by sim/coffee_world.cc. -->
<mujoco>
  <worldbody>
    <!-- Hand-crank burr grinder: body, hopper on top (beans go in there), funnel spout below the
         burrs where the spoon picks the grounds. Origin on the table top. -->
    <body name="grinder" mocap="true" pos="-0.48 -1.11 0.75">
      <geom name="grinder_base" class="coffee_static" type="box" size="0.06 0.06 0.07" pos="0 0 0.07" rgba="0.2 0.2 0.22 1"/>
      <geom name="grinder_column" class="coffee_static" type="box" size="0.03 0.06 0.08" pos="-0.03 0 0.22" rgba="0.2 0.2 0.22 1"/>
      <geom name="grinder_hopper" class="coffee_static" type="cylinder" size="0.05 0.04" pos="0 0 0.34" rgba="0.6 0.6 0.65 0.7"/>
      <geom name="grinder_spout" class="coffee_static" type="cylinder" size="0.012 0.015" pos="0.035 0 0.205" rgba="0.3 0.3 0.3 1"/>
      <site name="grinder_hopper_top" pos="0 0 0.38"/>
      <site name="grinder_spout_exit" pos="0.035 0 0.19"/>
    </body>
  </worldbody>
</mujoco>
