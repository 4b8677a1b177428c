"""Write the well catalogue configs/wells/*.yaml with headers computed by the code.

    PYTHONPATH=. python configs/wells/make_catalogue.py

Each well's body (its string, bit and rock) is below; the header's numbers (mesh, the resolved
step, the first torsional frequencies with the top held, the weights and steady drilling at the
operating point) come from drill_env.wells.well_summary. The operating point of every well but the
paper's is the first one drill_env.wells.find_operating_point finds (seed 0, first-mode
weights, 40-90 rpm): the string develops torsional stick-slip there under constant set-points within the env's
150 s warm-up (top drive, stiff PI). tests/test_wells.py checks the headers against the code.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from drill_env.config import load_config, make_config
from drill_env.wells import BITS_FOR_COLLAR, COLLARS, INCH, PIPES, find_operating_point, well_summary

HERE = Path(__file__).resolve().parent

SOURCES = (
    "# Sizes: drill pipe from API Spec 5DP / API RP 7G nominal sizes (OD and nominal weight give the wall\n"
    "# thickness and the ID; pipe body only, tool joints left out); drill collars from the API Spec 7-1\n"
    "# standard drill-collar sizes (OD x bore); the bit is a size run on those collars. The same tables are\n"
    "# drill_env.wells.PIPES, COLLARS and BITS_FOR_COLLAR.\n"
)

# name: (title, pipe, pipe length [m], collar, collar length [m], bit [in])
WELLS = {
    "w1_1000m_4in": ("about 1 km, 4\" drill pipe on 6-1/4\" collars, 8-1/2\" bit", '4" 14.00', 850.0, '6-1/4" x 2-1/4"', 150.0, 8.5),
    "w3_2500m_5in": ("2.5 km, 5\" drill pipe on 8\" collars, 12-1/4\" bit", '5" 19.50', 2300.0, '8" x 2-13/16"', 200.0, 12.25),
    "w4_3500m_5in": ("3.5 km, 5\" drill pipe on 6-1/2\" collars, 8-1/2\" bit", '5" 19.50', 3300.0, '6-1/2" x 2-13/16"', 200.0, 8.5),
    "w5_4500m_5half": ("4.5 km, 5-1/2\" drill pipe on 8\" collars, 12-1/4\" bit", '5-1/2" 21.90', 4250.0, '8" x 2-13/16"', 250.0, 12.25),
    "w6_6000m_5half": ("6 km, 5-1/2\" drill pipe on 9-1/2\" collars, 12-1/4\" bit", '5-1/2" 21.90', 5750.0, '9-1/2" x 3"', 250.0, 12.25),
}


def _mm(x: float) -> str:
    return f"{x * 1e3:.2f} mm"


def body(pipe: str, lp: float, collar: str, lb: float, bit_in: float) -> dict:
    p, c = PIPES[pipe], COLLARS[collar]
    assert bit_in in BITS_FOR_COLLAR[collar]
    return {
        "string": {"sections": [
            {"name": "drill_pipe", "length": lp, "r_outer": round(p.r_outer, 6), "r_inner": round(p.r_inner, 6), "element_length": 20.0},
            {"name": "drill_collars", "length": lb, "r_outer": round(c.r_outer, 6), "r_inner": round(c.r_inner, 6), "element_length": 20.0},
        ]},
        "bit": {"radius": round(0.5 * bit_in * INCH, 6)},
        "numerics": {"dt": "auto"},
    }


def header(title: str, lines: list[str], s: dict, op_note: str, dt_note: str = "auto: 0.01 s / k, the largest stable") -> str:
    out = [f"# Well: {title}.", *[f"# {x}" for x in lines], SOURCES.rstrip("\n"),
           "# Rock, bit law, damping and steel: the paper case (configs/paper.yaml); keys left out keep it.",
           f"# Computed by drill_env.wells.well_summary (configs/wells/make_catalogue.py): length {s['length_m']:.0f} m,",
           f"# {s['elements']} elements, dt = {s['dt']:.6g} s ({dt_note}),",
           f"# f1 = {s['f1_hz']:.4f} Hz, f2 = {s['f2_hz']:.4f} Hz (torsional, top held, consistent mass),",
           f"# string weight {s['string_weight_kn']:.1f} kN, W_fs {s['W_fs_kn']:.2f} kN.",
           f"# Operating point {s['rpm']:.0f} rpm, {s['wob_kn']:.1f} kN{op_note}: steady depth of cut {s['depth_of_cut_mm']:.3f} mm/rev,",
           f"# torque on bit {s['tob_knm'] * 1e3:.0f} N m, ROP {s['rop_m_per_h']:.2f} m/h, hook load {s['hook_load_kn']:.1f} kN."]
    return "\n".join(out) + "\n"


def main() -> None:
    # the paper string: configs/paper.yaml with its own mesh and step (identical physics)
    paper = load_config(HERE.parent / "paper.yaml")
    s = well_summary(paper)
    text = (HERE.parent / "paper.yaml").read_text()
    lines = ["The paper case (Germay, Denoel & Detournay 2009, section 5.1): configs/paper.yaml, identical physics",
             "(its 48 + 10 elements and 2 ms step kept). 5\" pipe (r_o 63.5 mm, r_i 54.0 mm: close to 5\" 19.50,",
             "ID 108.6 mm) on 6\" x 2-1/4\" collars (OD 152.4 mm, ID 57.2 mm), 8-1/2\" bit (a = 108 mm)."]
    (HERE / "w2_paper.yaml").write_text(header("the paper string, 1.2 km", lines, s, " (paper.yaml's; the env drills it at 40-70 rpm, 15 kN)",
                                                         "paper.yaml's") + text)
    for i, (name, (title, pipe, lp, collar, lb, bit_in)) in enumerate(WELLS.items()):
        data = body(pipe, lp, collar, lb, bit_in)
        cfg = make_config(data)
        seed = i
        while True:  # the first seed from the well's index whose point is first-mode stick-slip
            well = find_operating_point(cfg, np.random.default_rng(seed), rpm=(40.0, 90.0))
            if well is not None and well.regime == "first_mode":
                break
            seed += 100
        rpm, wob = round(well.rpm), round(well.wob_kn, 1)
        data["operation"] = {"wob_kn": wob, "rpm": float(rpm)}
        cfg = make_config(data)
        s = well_summary(cfg)
        p, c = PIPES[pipe], COLLARS[collar]
        lines = [f"Drill pipe {pipe} lb/ft: OD {p.od_in * INCH * 1e3:.1f} mm, wall {p.wall_in * INCH * 1e3:.2f} mm, ID {p.id_in * INCH * 1e3:.2f} mm; "
                 f"{lp:.0f} m.",
                 f"Drill collars {collar}: OD {c.od_in * INCH * 1e3:.1f} mm, bore {c.id_in * INCH * 1e3:.2f} mm; {lb:.0f} m.",
                 f"Bit {bit_in:g}\" (radius {bit_in * INCH / 2 * 1e3:.2f} mm)."]
        note = (f" (first-mode stick-slip: first stick at {well.description['first_stick_s']:.0f} s of the warm-up"
                f" from {well.perturbation:.3g} rad)")
        text = header(title, lines, s, note) + yaml.safe_dump(data, sort_keys=False)
        (HERE / f"{name}.yaml").write_text(text)
        print(name, s, well.regime, math.isfinite(well.description["dominant_hz"]))


if __name__ == "__main__":
    main()
