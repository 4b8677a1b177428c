"""Rendering of the drillstring environments through matplotlib's Agg canvas (works headless).

Nothing is imported or drawn until :meth:`Renderer.draw` is called; while a render mode is set, each
step writes one row of a preallocated ring buffer (recent 20 s)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import integrator as ig
from ..units import RPM
from . import kernel as K

if TYPE_CHECKING:
    import gymnasium as gym

    from ..system import DrillSystem
    from .core import StringSetup

WINDOW_S = 20.0
COLS = ("t", "bit_min", "bit_mean", "bit_max", "top", "wob", "tob", "sp_om", "sp_w")


class Renderer:
    def __init__(self, env: gym.Env, physics: StringSetup) -> None:
        self.env = env
        self.n = max(2, int(round(WINDOW_S / physics.ecfg.control_dt)))
        self.buf = np.full((self.n, len(COLS)), np.nan)
        self.k = 0
        self.fig = None
        self.canvas = None
        self.human_every = max(1, int(round(1.0 / (env.metadata["render_fps"] * physics.ecfg.control_dt))))
        self._count = 0
        self._window = None

    def clear(self) -> None:
        self.buf[:] = np.nan
        self.k = 0

    def record(self, s: DrillSystem, es: np.ndarray) -> None:
        acc = s.acc
        steps = acc[ig.A_STEPS]
        row = self.buf[self.k % self.n]
        self.k += 1
        row[0] = s.time
        if steps > 0:
            row[1] = acc[ig.A_OMEGA_MIN]
            row[2] = acc[ig.A_OMEGA_SUM] / steps
            row[3] = acc[ig.A_OMEGA_MAX]
            row[4] = acc[ig.A_TOP_OMEGA_SUM] / steps
            row[5] = acc[ig.A_WOB_SUM] / steps
            row[6] = acc[ig.A_TOB_SUM] / steps
        row[7] = es[K.X_SP_OM]
        row[8] = es[K.X_SP_W]

    def _series(self):
        if self.k < self.n:
            return self.buf[: self.k]
        i = self.k % self.n
        return np.concatenate([self.buf[i:], self.buf[:i]])

    def draw(self) -> np.ndarray:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        if self.fig is None:
            self.fig = Figure(figsize=(6.4, 4.8), dpi=100)
            self.canvas = FigureCanvasAgg(self.fig)
            self.axes = self.fig.subplots(3, 1, sharex=True)
        d = self._series()
        rpm = 1.0 / RPM  # rev/min per rad/s (plot only)
        ax1, ax2, ax3 = self.axes
        for ax in self.axes:
            ax.cla()
        if d.shape[0]:
            t = d[:, 0]
            ax1.fill_between(t, d[:, 1] * rpm, d[:, 3] * rpm, color="C0", alpha=0.3, lw=0)
            ax1.plot(t, d[:, 2] * rpm, "C0", lw=1, label="bit")
            ax1.plot(t, d[:, 4] * rpm, "C1", lw=1, label="top drive")
            ax1.plot(t, d[:, 7] * rpm, "k--", lw=1, label="set-point")
            ax2.plot(t, d[:, 5] / 1e3, "C2", lw=1, label="WOB")
            ax2.plot(t, d[:, 8] / 1e3, "k--", lw=1, label="surface WOB set-point")
            ax3.plot(t, d[:, 6] / 1e3, "C3", lw=1, label="TOB")
        ax1.set_ylabel("speed [rpm]")
        ax2.set_ylabel("weight [kN]")
        ax3.set_ylabel("torque [kN m]")
        ax3.set_xlabel("time [s]")
        for ax in self.axes:
            ax.legend(loc="upper left", fontsize=7)
        self.canvas.draw()
        img = np.asarray(self.canvas.buffer_rgba())[:, :, :3]
        return np.array(img, dtype=np.uint8)

    def draw_human(self, force: bool = False) -> None:
        self._count += 1
        if not force and self._count % self.human_every:
            return
        img = self.draw()
        # show in a window only where an interactive backend exists; headless stays silent
        try:
            import matplotlib

            backend = matplotlib.get_backend().lower()
        except Exception:  # pragma: no cover
            backend = "agg"
        if "agg" in backend and "tk" not in backend and "qt" not in backend:
            self.last_frame = img
            return
        import matplotlib.pyplot as plt  # pragma: no cover - interactive only

        if self._window is None:  # pragma: no cover
            plt.ion()
            fig, ax = plt.subplots()
            self._window = (fig, ax, ax.imshow(img))
            ax.axis("off")
        else:  # pragma: no cover
            self._window[2].set_data(img)
        self._window[0].canvas.draw_idle()  # pragma: no cover
        plt.pause(1e-3)  # pragma: no cover

    def close(self) -> None:
        self.fig = None
        self.canvas = None
        if self._window is not None:  # pragma: no cover
            import matplotlib.pyplot as plt

            plt.close(self._window[0])
            self._window = None
