# Well: 6 km, 5-1/2" drill pipe on 9-1/2" collars, 12-1/4" bit.
# Drill pipe 5-1/2" 21.90 lb/ft: OD 139.7 mm, wall 9.17 mm, ID 121.36 mm; 5750 m.
# Drill collars 9-1/2" x 3": OD 241.3 mm, bore 76.20 mm; 250 m.
# Bit 12.25" (radius 155.57 mm).
# Sizes: drill pipe from API Spec 5DP / API RP 7G nominal sizes (OD and nominal weight give the wall
# thickness and the ID; pipe body only, tool joints left out); drill collars from the API Spec 7-1
# standard drill-collar sizes (OD x bore); the bit is a size run on those collars. The same tables are
# drill_env.wells.PIPES, COLLARS and BITS_FOR_COLLAR.
# Rock, bit law, damping and steel: the paper case (configs/paper.yaml); keys left out keep it.
# Computed by drill_env.wells.well_summary (configs/wells/make_catalogue.py): length 6000 m,
# 301 elements, dt = 0.0025 s (auto: 0.01 s / k, the largest stable),
# f1 = 0.0770 Hz, f2 = 0.2966 Hz (torsional, top held, consistent mass),
# string weight 2504.5 kN, W_fs 11.20 kN.
# Operating point 87 rpm, 19.7 kN (first-mode stick-slip: first stick at 147 s of the warm-up from 11.2 rad): steady depth of cut 1.517 mm/rev,
# torque on bit 1625 N m, ROP 7.92 m/h, hook load 2484.8 kN.
string:
  sections:
  - name: drill_pipe
    length: 5750.0
    r_outer: 0.06985
    r_inner: 0.060681
    element_length: 20.0
  - name: drill_collars
    length: 250.0
    r_outer: 0.12065
    r_inner: 0.0381
    element_length: 20.0
bit:
  radius: 0.155575
numerics:
  dt: auto
operation:
  wob_kn: 19.7
  rpm: 87.0
