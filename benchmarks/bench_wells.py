"""Speed and statistics of the well generator (drill_env.wells).

    python benchmarks/bench_wells.py [N] [SEED]

Draws N wells (default 100) from np.random.default_rng(SEED) and prints draws/s, the share of
wells redrawn because no operating point stuck within the warm-up, the operating points tried per
well and the share of each regime.
"""

from __future__ import annotations

import sys

import numpy as np

from drill_env.wells import draw_well, well_statistics


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    draw_well(np.random.default_rng(seed + 1))  # compile / load the kernels outside the timing
    s = well_statistics(n, seed=seed)
    print(f"{n} wells in {s['seconds']:.1f} s: {s['draws_per_s']:.2f} draws/s ({1e3 / s['draws_per_s']:.0f} ms per well)")
    print(f"redrawn wells: {s['redraws']} ({100 * s['redraw_share']:.1f} % of the wells drawn)")
    print(f"operating points tried per well: {s['operating_points_per_well']:.2f}")
    print("regimes: " + ", ".join(f"{k} {100 * v:.1f} %" for k, v in s["regime_shares"].items())
          + f" (high-weight draws {100 * s['high_weight_share']:.1f} %)")
    lengths = np.array([w.length_m for w in s["wells"]])
    print(f"lengths: {lengths.min():.0f}-{lengths.max():.0f} m, mean {lengths.mean():.0f} m")


if __name__ == "__main__":
    main()
