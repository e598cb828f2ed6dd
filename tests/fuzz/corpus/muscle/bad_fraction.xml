<?xml version="1.0"?>
<muscle name="bad" mass="0.15" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="continuous" fiber_types="../../muscles/fiber_types.xml">
  <fibers type="slow" fraction="0.5"/>
  <fibers type="fast" fraction="1.5"/>
</muscle>
