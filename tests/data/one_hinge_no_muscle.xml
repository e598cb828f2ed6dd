<?xml version="1.0"?>
<!-- one body on one hinge and no muscles: a passive pendulum (issue 18, High 1: such a limb
     runs everywhere, its muscle outputs empty) -->
<limb name="one_hinge" planar="true" gravity="0 -9.8066 0" fiber_types="../../muscles/fiber_types.xml">
  <body name="base" pos="0 0.8 0">
    <body name="rod" pos="0 0 0" mass="1.5" com="0 -0.2 0" inertia="0.02 0.002 0.02">
      <joint name="hinge" axis="0 0 1" range="-120 120" init="30" damping="0.05"/>
    </body>
  </body>
</limb>
