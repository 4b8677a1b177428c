"""Speed and statistics of the well generator (drill_env.wells).

    python benchmarks/bench_wells.py [N] [SEED]

Draws N wells (default 100) from np.random.default_rng(SEED) and prints draws/s, the share of
wells redrawn because no operating point stuck within the warm-up, the operating points tried per
well and the share of each regime.
"""

from __future__ import annotations

import argparse

import numpy as np

from drill_env.wells import draw_well, well_statistics


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("n", nargs="?", type=int, default=100, help="wells to draw")
    p.add_argument("seed", nargs="?", type=int, default=0, help="seed of np.random.default_rng")
    args = p.parse_args()
    n, seed = args.n, args.seed
    if n < 1:
        p.error(f"N = {n} must be >= 1")
    draw_well(np.random.default_rng(seed + 1))  # compile / load the kernels outside the timing
    s = well_statistics(n, seed=seed)
    print(f"{n} wells in {s['seconds']:.1f} s: {s['draws_per_s']:.2f} draws/s ({1e3 / s['draws_per_s']:.0f} ms per well)")
    print(f"redrawn wells: {s['redraws']} ({100 * s['redraw_share']:.1f} % of the wells drawn)")
    print(f"operating points tried per well: {s['operating_points_per_well']:.2f} "
          f"({100 * s['runaway_share']:.1f} % of them rejected as runaways, {100 * s['stall_share']:.1f} % as stalls)")
    print("regimes: " + ", ".join(f"{k} {100 * v:.1f} %" for k, v in s["regime_shares"].items())
          + f" (high-weight draws {100 * s['high_weight_share']:.1f} %)")
    lengths = np.array([w.length_m for w in s["wells"]])
    print(f"lengths: {lengths.min():.0f}-{lengths.max():.0f} m, mean {lengths.mean():.0f} m")


if __name__ == "__main__":
    main()
