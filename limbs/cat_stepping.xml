<?xml version="1.0" encoding="UTF-8"?>
<!--
  cat_stepping: the locomotor controller that walks limbs/cat_treadmill.xml on its belt
  (README "The stepping cat"; python3 -m sinew.walk judges a run). Two phases, stance and swing,
  each with its own drive and reflexes; the transitions read the limb's own state.

  Where each choice comes from (limbs.md F.3 and F.5; the numbers were tuned, see below):
  * stance (E1 carried over, E2 yield, E3 propulsion): the ankle extensors SOL, MG, LG and plantaris
    and the knee extensors VL, VM, VI on through stance (Engberg & Lundberg 1969; Rossignol 1996),
    rectus femoris with them; the hip extensors BFa, SM, gluteals on through stance, weakly (the
    sled clamps the pelvis's pitch, so the hip needs little); the digital flexors FHL, FDL hold the
    toes on the belt. SOL is driven harder than its synergists (0.87 against 0.1 for MG, LG and
    plantaris, which the Ib loop adds to): it is recruited first and works near 80 % of its
    tetanic force in walking at every speed (Walmsley, Hodgson & Burke 1978).
    The hip flexors psoas and sartorius rise over the first 0.1 s of stance and stay on to
    lift-off. F.5 has them start near the end of stance; here the sled clamps the pelvis's pitch,
    and with the paw behind the hip its reaction extends the hip, which the flexors must hold
    (the standing drive limbs/cat_stand.csv, static optimisation, needs them too: psoas 0.24,
    sartorius 0.33, rectus femoris 0.55); and they must be active at lift-off: in this model
    they act slowly (about 80 ms to force) and psoas has a 1-3 mm hip moment arm, so a flexor
    burst that began at lift-off could not reverse the hip in time.
  * stance reflexes: Ib positive force feedback among the ankle extensors (each of the four Ib
    excites all four, 30 ms; Pearson & Collins 1993; Prochazka, Gillard & Bennett 1997; Donelan &
    Pearson 2004), the semantics and delay of limbs/cat_stand_reflex.xml, at 0.0001 per pps (the
    search's floor: more gain keeps the extensors loaded longer, ends stance later in the belt's
    sweep and lowers SOL's peak; at 0.00025, the standing file's, SOL peaks at 0.56 F0); and the
    vasti's Ia stretch reflex (homonymous, 20 ms) with the thresholds of limbs/cat_stand_reflex.xml
    (their Ia at the standing posture), so that it acts when the knee yields below that angle.
  * stance -> swing: the hip extended past a threshold AND the ankle extensors' Ib (summed, read
    30 ms late as a reflex would) fallen below a threshold: Ekeberg & Pearson 2005's unloading
    rule; a time bound ends a stance that never unloads. The hip is past -60 deg whenever the
    extensors unload, so the Ib term times every lift-off (README "The stepping cat").
  * swing (F, then E1): psoas and sartorius on hard for the first part of swing, then off; TA and
    EDL through swing (ankle dorsiflexion and digit extension for clearance: F.5); the knee
    extensors and then the ankle extensors switch on in late swing, before the paw lands (E1
    pre-activation, F.5).
  * swing -> stance: paw contact (either pad), once a minimum swing time has passed (a toe that
    brushes the belt just after lift-off does not end the swing).

  Tuned (every level, time and threshold below): by hand from the draft, then by a random
  coordinate search over these values with the pelvis sled of cat_treadmill.xml, scored on
  sinew.walk's criteria (periodic cycle, no joint on a stop, pelvis height, cycle 0.6-0.8 s,
  stance 60-70 %, vertical reaction 0.4-0.6 body weight, braking then propulsion, SOL's peak
  force, MG's yield, and the controller's stance agreeing with the loaded paw), at belts 0.6,
  0.64 and 0.7 m/s and, weighted less, 0.4 and 0.9. Excitations stay at or below 0.6 except SOL
  in stance (0.866, Walmsley above), the hip flexors (0.854 in stance, 0.945 in early swing),
  TA (0.667) and EDL (0.8) in swing.
-->
<controller initial="swing">
  <!-- stance: E1 to E3 (the drive is a constant level, or rises with the time since touchdown) -->
  <phase name="stance">
    <drive muscles="sol" level="0.866"/>
    <drive muscles="mg lg plan" level="0.100"/>
    <drive muscles="vl vm vi" level="0.339"/>
    <drive muscles="rf" level="0.600"/>
    <drive muscles="bfa sm gmax gmed" level="0.067"/>
    <drive muscles="fhl fdl" level="0.500"/>
    <drive muscles="psoas sart" t="0 0.011 0.100" u="0 0 0.854"/>
    <reflex from="sol" afferent="ib" to="sol" gain="0.000100" delay="0.03"/>
    <reflex from="sol" afferent="ib" to="mg" gain="0.000100" delay="0.03"/>
    <reflex from="sol" afferent="ib" to="lg" gain="0.000100" delay="0.03"/>
    <reflex from="sol" afferent="ib" to="plan" gain="0.000100" delay="0.03"/>
    <reflex from="mg" afferent="ib" to="sol" gain="0.000100" delay="0.03"/>
    <reflex from="mg" afferent="ib" to="mg" gain="0.000100" delay="0.03"/>
    <reflex from="mg" afferent="ib" to="lg" gain="0.000100" delay="0.03"/>
    <reflex from="mg" afferent="ib" to="plan" gain="0.000100" delay="0.03"/>
    <reflex from="lg" afferent="ib" to="sol" gain="0.000100" delay="0.03"/>
    <reflex from="lg" afferent="ib" to="mg" gain="0.000100" delay="0.03"/>
    <reflex from="lg" afferent="ib" to="lg" gain="0.000100" delay="0.03"/>
    <reflex from="lg" afferent="ib" to="plan" gain="0.000100" delay="0.03"/>
    <reflex from="plan" afferent="ib" to="sol" gain="0.000100" delay="0.03"/>
    <reflex from="plan" afferent="ib" to="mg" gain="0.000100" delay="0.03"/>
    <reflex from="plan" afferent="ib" to="lg" gain="0.000100" delay="0.03"/>
    <reflex from="plan" afferent="ib" to="plan" gain="0.000100" delay="0.03"/>
    <reflex from="vl" afferent="ia" to="vl" gain="0.00577" delay="0.02" threshold="147.5"/>
    <reflex from="vm" afferent="ia" to="vm" gain="0.00577" delay="0.02" threshold="152.8"/>
    <reflex from="vi" afferent="ia" to="vi" gain="0.00577" delay="0.02" threshold="168.1"/>
    <transition to="swing" when="all">
      <joint name="hip_flexion" below="-60.00"/>
      <afferent muscles="sol mg lg plan" type="ib" delay="0.03" below="182.79"/>
    </transition>
    <transition to="swing"><time above="0.642"/></transition>
  </phase>
  <!-- swing: F (hip flexors, TA, EDL), then E1 (knee, then ankle extensors before landing) -->
  <phase name="swing">
    <drive muscles="psoas sart" t="0 0.055 0.201" u="0.945 0.945 0"/>
    <drive muscles="ta" level="0.667"/>
    <drive muscles="edl" level="0.800"/>
    <drive muscles="vl vm vi" t="0 0.111 0.161" u="0 0 0.548"/>
    <drive muscles="sol mg lg plan" t="0 0.099 0.149" u="0 0 0.384"/>
    <transition to="stance" when="all">
      <time above="0.112"/>
      <contact names="mtp_pad toe_pad" touching="1"/>
    </transition>
  </phase>
</controller>
