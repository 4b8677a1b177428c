"""Numba kernels of the Gymnasium layer: one control interval of one environment (action mapping,
rate limits, physics, observation, reward terms), and the same for ``N`` environments.

:func:`env_step` (one system), :func:`env_step_batch` (``N`` systems one after the other) and
:func:`env_step_batch_parallel` (``prange`` over the systems) all call :func:`_env_step_one`, so a batched environment runs exactly the floating-point operations of the
single ones. Randomness never enters here: noise is drawn by the Python layer from ``np_random``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .. import integrator as ig
from .. import metrics as M
from ..units import RPM
from . import spec

# ---- env parameters (shared by all systems of one env) -----------------------------------
E_NSTEPS = 0  # physics steps per control interval
E_MODE = 1  # 0 absolute, 1 increment
E_BAND_OM = 2  # rig-speed band half-width [rad/s]
E_BAND_W = 3  # surface-WOB band half-width [N]
E_RATE_OM = 4  # largest set-point change per interval [rad/s]
E_RATE_W = 5  # [N]
E_OM_MIN = 6
E_OM_MAX = 7
E_W_MIN = 8  # absolute surface-WOB limits [N]
E_W_MAX = 9
E_WEIGHT = 10  # buoyed string weight [N]: hook = weight - surface WOB
E_CDT = 11  # control interval [s]
E_EMA = 12  # EMA coefficient per interval, control_dt / tau
E_DOWNHOLE = 13
E_DELAY = 14  # the largest telemetry delay of an episode [intervals] (the telemetry buffer holds it; the episode's: X_DELAY)
E_W_ROP = 15
E_W_FLUCT = 16
E_W_STUCK = 17
E_W_DEV = 18
E_W_ACT = 19
E_BOUNCE = 20  # penalty of a lift-off that ends the episode (terminate_on_bounce)
E_S_OM = 21  # observation scales
E_S_T = 22
E_S_W = 23
E_S_V = 24
E_S_D = 25
E_HIGH = 26  # observation bound
E_BIT_AREA = 27  # π a^2 [m^2]
E_W_OFF = 28  # weight of the fraction of the interval off bottom
E_W_BACK = 29  # weight of the fraction of the interval turning backwards
E_LATENCY = 30  # the largest set-point latency of an episode [intervals] (the latency buffer holds it; the episode's: X_LATENCY)
E_TELEMETRY_EVERY = 31  # downhole entries refreshed every this many intervals (1: every interval)
E_SIZE = 32

# ---- env state (per system) ---------------------------------------------------------------
X_SP_OM = 0  # commanded rig-speed set-point (band and rate limits applied) [rad/s]
X_SP_W = 1  # commanded surface WOB [N]
X_TGT_OM = 2  # target (increment mode) [rad/s]
X_TGT_W = 3
X_PREV_A0 = 4  # previous action
X_PREV_A1 = 5
X_EMA_OM = 6  # EMA of the set-point [rad/s]
X_NOM_OM = 7  # scenario's nominal rig speed [rad/s]
X_NOM_W = 8  # nominal surface WOB [N]
X_ROP_NOM = 9  # steady ROP at the nominal set-points [m/s]
X_DPTR = 10  # telemetry ring-buffer pointer
X_STEPS = 11  # control intervals since reset
X_DRV_OM = 12  # rig-speed set-point the top drive follows (X_SP_OM of X_LATENCY intervals earlier) [rad/s]
X_DRV_W = 13  # surface WOB the hook applies [N]
X_LPTR = 14  # latency ring-buffer pointer
X_LATENCY = 15  # the episode's set-point latency L [intervals]: the drive follows the commanded set-points L later
X_DELAY = 16  # the episode's telemetry delay D [intervals]: the downhole entries are those of D intervals ago
X_NOISE = 17  # the episode's observation noise σ (added by the Python layer, drill_env.envs.core.Physics.add_noise)
X_CTX = 18  # the well-context entries, already scaled (spec.CONTEXT_NAMES; constant per episode, set at reset)
X_SIZE = X_CTX + len(spec.CONTEXT_NAMES)
# (X_LATENCY, X_DELAY, X_NOISE are set at reset: fixed by the options or drawn per episode)
# then the latency ring buffer, sized for the largest latency E_LATENCY: with X_LATENCY = L > 0 its
# first L pairs (speed, WOB) of commanded set-points from X_SIZE on (slot X_SIZE + 2 X_LPTR holds the
# oldest); the env state has X_SIZE + 2 E_LATENCY entries

# ---- reward terms, metrics and observations: names and order from the spec (drill_env.envs.spec) ------
TERMS = spec.TERM_NAMES
N_TERMS = len(TERMS)
R_TOTAL = N_TERMS  # the terms array has one more slot: the reward, their sum (computed here only)
METRICS = spec.METRIC_NAMES
N_METRICS = len(METRICS)
SURFACE_NAMES = spec.SURFACE_NAMES
DOWN_NAMES = spec.DOWN_NAMES
CONTEXT_NAMES = spec.CONTEXT_NAMES
N_SURFACE = len(SURFACE_NAMES)
N_DOWN = len(DOWN_NAMES)
N_CONTEXT = len(CONTEXT_NAMES)
# measured surface entries (noise applies; every downhole entry is measured)
MEASURED_SURFACE = tuple(i for i in spec.measured_indices(False))
#: the env parameter slot of each reward term's weight, in the order of TERMS
E_TERM_WEIGHTS = (E_W_ROP, E_W_FLUCT, E_W_STUCK, E_W_DEV, E_W_ACT, E_W_OFF, E_W_BACK, E_BOUNCE)
#: the env parameter slot of each observation scale (spec.SCALES quantity)
E_SCALES = {"speed": E_S_OM, "torque": E_S_T, "force": E_S_W, "velocity": E_S_V, "depth_of_cut": E_S_D}

# the order in which _observe_one and _env_step_one write them (a new entry needs its line there)
_WRITTEN_OBS = ("top_drive_speed", "surface_torque", "hook_load_wob", "block_velocity", "rig_speed_setpoint", "prev_action_speed",
                "prev_action_wob", "nominal_speed", "nominal_wob", "speed_deviation_avg", "bit_speed_min", "bit_speed_mean",
                "bit_speed_max", "wob", "tob", "depth_of_cut", "bit_velocity", "stuck_fraction", "off_bottom_fraction",
                "well_length", "well_pipe_impedance", "well_f1", "well_bha_weight", "well_bit_radius", "well_max_inclination",
                "well_off_bottom_torque")
_WRITTEN_TERMS = ("rop", "fluctuation", "stuck", "speed_deviation", "action", "off_bottom", "backward", "bounce")
_WRITTEN_METRICS = ("interval_stick_slip_index", "stuck_fraction", "rop_m_per_h", "mse_mpa", "bit_rpm_mean", "rig_rpm_setpoint",
                    "surface_wob_kn", "bounced", "backward_rotation", "off_bottom_fraction", "backward_fraction")
if SURFACE_NAMES + DOWN_NAMES + CONTEXT_NAMES != _WRITTEN_OBS or TERMS != _WRITTEN_TERMS or METRICS != _WRITTEN_METRICS:
    raise ImportError("drill_env.envs.spec and the env kernel disagree on the order of the observations, reward terms or "
                      "metrics: update kernel._observe_one / _env_step_one with the spec")
M_BOUNCED = METRICS.index("bounced")
M_BACKWARD = METRICS.index("backward_rotation")


@njit(cache=True, inline="always")
def _clip(x, lo, hi):
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@njit(cache=True)
def _observe_one(state, na, nt, acc, es, ep, obs, dbuf, fill):
    """Observation of the interval just simulated (``acc``); ``fill`` primes the telemetry buffer (every
    row). The buffer's ring is the first ``X_DELAY + 1`` rows of ``dbuf`` (it has rows for the largest delay)."""
    sc = state[2 * na + 2 * nt :]
    steps = acc[ig.A_STEPS]
    s_om = ep[E_S_OM]
    s_t = ep[E_S_T]
    s_w = ep[E_S_W]
    s_v = ep[E_S_V]
    hi = ep[E_HIGH]
    if steps > 0.0:
        inv = 1.0 / steps
        top = acc[ig.A_TOP_OMEGA_SUM] * inv
        tsurf = acc[ig.A_TSURF_SUM] * inv
        om_min = acc[ig.A_OMEGA_MIN]
        om_mean = acc[ig.A_OMEGA_SUM] * inv
        om_max = acc[ig.A_OMEGA_MAX]
        wob = acc[ig.A_WOB_SUM] * inv
        tob = acc[ig.A_TOB_SUM] * inv
        doc = acc[ig.A_DOC_SUM] * inv
        vbit = acc[ig.A_V_SUM] * inv
        stuck = acc[ig.A_STUCK] * inv
        off = acc[ig.A_OFF_BOTTOM] * inv
    else:
        top = state[2 * na + nt]
        tsurf = 0.0
        om_min = state[2 * na + 2 * nt - 1]
        om_mean = om_min
        om_max = om_min
        wob = sc[ig.S_W]
        tob = sc[ig.S_TOB]
        doc = sc[ig.S_DOC]
        vbit = state[2 * na - 1]
        stuck = sc[ig.S_STUCK]
        off = 1.0 if sc[ig.S_DOC] < 0.0 else 0.0
    obs[0] = _clip(top / s_om, -hi, hi)
    obs[1] = _clip(tsurf / s_t, -hi, hi)
    obs[2] = _clip((ep[E_WEIGHT] - sc[ig.S_SP_HOOK]) / s_w, -hi, hi)
    obs[3] = _clip(state[na] / s_v, -hi, hi)
    obs[4] = _clip(es[X_SP_OM] / s_om, -hi, hi)
    obs[5] = es[X_PREV_A0]
    obs[6] = es[X_PREV_A1]
    obs[7] = _clip(es[X_NOM_OM] / s_om, -hi, hi)
    obs[8] = _clip(es[X_NOM_W] / s_w, -hi, hi)
    obs[9] = _clip((es[X_EMA_OM] - es[X_NOM_OM]) / ep[E_BAND_OM], -hi, hi)
    # the well context: the last N_CONTEXT entries (after the downhole ones when present), scaled at reset
    nc = obs.shape[0] - N_CONTEXT
    for k in range(N_CONTEXT):
        obs[nc + k] = _clip(es[X_CTX + k], -hi, hi)
    if ep[E_DOWNHOLE] > 0.0:
        nd = int(es[X_DELAY]) + 1
        ptr = int(es[X_DPTR])
        if fill:
            rows_lo = 0
            rows_hi = dbuf.shape[0]
        else:
            ptr = (ptr + 1) % nd
            rows_lo = ptr
            rows_hi = ptr + 1
        for r in range(rows_lo, rows_hi):
            row = dbuf[r]
            row[0] = _clip(om_min / s_om, -hi, hi)
            row[1] = _clip(om_mean / s_om, -hi, hi)
            row[2] = _clip(om_max / s_om, -hi, hi)
            row[3] = _clip(wob / s_w, -hi, hi)
            row[4] = _clip(tob / s_t, -hi, hi)
            row[5] = _clip(doc / ep[E_S_D], -hi, hi)
            row[6] = _clip(vbit / s_v, -hi, hi)
            row[7] = stuck
            row[8] = off
        es[X_DPTR] = ptr
        # sample-and-hold telemetry: refreshed every E_TELEMETRY_EVERY intervals counted from the reset,
        # left as they are in between (they hold the last update, its noise included)
        if fill or int(es[X_STEPS]) % int(ep[E_TELEMETRY_EVERY]) == 0:
            # the oldest row is the one written ``delay`` intervals ago
            old = dbuf[(ptr + 1) % nd]
            for k in range(N_DOWN):
                obs[N_SURFACE + k] = old[k]


@njit(cache=True)
def _env_step_one(p, law, axial, torsion, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out):
    """One control interval. The physics arrays ``p`` … ``surf`` are those of
    :func:`drill_env.integrator.run`, ``ctrl`` its scratch set-point ramp and ``out`` its (empty)
    sample array; ``es`` (``X_*``) the env state, ``ep`` (``E_*``) the env parameters. Returns 0
    (running), 1 (the run stopped at a lift-off: only with ``p[P_STOP_ON_BOUNCE] = 1``,
    ``terminate_on_bounce``) or -1 (non-finite action)."""
    a0 = action[0]
    a1 = action[1]
    if not (math.isfinite(a0) and math.isfinite(a1)):
        return -1
    a0 = _clip(a0, -1.0, 1.0)
    a1 = _clip(a1, -1.0, 1.0)
    na = axial.shape[1]
    nt = torsion.shape[1]
    sp_om = es[X_SP_OM]
    sp_w = es[X_SP_W]
    om_lo = max(ep[E_OM_MIN], es[X_NOM_OM] - ep[E_BAND_OM])
    om_hi = min(ep[E_OM_MAX], es[X_NOM_OM] + ep[E_BAND_OM])
    w_lo = max(ep[E_W_MIN], es[X_NOM_W] - ep[E_BAND_W])
    w_hi = min(ep[E_W_MAX], es[X_NOM_W] + ep[E_BAND_W])
    if ep[E_MODE] > 0.0:
        tgt_om = _clip(es[X_TGT_OM] + a0 * ep[E_RATE_OM], om_lo, om_hi)
        tgt_w = _clip(es[X_TGT_W] + a1 * ep[E_RATE_W], w_lo, w_hi)
    else:
        tgt_om = _clip(es[X_NOM_OM] + a0 * ep[E_BAND_OM], om_lo, om_hi)
        tgt_w = _clip(es[X_NOM_W] + a1 * ep[E_BAND_W], w_lo, w_hi)
    es[X_TGT_OM] = tgt_om
    es[X_TGT_W] = tgt_w
    new_om = sp_om + _clip(tgt_om - sp_om, -ep[E_RATE_OM], ep[E_RATE_OM])
    new_w = sp_w + _clip(tgt_w - sp_w, -ep[E_RATE_W], ep[E_RATE_W])
    # set-point latency: the drive and the hook get the commanded set-points of X_LATENCY intervals ago
    nl = int(es[X_LATENCY])
    if nl > 0:
        ptr = int(es[X_LPTR])
        j = X_SIZE + 2 * ptr
        drv_om = es[j]
        drv_w = es[j + 1]
        es[j] = new_om
        es[j + 1] = new_w
        es[X_LPTR] = (ptr + 1) % nl
    else:
        drv_om = new_om
        drv_w = new_w
    weight = ep[E_WEIGHT]
    ctrl[0] = es[X_DRV_OM]
    ctrl[1] = drv_om
    ctrl[2] = weight - es[X_DRV_W]
    ctrl[3] = weight - drv_w
    ig.reset_acc(acc)
    n = int(ep[E_NSTEPS])
    taken = ig.run(p, law, axial, torsion, state, surf, n, ctrl, out, 0, acc)
    stopped = taken < n
    es[X_SP_OM] = new_om
    es[X_SP_W] = new_w
    es[X_DRV_OM] = drv_om
    es[X_DRV_W] = drv_w
    es[X_EMA_OM] += ep[E_EMA] * (new_om - es[X_EMA_OM])
    es[X_STEPS] += 1.0
    da0 = 0.5 * (a0 - es[X_PREV_A0])
    da1 = 0.5 * (a1 - es[X_PREV_A1])
    es[X_PREV_A0] = a0
    es[X_PREV_A1] = a1
    _observe_one(state, na, nt, acc, es, ep, obs, dbuf, False)
    # ---- reward terms ----------------------------------------------------------------------
    steps = acc[ig.A_STEPS]
    nom = es[X_NOM_OM]
    if steps > 0.0:
        inv = 1.0 / steps
        drilled = acc[ig.A_HOLE1] - acc[ig.A_HOLE0]
        span = steps * p[ig.P_DT]
        rop = M.rate_of_penetration(drilled, span)
        fl = (acc[ig.A_OMEGA_SQ] - 2.0 * nom * acc[ig.A_OMEGA_SUM]) * inv / (nom * nom) + 1.0
        stuck = acc[ig.A_STUCK] * inv
        om_mean = acc[ig.A_OMEGA_SUM] * inv
        ssi = M.range_ratio(acc[ig.A_OMEGA_MIN], acc[ig.A_OMEGA_MAX], om_mean)
        mse = M.specific_energy(acc[ig.A_BIT_ENERGY], ep[E_BIT_AREA], drilled) / 1e6
        off = acc[ig.A_OFF_BOTTOM] * inv
        back = acc[ig.A_BACKWARD] * inv
    else:
        rop = 0.0
        fl = 0.0
        stuck = 0.0
        om_mean = 0.0
        ssi = 0.0
        mse = np.inf
        off = 1.0 if stopped else 0.0
        back = 0.0
    dev = (es[X_EMA_OM] - nom) / ep[E_BAND_OM]
    terms[0] = ep[E_W_ROP] * rop / es[X_ROP_NOM]
    terms[1] = -ep[E_W_FLUCT] * fl
    terms[2] = -ep[E_W_STUCK] * stuck
    terms[3] = -ep[E_W_DEV] * dev * dev
    terms[4] = -ep[E_W_ACT] * (da0 * da0 + da1 * da1)
    terms[5] = -ep[E_W_OFF] * off
    terms[6] = -ep[E_W_BACK] * back
    terms[7] = -ep[E_BOUNCE] if stopped else 0.0
    total = 0.0
    for j in range(N_TERMS):
        total += terms[j]
    terms[R_TOTAL] = total
    metrics[0] = ssi
    metrics[1] = stuck
    metrics[2] = rop * 3600.0
    metrics[3] = mse
    metrics[4] = om_mean / RPM
    metrics[5] = new_om / RPM
    metrics[6] = new_w / 1e3
    metrics[7] = 1.0 if (stopped or off > 0.0) else 0.0
    metrics[8] = 1.0 if back > 0.0 else 0.0
    metrics[9] = off
    metrics[10] = back
    return 1 if stopped else 0


@njit(cache=True)
def env_step(p, law, axial, torsion, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out):
    """One control interval of one environment (see :func:`_env_step_one`)."""
    return _env_step_one(p, law, axial, torsion, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out)


@njit(cache=True, inline="always")
def _env_step_row(i, p, law, axial, torsion, dims, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out):
    """Row ``i`` of a batch (see :func:`env_step_batch`): its views, then :func:`_env_step_one`."""
    rows = ig.M_ROWS
    na = dims[i, 0]
    nt = dims[i, 1]
    ax = axial[i, : rows * na].reshape((rows, na))
    to = torsion[i, : rows * nt].reshape((rows, nt))
    return _env_step_one(
        p[i], law[i], ax, to, state[i, : dims[i, 2]], surf[i, : dims[i, 3]], acc[i], ctrl[i], es[i], ep[i],
        action[i], obs[i], terms[i], metrics[i], dbuf[i], out,
    )


@njit(cache=True)
def env_step_batch(p, law, axial, torsion, dims, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out, codes):
    """One control interval of ``N`` environments, one after the other on the calling thread, each with
    its own string (leading axis ``N`` on every array but ``out``). Systems of different sizes share
    padded storage: row ``i`` of ``axial`` / ``torsion`` holds system ``i``'s packed chain flattened
    (``M_ROWS × nodes`` values), of ``state`` / ``surf`` its state and rock surface, and ``dims[i]`` =
    (axial nodes, torsion nodes, state length, surface length) says how much of each row is used. Each
    system runs the floating-point operations of :func:`env_step` on C-contiguous views of its rows.

    The batched env's default: it starts no thread pool, so nothing spins next to PyTorch's threads
    (see :func:`env_step_batch_parallel`)."""
    for i in range(state.shape[0]):
        codes[i] = _env_step_row(i, p, law, axial, torsion, dims, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out)


@njit(cache=True, parallel=True)
def env_step_batch_parallel(p, law, axial, torsion, dims, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out,
                            codes):
    """:func:`env_step_batch` with the rows spread over numba's threads (``prange``; the batched env's
    ``num_threads`` > 1). The same bits as the serial kernel. Next to a PyTorch learner on a loaded
    machine, numba's and PyTorch's OpenMP threads wait for work by spinning and slow each other down
    several times (benchmarks/bench_sb3.py), so this is opt-in."""
    for i in prange(state.shape[0]):
        codes[i] = _env_step_row(i, p, law, axial, torsion, dims, state, surf, acc, ctrl, es, ep, action, obs, terms, metrics, dbuf, out)


@njit(cache=True)
def observe(state, na, nt, acc, es, ep, obs, dbuf):
    """Observation after a reset (fills the telemetry buffer with the current downhole values)."""
    _observe_one(state, na, nt, acc, es, ep, obs, dbuf, True)
