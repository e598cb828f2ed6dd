<?xml version="1.0"?>
<!-- The spinal loops of the standing cat hindlimb (limbs/cat_hindlimb_ground.xml with
     limbs/cat_stand.csv; README "The cat on the ground").

     Ib positive force feedback of the ankle extensors: each tendon organ of SOL, MG, LG and
     plantaris (plan) excites all four (homonymous and synergist Ib excitation, which replaces
     Ib inhibition in the stance of walking and standing cats: Pearson & Collins 1993; Prochazka,
     Gillard & Bennett 1997). Gain 0.00025 per pps from each source, threshold 0: at the stance
     their Ib fire 9.8, 47.3, 60.3 and 33.3 pps, which adds 0.038 to each extensor's excitation,
     0.25-0.46 of its total (drive plus reflex): the published range 0.2-0.5 (with the muscles
     calibrated for walking, issue 21, the held excitations are lower than with B.6's lengths, and
     the former 0.0005 would make SOL's share 0.92) (Donelan & Pearson 2004: loop
     gain 0.2-0.5 in MG; Yakovenko, Gritsenko & Prochazka 2004: Ia/Ib feedback at 30 % of the drive).
     Delay 30 ms, the 30-35 ms of those models.

     Ia stretch reflex of the knee extensors: each of VL, VM, VI excites itself from its
     spindle primary (homonymous monosynaptic excitation), delay 20 ms (the cat quadriceps'
     short-latency stretch reflex), gain 0.004 per pps, as the arm's. Thresholds at the Ia of the
     stance (sinew hold's, with the limb file's fusimotor drive of 70 pps): 147.5, 152.8, 168.1 pps
     (the vasti at 1.19-1.25 L0 there with the walking calibration's tendon lengths), so the loop is
     silent while the knee keeps its angle and acts when it flexes.

     Ia stretch reflex of the ankle extensors SOL, MG, LG, plantaris, the same way (homonymous,
     20 ms, 0.004 per pps, thresholds at their Ia of the stance without fusimotor drive: 57.8,
     73.1, 53.8, 79.8 pps). With the tendon lengths calibrated for walking (issue 21) these muscles
     stand at 1.13-1.21 L0 at the natural posture, on the descending limb of force-length, where
     their force falls as the ankle flexes: without this loop the limb sinks onto its ankle stop
     (ankle -114.6 deg, pelvis -19 mm at 10 s). -->
<reflexes>
  <reflex from="sol" afferent="ib" to="sol" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="sol" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="sol" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="sol" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="mg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="mg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="mg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="mg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="lg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="lg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="lg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="lg" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="sol" afferent="ib" to="plan" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="mg" afferent="ib" to="plan" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="lg" afferent="ib" to="plan" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="plan" afferent="ib" to="plan" gain="0.00025" delay="0.03" threshold="0.0"/>
  <reflex from="vl" afferent="ia" to="vl" gain="0.004" delay="0.02" threshold="147.5"/>
  <reflex from="vm" afferent="ia" to="vm" gain="0.004" delay="0.02" threshold="152.8"/>
  <reflex from="vi" afferent="ia" to="vi" gain="0.004" delay="0.02" threshold="168.1"/>
  <reflex from="sol" afferent="ia" to="sol" gain="0.004" delay="0.02" threshold="57.82"/>
  <reflex from="mg" afferent="ia" to="mg" gain="0.004" delay="0.02" threshold="73.09"/>
  <reflex from="lg" afferent="ia" to="lg" gain="0.004" delay="0.02" threshold="53.84"/>
  <reflex from="plan" afferent="ia" to="plan" gain="0.004" delay="0.02" threshold="79.83"/>
</reflexes>
