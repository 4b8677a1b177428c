"""Figures of the physics layer: a run's time traces and spectrograms (:func:`plot_run`) and the
torque-and-drag chart (:func:`plot_torque_drag`); a sweep's stability map is
:func:`drill_env.sweep.plot.plot_sweep`. Matplotlib's Agg canvas: headless, nothing is drawn until
asked."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any
from collections.abc import Mapping

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _figure(nrows: int, ncols: int, size):
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes


def plot_run(res: Any, path: str | Path | None = None, t_from: float | None = None) -> Figure:
    """Bit speed, bit axial velocity and depth of cut: time traces (left) and spectrograms (right).
    ``res``: a :class:`drill_env.simulate.SimulationResult` (its ``series``, ``meta``, ``bounced``
    and ``end_time``)."""
    s = res.series
    t = s["t"]
    if t.size < 4:
        raise ValueError("the run holds fewer than 4 samples: nothing to plot")
    fs = 1.0 / (t[1] - t[0])
    rows = [
        ("bit speed [rpm]", s["bit_rpm"]),
        ("bit axial velocity [mm/s]", 1e3 * s["bit_velocity"]),
        ("depth of cut [mm/rev]", 1e3 * s["depth_of_cut"]),
    ]
    fig, ax = _figure(3, 2, (13, 8.5))
    m = slice(None) if t_from is None else t >= t_from
    nfft = int(min(2 ** np.floor(np.log2(max(16, t.size // 8))), 2 ** np.round(np.log2(20.0 * fs))))
    for i, (label, y) in enumerate(rows):
        a = ax[i, 0]
        a.plot(t[m], y[m], lw=0.6, color="C0")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
        if i == 0:
            a.plot(t[m], s["surface_rpm"][m], lw=0.6, color="C1", alpha=0.7, label="surface")
            a.legend(loc="upper right", fontsize=8)
        b = ax[i, 1]
        if y.size > nfft:
            spec, _, _, im = b.specgram(y - y.mean(), NFFT=nfft, Fs=fs, noverlap=nfft // 2, xextent=(t[0], t[-1]), cmap="viridis", scale="dB")
            top = 10 * np.log10(max(float(spec.max()), 1e-300))
            im.set_clim(top - 60.0, top)  # 60 dB of dynamic range
            fig.colorbar(im, ax=b, label="dB")
        b.set_ylim(0, min(10.0, fs / 2))
        b.set_ylabel("frequency [Hz]")
    ax[-1, 0].set_xlabel("time [s]")
    ax[-1, 1].set_xlabel("time [s]")
    meta = res.meta
    title = f"{meta.get('model', '')} model, W0 = {meta.get('wob_kn', 0):g} kN, {meta.get('rpm', 0):g} rpm"
    if res.bounced:
        title += f": bit bounced at t = {res.end_time:.2f} s"
    fig.suptitle(title)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def plot_torque_drag(chart: Mapping[str, Any], path: str | Path | None = None) -> Figure:
    """The torque-and-drag chart of :func:`drill_env.torque_drag.chart`: tension and torque along the
    string (soft-string reference, lines) for each friction factor, and the dynamic model's surface
    values (markers at the rig, the mean over the end of a run from rest)."""
    fig, ax = _figure(1, 2, (11, 5))
    colors = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e")
    styles = {"pick-up": "-", "rotating": "--", "slack-off": ":"}
    for k, (mu, rows) in enumerate(chart["curves"].items()):
        c = colors[k % len(colors)]
        for op, prof in rows.items():
            ax[0, 0].plot(prof["tension"] / 1e3, prof["s"], styles[op], color=c, lw=1.3,
                          label=f"μ = {mu:g}, {op}" if k == 0 or op == "rotating" else None)
            sim = chart["simulated"][mu][op]
            ax[0, 0].plot(sim["hook_load"] / 1e3, 0.0, "o", color=c, mfc="none", ms=7)
        rot = rows["rotating"]
        ax[0, 1].plot(rot["torque"] / 1e3, rot["s"], "--", color=c, lw=1.3, label=f"μ = {mu:g}")
        ax[0, 1].plot(chart["simulated"][mu]["rotating"]["surface_torque"] / 1e3, 0.0, "o", color=c, mfc="none", ms=7)
    for a in ax[0]:
        a.invert_yaxis()
        a.set_ylabel("measured depth [m]")
        a.grid(alpha=0.3)
    ax[0, 0].set_xlabel("tension [kN]  (line: soft-string reference; circle: simulated hook load)")
    ax[0, 1].set_xlabel("torque [kN m], rotating off bottom  (circle: simulated surface torque)")
    ax[0, 0].legend(fontsize=7, loc="lower left")
    ax[0, 1].legend(fontsize=7, loc="lower right")
    fig.suptitle(chart["title"], fontsize=10)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
