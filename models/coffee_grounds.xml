<!-- Ground coffee for coffee_task.xml: 16 clumps (2 per bean of coffee_beans.xml), spheres of
     2.5 mm radius and 0.075 g (half a bean's mass). They start parked out of sight, above the
     ceiling cameras, 5 cm apart; sim/coffee_grinder.h holds parked ones still and drops them from
     the grinder's spout. Size and mass: models/README.md. -->
<mujoco>
  <worldbody>
    <body name="grounds0" pos="-0.40 0.5 8">
      <freejoint name="grounds0_free"/>
      <geom name="grounds0_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds1" pos="-0.35 0.5 8">
      <freejoint name="grounds1_free"/>
      <geom name="grounds1_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds2" pos="-0.30 0.5 8">
      <freejoint name="grounds2_free"/>
      <geom name="grounds2_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds3" pos="-0.25 0.5 8">
      <freejoint name="grounds3_free"/>
      <geom name="grounds3_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds4" pos="-0.20 0.5 8">
      <freejoint name="grounds4_free"/>
      <geom name="grounds4_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds5" pos="-0.15 0.5 8">
      <freejoint name="grounds5_free"/>
      <geom name="grounds5_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds6" pos="-0.10 0.5 8">
      <freejoint name="grounds6_free"/>
      <geom name="grounds6_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds7" pos="-0.05 0.5 8">
      <freejoint name="grounds7_free"/>
      <geom name="grounds7_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds8" pos="0.00 0.5 8">
      <freejoint name="grounds8_free"/>
      <geom name="grounds8_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds9" pos="0.05 0.5 8">
      <freejoint name="grounds9_free"/>
      <geom name="grounds9_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds10" pos="0.10 0.5 8">
      <freejoint name="grounds10_free"/>
      <geom name="grounds10_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds11" pos="0.15 0.5 8">
      <freejoint name="grounds11_free"/>
      <geom name="grounds11_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds12" pos="0.20 0.5 8">
      <freejoint name="grounds12_free"/>
      <geom name="grounds12_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds13" pos="0.25 0.5 8">
      <freejoint name="grounds13_free"/>
      <geom name="grounds13_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds14" pos="0.30 0.5 8">
      <freejoint name="grounds14_free"/>
      <geom name="grounds14_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
    <body name="grounds15" pos="0.35 0.5 8">
      <freejoint name="grounds15_free"/>
      <geom name="grounds15_geom" class="bean" type="sphere" size="0.0025" mass="0.000075" friction="0.8 0.01 0.003" rgba="0.45 0.3 0.18 1"/>
    </body>
  </worldbody>
</mujoco>
