<?xml version="1.0" encoding="UTF-8"?>
<!--
  planar_arm: OpenSim arm26 (Holzbaur, Murray & Delp 2005, reduced by the OpenSim team) in the
  sagittal plane, per shared/reference/limbs.md part A. Units m, kg, s; angles in degrees.

  Geometry (A.2-A.4): every point, joint and COM keeps its (x, y) in its own body frame (z
  dropped); both hinges turn about +z at the joint locations. Coordinates r_shoulder_elev and
  r_elbow_flex keep arm26's signs: 0 with the arm hanging and the elbow straight, positive
  shoulder elevation swings the arm forward, positive elbow flexion bends the elbow.
  The TRI elbow cylinder becomes a circle (r 16 mm at (2.8, -291.9) mm in the humerus) that the
  three triceps heads wrap on its posterior side (counter-clockwise seen from +z, travelling
  origin to insertion) and BRA on its anterior side (clockwise): A.4's fixed-side rule.
  The humeral heads and the shoulder (arm26's TRIlonghh and BIClonghh ellipsoids, which
  limbs/arm26_3d.xml imports; A.4 had no validated planar treatment) are sinew import-osim's
  planar fit (src/import/osim_import.c), which this file's shoulder paths equal to 0.01 mm:
  the importer's options planar, skip-unsupported and range r_shoulder_elev:-67.5:90 (the
  README's command; a double hyphen cannot stand in an XML comment).
  Where a projected path's moment arm is more than 2 mm from the imported 3-D model's over a
  joint's range (elbow 0), its point on the parent's side of the joint moves in the plane, and
  a segment wrapping an ellipsoid in 3-D wraps a circle fitted with it (least max error):
  TRIlong wraps a circle of r 7.49 mm at (-14.38, -21.42) mm in the humerus counter-clockwise,
  its scapular point moved to (-54.55, -13.76) mm (from -53.65, -13.73); BIClong a circle of
  r 10.87 mm at (-15.60, 4.23) mm in the base clockwise (on the humerus, where the ellipsoid
  is, no circle comes within 2 mm), its second scapular point moved to (-26.01, 7.38) mm (from
  -28.95, 13.91); BICshort's second scapular point moved to (-8.48, -39.19) mm (from -7.07,
  -40.04), which takes up the 3-D path's leaving the plane. Within 1.68 mm (BIClong), 0.135 mm
  (BICshort) and 0.078 mm (TRIlong) of the 3-D model's over the shoulder range at 0.25 deg
  (tests/test_import_osim.c). The elbow's paths are the plain projection (A.4, D.1's 2-D column).
  Ranges: elbow 0-130 deg (arm26); shoulder -67.5-90 deg, MyoSuite's limited range (arm26's
  -90-180 is unclamped, and its top lies on the hinge angle's wrap-around at 180 deg).
  Segments (A.3): arm26 masses, COMs and inertias; drawn as capsules to the elbow and to
  MyoSuite's wrist site (7, -261) mm.

  Muscles (A.5), Virtual Muscle parameters:
  - mass = F0 / (31.8 N/cm^2) * L0 * 1.06 g/cm^3, so that VM's F0 equals arm26's max force;
  - l0 = arm26's optimal fibre length; pennation = arm26's;
  - l0t = 1.05 * Lts,2D, with the slack length re-based for 2-D (A.2):
    Lts,2D = Lts - (L_MT,3D - L_MT,2D) at shoulder 0 deg, elbow 90 deg (A.5's last column,
    but with L_MT,3D of limbs/arm26_3d.xml with its humeral heads and L_MT,2D of these paths:
    BIClong 17.59 mm, BICshort 4.83 mm; the others as A.5);
    except TRIlong, where that rule puts the fascicle at 1.73 L0 at the longest path, past the
    slow fibres' validity limit (n_f > 0 for L < 1.72 L0, virtual-muscle.md §3); TRIlong takes
    A.5's other rule, a tendon that puts the passive fascicle at L0 at shoulder 0, elbow 90 deg;
  - lmt_max is left out: sinew computes it as the longest path over the joint ranges;
  - slow-fibre PCSA fraction 0.35 triceps, 0.45 biceps, 0.50 brachialis (A.5's recommendation,
    UNCONFIRMED pending Johnson et al. 1973's tables); continuous recruitment, U_r = 0.8.
-->
<limb name="planar_arm" planar="true" gravity="0 -9.8066 0" fiber_types="../muscles/fiber_types.xml">
  <body name="base" pos="0 0.8 0">
    <geom type="box" size="0.05 0.09 0.05" pos="-0.06 0.02 0"/>
    <wrap name="BIClonghh" type="circle" center="-0.01560 0.00423 0" radius="0.01087"/>
    <body name="r_humerus" pos="-0.017545 -0.007 0" mass="1.864572" com="0 -0.180496 0"
          inertia="0.01481 0.004551 0.013193">
      <joint name="r_shoulder_elev" axis="0 0 1" range="-67.5 90" init="0" damping="0.05"/>
      <geom type="capsule" from="0 0 0" to="0.0061 -0.2904 0" radius="0.022"/>
      <wrap name="elbow" type="circle" center="0.0028 -0.2919 0" radius="0.016"/>
      <wrap name="TRIlonghh" type="circle" center="-0.01438 -0.02142 0" radius="0.00749"/>
      <body name="r_ulna_radius_hand" pos="0.0061 -0.2904 0" mass="1.534315" com="0 -0.181479 0"
            inertia="0.019281 0.001571 0.020062">
        <joint name="r_elbow_flex" axis="0 0 1" range="0 130" init="90" damping="0.05"/>
        <geom type="capsule" from="0 0 0" to="0.007 -0.261 0" radius="0.018"/>
        <!-- the hand: MyoSuite's wrist site, where the forearm's capsule ends -->
        <site name="hand" pos="0.007 -0.261 0"/>
      </body>
    </body>
  </body>
  <!-- TRIlong: F0 798.52 N, L0 13.40 cm, pennation 12.0 deg; l0t: passive fascicle at L0 at shoulder 0, elbow 90 deg (L_MT,2D 310.96 mm) -->
  <muscle name="TRIlong" mass="0.356672" l0="0.1340" l0t="0.194046" pennation="0.209440"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="base" pos="-0.05455 -0.01376 0"/>
      <wrap surface="TRIlonghh" dir="ccw"/>
      <point body="r_humerus" pos="-0.02714 -0.11441 0"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 0"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 0"/>
      <wrap surface="elbow" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.02190 0.01046 0"/>
    </path>
  </muscle>
  <!-- TRIlat: F0 624.30 N, L0 11.38 cm, pennation 9.0 deg; l0t: 1.05 * Lts,2D = 1.05 * (98.00 - 3.3) mm -->
  <muscle name="TRIlat" mass="0.236818" l0="0.1138" l0t="0.099435" pennation="0.157080"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="r_humerus" pos="-0.00599 -0.12646 0"/>
      <point body="r_humerus" pos="-0.02344 -0.14528 0"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 0"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 0"/>
      <wrap surface="elbow" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.02190 0.01046 0"/>
    </path>
  </muscle>
  <!-- TRImed: F0 624.30 N, L0 11.38 cm, pennation 9.0 deg; l0t: 1.05 * Lts,2D = 1.05 * (90.80 - 0.1) mm -->
  <muscle name="TRImed" mass="0.236818" l0="0.1138" l0t="0.095235" pennation="0.157080"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.35"/>
    <fibers type="fast" fraction="0.65"/>
    <path>
      <point body="r_humerus" pos="-0.00838 -0.13695 0"/>
      <point body="r_humerus" pos="-0.02601 -0.15139 0"/>
      <point body="r_humerus" pos="-0.03184 -0.22637 0"/>
      <point body="r_humerus" pos="-0.01743 -0.26757 0"/>
      <wrap surface="elbow" dir="ccw"/>
      <point body="r_ulna_radius_hand" pos="-0.02190 0.01046 0"/>
    </path>
  </muscle>
  <!-- BIClong: F0 624.30 N, L0 11.57 cm, pennation 0.0 deg; l0t: 1.05 * Lts,2D = 1.05 * (272.30 - 17.59) mm -->
  <muscle name="BIClong" mass="0.240772" l0="0.1157" l0t="0.267445" pennation="0.000000"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.45"/>
    <fibers type="fast" fraction="0.55"/>
    <path>
      <point body="base" pos="-0.03923 0.00347 0"/>
      <point body="base" pos="-0.02601 0.00738 0"/>
      <wrap surface="BIClonghh" dir="cw"/>
      <point body="r_humerus" pos="0.02131 0.01793 0"/>
      <point body="r_humerus" pos="0.02378 -0.00511 0"/>
      <point body="r_humerus" pos="0.01345 -0.02827 0"/>
      <point body="r_humerus" pos="0.01068 -0.07736 0"/>
      <point body="r_humerus" pos="0.01703 -0.12125 0"/>
      <point body="r_humerus" pos="0.02280 -0.17540 0"/>
      <point body="r_ulna_radius_hand" pos="0.00751 -0.04839 0"/>
    </path>
  </muscle>
  <!-- BICshort: F0 435.56 N, L0 13.21 cm, pennation 0.0 deg; l0t: 1.05 * Lts,2D = 1.05 * (192.30 - 4.83) mm -->
  <muscle name="BICshort" mass="0.191792" l0="0.1321" l0t="0.196840" pennation="0.000000"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.45"/>
    <fibers type="fast" fraction="0.55"/>
    <path>
      <point body="base" pos="0.00468 -0.01231 0"/>
      <point body="base" pos="-0.00848 -0.03919 0"/>
      <point body="r_humerus" pos="0.01117 -0.07576 0"/>
      <point body="r_humerus" pos="0.01703 -0.12125 0"/>
      <point body="r_humerus" pos="0.02280 -0.17540 0"/>
      <point body="r_ulna_radius_hand" pos="0.00751 -0.04839 0"/>
    </path>
  </muscle>
  <!-- BRA: F0 987.26 N, L0 8.58 cm, pennation 0.0 deg; l0t: 1.05 * Lts,2D = 1.05 * (53.50 - 0.4) mm -->
  <muscle name="BRA" mass="0.282356" l0="0.0858" l0t="0.055755" pennation="0.000000"
          recruitment="continuous" ur="0.8">
    <fibers type="slow" fraction="0.50"/>
    <fibers type="fast" fraction="0.50"/>
    <path>
      <point body="r_humerus" pos="0.00680 -0.17390 0"/>
      <wrap surface="elbow" dir="cw"/>
      <point body="r_ulna_radius_hand" pos="-0.00320 -0.02390 0"/>
    </path>
  </muscle>
</limb>
