<?xml version="1.0"?>
<!-- planar_arm's segments (limbs.md A.3) with joint ranges wide enough that a free swing never
     meets a stop, no damping and no muscles: the energy-conservation fixture -->
<limb name="arm_no_limits" planar="true" gravity="0 -9.8066 0" fiber_types="../muscles/fiber_types.xml">
  <body name="base" pos="0 0.8 0">
    <body name="r_humerus" pos="-0.017545 -0.007 0" mass="1.864572" com="0 -0.180496 0"
          inertia="0.01481 0.004551 0.013193">
      <joint name="r_shoulder_elev" axis="0 0 1" range="-170 170" init="0"/>
      <body name="r_ulna_radius_hand" pos="0.0061 -0.2904 0" mass="1.534315" com="0 -0.181479 0"
            inertia="0.019281 0.001571 0.020062">
        <joint name="r_elbow_flex" axis="0 0 1" range="-170 170" init="0"/>
      </body>
    </body>
  </body>
</limb>
