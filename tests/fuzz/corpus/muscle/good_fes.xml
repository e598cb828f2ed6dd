<?xml version="1.0"?>
<!-- the example muscle under intramuscular FES, 8 units per type -->
<muscle name="example_fes" mass="0.150" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="fes" fiber_types="../../muscles/fiber_types.xml">
  <fibers type="slow" fraction="0.5" units="8"/>
  <fibers type="fast" fraction="0.5" units="8"/>
</muscle>
