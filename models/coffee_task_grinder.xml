<!-- The grinder of coffee_task.xml (thesis fig. 2.8, the whole task): a hand-crank burr grinder whose
     hopper is an open cup, so poured beans land in it, and whose spout stands out from the column
     over the table, so the scoop fits under it. sim/coffee_grinder.h is its mechanism: a bean inside
     the hopper is ground, and its grounds drop from the site grinder_spout_exit. A mocap body placed
     per trial by sim/coffee_world.cc; origin on the table top. Generated ring: 16 boxes of 4 mm wall
     around the 45 mm inner radius, overlapping so no gap opens between neighbours. Sizes:
     models/README.md. -->
<mujoco>
  <worldbody>
    <body name="grinder" mocap="true" pos="-0.40 -1.25 0.75">
      <geom name="grinder_foot" class="coffee_static" type="box" size="0.06 0.06 0.015" pos="-0.02 0 0.015" rgba="0.2 0.2 0.22 1"/>
      <geom name="grinder_column" class="coffee_static" type="box" size="0.035 0.045 0.145" pos="-0.02 0 0.175" rgba="0.2 0.2 0.22 1"/>
      <geom name="grinder_spout" class="coffee_static" type="capsule" fromto="0.015 0 0.2 0.07 0 0.2" size="0.01" rgba="0.3 0.3 0.3 1"/>
      <geom name="grinder_nozzle" class="coffee_static" type="cylinder" size="0.012 0.012" pos="0.07 0 0.188" rgba="0.3 0.3 0.3 1"/>
      <geom name="hopper_floor" class="coffee_static" type="cylinder" size="0.049 0.005" pos="0 0 0.315" rgba="0.6 0.6 0.65 1"/>
      <geom name="hopper_wall0" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.04700 0.00000 0.360" quat="1.000000 0 0 0.000000" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall1" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.04342 0.01799 0.360" quat="0.980785 0 0 0.195090" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall2" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.03323 0.03323 0.360" quat="0.923880 0 0 0.382683" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall3" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.01799 0.04342 0.360" quat="0.831470 0 0 0.555570" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall4" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.00000 0.04700 0.360" quat="0.707107 0 0 0.707107" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall5" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.01799 0.04342 0.360" quat="0.555570 0 0 0.831470" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall6" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.03323 0.03323 0.360" quat="0.382683 0 0 0.923880" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall7" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.04342 0.01799 0.360" quat="0.195090 0 0 0.980785" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall8" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.04700 0.00000 0.360" quat="0.000000 0 0 1.000000" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall9" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.04342 -0.01799 0.360" quat="-0.195090 0 0 0.980785" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall10" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.03323 -0.03323 0.360" quat="-0.382683 0 0 0.923880" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall11" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.01799 -0.04342 0.360" quat="-0.555570 0 0 0.831470" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall12" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="-0.00000 -0.04700 0.360" quat="-0.707107 0 0 0.707107" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall13" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.01799 -0.04342 0.360" quat="-0.831470 0 0 0.555570" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall14" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.03323 -0.03323 0.360" quat="-0.923880 0 0 0.382683" rgba="0.6 0.6 0.65 0.5"/>
      <geom name="hopper_wall15" class="coffee_static" type="box" size="0.0020 0.0102 0.040" pos="0.04342 -0.01799 0.360" quat="-0.980785 0 0 0.195090" rgba="0.6 0.6 0.65 0.5"/>
      <site name="grinder_hopper_top" pos="0 0 0.40"/>
      <site name="grinder_spout_exit" pos="0.07 0 0.171"/>
    </body>
  </worldbody>
</mujoco>
