<?xml version="1.0" encoding="UTF-8"?>
<!--
  cat_hindlimb_ground: limbs/cat_hindlimb.xml (every segment, joint and muscle as there; see its
  header for the sources) on the ground, as a one-hindlimb treadmill rig (hindlimb-only treadmill
  walking with the forelimbs on a stationary platform: limbs.md F.2, Frigon lab 2022):

  * The pelvis rides a sled (<support>): a horizontal slide pelvis_x, held over the belt by a
    spring, and a vertical slide pelvis_y; its pitch is clamped. Body 0 is the world.
  * Weight: the pelvis, sled and limb stand for the hindquarters of a 3 kg cat (29.4 N): 1.2 kg,
    40 % of the body (cats carry about 60 % of their weight on the forelimbs; approximate). The
    sled's lift carries 0.375 of that weight, the share this one hindlimb does not carry, so the
    paw bears 7.35 N = 0.25 body weight standing: the stance load stored in the Neuromechanic
    model (limbs.md D: 7.9 N on one hindlimb, about a quarter of a 3.2 kg cat). Pelvis mass
    1.2 kg - 0.2532 kg of limb; its COM is the model's (B.3).
  * A digitigrade foot: a digits segment on a metatarsophalangeal hinge mtp_extension at the
    foot's distal end (the MTP, B.3). The model has no toes (limbs.md B.3: UNCONFIRMED); the
    segment is 25 mm and 5 g, limbs.md's rough starting point (25-30 mm, 5-10 g), COM at 10 mm.
    mtp_extension: 0 with the digits in line with the metatarsals, positive in dorsiflexion
    (anatomical MTP extension); the dorsal included angle is 180 deg - mtp_extension. Passive
    stiffness 0.01 N m/rad about 0 (the MuJoCo cat models', limbs.md F.2), damping 5e-4 N m s/rad.
    init 65.985 deg puts the digits level at the natural posture.
  * FDL and FHL (plantar) and EDL (dorsal) cross the MTP to the digits (limbs.md B.3's advice):
    FDL and FHL wrap under the MTP on a 5 mm circle (the plantar sesamoids' bed; a moment arm
    of 5 mm, as the cat's digital flexors have about) to an insertion on the digits; EDL gains a
    via point on the MTP's dorsal side and its last point, beyond the MTP in the 3-D file, moves
    onto the digits. Their paths
    across the ankle are unchanged, so are their ankle moment arms; each tendon slack length
    l0t grows by what the path gains at the natural posture with the digits level, so the
    fascicles work where they do in cat_hindlimb.xml.
  * Fusimotor drive: gamma_dynamic = gamma_static = 70 pps on the knee extensors VL, VM, VI,
    a tonic drive of standing (cat fusimotor neurons fire tens of pps in posture: the ranges of
    spindle.md), which puts their Ia at 148-168 pps at the standing posture (74-95 pps without
    it), where the stretch reflex of limbs/cat_stand_reflex.xml acts. With B.6's tendon lengths
    their spindles were silent there (0.89-0.92 L0) without the drive; with the walking
    calibration (issue 21) they stand at 1.19-1.25 L0.
  * Contacts: the metatarsal (MTP) pad, a 4 mm sphere at the MTP, and the toe pads, a 4 mm
    sphere 20 mm along the digits; both touch when the digits are level. Ground defaults: mu 0.8,
    2.5 kN/m and 15 N s/m per sphere (limbs.md F.1). The ground is 4 mm below the MTP at the
    natural posture with pelvis_y = 0; the limb starts 5 mm above it and is lowered onto it.
-->
<limb name="cat_hindlimb_ground" planar="true" gravity="0 -9.8066 0" fiber_types="../muscles/fiber_types.xml">
  <body name="pelvis" pos="0 0 0" mass="0.9468" com="-0.0241 -0.0221 0" inertia="1e-3 1e-3 1e-3">
    <support axes="x y" lift="0.375"
             x_range="-0.3 0.3" x_init="0" x_stiffness="100" x_damping="5"
             y_range="-0.12 0.06" y_init="0.005" y_rest="0" y_stiffness="100" y_damping="5"/>
    <geom type="sphere" radius="0.012" pos="-0.024 -0.022 0"/>
    <body name="thigh" pos="-0.0200 -0.0348 0" mass="0.1695" com="0.0496 -0.0121 0"
          inertia="9.450e-5 1.0486e-4 1.7123e-4">
      <joint name="hip_flexion" axis="0 0 1" offset="-0.893" range="-110.5 -0.5" init="-60.49" damping="0.002"/>
      <geom type="capsule" from="0 0 0" to="0.09725 0 0" radius="0.009"/>
      <body name="shank" pos="0.09725 0 0" mass="0.0588" com="0.0510 -0.0034 0"
            inertia="7.638e-6 4.270e-5 4.476e-5">
        <joint name="knee_extension" axis="0 0 1" offset="-2.440" range="-121.2 -5.9" init="-82.0" damping="0.002"/>
        <geom type="capsule" from="0 0 0" to="0.11616 0 0" radius="0.006"/>
        <body name="foot" pos="0.11616 0 0" mass="0.02044" com="0.0407 -0.0094 0"
              inertia="7.58e-7 1.7534e-5 1.7533e-5">
          <joint name="ankle_extension" axis="0 0 1" sign="-1" offset="1.838" range="-118.0 -8.1" init="-78.0" damping="0.002"/>
          <geom type="capsule" from="0 0 0" to="0.07183 0 0" radius="0.005"/>
          <!-- the paw: the metatarsophalangeal joint at the foot segment's distal end (B.3) -->
          <site name="paw" pos="0.07183 0 0"/>
          <!-- the flexor tendons' bed under the MTP (the plantar sesamoids): FHL and FDL wrap on it -->
          <wrap name="mtp" type="circle" center="0.07183 0 0" radius="0.005"/>
          <body name="digits" pos="0.07183 0 0" mass="0.005" com="0.010 0 0" inertia="2e-8 2.6e-7 2.6e-7">
            <joint name="mtp_extension" axis="0 0 1" range="-30 100" init="65.985" damping="0.0005" stiffness="0.01" rest="0"/>
            <geom type="capsule" from="0 0 0" to="0.025 0 0" radius="0.004"/>
            <site name="toe" pos="0.025 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </body>
  <!-- psoas (psoas (iliopsoas)): Fmax 122.0 N, Lopt 21.2 mm, Lts95 re-based 41.5 mm, pennation 5 deg -->
  <muscle name="psoas" mass="0.0086213" l0="0.0212" l0t="0.04358" pennation="0.087266" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="0.02550 0.00110 0"/>
      <point body="thigh" pos="0.00361 -0.00284 0"/>
    </path>
  </muscle>
  <!-- sart (sartorius): Fmax 20.1 N, Lopt 116.7 mm, Lts95 re-based 1.1 mm, pennation 0 deg -->
  <muscle name="sart" mass="0.0078189" l0="0.1167" l0t="0.00116" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.00210 -0.02010 0"/>
      <point body="thigh" pos="0.09962 0.01130 0"/>
    </path>
  </muscle>
  <!-- rf (rectus femoris): Fmax 122.0 N, Lopt 21.2 mm, Lts95 re-based 112.3 mm, pennation 7 deg -->
  <muscle name="rf" mass="0.0086213" l0="0.0212" l0t="0.11792" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.02120 -0.02830 0"/>
      <point body="thigh" pos="0.10331 0.01512 0"/>
      <point body="shank" pos="0.00693 0.01215 0"/>
    </path>
  </muscle>
  <!-- vl (vastus lateralis), L0T calibrated for walking (issue 21): F0 147.0 N, L0 30.2 mm (B.6: Fmax, Lopt; no measured
       cat vasti architecture was accessible), L0T 93.29 mm (B.6 rule: 102.37 mm, the fascicle at 0.70 L0 in stance
       fully
       active), pennation 17 deg. l0t chosen on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.975 L0 at mid-stance. -->
  <muscle name="vl" gamma_dynamic="70" gamma_static="70" mass="0.0147980" l0="0.0302" l0t="0.09329" pennation="0.296706" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="thigh" pos="-0.00152 0.00058 0"/>
      <point body="thigh" pos="0.10167 0.01320 0"/>
      <point body="shank" pos="0.00693 0.01215 0"/>
    </path>
  </muscle>
  <!-- vm (vastus medialis), L0T calibrated for walking (issue 21): F0 61.1 N, L0 29.8 mm (B.6: Fmax, Lopt; no measured
       cat vasti architecture was accessible), L0T 78.06 mm (B.6 rule: 86.73 mm, the fascicle at 0.70 L0 in stance
       fully
       active), pennation 17 deg. l0t chosen on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.975 L0 at mid-stance. -->
  <muscle name="vm" gamma_dynamic="70" gamma_static="70" mass="0.0060693" l0="0.0298" l0t="0.07806" pennation="0.296706" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="thigh" pos="0.01241 0.00119 0"/>
      <point body="thigh" pos="0.10402 0.01052 0"/>
      <point body="shank" pos="0.00693 0.01215 0"/>
    </path>
  </muscle>
  <!-- vi (vastus intermedius), L0T calibrated for walking (issue 21): F0 40.8 N, L0 25.0 mm (B.6: Fmax, Lopt; no measured
       cat vasti architecture was accessible), L0T 82.55 mm (B.6 rule: 90.93 mm, the fascicle at 0.70 L0 in stance
       fully
       active), pennation 7 deg. l0t chosen on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.975 L0 at mid-stance. -->
  <muscle name="vi" gamma_dynamic="70" gamma_static="70" mass="0.0034000" l0="0.0250" l0t="0.08255" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.50"/>
    <fibers type="fast" fraction="0.50"/>
    <path>
      <point body="thigh" pos="0.01343 0.00251 0"/>
      <point body="thigh" pos="0.10216 0.01348 0"/>
      <point body="shank" pos="0.00693 0.01215 0"/>
    </path>
  </muscle>
  <!-- bfa (biceps femoris anterior): Fmax 47.0 N, Lopt 38.2 mm, Lts95 re-based 75.6 mm, pennation 14 deg -->
  <muscle name="bfa" mass="0.0059847" l0="0.0382" l0t="0.07938" pennation="0.244346" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.05170 -0.04500 0"/>
      <point body="thigh" pos="0.10314 -0.01527 0"/>
    </path>
  </muscle>
  <!-- bfp (biceps femoris posterior): Fmax 170.0 N, Lopt 40.8 mm, Lts95 re-based 80.8 mm, pennation 14 deg -->
  <muscle name="bfp" mass="0.0231200" l0="0.0408" l0t="0.08484" pennation="0.244346" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.05170 -0.04500 0"/>
      <point body="shank" pos="0.03219 0.00551 0"/>
      <point body="shank" pos="0.03273 0.01175 0"/>
    </path>
  </muscle>
  <!-- sm (semimembranosus): Fmax 77.3 N, Lopt 81.0 mm, Lts95 re-based 20.1 mm, pennation 0 deg -->
  <muscle name="sm" mass="0.0208710" l0="0.0810" l0t="0.02111" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.04620 -0.04970 0"/>
      <point body="shank" pos="0.00559 -0.00336 0"/>
    </path>
  </muscle>
  <!-- st: this geometry sweeps its path over 93-154 mm for Lopt 33.5 mm, so L_max comes out
       2.05 L0 and walking postures stretch the fascicle near 2 L0, past where the slow fibres'
       n_f would turn negative (sinew floors n_f there; FL is then ~0). The model's st
       architecture is its own (limbs.md B.6): treat its active force at long lengths with care. -->
  <!-- st (semitendinosus): Fmax 88.2 N, Lopt 33.5 mm, Lts95 re-based 85.0 mm, pennation 0 deg -->
  <muscle name="st" mass="0.0098490" l0="0.0335" l0t="0.08925" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.05430 -0.04980 0"/>
      <point body="shank" pos="0.03564 -0.00305 0"/>
      <point body="shank" pos="0.03080 0.01195 0"/>
    </path>
  </muscle>
  <!-- grac (gracilis): Fmax 30.2 N, Lopt 71.2 mm, Lts95 re-based 42.3 mm, pennation 0 deg -->
  <muscle name="grac" mass="0.0071675" l0="0.0712" l0t="0.04441" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="pelvis" pos="-0.04440 -0.05130 0"/>
      <point body="shank" pos="0.02934 0.01264 0"/>
    </path>
  </muscle>
  <!-- gmax (gluteus maximus): Fmax 12.0 N, Lopt 24.2 mm, Lts95 re-based 23.7 mm, pennation 0 deg -->
  <muscle name="gmax" mass="0.0009680" l0="0.0242" l0t="0.02489" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.00460 -0.02170 -0.0292"/>
      <point body="thigh" pos="-0.00879 0.00136 0.0134"/>
    </path>
  </muscle>
  <!-- sol (soleus), calibrated for walking (issue 21): F0 20.8 N, L0 38.0 mm, L0T 62.71 mm, pennation 7 deg.
       F0: Spector et al. 1980 (J Neurophysiol 44:951) P0 20.8 N (B.6 Fmax 20.5 N). L0: Scott & Loeb 1995
       (J Morphol 224:73) optimal fascicle length 38 mm, measured at the optimum under load; B.6 Lopt 46.1 mm
       was above every measured value (Spector 36.6 mm and Sacks & Roy 1982 41.7 mm are fibre lengths at
       fixation, Herzog & Leonard 2002 42.9 mm another preparation). Scott & Loeb's 27 mm is the free
       tendon alone; VM's L0T is all series elastic tissue (tendon and aponeurosis) at F0, so it is
       n on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.99 L0 at mid-stance (t = 0.3 s),
       the tendon taut through stance. mass from F0 at 31.8 N/cm^2 (2.63 g; Spector 3.31 g): force kept. -->
  <muscle name="sol" mass="0.0026347" l0="0.0380" l0t="0.06271" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="1"/>
    <path>
      <point body="shank" pos="0.01428 -0.00090 0"/>
      <point body="foot" pos="-0.01353 -0.00282 0"/>
    </path>
  </muscle>
  <!-- mg (medial gastrocnemius), calibrated for walking (issue 21): F0 96.6 N, L0 20.1 mm, L0T 98.88 mm,
       pennation 21 deg (Spector 21.4). F0 and L0: Spector et al. 1980 P0 96.6 N, fibre 20.1 mm (B.6: 90.2 N,
       23.1 mm). Mass and force disagree at VM's 31.8 N/cm^2: Spector's 9.80 g would give 146 N (the
       cat's measured specific tension is 21-24 N/cm^2). The force is kept, since forces and the ground
       reaction are what the walk is validated on: mass = F0 / 31.8 N/cm^2 * L0 * 1.06 g/cm^3 = 6.47 g.
       n on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.99 L0 at mid-stance. -->
  <muscle name="mg" mass="0.0064722" l0="0.0201" l0t="0.09888" pennation="0.366519" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.25"/>
    <fibers type="fast" fraction="0.75"/>
    <path>
      <point body="thigh" pos="0.08830 0.00023 0"/>
      <point body="foot" pos="-0.01553 -0.00255 0"/>
    </path>
  </muscle>
  <!-- lg (lateral gastrocnemius), calibrated for walking (issue 21): F0 102.9 N, L0 27.1 mm (B.6: no measured
       LG architecture was accessible, so Fmax and Lopt are the Neuromechanic file's), L0T 92.35 mm (B.6 rule:
       98.28 mm, slack in stance), pennation 17 deg. l0t chosen on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.99 L0 at mid-stance. -->
  <muscle name="lg" mass="0.0092953" l0="0.0271" l0t="0.09235" pennation="0.296706" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.20"/>
    <fibers type="fast" fraction="0.80"/>
    <path>
      <point body="thigh" pos="0.08866 0.00261 0"/>
      <point body="foot" pos="-0.01508 -0.00097 0"/>
    </path>
  </muscle>
  <!-- plan (plantaris), calibrated for walking (issue 21): F0 76.8 N, L0 20.7 mm (B.6: no measured plantaris
       architecture was accessible, so Fmax and Lopt are the Neuromechanic file's), L0T 104.18 mm (B.6 rule:
       110.36 mm, slack in stance), pennation 14 deg. l0t chosen on the walking stride (limbs/cat_walk_kinematics.csv, sinew replay at full
       excitation, second cycle settled): fascicle 0.99 L0 at mid-stance. -->
  <muscle name="plan" mass="0.0052992" l0="0.0207" l0t="0.10418" pennation="0.244346" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.20"/>
    <fibers type="fast" fraction="0.80"/>
    <path>
      <point body="thigh" pos="0.08816 0.00277 0"/>
      <point body="foot" pos="-0.01508 -0.00691 0"/>
    </path>
  </muscle>
  <!-- ta (tibialis anterior): Fmax 26.2 N, Lopt 60.4 mm, Lts95 re-based 62.9 mm, pennation 7 deg -->
  <muscle name="ta" mass="0.0052749" l0="0.0604" l0t="0.06605" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.00864 0.01227 0"/>
      <point body="shank" pos="0.09958 0.00771 0"/>
      <point body="foot" pos="0.02296 -0.00443 0"/>
    </path>
  </muscle>
  <!-- edl (extensor digitorum longus): Fmax 21.5 N, Lopt 38.9 mm, Lts95 re-based 147.3 mm, pennation 8 deg -->
  <muscle name="edl" mass="0.0027878" l0="0.0389" l0t="0.15358" lmt_max="0.19593" pennation="0.139626" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.10"/>
    <fibers type="fast" fraction="0.90"/>
    <path>
      <point body="thigh" pos="0.09905 0.00283 0"/>
      <point body="shank" pos="0.01216 0.00646 0"/>
      <point body="shank" pos="0.09959 0.00683 0"/>
      <point body="foot" pos="0.01090 0.00672 0"/>
      <point body="foot" pos="0.06900 0.00500 0"/>
      <point body="digits" pos="0.01200 0.00300 0"/>
    </path>
  </muscle>
  <!-- fhl (flexor hallucis longus): Fmax 104.9 N, Lopt 85.1 mm, Lts95 re-based 25.7 mm, pennation 7 deg -->
  <muscle name="fhl" mass="0.0297566" l0="0.0851" l0t="0.12447" lmt_max="0.20405" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.01457 -0.00216 0"/>
      <point body="foot" pos="-0.00184 -0.00459 0"/>
      <wrap surface="mtp" dir="ccw"/>
      <point body="digits" pos="0.01800 -0.00350 0"/>
    </path>
  </muscle>
  <!-- fdl (flexor digitorum longus): Fmax 20.3 N, Lopt 22.8 mm, Lts95 re-based 122.4 mm, pennation 10 deg -->
  <muscle name="fdl" mass="0.0015428" l0="0.0228" l0t="0.17398" lmt_max="0.19035" pennation="0.174533" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.02749 0.00337 0"/>
      <point body="shank" pos="0.11738 -0.00153 0"/>
      <point body="foot" pos="0.01313 -0.00680 0"/>
      <point body="foot" pos="0.05126 -0.01181 0"/>
      <wrap surface="mtp" dir="ccw"/>
      <point body="digits" pos="0.01800 -0.00350 0"/>
    </path>
  </muscle>
  <!-- adf (adductor femoris): Fmax 102.0 N, Lopt 62.9 mm, Lts95 re-based 3.1 mm, pennation 0 deg -->
  <muscle name="adf" mass="0.0213860" l0="0.0629" l0t="0.00326" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.18"/>
    <fibers type="fast" fraction="0.82"/>
    <path>
      <point body="pelvis" pos="-0.03680 -0.05960 0"/>
      <point body="thigh" pos="0.05101 0.00024 0"/>
    </path>
  </muscle>
  <!-- adl (adductor longus): Fmax 11.3 N, Lopt 29.3 mm, Lts95 re-based 5.7 mm, pennation 0 deg -->
  <muscle name="adl" mass="0.0011036" l0="0.0293" l0t="0.00599" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.38"/>
    <fibers type="fast" fraction="0.62"/>
    <path>
      <point body="pelvis" pos="-0.02590 -0.05300 0"/>
      <point body="thigh" pos="0.04383 -0.00022 0"/>
    </path>
  </muscle>
  <!-- gmed (gluteus medius): Fmax 90.5 N, Lopt 19.2 mm, Lts95 re-based 19.2 mm, pennation 0 deg -->
  <muscle name="gmed" mass="0.0057920" l0="0.0192" l0t="0.02016" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.00470 0.00070 0"/>
      <point body="thigh" pos="-0.00489 -0.00178 0"/>
    </path>
  </muscle>
  <!-- gmin (gluteus minimus): Fmax 4.2 N, Lopt 13.5 mm, Lts95 re-based 10.2 mm, pennation 10 deg -->
  <muscle name="gmin" mass="0.0001890" l0="0.0135" l0t="0.01071" pennation="0.174533" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.00410 -0.00790 0"/>
      <point body="thigh" pos="-0.00572 0.00641 0"/>
    </path>
  </muscle>
  <!-- pb (peroneus brevis): Fmax 33.5 N, Lopt 9.7 mm, Lts95 re-based 106.6 mm, pennation 5 deg -->
  <muscle name="pb" mass="0.0010832" l0="0.0097" l0t="0.11193" pennation="0.087266" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.03179 -0.00057 0"/>
      <point body="shank" pos="0.11505 -0.00292 0"/>
      <point body="foot" pos="0.00374 -0.00154 0"/>
      <point body="foot" pos="0.02903 -0.00249 0"/>
    </path>
  </muscle>
  <!-- pec (pectineus): Fmax 10.6 N, Lopt 23.3 mm, Lts95 re-based 21.4 mm, pennation 0 deg -->
  <muscle name="pec" mass="0.0008233" l0="0.0233" l0t="0.02247" pennation="0.000000" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.02780 -0.04050 0"/>
      <point body="thigh" pos="0.04383 -0.00022 0"/>
    </path>
  </muscle>
  <!-- pl (peroneus longus): Fmax 16.3 N, Lopt 27.4 mm, Lts95 re-based 84.5 mm, pennation 7 deg -->
  <muscle name="pl" mass="0.0014887" l0="0.0274" l0t="0.08873" pennation="0.122173" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.01457 0.00356 0"/>
      <point body="shank" pos="0.10979 -0.00254 0"/>
      <point body="foot" pos="0.00768 -0.00380 0"/>
    </path>
  </muscle>
  <!-- pt (peroneus tertius): Fmax 16.0 N, Lopt 23.3 mm, Lts95 re-based 129.0 mm, pennation 5 deg -->
  <muscle name="pt" mass="0.0012427" l0="0.0233" l0t="0.13545" pennation="0.087266" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.02645 0.00135 0"/>
      <point body="shank" pos="0.11369 -0.00209 0"/>
      <point body="foot" pos="0.06042 -0.00783 0"/>
    </path>
  </muscle>
  <!-- pyr (piriformis): Fmax 26.1 N, Lopt 13.2 mm, Lts95 re-based 6.3 mm, pennation 5 deg -->
  <muscle name="pyr" mass="0.0011484" l0="0.0132" l0t="0.00662" pennation="0.087266" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.03250 -0.02450 -0.0041"/>
      <point body="thigh" pos="-0.00475 -0.00087 0.0107"/>
    </path>
  </muscle>
  <!-- qf (quadratus femoris): Fmax 40.5 N, Lopt 11.1 mm, Lts95 re-based 17.8 mm, pennation 12 deg -->
  <muscle name="qf" mass="0.0014985" l0="0.0111" l0t="0.01869" pennation="0.209440" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="pelvis" pos="-0.05270 -0.04730 0"/>
      <point body="thigh" pos="0.00241 -0.00746 0"/>
    </path>
  </muscle>
  <!-- tp (tibialis posterior): Fmax 40.6 N, Lopt 9.3 mm, Lts95 re-based 98.2 mm, pennation 14 deg -->
  <muscle name="tp" mass="0.0012586" l0="0.0093" l0t="0.10311" pennation="0.244346" recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.30"/>
    <fibers type="fast" fraction="0.70"/>
    <path>
      <point body="shank" pos="0.02126 0.00076 0"/>
      <point body="shank" pos="0.11437 -0.00077 0"/>
      <point body="foot" pos="0.01070 -0.00545 0"/>
    </path>
  </muscle>
  <!-- the ground and the paw's pads -->
  <ground height="-0.25504"/>
  <contact name="mtp_pad" body="foot" pos="0.07183 0 0" radius="0.004"/>
  <contact name="toe_pad" body="digits" pos="0.020 0 0" radius="0.004"/>
</limb>
