# Well: 2.5 km, 5" drill pipe on 8" collars, 12-1/4" bit.
# Drill pipe 5" 19.50 lb/ft: OD 127.0 mm, wall 9.19 mm, ID 108.61 mm; 2300 m.
# Drill collars 8" x 2-13/16": OD 203.2 mm, bore 71.44 mm; 200 m.
# Bit 12.25" (radius 155.57 mm).
# Sizes: drill pipe from API Spec 5DP / API RP 7G nominal sizes (OD and nominal weight give the wall
# thickness and the ID; pipe body only, tool joints left out); drill collars from the API Spec 7-1
# standard drill-collar sizes (OD x bore); the bit is a size run on those collars. The same tables are
# drill_env.wells.PIPES, COLLARS and BITS_FOR_COLLAR.
# Rock, bit law, damping and steel: the paper case (configs/paper.yaml); keys left out keep it.
# Computed by drill_env.wells.well_summary (configs/wells/make_catalogue.py): length 2500 m,
# 125 elements, dt = 0.00333333 s (auto: 0.01 s / k, the largest stable),
# f1 = 0.1720 Hz, f2 = 0.7247 Hz (torsional, top held, consistent mass),
# string weight 1060.4 kN, W_fs 11.20 kN.
# Operating point 56 rpm, 22.5 kN (first-mode stick-slip: first stick at 25 s of the warm-up from 2.14 rad): steady depth of cut 2.017 mm/rev,
# torque on bit 1988 N m, ROP 6.78 m/h, hook load 1037.9 kN.
string:
  sections:
  - name: drill_pipe
    length: 2300.0
    r_outer: 0.0635
    r_inner: 0.054305
    element_length: 20.0
  - name: drill_collars
    length: 200.0
    r_outer: 0.1016
    r_inner: 0.035719
    element_length: 20.0
bit:
  radius: 0.155575
numerics:
  dt: auto
operation:
  wob_kn: 22.5
  rpm: 56.0
