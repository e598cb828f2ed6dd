<?xml version="1.0"?>
<!-- units="0" would silently be the default 10 -->
<muscle name="example_discrete" mass="0.150" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="discrete" fiber_types="../../muscles/fiber_types.xml">
  <fibers type="slow" fraction="0.5" units="0"/>
  <fibers type="fast" fraction="0.5" units="10"/>
</muscle>
