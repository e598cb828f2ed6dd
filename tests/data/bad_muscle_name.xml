<?xml version="1.0"?>
<!-- a name with '=' and a newline: the CSV columns would not match the rows -->
<muscle name="a=b&#10;c" mass="0.150" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="continuous" fiber_types="../../muscles/fiber_types.xml">
  <fibers type="slow" fraction="0.5"/>
  <fibers type="fast" fraction="0.5"/>
</muscle>
