<?xml version="1.0"?>
<!-- The stretch reflex of the elbow flexors: each flexor's spindle primary (Ia) afferent
     excites its own motoneurons (homonymous monosynaptic excitation) after the spinal loop
     delay. Delay 25 ms: the short-latency (M1) stretch response of human biceps appears
     20-25 ms after a stretch (Lee & Tatton 1975; Matthews 1991). Threshold 100 pps: the
     flexors' Ia fires below it at the held posture with a 0.05 excitation, so only stretch
     beyond that drives the loop. Gain 0.004 per pps: 50 pps of extra Ia discharge adds 0.2 to
     the excitation. Used with limbs/planar_arm_perturb.csv (README: "Reflexes and
     perturbations"). -->
<reflexes>
  <reflex from="BIClong" afferent="ia" to="BIClong" gain="0.004" delay="0.025" threshold="100"/>
  <reflex from="BICshort" afferent="ia" to="BICshort" gain="0.004" delay="0.025" threshold="100"/>
  <reflex from="BRA" afferent="ia" to="BRA" gain="0.004" delay="0.025" threshold="100"/>
</reflexes>
