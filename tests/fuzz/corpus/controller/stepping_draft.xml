<controller initial="stance">
  <phase name="stance">
    <drive muscles="sol mg lg plan" level="0.25"/>
    <drive muscles="vl vm vi" level="0.15"/>
    <drive muscles="bfa sm gmax gmed" level="0.2"/>
    <reflex from="sol" afferent="ib" to="sol" gain="0.0005" delay="0.03"/>
    <transition to="swing" when="all">
      <joint name="hip_flexion" below="-68"/>
      <afferent muscles="sol mg lg plan" type="ib" below="200" delay="0.03"/>
    </transition>
    <transition to="swing"><time above="0.8"/></transition>
  </phase>
  <phase name="swing">
    <drive muscles="psoas sart" level="0.5"/>
    <drive muscles="st bfp" t="0 0.15 0.2" u="0.4 0.4 0"/>
    <drive muscles="ta" level="0.4"/>
    <drive muscles="vl vm vi" t="0 0.15 0.25" u="0 0 0.3"/>
    <transition to="stance" when="all">
      <time above="0.15"/>
      <contact names="mtp_pad toe_pad" touching="1"/>
    </transition>
  </phase>
</controller>
