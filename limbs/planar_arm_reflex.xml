<?xml version="1.0"?>
<!-- The stretch reflex of the elbow flexors: each flexor's spindle primary (Ia) afferent
     excites its own motoneurons (homonymous monosynaptic excitation) after the spinal loop
     delay. Delay 25 ms: the short-latency (M1) stretch response of human biceps appears
     20-25 ms after a stretch (Lee & Tatton 1975; Matthews 1991). Threshold 60 pps, chosen
     against the held Ia: at the elbow-90-deg hold of the README's experiment (sinew run
     with a hold and a co-contraction floor of 0.05, with limbs/planar_arm_fusimotor.csv) the flexors' Ia is
     38.7 (BICshort), 57.6 (BIClong) and 50.4 pps (BRA), so the loop is silent at the hold and
     only stretch drives it. Gain 0.004 per pps: 50 pps above threshold adds 0.2 to the
     excitation. Used with limbs/planar_arm_perturb.csv (README: "Reflexes and
     perturbations"). -->
<reflexes>
  <reflex from="BIClong" afferent="ia" to="BIClong" gain="0.004" delay="0.025" threshold="60"/>
  <reflex from="BICshort" afferent="ia" to="BICshort" gain="0.004" delay="0.025" threshold="60"/>
  <reflex from="BRA" afferent="ia" to="BRA" gain="0.004" delay="0.025" threshold="60"/>
</reflexes>
