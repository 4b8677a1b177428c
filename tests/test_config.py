"""Configuration: derived constants of docs/MODEL.md section 4, YAML round trip, clear errors."""

import math
from pathlib import Path

import pytest

from drill_env.config import ConfigError, load_config, make_config
from drill_env.fem import derived_constants, time_step
from drill_env.system import DrillSystem

ROOT = Path(__file__).resolve().parents[1]

# docs/MODEL.md section 4, "Derived (computed independently from the table)"
EXPECTED = {
    "A_p": (3.507e-3, 4),
    "A_b": (1.567e-2, 4),
    "J_p": (1.218e-5, 4),
    "J_b": (5.191e-5, 4),
    "C_p": (938.0, 3),
    "I_b": (83.05, 4),
    "I_p": (97.5, 3),
    "M_b": (25075.0, 5),
    "M_p": (28054.0, 5),
    "C_b": (19985.0, 5),
    "t_star": (2.205, 4),  # the paper prints 2.20: 2π√(346.6/2814.3) = 2.2051, truncated there
    "psi": (13.7, 3),
    "psi_u": (1.49, 3),
    "psi_phi": (0.28, 2),
    "W_fs": (7780.0, 3),
    "beta": (0.36, 2),
    "d_star": (2.68e-3, 3),
    "W_star": (10.4e3, 3),
    "lambda": (0.746, 3),
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_derived_constants_match_model_md(paper, name):
    value, digits = EXPECTED[name]
    got = derived_constants(paper)[name]
    # docs/MODEL.md quotes `digits` significant figures: agree to half a unit in the last one
    tol = 0.5 * 10 ** (math.floor(math.log10(abs(value))) - digits + 1)
    assert abs(got - value) <= tol * 1.0001, f"{name}: {got} vs docs/MODEL.md {value}"


def test_paper_yaml_is_the_default(paper):
    assert load_config(ROOT / "configs" / "paper.yaml") == paper


def test_yaml_round_trip_and_overrides(paper, tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text(paper.to_yaml())
    assert load_config(p) == paper
    c = load_config(p, **{"numerics.dt": 1e-3, "rock": {"epsilon": 50e6}})
    assert c.numerics.dt == 1e-3 and c.rock.epsilon == 50e6 and c.bit == paper.bit
    c2 = paper.replace(**{"string.sections.1.length": 150.0})
    assert c2.string.sections[1].length == 150.0 and c2.string.length == 1150.0
    with pytest.raises(Exception):
        c.numerics.dt = 5e-3  # frozen


BAD = [
    ({"string.sections.0.length": -10.0}, "string.sections.0.length", "greater than 0"),
    ({"string.sections.1.r_inner": 0.08}, "r_inner", "r_inner < r_outer"),
    ({"string.sections.0.elements": 0}, "string.sections.0.elements", ">= 1"),
    ({"bit.blades": 0}, "bit.blades", ">= 1"),
    ({"operation.wob_kn": 7.0}, "operation.wob_kn", "wob_kn > 7.776"),
    ({"material.E": 0.0}, "material.E", "> 0"),
    ({"rock.mu": -0.1}, "rock.mu", ">= 0"),
    ({"operation.mud_density": 9000.0}, "mud_density", "mud_density < 8000"),
    ({"operation.wob_kn": 600.0}, "operation.wob_kn", "wob_kn <"),
    ({"top.mode": "hydraulic"}, "top.mode", "imposed"),
]


@pytest.mark.parametrize("override,field,valid", BAD, ids=[b[1] + "=" + str(list(b[0].values())[0]) for b in BAD])
def test_invalid_values_name_field_value_and_range(paper, override, field, valid):
    with pytest.raises(ConfigError) as ei:
        paper.replace(**override)
    msg = str(ei.value)
    assert field in msg, msg
    assert valid in msg, msg
    value = list(override.values())[0]
    assert str(value) in msg or f"{value:g}" in msg, msg


def test_an_unstable_step_names_field_value_and_range_where_the_mesh_is_built(paper):
    # validation accepts the step (it builds no model); the system, which builds the mesh, refuses it
    cfg = paper.replace(**{"numerics.dt": 4e-3})
    for build in (lambda: DrillSystem(cfg), lambda: time_step(cfg), lambda: DrillSystem(paper, dt=4e-3)):
        with pytest.raises(ConfigError) as ei:
            build()
        msg = str(ei.value)
        assert "numerics.dt" in msg and "dt <= 0.00335" in msg and "0.004" in msg, msg


def test_unknown_keys_are_rejected(paper, tmp_path):
    with pytest.raises(ConfigError, match="unknown configuration"):
        paper.replace(**{"rock.hardness": 3.0})
    with pytest.raises(ConfigError, match="unknown configuration key 'bitt'"):
        make_config({"bitt": {"radius": 0.1}})
    p = tmp_path / "bad.yaml"
    p.write_text("bit:\n  radius: -1\n")
    with pytest.raises(ConfigError, match=r"bad.yaml.*bit.radius"):
        load_config(p)
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.yaml")
