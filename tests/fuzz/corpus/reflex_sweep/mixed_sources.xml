<reflexes>
  <reflex from="BIClong" afferent="ia" to="BIClong" gain="0.004" delay="0.025" threshold="100"/>
  <reflex from="BIClong" afferent="ia" to="TRIlong" gain="-0.002" delay="0.005" threshold="10"/>
  <reflex from="BIClong" afferent="ib" to="BRA" gain="0.001" delay="0.04"/>
  <reflex from="TRIlong" afferent="ii" to="BICshort" gain="0.003" delay="0.0"/>
  <reflex from="BRA" afferent="ii" to="BRA" gain="0.002" delay="0.013" threshold="5"/>
</reflexes>
