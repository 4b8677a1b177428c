# The paper case: Germay, Denoël & Detournay (2009), section 5.1 (docs/MODEL.md section 4).
# SI units unless a name says otherwise. Keys left out keep these values.
model: fe                      # fe (finite elements) | lumped (2-DOF RGD model)
string:
  sections:                    # from the rig down to the bit
    - {name: drill_pipe, length: 1000.0, r_outer: 0.0635, r_inner: 0.0540, elements: 48}   # [m], [m], [m], [-]
    - {name: bha,        length: 200.0,  r_outer: 0.0762, r_inner: 0.0286, elements: 10}
material:
  E: 200.0e+9                  # Young's modulus [Pa]
  G: 77.0e+9                   # shear modulus [Pa]
  rho: 8000.0                  # density [kg/m^3]
bit:
  radius: 0.108                # a [m]
  blades: 4                    # n [-]
  wear_flat_length: 1.2e-3     # total wear-flat length ℓ [m]
  gamma: 1.0                   # wear-flat orientation number γ [-]
  backward_rotation: allowed   # a bit at rest under torque below -T_fs: allowed (turns backwards) | hindered (the paper: stays at rest, reported)
rock:
  epsilon: 60.0e+6             # intrinsic specific energy ε [Pa]
  zeta: 0.6                    # cutting-force inclination ζ [-]
  sigma: 60.0e+6               # wear-flat contact strength σ [Pa]
  mu: 0.6                      # wear-flat friction coefficient μ [-]
damping:                       # Rayleigh D = α M + β K
  alpha_axial: 0.0             # [1/s]
  beta_axial: 5.0e-4           # [s]
  alpha_torsional: 0.0         # [1/s]
  beta_torsional: 1.0e-4       # [s]
top:
  mode: imposed                # imposed (the paper: rig angle follows the set-point) | top_drive
  inertia: 2900.0              # top-drive inertia J_td [kg m^2] (top_drive only)
  kp: null                     # PI proportional gain [N m s/rad]; null: 50 ζ_p (Simulator4nDOF)
  ki: null                     # PI integral gain [N m/rad]; null: 5 J_td
  torque_limit: 60000.0        # motor torque limit, driving and braking [N m]
numerics:
  dt: 2.0e-3                   # integration step [s] (explicit; stability limit 3.53 ms here)
  history_points_per_blade: 256  # rock-surface grid points per blade spacing 2π/n
  on_bounce: continue          # bit off bottom (depth of cut < 0): continue (fly and land) | stop (the paper)
  stability_safety: 0.95       # dt may be at most this fraction of the critical step
operation:
  wob_kn: 15.0                 # default weight-on-bit W_0 [kN]
  rpm: 120.0                   # default rig speed Ω_0 [rev/min]
  gravity: 9.81                # [m/s^2]
  mud_density: 0.0             # mud density for buoyancy [kg/m^3] (paper: none)
