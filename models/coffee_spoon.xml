<!-- The spoon: an open scoop of the AeroPress scoop's size at the end of a 7 cm handle, welded to the
     arm's racket frame a_racket (= DH frame 7, the flange; z along the handle). wam_a.xml is shared
     with the table tennis scene and carries the racket; coffee.xml's defaults switch the blade's
     collision off and sim/coffee_world.cc hides its two visual discs, so the spoon takes its place.
     Spoon frame = flange frame: the scoop's floor normal ("up") is +x, the pouring lip is the +y
     wall's top edge (site spoon_lip), so rolling the flange about z by +angle tips the beans over
     the lip. Inner bowl: 4 cm along z (the lip is shorter than the chamber opening is wide, so every
     bean can fall inside), 5 cm along y, 2 cm deep. -->
<mujoco>
  <worldbody>
    <body name="spoon" pos="0 -1.5 1.5">
      <freejoint name="spoon_free"/>
      <geom name="spoon_handle" class="spoon" type="capsule" fromto="0 0 0.095 0 0 0.168" size="0.005" mass="0.004"/>
      <geom name="spoon_floor" class="spoon" type="box" size="0.002 0.029 0.022" pos="-0.002 0 0.19" mass="0.006"/>
      <geom name="spoon_wall_lip" class="spoon" type="box" size="0.012 0.002 0.022" pos="0.008 0.027 0.19" mass="0.002"/>
      <geom name="spoon_wall_back" class="spoon" type="box" size="0.012 0.002 0.022" pos="0.008 -0.027 0.19" mass="0.002"/>
      <geom name="spoon_wall_near" class="spoon" type="box" size="0.012 0.029 0.002" pos="0.008 0 0.168" mass="0.002"/>
      <geom name="spoon_wall_far" class="spoon" type="box" size="0.012 0.029 0.002" pos="0.008 0 0.212" mass="0.002"/>
      <site name="spoon_lip" pos="0.02 0.029 0.19"/>
      <site name="spoon_bowl" pos="0.002 0 0.19"/>
    </body>
  </worldbody>
  <equality>
    <!-- Stiff weld (time constant 2 ms = 2 physics steps, MuJoCo's safe minimum at dt = 1 ms). -->
    <weld name="spoon_to_flange" body1="spoon" body2="a_racket" relpose="0 0 0 1 0 0 0" solref="0.002 1"/>
  </equality>
</mujoco>
