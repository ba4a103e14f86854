<!-- The 8 coffee beans of both coffee scenes (free capsules; sim/coffee_world.cc lays them in the
     scoop at reset). Size, mass and friction: models/README.md. -->
<mujoco>
  <worldbody>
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
