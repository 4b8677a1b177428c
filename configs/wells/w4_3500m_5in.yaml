# Well: 3.5 km, 5" drill pipe on 6-1/2" collars, 8-1/2" bit.
# Drill pipe 5" 19.50 lb/ft: OD 127.0 mm, wall 9.19 mm, ID 108.61 mm; 3300 m.
# Drill collars 6-1/2" x 2-13/16": OD 165.1 mm, bore 71.44 mm; 200 m.
# Bit 8.5" (radius 107.95 mm).
# Sizes: drill pipe from API Spec 5DP / API RP 7G nominal sizes (OD and nominal weight give the wall
# thickness and the ID; pipe body only, tool joints left out); drill collars from the API Spec 7-1
# standard drill-collar sizes (OD x bore); the bit is a size run on those collars. The same tables are
# drill_env.wells.PIPES, COLLARS and BITS_FOR_COLLAR.
# Rock, bit law, damping and steel: the paper case (configs/paper.yaml); keys left out keep it.
# Computed by drill_env.wells.well_summary (configs/wells/make_catalogue.py): length 3500 m,
# 175 elements, dt = 0.00333333 s (auto: 0.01 s / k, the largest stable),
# f1 = 0.1753 Hz, f2 = 0.5640 Hz (torsional, top held, consistent mass),
# string weight 1154.4 kN, W_fs 7.77 kN.
# Operating point 45 rpm, 14.3 kN (first-mode stick-slip: first stick at 117 s of the warm-up from 2.2 rad): steady depth of cut 1.680 mm/rev,
# torque on bit 839 N m, ROP 4.54 m/h, hook load 1140.1 kN.
string:
  sections:
  - name: drill_pipe
    length: 3300.0
    r_outer: 0.0635
    r_inner: 0.054305
    element_length: 20.0
  - name: drill_collars
    length: 200.0
    r_outer: 0.08255
    r_inner: 0.035719
    element_length: 20.0
bit:
  radius: 0.10795
numerics:
  dt: auto
operation:
  wob_kn: 14.3
  rpm: 45.0
