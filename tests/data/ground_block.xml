<limb name="block" planar="true" gravity="0 -9.8066 0" fiber_types="../../muscles/fiber_types.xml">
  <body name="block" mass="0.5" com="0 0 0" inertia="1e-4 1e-4 1e-4">
    <support axes="x y" x_range="-10 10" y_range="-1 1" y_init="0"/>
    <geom type="sphere" radius="0.02"/>
  </body>
  <ground height="-0.02" mu="0.5" stiffness="2500" damping="15" belt="0.5"/>
  <contact name="pad" body="block" pos="0 0 0" radius="0.02"/>
</limb>
