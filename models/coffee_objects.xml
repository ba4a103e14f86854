<!-- The coffee task's objects (thesis section 2.4.2, fig. 2.8): a table, a grinder, the "coffee
     machine" (an AeroPress brewing chamber standing on a mug, with the table tennis ball the cameras
     track on a rod at its side), and 8 coffee beans. Sizes, masses and friction with their sources:
     models/README.md, section "The coffee scene". Frames: W of models/README.md.
     The machine and the grinder are mocap bodies: sim/coffee_world.cc places them per trial without
     touching the model (they never move during a trial). The machine's origin is the point of the
     table top below the chamber's axis. Generated ring: 16 boxes of 4 mm wall around the 32 mm inner
     radius, overlapping so no gap opens between neighbours. -->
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
    <body name="bean0" pos="-0.045 -0.6 0.020">
      <freejoint name="bean0_free"/>
      <geom name="bean0_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean1" pos="-0.015 -0.6 0.020">
      <freejoint name="bean1_free"/>
      <geom name="bean1_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean2" pos="0.015 -0.6 0.020">
      <freejoint name="bean2_free"/>
      <geom name="bean2_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean3" pos="0.045 -0.6 0.020">
      <freejoint name="bean3_free"/>
      <geom name="bean3_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean4" pos="-0.045 -0.6 0.030">
      <freejoint name="bean4_free"/>
      <geom name="bean4_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean5" pos="-0.015 -0.6 0.030">
      <freejoint name="bean5_free"/>
      <geom name="bean5_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean6" pos="0.015 -0.6 0.030">
      <freejoint name="bean6_free"/>
      <geom name="bean6_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
    <body name="bean7" pos="0.045 -0.6 0.030">
      <freejoint name="bean7_free"/>
      <geom name="bean7_geom" class="bean" type="capsule" size="0.0032 0.0018" euler="0 1.5707963 0"/>
    </body>
  </worldbody>
</mujoco>
