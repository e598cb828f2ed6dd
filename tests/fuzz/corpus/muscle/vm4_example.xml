<?xml version="1.0" encoding="UTF-8"?>
<!--
  The VM4 / MSMS example muscle (virtual-muscle.md §7, MSMS-DB): M = 150 g, L0 = 6.8 cm,
  L0T = 24.1 cm, L_path,max = 31.8 cm, which give PCSA = 20.810 cm^2, F0 = 661.7647 N and
  L_max = 1.285185 L0. Half slow, half fast, continuous (Song 2008) recruitment.
-->
<muscle name="vm4_example" mass="0.150" l0="0.068" l0t="0.241" lmt_max="0.318"
        recruitment="continuous" ur="0.8">
  <fibers type="slow" fraction="0.5" threshold="0.001"/>
  <fibers type="fast" fraction="0.5" threshold="0.4"/>
</muscle>
