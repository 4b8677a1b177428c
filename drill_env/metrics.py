"""Vibration and drilling-performance metrics of a bit-speed (and depth) time series.

One definition for the whole project: the simulation API, the environment, the evaluation harness
and the sweeps all call these functions.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["stick_slip_index", "dominant_frequency", "onset_time", "series_metrics", "off_bottom_metrics", "WINDOW_S"]

WINDOW_S = 20.0  # window of the stick-slip index [s]


def stick_slip_index(t: np.ndarray, omega: np.ndarray, window: float = WINDOW_S) -> float:
    """Mean over consecutive ``window``-second windows of ``(max − min)/(2 mean)`` of bit speed.

    0 for steady rotation, 1 for a bit that stops and reaches twice its mean speed; a trailing
    partial window shorter than half a window is ignored (a series shorter than that is one window).
    """
    t = np.asarray(t, float)
    omega = np.asarray(omega, float)
    if t.size < 2:
        return 0.0
    span = t[-1] - t[0]
    n_win = max(1, int(math.floor(span / window + 0.5)))
    edges = t[0] + window * np.arange(n_win + 1)
    edges[-1] = max(edges[-1], t[-1]) + 1e-12
    vals = []
    for a, b in zip(edges[:-1], edges[1:]):
        w = omega[(t >= a) & (t < b)]
        if w.size < 2:
            continue
        mean = w.mean()
        vals.append((w.max() - w.min()) / (2 * mean) if mean > 0 else np.inf)
    return float(np.mean(vals)) if vals else 0.0


def dominant_frequency(t: np.ndarray, x: np.ndarray) -> float:
    """Frequency [Hz] of the largest peak of the Hann-windowed spectrum of ``x`` (mean removed).

    The peak bin is refined by parabolic interpolation of the log-spectrum only where it is a true
    local maximum between two nonzero bins (not the first bin above 0 Hz, whose neighbour is the
    mean's bin), and the refinement stays within half a bin of it, so the result is never below
    0 Hz nor further than half a bin from the largest bin.
    """
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    if x.size < 8:
        return 0.0
    dt = (t[-1] - t[0]) / (t.size - 1)
    y = (x - x.mean()) * np.hanning(x.size)
    P = np.abs(np.fft.rfft(y)) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    k = int(np.argmax(P[1:]) + 1)
    if 2 <= k < P.size - 1 and P[k - 1] > 0 and P[k + 1] > 0 and P[k] >= P[k - 1] and P[k] >= P[k + 1]:
        a, b, c = np.log(P[k - 1]), np.log(P[k]), np.log(P[k + 1])
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den < 0 else 0.0
        shift = min(0.5, max(-0.5, shift))
        return float(f[k] + shift * (f[1] - f[0]))
    return float(f[k])


def onset_time(t: np.ndarray, stuck: np.ndarray) -> float | None:
    """Time of the first torsional stick [s], or ``None``."""
    idx = np.flatnonzero(np.asarray(stuck) > 0.5)
    return float(t[idx[0]]) if idx.size else None


def series_metrics(t, omega, stuck, depth, tob, wob, bit_velocity, bit_area: float, t_from: float = 0.0,
                   off_bottom=None) -> dict:
    """Metrics of a sampled run from ``t_from`` on.

    Keys: ``stick_slip_index``, ``stuck_fraction``, ``rop_m_per_h`` (mean rate of penetration),
    ``mse_mpa`` (mechanical specific energy: bit work per drilled volume), ``dominant_frequency_hz``
    (of bit speed), ``omega_min``, ``omega_max``, ``omega_mean`` [rad/s], ``onset_s``,
    ``backward_fraction`` (of the samples with bit speed < 0) and, when the 1/0 series
    ``off_bottom`` is given, ``off_bottom_fraction`` and ``liftoffs`` (0 → 1 transitions).
    """
    t = np.asarray(t)
    m = t >= t_from
    if m.sum() < 2:
        return {}
    tt, om = t[m], np.asarray(omega)[m]
    dur = tt[-1] - tt[0]
    dep = np.asarray(depth)[m]
    drilled = dep[-1] - dep[0]
    power = np.asarray(tob)[m] * om + np.asarray(wob)[m] * np.asarray(bit_velocity)[m]
    energy = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(tt)))
    return {
        "stick_slip_index": stick_slip_index(tt, om),
        "stuck_fraction": float(np.mean(np.asarray(stuck)[m] > 0.5)),
        "rop_m_per_h": float(drilled / dur * 3600.0) if dur > 0 else 0.0,
        "mse_mpa": float(energy / (bit_area * drilled) / 1e6) if drilled > 0 else float("inf"),
        "dominant_frequency_hz": dominant_frequency(tt, om),
        "omega_min": float(om.min()),
        "omega_max": float(om.max()),
        "omega_mean": float(om.mean()),
        "onset_s": onset_time(t, stuck),
        "backward_fraction": float(np.mean(om < 0.0)),
        **({} if off_bottom is None else off_bottom_metrics(np.asarray(off_bottom)[m])),
    }


def off_bottom_metrics(off_bottom) -> dict:
    """``off_bottom_fraction`` (share of the samples off bottom) and ``liftoffs`` (0 → 1 transitions,
    a series that starts off bottom counting one) of a 1/0 off-bottom series."""
    ob = np.asarray(off_bottom) > 0.5
    if ob.size == 0:
        return {"off_bottom_fraction": 0.0, "liftoffs": 0}
    return {"off_bottom_fraction": float(ob.mean()), "liftoffs": int(ob[0]) + int(np.count_nonzero(ob[1:] & ~ob[:-1]))}
