"""Real-time factor of the simulation (simulated seconds per wall-clock second), one core.

    python benchmarks/bench_sim.py [--duration 700] [--repeat 5]

Runs the paper case (15 kN, 120 rpm, from steady drilling plus the default perturbation) for
both models at the default step, JIT compilation excluded (a warm-up call compiles first), and
prints the best of ``--repeat`` runs. The kernel is single-threaded; NUMBA_NUM_THREADS=1 is set
so nothing else competes.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np

from drill_env import integrator as ig
from drill_env.config import default_config
from drill_env.simulate import DEFAULT_PERTURBATION
from drill_env.system import DrillSystem, rpm_to_rad


def real_time_factor(model: str, duration: float, repeat: int, dt: float | None, sample: bool) -> tuple[float, float]:
    cfg = default_config()
    sys_ = DrillSystem(cfg, model=model, dt=dt)
    omega = rpm_to_rad(120.0)
    st = sys_.reset_steady(15e3, omega, DEFAULT_PERTURBATION)
    sys_.advance(10, omega, st.hook_load)  # compile (or load the cache)
    n = int(round(duration / sys_.dt))
    every = int(round(0.01 / sys_.dt)) if sample else 0
    out = np.zeros((n // max(every, 1) + 1, ig.N_CHANNELS)) if sample else None
    best = np.inf
    for _ in range(repeat):
        sys_.reset_steady(15e3, omega, DEFAULT_PERTURBATION)
        t0 = time.perf_counter()
        taken = sys_.advance(n, omega, st.hook_load, out=out, out_every=every)
        best = min(best, time.perf_counter() - t0)
        assert taken == n, "the benchmark run stopped early"
    return duration / best, best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--duration", type=float, default=700.0, help="simulated time per run [s]")
    p.add_argument("--repeat", type=int, default=5, help="runs per model (best is reported)")
    p.add_argument("--dt", type=float, default=None, help="integration step [s] (default: the config's)")
    p.add_argument("--no-sampling", action="store_true", help="do not record the 100 Hz output")
    args = p.parse_args()
    print(f"paper case 15 kN / 120 rpm, {args.duration:g} s simulated, best of {args.repeat}, one core")
    print(f"{'model':<8} {'dt [ms]':>8} {'wall [s]':>9} {'real-time factor':>17}")
    for model in ("fe", "lumped"):
        rtf, wall = real_time_factor(model, args.duration, args.repeat, args.dt, not args.no_sampling)
        dt = args.dt or default_config().numerics.dt
        print(f"{model:<8} {dt * 1e3:>8.2f} {wall:>9.3f} {rtf:>16,.0f}x")


if __name__ == "__main__":
    main()
