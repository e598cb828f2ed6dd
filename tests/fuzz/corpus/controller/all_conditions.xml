<controller initial="b">
  <phase name="a">
    <drive muscles="sol mg" t="0 0.1 0.2" u="0 0.5 0.1"/>
    <reflex from="vl" afferent="ia" to="vl" gain="0.004" delay="0.02" threshold="40"/>
    <transition to="b" when="any">
      <joint name="knee_extension" above="-40"/>
      <force muscles="sol mg" below="2"/>
      <time above="0.4"/>
    </transition>
  </phase>
  <phase name="b">
    <drive muscles="ta" level="0.3"/>
    <transition to="a">
      <contact names="toe_pad" touching="0"/>
      <afferent muscles="sol" type="ii" delay="0.01" above="5"/>
      <joint name="pelvis_y" below="0.01"/>
    </transition>
  </phase>
</controller>
