"""Figures (matplotlib's Agg canvas: headless, nothing is drawn until asked)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any
from collections.abc import Mapping

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .simulate import SimulationResult
    from .sweep import SweepResult

# the stability maps of drill_env.sweep
#: time off bottom [fraction] at which the map draws the contours of the bouncing region
OFF_BOTTOM_LEVELS = (0.001, 0.1)
STALLED_COLOR = "#b2182b"  # cells whose metric is not finite: the bit stalled (mean speed <= 0 in a window)
BOUNCED_COLOR = "#f4a582"  # bounced cells on the map


def _figure(nrows: int, ncols: int, size):
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes


def plot_run(res: SimulationResult, path: str | Path | None = None, t_from: float | None = None) -> Figure:
    """Bit speed, bit axial velocity and depth of cut: time traces (left) and spectrograms (right)."""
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


# ============================================================================ stability maps
def _edges(v):
    v = np.asarray(v, float)
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _fixed_label(a) -> str:
    v = a.values[0]
    if a.path == "operation.wob_kn":
        return f"W0 = {v:g} kN"
    if a.path == "operation.rpm":
        return f"Ω0 = {v:g} rpm"
    return f"{a.name} = {v:g}" if a.numeric else f"{a.name} = {v}"


def plot_sweep(res: SweepResult | Mapping | str | Path, path: str | Path | None = None, metric: str = "stick_slip_index",
               title: str | None = None) -> Figure:
    """The map of ``metric`` over the two swept axes (heat map, stick-slip boundary contour,
    bounced cells hatched, invalid cells grey), or a line plot for one swept axis. Returns the
    matplotlib Figure (Agg canvas, no pyplot) and saves it when ``path`` is given."""
    from matplotlib import patheffects
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    from .sweep.cells import METRIC_LABELS, METRICS, metric_value, off_bottom_value, stick_slip_indicator
    from .sweep.core import SweepResult
    from .sweep.grid import SweepError, swept_axes

    if isinstance(res, (str, Path)):
        res = SweepResult.load(res)
    elif isinstance(res, Mapping):
        res = SweepResult(res["cells"], res["settings"], res.get("run", {}))
    if metric not in METRICS:
        raise SweepError(f"metric = {metric!r}: choose one of {', '.join(METRICS)}")
    axes = res.axes
    swept = swept_axes(axes)
    if not 1 <= len(swept) <= 2:
        raise SweepError(f"a plot needs one or two axes with several values; this sweep has {len(swept)} ({', '.join(a.name for a in swept) or 'none'})")
    if not all(a.numeric for a in swept):
        raise SweepError(f"a plot needs numeric axes; {', '.join(a.name for a in swept if not a.numeric)} is not")
    s = res.settings
    dur = s["duration_s"]
    fixed = [_fixed_label(a) for a in axes if len(a.values) == 1]
    head = title or (
        f"{METRIC_LABELS[metric].split(' [')[0]}: {s['model'].upper()} model, {dur:g} s, controller {s['controller']}"
        + (f", {', '.join(fixed)}" if fixed else "")
    )
    fig = Figure(figsize=(8.2, 6.2) if len(swept) == 2 else (7.5, 4.8), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    cells = res.cells
    # the cells' position on the swept axes (other axes hold one value)
    pos = [{v: i for i, v in enumerate(a.values)} for a in swept]

    if len(swept) == 1:
        a = swept[0]
        x = np.array(a.values, float)
        y = np.full(x.size, np.nan)
        ind = np.full(x.size, np.nan)
        status = [""] * x.size
        for c in cells:
            i = pos[0][c["params"][a.path]]
            y[i] = metric_value(c, metric, dur)
            ind[i] = stick_slip_indicator(c)
            status[i] = c["status"]
        ax.plot(x, y, "-", color="C0", lw=1.2)
        b = np.array([st == "bounced" for st in status])
        ss = (ind == 1) & ~b
        calm = (ind == 0) & ~b
        ax.plot(x[calm], y[calm], "o", color="C0", label="no stick-slip")
        ax.plot(x[ss], y[ss], "o", color="C3", label="stick-slip (stuck_fraction > 0)")
        if b.any():
            ax.plot(x[b], y[b], "x", color="k", ms=10, mew=2, label="bit bounced")
        bad = np.array([st in ("invalid", "error") for st in status])
        for xi in x[bad]:
            ax.axvline(xi, color="0.6", ls=":", lw=1)
        if bad.any():
            ax.plot([], [], ls=":", color="0.6", label="invalid / error")
        ax.set_xlabel(a.label)
        ax.set_ylabel(METRIC_LABELS[metric])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(head, fontsize=10)
    else:
        ax_x, ax_y = swept
        xv, yv = np.array(ax_x.values, float), np.array(ax_y.values, float)
        Z = np.full((yv.size, xv.size), np.nan)
        S = np.full((yv.size, xv.size), np.nan)
        OB = np.full((yv.size, xv.size), np.nan)
        st = np.full((yv.size, xv.size), "", dtype=object)
        for c in cells:
            i = pos[0][c["params"][ax_x.path]]
            j = pos[1][c["params"][ax_y.path]]
            Z[j, i] = metric_value(c, metric, dur)
            S[j, i] = stick_slip_indicator(c)
            OB[j, i] = off_bottom_value(c)
            st[j, i] = c["status"]
        xe, ye = _edges(xv), _edges(yv)
        finite = Z[np.isfinite(Z)]
        kw: dict[str, Any] = {"cmap": "viridis", "shading": "flat"}
        if metric == "stick_slip_index" and finite.size:
            kw.update(vmin=0.0, vmax=max(1.5, float(np.nanpercentile(finite, 98))))
        elif metric == "stuck_fraction":
            kw.update(vmin=0.0, vmax=max(0.05, float(finite.max()) if finite.size else 1.0))
        elif metric == "onset_time":
            kw.update(vmin=0.0, vmax=dur, cmap="viridis_r")
        elif metric in ("off_bottom", "backward"):
            kw.update(vmin=0.0, vmax=max(0.01, float(finite.max()) if finite.size else 1.0), cmap="magma")
        im = ax.pcolormesh(xe, ye, np.ma.masked_invalid(Z), **kw)
        ax.set_facecolor("0.75")  # invalid / error cells
        fig.colorbar(im, ax=ax, label=METRIC_LABELS[metric])
        handles = []
        if np.isfinite(S).sum() >= 4 and np.nanmin(S) < 0.5 < np.nanmax(S) and xv.size >= 2 and yv.size >= 2:
            ax.contour(xv, yv, np.ma.masked_invalid(S), levels=[0.5], colors="white", linewidths=2.2)
            ax.contour(xv, yv, np.ma.masked_invalid(S), levels=[0.5], colors="k", linewidths=0.8, linestyles="--")
            handles.append(Line2D([], [], color="k", lw=0.8, ls="--", label="boundary of the stick-slip-free region",
                                  path_effects=[patheffects.withStroke(linewidth=3.0, foreground="0.85")]))
        # the bouncing region: contours of the time off bottom (second half of each run)
        obf = np.where(np.isfinite(OB), OB, 0.0)
        if xv.size >= 2 and yv.size >= 2 and np.nanmax(obf) > OFF_BOTTOM_LEVELS[0]:
            levels = [lv for lv in OFF_BOTTOM_LEVELS if lv < np.nanmax(obf)]
            cs = ax.contour(xv, yv, np.ma.masked_invalid(OB), levels=levels, colors=BOUNCED_COLOR, linewidths=[2.4, 1.0][: len(levels)])
            ax.clabel(cs, fmt=lambda v: f"{100 * v:g} %", fontsize=7, colors=BOUNCED_COLOR)
            handles.append(Line2D([], [], color=BOUNCED_COLOR, lw=2.0,
                                  label="time off bottom (bit bouncing): " + " / ".join(f"{100 * lv:g}" for lv in OFF_BOTTOM_LEVELS) + " % contours"))
        # mark the cells' class: hatch = stopped at a bounce (on_bounce: stop; its metrics cover
        # only the run until then, so the colour would mislead: a fixed colour instead), cross = the
        # bit left the rock in the second half, dot = torsional stick in the second half
        for j in range(yv.size):
            for i in range(xv.size):
                w, h = xe[i + 1] - xe[i], ye[j + 1] - ye[j]
                if st[j, i] == "bounced":
                    ax.add_patch(Rectangle((xe[i], ye[j]), w, h, facecolor=BOUNCED_COLOR, hatch="///", edgecolor="0.45", lw=0))
                    continue
                if st[j, i] == "ok" and not np.isfinite(Z[j, i]):
                    ax.add_patch(Rectangle((xe[i], ye[j]), w, h, facecolor=STALLED_COLOR, hatch="xx", edgecolor="0.3", lw=0))
                if OB[j, i] > 0:
                    ax.plot(xv[i], yv[j], "x", color=BOUNCED_COLOR, ms=3.5, mew=1.0)
                elif S[j, i] == 1:
                    ax.plot(xv[i], yv[j], ".", color="white", ms=3)
        if (st == "bounced").any():
            handles.append(Patch(facecolor=BOUNCED_COLOR, hatch="///", edgecolor="0.45", label="bit bounced: run stopped (on_bounce: stop)"))
        if ((st == "ok") & ~np.isfinite(Z)).any():
            handles.append(Patch(facecolor=STALLED_COLOR, hatch="xx", edgecolor="0.3", label="not finite: the bit stalled (mean speed <= 0 in a window)"))
        if (obf > 0).any():
            handles.append(Line2D([], [], ls="", marker="x", color=BOUNCED_COLOR, label="bit off bottom in the 2nd half"))
        if (S == 1).any():
            handles.append(Line2D([], [], ls="", marker=".", color="0.2", label="torsional stick in the 2nd half"))
        if np.isin(st, ["invalid", "error"]).any():
            handles.append(Patch(facecolor="0.75", label="invalid configuration / error"))
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(ye[0], ye[-1])
        ax.set_xlabel(ax_x.label)
        ax.set_ylabel(ax_y.label)
        ax.set_title(head, fontsize=10)
        if handles:
            ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    if path is not None:
        fig.savefig(path, dpi=120)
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
