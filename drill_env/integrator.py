"""Time integration of the drillstring (numba kernels over plain NumPy arrays).

Scheme
------
Symplectic (semi-implicit) Euler on the lumped-mass chains, with the bit–rock law implicit at the
velocity level (Moreau-type time stepping)::

    v⁺ = v + dt M⁻¹ (f_ext − K u − D v + f_cut(u) + f_set(v⁺_bit))      u⁺ = u + dt v⁺

* The string is explicit: one pass over the elements per step, no solve, so a step costs a few
  hundred floating-point operations. Symplectic Euler (the velocity form of the central-difference
  method) is second-order for the undamped string and conserves a shadow energy, so waves travel
  for hundreds of seconds without artificial decay. Its stability limit
  ``dt ≤ (−c + √(c² + 4ω²))/ω²`` (``c = α + β ω²`` at the highest frequency, cutting stiffness
  ``n a ζ ε`` included at the bit) is checked when the configuration is built.
* The cutting forces ``W_c``, ``T_c`` are smooth in the state: like the string's elastic forces,
  they are evaluated at the start of the step from the depth of cut there. (Evaluating them at the
  end-of-step position damps the bit's axial motion numerically by about ``ω dt/2``, and the
  limit cycle then depends on ``dt``.)
* The set-valued parts (the Filippov wear-flat force of axial stick, the torsional stick torque,
  loss of contact) are solved for the end-of-step velocities. Stick is therefore exact
  (``Ω = V = 0`` to the bit, no chattering, no event location needed). Transitions are located to
  within one step, which makes the scheme first order at the events; the convergence tests bound
  the effect on the limit cycle.
* The regenerative delay is the rock surface under the blades: the bottom-hole depth on a grid of
  ``history_points_per_blade`` angles over one blade spacing ``2π/n`` (the surface repeats with
  that period). Each step reads the surface ahead of the blade (O(1), interpolated) and then lets
  the blades cut the grid points they swept (:func:`drill_env.bit_rock.sweep_surface`). Memory is
  bounded whatever the delay; nothing is cut while the bit is stuck, off bottom or turning
  backwards, so lift-off, flight, landing and backward rotation need no special bookkeeping.
* Off bottom (``d < 0``) the bit flies free (``W = T = 0``) and lands on the surface it left. With
  ``p[P_STOP_ON_BOUNCE] = 1`` the run stops at the first lift-off instead (the paper's program).

Top boundary: ``imposed`` rotation (the paper: the rig node turns at the set-point) or a
``top_drive`` with inertia, a PI speed loop and a four-quadrant torque limit, at every step.
With ``p[P_DRIVE] = 1`` the top drive also runs a torque-feedback loop at every step: its speed
command is the set-point minus ``p[P_FB_GAIN]`` times the high-passed surface torque (surface
torque minus a first-order low-pass of time constant ``p[P_FB_TAU]``, state ``S_T_LP``); this is
the structure of soft-torque and Z-torque rotary systems (the gains decide which).
Axially the hook load acts as a force at the top node. Controls (speed set-point, hook load) ramp
linearly over each call, so the caller may change them every control interval.

Layout
------
``state`` is one float64 vector: axial displacements and velocities, torsional angles and
velocities, then the scalars indexed by the ``S_*`` constants; ``surf`` is the rock surface
under the blades (one blade spacing). :func:`run` advances one system; :func:`run_batch` advances many in parallel.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .bit_rock import AXIAL_STICK, BOUNCE, STICK, solve_bit, surface_ahead, sweep_surface

# ---- parameter vector --------------------------------------------------------------------
P_DT = 0
P_TOP_MODE = 1  # 0 imposed, 1 top drive
P_J_TOP = 2  # top-drive inertia added to node 0 [kg m^2]
P_KP = 3
P_KI = 4
P_TMAX = 5
P_DPHI = 6  # rock-surface grid spacing [rad]
P_NSURF = 7  # rock-surface grid points over one blade spacing
P_LAW = 8  # 6 bit-rock constants follow (BitRockLaw.array())
P_TRACK_ENERGY = 14
P_DRIVE = 15  # top-drive speed loop: 0 plain PI on the set-point, 1 torque feedback through the set-point
P_FB_GAIN = 16  # torque-feedback gain [rad/s per N m] (speed command lowered by gain × high-passed surface torque)
P_FB_TAU = 17  # time constant of the low-pass whose residual is the high-passed surface torque [s]
P_STOP_ON_BOUNCE = 18  # 1: stop at the first lift-off (the paper's program), 0: drill on through it
P_SIZE = 19

# ---- scalars appended to the state -------------------------------------------------------
S_T = 0  # time [s]
S_PI_INT = 1  # PI integral of the speed error [rad]
S_STUCK = 2  # 1 while in torsional stick
S_REGIME = 3  # regime of the last step
S_STATUS = 4  # 0 running, 1 stopped at a bounce (P_STOP_ON_BOUNCE)
S_SURF_K = 5  # grid point the blades passed last (whole angle k * dphi, not reduced)
S_W = 6  # weight on bit of the last step [N]
S_TOB = 7  # torque on bit [N m]
S_DOC = 8  # depth of cut [m]
S_WF = 9  # wear-flat normal force [N]
S_TMOTOR = 10  # motor (or rig reaction) torque [N m]
S_BACKWARD = 11  # 1 when the bit turned backwards (Ω < 0) in the last step
S_E_RIG = 12  # work of the rig torque on the top node [J]
S_E_HOOK = 13  # work of the hook load [J]
S_E_GRAV = 14  # work of gravity [J]
S_E_DAMP = 15  # energy dissipated by damping [J]
S_E_BIT = 16  # work done by the string on the rock at the bit [J]
S_SP_OMEGA = 17  # speed set-point at the end of the last call [rad/s]
S_SP_HOOK = 18  # hook load at the end of the last call [N]
S_T_LP = 19  # low-passed surface torque of the torque-feedback drive [N m]
S_SURF_PENDING = 20  # depth the blades cut at grid point S_SURF_K, final once they leave its cell [m]
N_SCALARS = 21

# ---- sampled output channels -------------------------------------------------------------
CHANNELS = (
    "t",  # [s]
    "bit_omega",  # [rad/s]
    "surface_omega",  # top node [rad/s]
    "bit_velocity",  # [m/s]
    "wob",  # [N]
    "hook_load",  # [N]
    "tob",  # [N m]
    "surface_torque",  # pipe torque in the top element [N m]
    "depth_of_cut",  # [m]
    "stuck",  # 1/0
    "bit_depth",  # U at the bit [m]
    "bit_angle",  # Φ at the bit [rad]
    "block_velocity",  # top node axial velocity [m/s]
    "motor_torque",  # [N m]
    "regime",  # code of drill_env.bit_rock
    "setpoint_omega",  # [rad/s]
    "off_bottom",  # 1 while the depth of cut is negative (bit bouncing)
)
C = {name: i for i, name in enumerate(CHANNELS)}
N_CHANNELS = len(CHANNELS)

# ---- per-call statistics (acc) -----------------------------------------------------------
A_STEPS = 0
A_OMEGA_SUM = 1
A_OMEGA_MIN = 2
A_OMEGA_MAX = 3
A_STUCK = 4  # steps in torsional stick
A_WOB_SUM = 5
A_TOB_SUM = 6
A_DOC_SUM = 7
A_V_SUM = 8
A_TSURF_SUM = 9
A_TOP_OMEGA_SUM = 10
A_BACKWARD = 11  # steps ending with the bit turning backwards (Ω < 0)
A_AXIAL_STICK = 12
A_OMEGA_SQ = 13
A_BIT_ENERGY = 14  # ∫ (T Ω + W V) dt  [J]
A_DEPTH0 = 15  # bit depth at the start of the call
A_DEPTH1 = 16  # bit depth at the end
A_TSURF_MIN = 17
A_TSURF_MAX = 18
A_TOP_OMEGA_MIN = 19
A_TOP_OMEGA_MAX = 20
A_WOB_MIN = 21
A_WOB_MAX = 22
A_STICK_ENTRIES = 23
A_OFF_BOTTOM = 24  # steps off bottom (d < 0)
A_LIFTOFFS = 25  # lift-offs (steps that begin a flight)
A_FLIGHT_MAX = 26  # highest flight above the rock surface, max of −d/n [m]
A_TOB_MIN = 27  # lowest torque on bit [N m]
N_ACC = 28


def state_size(n_axial: int, n_torsion: int) -> int:
    return 2 * n_axial + 2 * n_torsion + N_SCALARS


def new_acc() -> np.ndarray:
    acc = np.zeros(N_ACC)
    reset_acc(acc)
    return acc


@njit(cache=True)
def reset_acc(acc):
    acc[:] = 0.0
    acc[A_OMEGA_MIN] = np.inf
    acc[A_OMEGA_MAX] = -np.inf
    acc[A_TSURF_MIN] = np.inf
    acc[A_TSURF_MAX] = -np.inf
    acc[A_TOP_OMEGA_MIN] = np.inf
    acc[A_TOP_OMEGA_MAX] = -np.inf
    acc[A_WOB_MIN] = np.inf
    acc[A_WOB_MAX] = -np.inf
    acc[A_TOB_MIN] = np.inf


@njit(cache=True)
def run(p, law, ma, ka, ca, dra, fa, mt, kt, ct, drt, ft, state, surf, n_steps, ctrl, out, out_every, acc):
    """Advance one drilling system by ``n_steps`` steps of ``p[P_DT]``.

    ``ctrl = (omega_sp_start, omega_sp_end, hook_start, hook_end)``: the rig speed set-point
    [rad/s] and hook load [N] ramp linearly across the call. ``out`` (rows × ``N_CHANNELS``)
    receives a sample every ``out_every`` steps (none if ``out_every <= 0``). ``acc`` accumulates
    the call's statistics; ``surf`` is the rock surface under the blades. Returns the number of
    steps taken (fewer than asked only if the bit lifted off with ``p[P_STOP_ON_BOUNCE] = 1``).
    """
    return _run_one(p, law, ma, ka, ca, dra, fa, mt, kt, ct, drt, ft, state, surf, n_steps, ctrl, out, out_every, acc)


@njit(cache=True, parallel=True)
def run_batch(p, law, ma, ka, ca, dra, fa, mt, kt, ct, drt, ft, state, surf, n_steps, ctrl, out, out_every, acc, taken, active):
    """Advance ``N`` systems of the same mesh in parallel (one ``prange`` iteration per system).

    Per-system arrays gain a leading axis of length ``N``: ``p`` (N, P_SIZE), ``law`` (N, 6),
    ``state``, ``surf``, ``ctrl`` (N, 4), ``out`` (N, rows, N_CHANNELS), ``acc`` (N, N_ACC); the
    model arrays are shared. Systems with ``active[i] == 0`` are skipped. ``taken[i]`` receives
    the steps taken. Each system runs exactly the floating-point operations of :func:`run`.
    """
    n = state.shape[0]
    for i in prange(n):
        if active[i] != 0:
            taken[i] = _run_one(p[i], law[i], ma, ka, ca, dra, fa, mt, kt, ct, drt, ft, state[i], surf[i], n_steps, ctrl[i], out[i], out_every, acc[i])
        else:
            taken[i] = 0


@njit(cache=True)
def _run_one(p, law, ma, ka, ca, dra, fa, mt, kt, ct, drt, ft, state, surf, n_steps, ctrl, out, out_every, acc):
    """Body of :func:`run` (shared with :func:`run_batch`)."""
    dt = p[P_DT]
    na = ma.size
    nt = mt.size
    ua = state[0:na]
    va = state[na : 2 * na]
    pt = state[2 * na : 2 * na + nt]
    wt = state[2 * na + nt : 2 * na + 2 * nt]
    sc = state[2 * na + 2 * nt :]
    top_mode = int(p[P_TOP_MODE])
    j_top = p[P_J_TOP]
    kp = p[P_KP]
    ki = p[P_KI]
    tmax = p[P_TMAX]
    dphi = p[P_DPHI]
    stop_on_bounce = p[P_STOP_ON_BOUNCE] > 0.0
    track = p[P_TRACK_ENERGY] > 0.0
    drive = int(p[P_DRIVE])
    fb_gain = p[P_FB_GAIN]
    fb_tau = p[P_FB_TAU]
    nb = law[0]
    blade = 2.0 * math.pi / nb
    ib = na - 1  # bit node, axial
    jb = nt - 1  # bit node, torsion
    a_u = dt / ma[ib]
    a_t = dt / mt[jb]
    m_top_t = mt[0] + j_top
    fa_loc = np.empty(na)
    ft_loc = np.empty(nt)
    sa = np.empty(max(na - 1, 1))  # element forces (tension positive)
    st = np.empty(max(nt - 1, 1))
    ia = np.empty(na)  # dt / m: multiply, never divide, in the loop
    it = np.empty(nt)
    for i in range(na):
        ia[i] = dt / ma[i]
    for i in range(nt):
        it[i] = dt / mt[i]
    if acc[A_STEPS] == 0.0:
        acc[A_DEPTH0] = ua[ib]
    row = 0
    nrows = out.shape[0]
    steps = 0
    for step in range(n_steps):
        frac = (step + 1.0) / n_steps
        om_sp = ctrl[0] + (ctrl[1] - ctrl[0]) * frac
        hook = ctrl[2] + (ctrl[3] - ctrl[2]) * frac
        # ---------------- axial internal + external forces (everything but the bit) -------
        # element forces first, then nodes: neither loop carries a dependence, so both vectorise
        for e in range(na - 1):
            sa[e] = ka[e] * (ua[e + 1] - ua[e]) + ca[e] * (va[e + 1] - va[e])
        if na > 1:
            fa_loc[0] = fa[0] - dra[0] * va[0] + sa[0]
            for i in range(1, na - 1):
                fa_loc[i] = fa[i] - dra[i] * va[i] + sa[i] - sa[i - 1]
            fa_loc[na - 1] = fa[na - 1] - dra[na - 1] * va[na - 1] - sa[na - 2]
        else:
            fa_loc[0] = fa[0] - dra[0] * va[0]
        fa_loc[0] -= hook
        # ---------------- torsional forces (at least two nodes: rig and bit) -----------------
        for e in range(nt - 1):
            st[e] = kt[e] * (pt[e + 1] - pt[e]) + ct[e] * (wt[e + 1] - wt[e])
        ft_loc[0] = ft[0] - drt[0] * wt[0] + st[0]
        for i in range(1, nt - 1):
            ft_loc[i] = ft[i] - drt[i] * wt[i] + st[i] - st[i - 1]
        ft_loc[nt - 1] = ft[nt - 1] - drt[nt - 1] * wt[nt - 1] - st[nt - 2]
        e_damp = 0.0
        if track:
            for e in range(na - 1):
                dv = va[e + 1] - va[e]
                e_damp += ca[e] * dv * dv
            for e in range(nt - 1):
                dw = wt[e + 1] - wt[e]
                e_damp += ct[e] * dw * dw
            for i in range(na):
                e_damp += dra[i] * va[i] * va[i]
            for i in range(nt):
                e_damp += drt[i] * wt[i] * wt[i]
        # surface (pipe) torque at the top: torque carried by the first element
        t_surf = -st[0]
        # ---------------- top boundary ----------------------------------------------------
        w_top_old = wt[0]
        if top_mode == 0:
            w_top_new = om_sp
            # rig reaction torque on the top node (what the rig must apply to impose the speed)
            t_mot = mt[0] * (w_top_new - w_top_old) / dt - ft_loc[0]
        else:
            if drive == 1:
                # torque feedback through the speed command (soft torque / Z-torque): lower the
                # command by gain × high-passed surface torque (surface torque minus its low-pass)
                sc[S_T_LP] += (dt / fb_tau) * (t_surf - sc[S_T_LP])
                err = om_sp - fb_gain * (t_surf - sc[S_T_LP]) - w_top_old
            else:
                err = om_sp - w_top_old
            t_cmd = kp * err + ki * sc[S_PI_INT]
            if t_cmd > tmax:
                t_mot = tmax
                if err < 0.0:
                    sc[S_PI_INT] += dt * err
            elif t_cmd < -tmax:
                t_mot = -tmax
                if err > 0.0:
                    sc[S_PI_INT] += dt * err
            else:
                t_mot = t_cmd
                sc[S_PI_INT] += dt * err
            w_top_new = w_top_old + dt * (ft_loc[0] + t_mot) / m_top_t
        # ---------------- free velocities ---------------------------------------------------
        v_old_bit = va[ib]
        w_old_bit = wt[jb]
        for i in range(na):
            va[i] += ia[i] * fa_loc[i]
        for i in range(1, nt):
            wt[i] += it[i] * ft_loc[i]
        Vf = va[ib]
        Wf_ = wt[jb]
        # ---------------- bit–rock law -------------------------------------------------------
        # depth of cut at the start of the step: n [U − s(Φ mod 2π/n)], O(1) look-up of the surface
        stuck = sc[S_STUCK] > 0.0
        phi_b = pt[jb]
        u_b = ua[ib]
        d = nb * (u_b - surface_ahead(surf, dphi, blade, phi_b))
        res_V, res_W, W, T, wflat, regime = solve_bit(law, Vf, Wf_, a_u, a_t, d, stuck, w_old_bit < 0.0)
        if regime == BOUNCE and stop_on_bounce:
            # the paper's program stops here: keep the last consistent state (undo the free velocities)
            for i in range(na):
                va[i] -= ia[i] * fa_loc[i]
            for i in range(1, nt):
                wt[i] -= it[i] * ft_loc[i]
            sc[S_STATUS] = 1.0
            sc[S_REGIME] = BOUNCE
            sc[S_DOC] = d
            break
        va[ib] = res_V
        wt[jb] = res_W
        wt[0] = w_top_new
        # ---------------- positions -----------------------------------------------------------
        u_top_old = ua[0]
        for i in range(na):
            ua[i] += dt * va[i]
        p_top_old = pt[0]
        for i in range(nt):
            pt[i] += dt * wt[i]
        # ---------------- the blades cut the rock surface ---------------------------------------
        k_s, pend = sweep_surface(surf, dphi, sc[S_SURF_K], sc[S_SURF_PENDING], phi_b, pt[jb], u_b, ua[ib])
        sc[S_SURF_K] = k_s
        sc[S_SURF_PENDING] = pend
        # ---------------- bookkeeping ---------------------------------------------------------
        if track:
            sc[S_E_DAMP] += dt * e_damp
            sc[S_E_RIG] += t_mot * (pt[0] - p_top_old)
            sc[S_E_HOOK] += -hook * (ua[0] - u_top_old)
            eg = 0.0
            for i in range(na):
                eg += fa[i] * va[i]
            for i in range(nt):
                eg += ft[i] * wt[i]
            sc[S_E_GRAV] += dt * eg
            sc[S_E_BIT] += W * (ua[ib] - u_b) + T * (pt[jb] - phi_b)
        if regime == STICK and not stuck:
            acc[A_STICK_ENTRIES] += 1.0
        if regime == BOUNCE:
            acc[A_OFF_BOTTOM] += 1.0
            if sc[S_REGIME] != BOUNCE:
                acc[A_LIFTOFFS] += 1.0
            if -d / nb > acc[A_FLIGHT_MAX]:
                acc[A_FLIGHT_MAX] = -d / nb
        sc[S_STUCK] = 1.0 if regime == STICK else 0.0
        sc[S_REGIME] = regime
        sc[S_W] = W
        sc[S_TOB] = T
        sc[S_DOC] = d
        sc[S_WF] = wflat
        sc[S_TMOTOR] = t_mot
        om_bit = wt[jb]
        back = 1.0 if om_bit < 0.0 else 0.0
        sc[S_BACKWARD] = back
        sc[S_T] += dt
        steps += 1
        acc[A_STEPS] += 1.0
        acc[A_OMEGA_SUM] += om_bit
        acc[A_OMEGA_SQ] += om_bit * om_bit
        if om_bit < acc[A_OMEGA_MIN]:
            acc[A_OMEGA_MIN] = om_bit
        if om_bit > acc[A_OMEGA_MAX]:
            acc[A_OMEGA_MAX] = om_bit
        if regime == STICK:
            acc[A_STUCK] += 1.0
        if regime == AXIAL_STICK:
            acc[A_AXIAL_STICK] += 1.0
        acc[A_BACKWARD] += back
        acc[A_WOB_SUM] += W
        acc[A_TOB_SUM] += T
        if T < acc[A_TOB_MIN]:
            acc[A_TOB_MIN] = T
        acc[A_DOC_SUM] += d
        acc[A_V_SUM] += va[ib]
        acc[A_TSURF_SUM] += t_surf
        acc[A_TOP_OMEGA_SUM] += wt[0]
        acc[A_BIT_ENERGY] += dt * (T * om_bit + W * va[ib])
        if t_surf < acc[A_TSURF_MIN]:
            acc[A_TSURF_MIN] = t_surf
        if t_surf > acc[A_TSURF_MAX]:
            acc[A_TSURF_MAX] = t_surf
        if wt[0] < acc[A_TOP_OMEGA_MIN]:
            acc[A_TOP_OMEGA_MIN] = wt[0]
        if wt[0] > acc[A_TOP_OMEGA_MAX]:
            acc[A_TOP_OMEGA_MAX] = wt[0]
        if W < acc[A_WOB_MIN]:
            acc[A_WOB_MIN] = W
        if W > acc[A_WOB_MAX]:
            acc[A_WOB_MAX] = W
        acc[A_DEPTH1] = ua[ib]
        if out_every > 0 and (step + 1) % out_every == 0 and row < nrows:
            o = out[row]
            o[0] = sc[S_T]
            o[1] = om_bit
            o[2] = wt[0]
            o[3] = va[ib]
            o[4] = W
            o[5] = hook
            o[6] = T
            o[7] = t_surf
            o[8] = d
            o[9] = 1.0 if regime == STICK else 0.0
            o[10] = ua[ib]
            o[11] = pt[jb]
            o[12] = va[0]
            o[13] = t_mot
            o[14] = regime
            o[15] = om_sp
            o[16] = 1.0 if regime == BOUNCE else 0.0
            row += 1
    sc[S_SP_OMEGA] = ctrl[1]
    sc[S_SP_HOOK] = ctrl[3]
    return steps
