<!-- The coffee task's objects (thesis section 2.4.2, fig. 2.8): a table, a grinder, the "coffee
     machine" (an AeroPress brewing chamber standing on a mug, with the table tennis ball the cameras
     track on a rod at its side), and 8 coffee beans. Sizes, masses and friction with their sources:
     models/README.md, section "The coffee scene". Frames: W of models/README.md.
     The machine and the grinder are mocap bodies: sim/coffee_world.cc places them per trial without
     touching the model (they never move during a trial). Split into four includes, in this order, so
     that coffee_task.xml can share the room, the machine and the beans and use its own grinder. -->
<mujoco>
  <include file="coffee_room.xml"/>
  <include file="coffee_grinder.xml"/>
  <include file="coffee_machine.xml"/>
  <include file="coffee_beans.xml"/>
</mujoco>
