<?xml version="1.0"?>
<!-- two joints of one name -->
<limb name="arm_no_limits" planar="true" gravity="0 -9.8066 0" fiber_types="../../muscles/fiber_types.xml">
  <body name="base" pos="0 0.8 0">
    <body name="r_humerus" pos="-0.017545 -0.007 0" mass="1.864572" com="0 -0.180496 0"
          inertia="0.01481 0.004551 0.013193">
      <joint name="r_shoulder_elev" axis="0 0 1" range="-170 170" init="0"/>
      <body name="r_ulna_radius_hand" pos="0.0061 -0.2904 0" mass="1.534" com="0 -0.181479 0"
            inertia="0.019281 0.001571 0.020062">
        <joint name="r_shoulder_elev" axis="0 0 1" range="-170 170" init="0"/>
      </body>
    </body>
  </body>
  <muscle name="flexor" mass="0.15" l0="0.068" l0t="0.241" recruitment="continuous">
    <fibers type="slow" fraction="0.5"/>
    <fibers type="fast" fraction="0.5"/>
    <path>
      <point body="base" pos="0.02 -0.05 0"/>
      <point body="r_ulna_radius_hand" pos="0.03 -0.05 0"/>
    </path>
  </muscle>
</limb>
