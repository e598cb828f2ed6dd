<?xml version="1.0"?>
<!-- a feather-light lever (0.1 g, 1e-10 kg m^2) pulled by a full-size muscle: its passive
     force alone spins it past 1e4 rad/s within the first step; the blow-up fixture -->
<limb name="runaway" planar="true" gravity="0 0 0" fiber_types="../../muscles/fiber_types.xml">
  <body name="base">
    <body name="lever" pos="0 0 0" mass="0.0001" com="0.05 0 0" inertia="1e-10 1e-10 1e-10">
      <joint name="spin" axis="0 0 1" range="-170 170" init="0"/>
    </body>
  </body>
  <muscle name="puller" mass="0.15" l0="0.068" l0t="0.241" recruitment="continuous">
    <fibers type="fast" fraction="1"/>
    <path>
      <point body="base" pos="-0.30 0.01 0"/>
      <point body="lever" pos="0.02 0.01 0"/>
    </path>
  </muscle>
</limb>
