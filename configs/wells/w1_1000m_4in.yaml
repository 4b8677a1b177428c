# Well: about 1 km, 4" drill pipe on 6-1/4" collars, 8-1/2" bit.
# Drill pipe 4" 14.00 lb/ft: OD 101.6 mm, wall 8.38 mm, ID 84.84 mm; 850 m.
# Drill collars 6-1/4" x 2-1/4": OD 158.8 mm, bore 57.15 mm; 150 m.
# Bit 8.5" (radius 107.95 mm).
# Sizes: drill pipe from API Spec 5DP / API RP 7G nominal sizes (OD and nominal weight give the wall
# thickness and the ID; pipe body only, tool joints left out); drill collars from the API Spec 7-1
# standard drill-collar sizes (OD x bore); the bit is a size run on those collars. The same tables are
# drill_env.wells.PIPES, COLLARS and BITS_FOR_COLLAR.
# Rock, bit law, damping and steel: the paper case (configs/paper.yaml); keys left out keep it.
# Computed by drill_env.wells.well_summary (configs/wells/make_catalogue.py): length 1000 m,
# 51 elements, dt = 0.0025 s (auto: 0.01 s / k, the largest stable),
# f1 = 0.3778 Hz, f2 = 1.9030 Hz (torsional, top held, consistent mass),
# string weight 366.6 kN, W_fs 7.77 kN.
# Operating point 67 rpm, 17.1 kN (first-mode stick-slip: first stick at 17 s of the warm-up from 1.33 rad): steady depth of cut 2.400 mm/rev,
# torque on bit 1091 N m, ROP 9.65 m/h, hook load 349.5 kN.
string:
  sections:
  - name: drill_pipe
    length: 850.0
    r_outer: 0.0508
    r_inner: 0.042418
    element_length: 20.0
  - name: drill_collars
    length: 150.0
    r_outer: 0.079375
    r_inner: 0.028575
    element_length: 20.0
bit:
  radius: 0.10795
numerics:
  dt: auto
operation:
  wob_kn: 17.1
  rpm: 67.0
