"""agents.benchmark: the suite's groups and seeds, the leaderboard, the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from agents import benchmark as B

ROOT = Path(__file__).resolve().parents[1]


def test_standard_suite_has_documented_groups_with_disjoint_seeds():
    groups = list(B.STANDARD.values())
    assert len(groups) >= 8
    names = [g.name for g in groups]
    for required in ("paper", "wells", "short", "long", "high_wob", "latency", "telemetry"):
        assert required in names
    assert any(g.tune_length_scale or g.tune_env_kwargs for g in groups)  # mistuned controllers
    doc = B.__doc__
    ranges = []
    for g in groups:
        assert g.description and f"``{g.name}``" in doc
        ranges.append((g.seed, g.seed + B.SEED_BLOCK))
    ranges.sort()
    for (_a0, a1), (b0, _b1) in zip(ranges, ranges[1:]):
        assert a1 <= b0
    for lo, hi in B.TRAINING_SEEDS.values():
        for g0, g1 in ranges:
            assert g1 <= lo or g0 >= hi
    assert min(r[0] for r in ranges) >= 20000


def test_mistuned_config_is_scaled():
    from drill_env.config import load_config

    base = load_config(B._repo_path(B.PAPER_YAML))
    for s in (0.7, 1.3):
        c = B.scaled_config(s)
        assert c.string.length == pytest.approx(s * base.string.length)


def _summ(ret, ssi):
    return {"return_scaled": ret, "stick_slip_index": ssi}


def test_leaderboard_ranking_hand_made():
    groups = {
        "g1": {"a": _summ(10.0, 0.5), "b": _summ(5.0, 0.1), "c": _summ(10.0, 0.2)},  # c beats a on the tie
        "g2": {"a": _summ(1.0, 0.5), "b": _summ(3.0, 0.1), "c": _summ(float("nan"), 0.2)},  # nan ranks last
    }
    assert B.group_ranks(groups["g1"]) == {"c": 1, "a": 2, "b": 3}
    assert B.group_ranks(groups["g2"]) == {"b": 1, "a": 2, "c": 3}
    board = B.leaderboard(groups)
    # mean ranks all 2.0 -> ties by the mean normalised return, then by name
    by = {r["policy"]: r for r in board}
    assert by["a"]["mean_rank"] == 2.0 and by["b"]["mean_rank"] == 2.0 and by["c"]["mean_rank"] == 2.0
    assert by["a"]["mean_normalised_return"] == pytest.approx(0.5)  # 1 in g1, 0 in g2
    assert by["b"]["mean_normalised_return"] == pytest.approx(0.5)  # 0 in g1, 1 in g2
    assert by["c"]["mean_normalised_return"] == pytest.approx(1.0)  # 1 in g1, none in g2
    assert [r["policy"] for r in board] == ["c", "a", "b"]
    assert [r["position"] for r in board] == [1, 2, 3]
    groups["g1"]["b"] = _summ(20.0, 0.9)
    assert B.leaderboard(groups)[0]["policy"] == "b"  # ranks 1 and 1
    text = B.format_leaderboard(board, ["g1", "g2"], markdown=True)
    assert text.splitlines()[0].startswith("| # | policy | mean rank | g1 | g2")


def test_cli_small_suite(tmp_path, capsys):
    out, png = tmp_path / "b.json", tmp_path / "b.png"
    rc = B.main(["--suite", "tiny", "--controllers", "constant,soft_torque", "--episodes", "1", "--json", str(out),
                 "--plot", str(png), "--markdown", "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Leaderboard" in text and "| # | policy | mean rank | paper | latency" in text
    doc = json.loads(out.read_text())
    assert set(doc) == {"groups", "leaderboard", "suite"}
    assert set(doc["groups"]) == {"paper", "latency"}
    for g, pols in doc["groups"].items():
        assert set(pols) == {"constant", "soft_torque"}
        for k in ("stick_slip_index", "stick_slip_index_ci95", "stuck_fraction", "off_bottom_fraction", "rop_m_per_h",
                  "mse_mpa", "return", "bounces", "episodes"):
            assert k in pols["constant"]
        assert "paired_vs_constant" in pols["soft_torque"]
        assert pols["constant"]["seed"] == doc["suite"]["groups"][g]["base_seed"]
    assert [r["policy"] for r in doc["leaderboard"]] and {r["policy"] for r in doc["leaderboard"]} == {"constant", "soft_torque"}
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"


def test_cli_small_suite_with_a_model(tmp_path, capsys):
    # a shipped model through the CLI on a paper group and a generated-wells group, paired with a
    # controller and checked against the simple rules (--rules)
    pytest.importorskip("stable_baselines3")
    model = ROOT / "models" / "ppo_ztorque" / "best_model.zip"
    out = tmp_path / "m.json"
    rc = B.main(["--groups", "paper,short", "--controllers", "z_torque", "--model", str(model), "--algo", "ppo", "--rules",
                 "--episodes", "1", "--json", str(out), "--no-progress"])
    assert rc == 0
    doc = json.loads(out.read_text())
    names = {r["policy"] for r in doc["leaderboard"]}
    agent = next(n for n in names if n.startswith("ppo:") and "[" not in n)
    assert names == {"z_torque", B.EDGE_RULE, agent, *(agent + sfx for sfx in B.RULE_SUFFIXES)}
    for g in ("paper", "short"):
        pol = doc["groups"][g]
        assert set(pol) == names and pol[agent]["episodes"] == 1
        assert np.isfinite(pol[agent]["return_scaled"]) and pol[agent]["seed"] == pol["z_torque"]["seed"] == B.STANDARD[g].seed
        # the rules run on the model's own env options (its drive and control interval)
        for sfx in B.RULE_SUFFIXES:
            assert pol[agent + sfx]["env_kwargs"]["drive"] == "z_torque" and pol[agent + sfx]["env_kwargs"]["control_dt"] == 0.1
        assert pol[B.EDGE_RULE]["gains"]["wob_offset_kn"] == -2.0
    assert agent in capsys.readouterr().out


def test_from_json_combines_runs_of_disjoint_groups(tmp_path, capsys):
    a, b, c = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    base = ["--controllers", "constant,soft_torque", "--episodes", "1", "--no-progress"]
    assert B.main(["--suite", "tiny", "--json", str(a), *base]) == 0
    assert B.main(["--groups", "mistuned_short", "--json", str(b), *base]) == 0
    capsys.readouterr()
    assert B.main(["--from-json", str(a), str(b), "--json", str(c), "--markdown", "--plot", str(tmp_path / "c.png")]) == 0
    assert "| # | policy | mean rank | paper | latency | mistuned_short |" in capsys.readouterr().out
    doc = json.loads(c.read_text())
    assert list(doc["groups"]) == ["paper", "latency", "mistuned_short"] and len(doc["leaderboard"]) == 2
    whole = B.leaderboard(doc["groups"])
    assert [r["policy"] for r in doc["leaderboard"]] == [r["policy"] for r in whole]
    with pytest.raises(SystemExit):
        B.main(["--from-json", str(a), str(a)])  # a policy twice
    assert "policy constant, soft_torque of group paper given twice" in capsys.readouterr().err
    # other policies on the same groups: merged per group
    e, f = tmp_path / "e.json", tmp_path / "f.json"
    assert B.main(["--suite", "tiny", "--controllers", "z_torque", "--episodes", "1", "--json", str(e), "--no-progress"]) == 0
    assert B.main(["--from-json", str(a), str(e), "--json", str(f)]) == 0
    assert set(json.loads(f.read_text())["groups"]["latency"]) == {"constant", "soft_torque", "z_torque"}
    d = tmp_path / "d.json"  # a policy missing from a group: no mean rank over unequal groups
    assert B.main(["--groups", "mistuned_long", "--controllers", "constant", "--episodes", "1", "--json", str(d), "--no-progress"]) == 0
    capsys.readouterr()
    with pytest.raises(SystemExit):
        B.main(["--from-json", str(a), str(d)])
    assert "mistuned_long lacks soft_torque" in capsys.readouterr().err


def test_goal_check_hand_made():
    def c(ret, ssi):
        return {**_summ(ret, ssi), "kind": "controller"}

    groups = {"g1": {"x": c(10.0, 0.30), "y": c(8.0, 0.10), "agent": {**_summ(10.0, 0.149), "kind": "model"}},
              "g2": {"x": c(10.0, 0.30), "agent": {**_summ(9.9, 0.0), "kind": "model"},
                     "rule": {**_summ(99.0, 0.0), "kind": "rule"}}}  # a rule is no classical controller
    rows = B.goal_check(groups, "agent")
    assert [(r["best_return_by"], r["best_index_by"]) for r in rows] == [("x", "y"), ("x", "x")]
    assert [(r["return_ok"], r["index_ok"]) for r in rows] == [(True, True), (False, True)]
    text = B.format_goal(rows, "agent", markdown=True)
    assert "met in 1 of 2 groups" in text and "| g2 | 10 | 10 (x) | 0.000 | 0.300 (x) | index only |" in text
    with pytest.raises(ValueError, match="not in group"):
        B.goal_check(groups, "nobody")


def test_fixed_action_policy():
    p = B.FixedAction([0.25, -1.0], "shift")
    a, st = p.predict(np.zeros(24), state="s")
    assert a.dtype == np.float32 and a.tolist() == [0.25, -1.0] and st == "s"
    a[0] = 9.0
    assert p.predict(np.zeros(24))[0].tolist() == [0.25, -1.0]  # a copy every time


def test_cli_groups_option_and_mistuned(tmp_path):
    out = tmp_path / "m.json"
    assert B.main(["--groups", "mistuned_short", "--controllers", "constant,z_torque", "--episodes", "1", "--json", str(out),
                   "--no-progress"]) == 0
    doc = json.loads(out.read_text())
    assert list(doc["groups"]) == ["mistuned_short"]
    assert doc["suite"]["groups"]["mistuned_short"]["tune_length_scale"] == 0.7
    assert doc["groups"]["mistuned_short"]["constant"]["seed"] == B.STANDARD["mistuned_short"].seed


@pytest.mark.parametrize("args, msg", [
    (["--groups", "nope"], "unknown group"),
    (["--controllers", "nope"], "unknown controller"),
    (["--episodes", "0"], "--episodes 0"),
    (["--seed-offset", "999", "--episodes", "2"], "--seed-offset"),
    (["--json", "/nonexistent_dir_x/out.json"], "--json"),
    (["--plot", "out.notaformat"], "--plot"),
    (["--suite", "nope"], "invalid choice"),
    (["--controllers", ""], "nothing to evaluate"),
])
def test_cli_bad_input(args, msg, capsys):
    with pytest.raises(SystemExit) as e:
        B.main(["--no-progress", "--episodes", "1", *args] if "--episodes" not in args else ["--no-progress", *args])
    assert e.value.code == 2
    assert msg in capsys.readouterr().err


def test_help(capsys):
    with pytest.raises(SystemExit) as e:
        B.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for g in B.STANDARD:
        assert g in out
