<!-- The "coffee machine" of both coffee scenes: an AeroPress brewing chamber standing on a mug,
     with the table tennis ball the cameras track on a rod at its side. A mocap body placed per trial
     by sim/coffee_world.cc; its origin is the point of the table top below the chamber's axis.
     Generated ring: 16 boxes of 4 mm wall around the 32 mm inner radius, overlapping so no gap opens
     between neighbours. Sizes: models/README.md. -->
<mujoco>
  <worldbody>
    <body name="machine" mocap="true" pos="0 -1.11 0.75">
      <geom name="machine_mug" class="coffee_static" type="cylinder" size="0.042 0.0475" pos="0 0 0.0475" rgba="0.9 0.9 0.88 1"/>
      <geom name="chamber_floor" class="coffee_static" type="box" size="0.036 0.036 0.01" pos="0 0 0.09" rgba="0.15 0.15 0.15 1"/>
      <geom name="chamber_wall0" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.03400 0.00000 0.165" quat="1.000000 0 0 0.000000" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall1" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.03141 0.01301 0.165" quat="0.980785 0 0 0.195090" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall2" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.02404 0.02404 0.165" quat="0.923880 0 0 0.382683" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall3" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.01301 0.03141 0.165" quat="0.831470 0 0 0.555570" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall4" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.00000 0.03400 0.165" quat="0.707107 0 0 0.707107" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall5" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.01301 0.03141 0.165" quat="0.555570 0 0 0.831470" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall6" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.02404 0.02404 0.165" quat="0.382683 0 0 0.923880" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall7" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.03141 0.01301 0.165" quat="0.195090 0 0 0.980785" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall8" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.03400 0.00000 0.165" quat="0.000000 0 0 1.000000" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall9" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.03141 -0.01301 0.165" quat="-0.195090 0 0 0.980785" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall10" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.02404 -0.02404 0.165" quat="-0.382683 0 0 0.923880" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall11" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.01301 -0.03141 0.165" quat="-0.555570 0 0 0.831470" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall12" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="-0.00000 -0.03400 0.165" quat="-0.707107 0 0 0.707107" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall13" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.01301 -0.03141 0.165" quat="-0.831470 0 0 0.555570" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall14" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.02404 -0.02404 0.165" quat="-0.923880 0 0 0.382683" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="chamber_wall15" class="coffee_static" type="box" size="0.0020 0.0076 0.065" pos="0.03141 -0.01301 0.165" quat="-0.980785 0 0 0.195090" rgba="0.25 0.25 0.28 0.5"/>
      <geom name="machine_ball_rod" class="coffee_static" type="capsule" fromto="0.042 0 0.05 0.06 0 0.05" size="0.003" rgba="0.3 0.3 0.3 1"/>
      <geom name="machine_ball" class="coffee_static" type="sphere" size="0.02" pos="0.08 0 0.05" rgba="1 0.55 0.1 1"/>
      <site name="chamber_opening" pos="0 0 0.23"/>
    </body>
  </worldbody>
</mujoco>
