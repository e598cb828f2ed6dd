<?xml version="1.0"?>
<!-- The spinal loops of the standing cat hindlimb (limbs/cat_hindlimb_ground.xml with
     limbs/cat_stand.csv; README "The cat on the ground").

     Ib positive force feedback of the ankle extensors: each tendon organ of SOL, MG, LG and
     plantaris (plan) excites all four (homonymous and synergist Ib excitation, which replaces
     Ib inhibition in the stance of walking and standing cats: Pearson & Collins 1993; Prochazka,
     Gillard & Bennett 1997). Gain 0.0005 per pps from each source, threshold 0: at the stance
     their Ib fire 10, 47, 58 and 40 pps, which adds 0.076 to each extensor's excitation, 0.27-0.46
     of its total (drive plus reflex): the published range 0.2-0.5 (Donelan & Pearson 2004: loop
     gain 0.2-0.5 in MG; Yakovenko, Gritsenko & Prochazka 2004: Ia/Ib feedback at 30 % of the drive).
     Delay 30 ms, the 30-35 ms of those models.

     Ia stretch reflex of the knee extensors: each of VL, VM, VI excites itself from its
     spindle primary (homonymous monosynaptic excitation), delay 20 ms (the cat quadriceps'
     short-latency stretch reflex), gain 0.004 per pps, as the arm's. Thresholds at the Ia of the
     stance (with the limb file's fusimotor drive of 70 pps): 47.7, 55.7, 59.1 pps, so the loop is
     silent while the knee keeps its angle and acts when it flexes. -->
<reflexes>
  <reflex from="sol" afferent="ib" to="sol" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="sol" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="sol" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="sol" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="mg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="mg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="mg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="mg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="lg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="lg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="lg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="lg" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="plan" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="plan" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="plan" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="plan" gain="0.0005" delay="0.03" threshold="0.0"/>
  <reflex from="vl" afferent="ia" to="vl" gain="0.004" delay="0.02" threshold="47.7"/>
  <reflex from="vm" afferent="ia" to="vm" gain="0.004" delay="0.02" threshold="55.7"/>
  <reflex from="vi" afferent="ia" to="vi" gain="0.004" delay="0.02" threshold="59.1"/>
</reflexes>
