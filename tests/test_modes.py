"""Modal analysis against the exact continuum and the discrete dispersion relation."""

import json
import math

import numpy as np
import pytest

from drill_env.config import make_config
from drill_env.fem import natural_frequencies
from drill_env.modes import continuum_frequencies, main, uniform_dispersion_frequencies

# docs/MODEL.md section 4: exact two-section continuum, and the 48+10 consistent-mass mesh
EXACT_AXIAL = [1.629, 3.870, 6.250]
EXACT_TORSION = [0.448, 1.690, 3.138, 4.618]
FE_AXIAL = [1.629, 3.872, 6.257]
FE_TORSION = [0.448, 1.690, 3.140, 4.625]


def test_continuum_solver_reproduces_model_md(paper):
    np.testing.assert_allclose(continuum_frequencies(paper, "axial", 3), EXACT_AXIAL, atol=5e-4)
    np.testing.assert_allclose(continuum_frequencies(paper, "torsional", 4), EXACT_TORSION, atol=5e-4)


@pytest.mark.parametrize("mass", ["consistent", "lumped"])
def test_paper_mesh_within_half_percent_of_continuum(paper, mass):
    fr = natural_frequencies(paper, mass=mass)
    ax = continuum_frequencies(paper, "axial", 3)
    to = continuum_frequencies(paper, "torsional", 4)
    np.testing.assert_array_less(np.abs(fr["axial_hz"][:3] / ax - 1), 0.005)
    np.testing.assert_array_less(np.abs(fr["torsional_hz"][:4] / to - 1), 0.005)
    # consistent mass bounds the continuum from above, lumped from below (for these modes)
    sign = 1 if mass == "consistent" else -1
    assert np.all(sign * (fr["torsional_hz"][:4] - to) > 0)


def test_paper_mesh_matches_model_md_consistent_values(paper):
    fr = natural_frequencies(paper, mass="consistent")
    np.testing.assert_allclose(fr["axial_hz"][:3], FE_AXIAL, atol=5e-4)
    np.testing.assert_allclose(fr["torsional_hz"][:4], FE_TORSION, atol=5e-4)


@pytest.mark.parametrize("mass", ["consistent", "lumped"])
def test_uniform_string_equals_discrete_dispersion_relation(mass):
    cfg = make_config({"string": {"sections": [{"name": "pipe", "length": 900.0, "r_outer": 0.06, "r_inner": 0.05, "elements": 30}]}, "operation": {"wob_kn": 10.0}})
    fr = natural_frequencies(cfg, mass=mass)
    m = cfg.material
    ax = uniform_dispersion_frequencies(30, 900.0, math.sqrt(m.E / m.rho), mass, "free-free")
    to = uniform_dispersion_frequencies(30, 900.0, math.sqrt(m.G / m.rho), mass, "fixed-free")
    np.testing.assert_allclose(fr["axial_hz"], ax, rtol=1e-11)
    np.testing.assert_allclose(fr["torsional_hz"], to, rtol=1e-11)
    # and the continuum is their limit
    exact = continuum_frequencies(cfg, "torsional", 3)
    np.testing.assert_allclose(exact, [(2 * j - 1) * math.sqrt(m.G / m.rho) / (4 * 900.0) for j in (1, 2, 3)], rtol=1e-10)


def test_mesh_refinement_converges_quadratically(paper):
    d = paper.to_dict()
    errs = []
    exact = continuum_frequencies(paper, "torsional", 4)
    for f in (1, 2, 4):
        for s in d["string"]["sections"]:
            s["elements"] = {"drill_pipe": 48, "bha": 10}[s["name"]] * f
        d["numerics"]["dt"] = 1e-4
        errs.append(abs(natural_frequencies(make_config(d))["torsional_hz"][3] / exact[3] - 1))
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.05)


def test_lumped_model_frequency_is_the_rayleigh_ritz_estimate(paper):
    fr = natural_frequencies(paper, kind="lumped")
    # 1/t_* of docs/MODEL.md: 2π √((3 I_b + I_p)/(3 C_p)) = 2.205 s
    assert fr["torsional_hz"][0] == pytest.approx(1 / 2.2051, rel=1e-4)


def test_modes_cli_json(capsys):
    assert main(["--json", "--n", "3"]) == 0
    out = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(out["axial_hz"], FE_AXIAL, atol=5e-4)
    np.testing.assert_allclose(out["torsional_hz"], FE_TORSION[:3], atol=5e-4)
    assert main(["--exact", "--n", "4"]) == 0
    assert "exact" in capsys.readouterr().out
