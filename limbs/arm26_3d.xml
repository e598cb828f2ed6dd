<?xml version="1.0" encoding="UTF-8"?>
<!--
  arm26_3d: imported by sinew import-osim from limbs/arm26.osim (OpenSim model 'arm26').
  Credits: The OpenSim Development Team (Reinbolt, J; Seth, A; Habib, A; Hamner, S) adapted from a model originally created by Kate Holzbaur (11/22/04) License: Creative Commons (CCBY 3.0). You are free to distribute, remix, tweak, and build upon this work, even commercially, as long as you credit us for the original creation. http://creativecommons.org/licenses/by/3.0/
  Publications: Holzbaur, K.R.S., Murray, W.M., Delp, S.L. A Model of the Upper Extremity for Simulating Musculoskeletal Surgery and Analyzing Neuromuscular Control. Annals of Biomedical Engineering, vol 33, pp 829–840, 2005

  Frames: every body's frame is parallel to the world's with all hinge angles 0 (OpenSim's
  reference pose), its origin at its joint's centre; bodies welded to their parent are merged
  into it. Joints keep OpenSim's coordinate names, ranges (within +-179 deg) and defaults;
  damping 0.05 N m s/rad is sinew's choice (OpenSim has none). Capsules are drawn from each
  joint to the next joint, or to twice the COM on a last body.
  Muscles, Virtual Muscle parameters (limbs.md A.5):
  - mass = F0 / (31.8 N/cm^2) * L0 * 1.06 g/cm^3, so that VM's F0 equals max_isometric_force;
  - l0 = optimal_fiber_length; pennation = pennation_angle_at_optimal;
  - l0t = 1.05 * tendon_slack_length (VM's L0T is the tendon length at F0);
  - lmt_max is left out: sinew computes it as the longest path over the joint ranges;
  - fibre-type PCSA fractions from the fiber-types table given, else slow 0.5 / fast 0.5;
    continuous recruitment, U_r = 0.8.
  Wraps: each OpenSim path wrap acts on the one segment it engages most over the coordinates'
  ranges, on a fixed side (quadrant all: the shorter way's; x, y: the side through it).
  * coordinate 'r_shoulder_elev': range -90 .. 180 deg narrowed to within +-179 deg (sinew's hinge stops)
  * muscle 'TRIlong': wrap 'TRI' (quadrant all) on segment P4-P5, ccw, engaged at 78 of 169 sampled poses
  * muscle 'TRIlong': wrap 'TRIlonghh' (quadrant z) on segment P1-P2, the quadrant's side, engaged at 39 of 169 sampled poses
  * muscle 'TRIlong': wrap 'TRIlongglen' would share segment 1-2 with wrap 'TRIlonghh' (sinew wraps one surface per segment): left out
  * muscle 'TRIlat': wrap 'TRI' (quadrant all) on segment P4-P5, ccw, engaged at 78 of 169 sampled poses
  * muscle 'TRImed': wrap 'TRI' (quadrant all) on segment P4-P5, ccw, engaged at 78 of 169 sampled poses
  * muscle 'BIClong': wrap 'BIClonghh' (quadrant -y) on segment P2-P3, the quadrant's side, engaged at 130 of 169 sampled poses
  * muscle 'BRA': wrap 'TRI' (quadrant all) on segment P1-P2, cw, engaged at 65 of 169 sampled poses
-->
<limb name="arm26_3d" gravity="0 -9.8066 0" fiber_types="../muscles/fiber_types.xml">
  <body name="base" pos="0 0.8 0">
    <site name="r_acromion" pos="-0.01256 0.04 0.17"/>
    <body name="r_humerus" pos="-0.017545 -0.007000000000000006 0.17" mass="1.864572" com="0 -0.180496 0"
          inertia="0.01480999999999999 0.0045509999999999995 0.01319300000000001">
      <joint name="r_shoulder_elev" axis="-0.05889801971643637 0.002299999988926685 0.9982613551938857" range="-90 179" init="0" damping="0.05"/>
      <geom type="capsule" from="0 0 0" to="0.006100000000000001 -0.2904 -0.012300000000000005" radius="0.02"/>
      <wrap name="TRIlonghh" type="ellipsoid" center="-0.0078 -0.0041 -0.0014" radii="0.035 0.02 0.02" axis="-0.7535633895240781 -0.09171438873051468 -0.6509459953550453" xaxis="-0.5543643799198494 -0.4435275992234958 0.7042466918652318"/>
      <wrap name="BIClonghh" type="ellipsoid" center="0.0033 0.0073 0.0003" radii="0.025 0.02 0.02" axis="-0.8423559485823864 0.48906204853480345 -0.22639516021949216" xaxis="0.30221811347071587 0.08085755238098974 -0.9498032786388753"/>
      <wrap name="TRI" type="cylinder" center="0.0028 -0.2919 -0.0069" axis="-0.006283148658286733 0.139688888075646 0.9901755079737772" radius="0.016" length="0.05"/>
      <site name="r_humerus_epicondyle" pos="0.005 -0.2904 0.03"/>
      <body name="r_ulna_radius_hand" pos="0.006100000000000001 -0.2904 -0.012300000000000005" mass="1.534315" com="0 -0.181479 0"
            inertia="0.019280999999999993 0.001571000000000003 0.020061999999999997">
        <joint name="r_elbow_flex" axis="0.04940000998917986 0.036600009991983457 0.9981082497813831" range="0 130" init="0" damping="0.05"/>
        <geom type="capsule" from="0 0 0" to="0 -0.362958 0" radius="0.02"/>
        <site name="r_radius_styloid" pos="-0.0011 -0.23559 0.0943"/>
      </body>
    </body>
  </body>
  <!-- TRIlong (Thelen2003Muscle, line 992): F0 798.52 N, L0 0.134 m, Lts 0.143 m, pennation 0.20943951 rad -->
  <muscle name="TRIlong" mass="0.356672" l0="0.134" l0t="0.15015" pennation="0.20943951"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="base" pos="-0.05365 -0.01373 0.14723"/>
      <wrap surface="TRIlonghh" dir="+z"/>
      <point body="r_humerus" pos="-0.02714 -0.11441 -0.00664"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 -0.01217"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 -0.01208"/>
      <wrap surface="TRI" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.0219 0.01046 -0.00078"/>
    </path>
  </muscle>
  <!-- TRIlat (Thelen2003Muscle, line 1098): F0 624.3 N, L0 0.1138 m, Lts 0.098 m, pennation 0.15707963 rad -->
  <muscle name="TRIlat" mass="0.236818" l0="0.1138" l0t="0.1029" pennation="0.15707963"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="r_humerus" pos="-0.00599 -0.12646 0.00428"/>
      <point body="r_humerus" pos="-0.02344 -0.14528 0.00928"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 -0.01217"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 -0.01208"/>
      <wrap surface="TRI" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.0219 0.01046 -0.00078"/>
    </path>
  </muscle>
  <!-- TRImed (Thelen2003Muscle, line 1188): F0 624.3 N, L0 0.1138 m, Lts 0.0908 m, pennation 0.15707963 rad -->
  <muscle name="TRImed" mass="0.236818" l0="0.1138" l0t="0.09534000000000001" pennation="0.15707963"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="r_humerus" pos="-0.00838 -0.13695 -0.00906"/>
      <point body="r_humerus" pos="-0.02601 -0.15139 -0.0108"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 -0.01217"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 -0.01208"/>
      <wrap surface="TRI" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.0219 0.01046 -0.00078"/>
    </path>
  </muscle>
  <!-- BIClong (Thelen2003Muscle, line 1278): F0 624.3 N, L0 0.1157 m, Lts 0.2723 m, pennation 0 rad -->
  <muscle name="BIClong" mass="0.240772" l0="0.1157" l0t="0.285915" pennation="0"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.45"/>
    <fibers type="fast" fraction="0.55"/>
    <path>
      <point body="base" pos="-0.039235 0.00347 0.14795"/>
      <point body="base" pos="-0.028945 0.01391 0.15639"/>
      <wrap surface="BIClonghh" dir="-y"/>
      <point body="r_humerus" pos="0.02131 0.01793 0.01028"/>
      <point body="r_humerus" pos="0.02378 -0.00511 0.01201"/>
      <point body="r_humerus" pos="0.01345 -0.02827 0.00136"/>
      <point body="r_humerus" pos="0.01068 -0.07736 -0.00165"/>
      <point body="r_humerus" pos="0.01703 -0.12125 0.00024"/>
      <point body="r_humerus" pos="0.0228 -0.1754 -0.0063"/>
      <point body="r_ulna_radius_hand" pos="0.00751 -0.04839 0.02179"/>
    </path>
  </muscle>
  <!-- BICshort (Thelen2003Muscle, line 1392): F0 435.56 N, L0 0.1321 m, Lts 0.1923 m, pennation 0 rad -->
  <muscle name="BICshort" mass="0.191792" l0="0.1321" l0t="0.201915" pennation="0"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.45"/>
    <fibers type="fast" fraction="0.55"/>
    <path>
      <point body="base" pos="0.004675 -0.01231 0.13475"/>
      <point body="base" pos="-0.007075 -0.04004 0.14507"/>
      <point body="r_humerus" pos="0.01117 -0.07576 -0.01101"/>
      <point body="r_humerus" pos="0.01703 -0.12125 -0.01079"/>
      <point body="r_humerus" pos="0.0228 -0.1754 -0.0063"/>
      <point body="r_ulna_radius_hand" pos="0.00751 -0.04839 0.02179"/>
    </path>
  </muscle>
  <!-- BRA (Thelen2003Muscle, line 1479): F0 987.26 N, L0 0.0858 m, Lts 0.0535 m, pennation 0 rad -->
  <muscle name="BRA" mass="0.282356" l0="0.0858" l0t="0.056175" pennation="0"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.5"/>
    <fibers type="fast" fraction="0.5"/>
    <path>
      <point body="r_humerus" pos="0.0068 -0.1739 -0.0036"/>
      <wrap surface="TRI" dir="cw"/>
      <point body="r_ulna_radius_hand" pos="-0.0032 -0.0239 0.0009"/>
    </path>
  </muscle>
</limb>
