<?xml version="1.0" encoding="UTF-8"?>
<!--
  Virtual Muscle fibre types, "set A" of shared/reference/virtual-muscle.md §8 (the set that
  the §11 validation numbers use: NAG-PY, HBP, PORT2). SI units: time constants in seconds,
  velocities in L0/s. Add a <fiber_type> of your own and name it in a muscle's <fibers type>.

  Choices where the sources disagree (virtual-muscle.md marks them UNCONFIRMED):
  - slow f05 = 8.5 pps: Brown & Loeb 2000 Table 2 as cited by NAG-M and PORT2 (MSMS-DB has
    20 pps). It only converts FES stimulus rates to f0.5 units.
  - PE2 k2 = -21, lr2 = 0.70 (NAG-PY, HBP, PORT2); MSMS-DB and Brown 1999 print -18.7, 0.79.
  - yield time constant ty = 0.2 s (1/T_Y = 5 1/s, as VM4-C hard-codes).
  rank orders natural recruitment (MSMS-DB: slow 2, fast 3).
  e1..e4, erec: the Tsianos et al. 2012 energy rate (virtual-muscle.md §9, transcribed by HBP;
  UNCONFIRMED): initial tetanic rate (e1 V^2 + e2 V + e3)/(e4 - V) W/kg, recovery heat erec
  times the initial heat. Leave them out for no energetics.
-->
<fiber_types>
  <passive c1="23" k1="0.046" lr1="1.17" eta="0.01"
           c2="-0.02" k2="-21" lr2="0.70"
           ct="27.8" kt="0.0047" lrt="0.964"/>
  <fiber_type name="slow" rank="2"
              omega="1.12" beta="2.30" rho="1.62"
              vmax="-7.88" cv0="5.88" cv1="0"
              av0="-4.70" av1="8.41" av2="-5.34" bv="0.35"
              af="0.56" nf0="2.1" nf1="5"
              tf1="0.0343" tf2="0.0227" tf3="0.0470" tf4="0.0252"
              cy="0.35" vy="0.1" ty="0.200"
              f05="8.5"
              e1="-76.6" e2="-792" e3="124" e4="0.72" erec="1.5"/>
  <fiber_type name="fast" rank="3"
              omega="0.75" beta="1.55" rho="2.12"
              vmax="-9.15" cv0="-5.70" cv1="9.18"
              av0="-1.53" av1="0" av2="0" bv="0.69"
              af="0.56" nf0="2.1" nf1="3.3"
              tf1="0.0206" tf2="0.0136" tf3="0.0282" tf4="0.0151"
              as1="1.76" as2="0.96" ts="0.043"
              f05="34"
              e1="145" e2="-3322" e3="1530" e4="1.45" erec="1.0"/>
</fiber_types>
