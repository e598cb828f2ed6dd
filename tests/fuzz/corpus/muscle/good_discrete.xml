<?xml version="1.0"?>
<!-- the example muscle with discrete recruitment, 10 units per type -->
<muscle name="example_discrete" mass="0.150" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="discrete" fiber_types="../../muscles/fiber_types.xml">
  <fibers type="slow" fraction="0.5" units="10"/>
  <fibers type="fast" fraction="0.5" units="10"/>
</muscle>
