<?xml version="1.0" encoding="UTF-8"?>
<!--
  cat_treadmill: limbs/cat_hindlimb_ground.xml on a moving belt, for stepping under
  limbs/cat_stepping.xml (README "The stepping cat"). Every segment, muscle and contact is the
  ground limb's; these sets change it as the option set-param would:

  * belt.speed 0.64 m/s (ground.belt), backwards along x: level walking at 0.64 m/s, the
    speed of the cat walking data in limbs.md F.3. The option set-param belt.speed=V changes it.
  * The sled stands for the rest of the body. In hindlimb-only treadmill walking (limbs.md
    F.2) the other hindlimb carries the hindquarters while this one swings; a one-leg rig
    needs that support, or the pelvis falls 19 cm in a 0.25 s swing. pelvis_y's spring is
    stiffened to 1500 N/m (damping 30 N s/m), so that unloading the paw (7.35 N) lowers the
    pelvis by 5 mm: the paw's load rises and falls with the leg's extension as on a stiff
    body; the lift still carries 0.375 of the weight. pelvis_x's spring (100 N/m) keeps the
    hip over the belt against the stance's drag.
  * The spring's rest is raised 18 mm (pelvis_y.rest 0.018 m): a walking cat's hindquarters
    ride higher than its crouched natural posture (level walking keeps the knee at 104-144 deg
    included, limbs.md B.4, against 96 deg at the natural posture), and the calibrated muscles'
    lengths are set on that walking stride. Standing here (limbs/cat_stand.csv and
    limbs/cat_stand_reflex.xml, belt 0) the limb extends to put the pelvis at 17.8 mm with the
    knee at 111 deg included; at the natural height the swinging paw could not clear the belt.
-->
<limb base="cat_hindlimb_ground.xml">
  <set key="belt.speed" value="0.64"/>
  <set key="pelvis_y.stiffness" value="1500"/>
  <set key="pelvis_y.damping" value="30"/>
  <set key="pelvis_y.rest" value="0.018"/>
</limb>
