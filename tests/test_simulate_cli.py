"""The simulation API and command line: arrays, units, early end, plot, errors."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest

from drill_env.simulate import SimulationResult, main, simulate

REQUIRED = ["t", "bit_rpm", "surface_rpm", "bit_velocity", "wob", "hook_load", "tob", "surface_torque", "depth_of_cut", "stuck"]


def test_cli_writes_npz_and_plot(tmp_path, capsys):
    out, png = tmp_path / "run.npz", tmp_path / "run.png"
    rc = main(["--wob", "15", "--rpm", "120", "--duration", "30", "--sample-dt", "0.02", "--out", str(out), "--plot", str(png), "--no-progress"])
    assert rc == 0
    with np.load(out) as z:
        for k in REQUIRED:
            assert k in z.files and z[k].shape == (1500,), k
        assert str(z["status"]) == "ok"
        np.testing.assert_allclose(np.diff(z["t"]), 0.02, atol=1e-9)
        assert z["surface_rpm"][5] == pytest.approx(120.0)
        assert z["wob"][0] == pytest.approx(15e3, rel=1e-3)
    assert png.stat().st_size > 20_000
    assert "status ok" in capsys.readouterr().out
    back = SimulationResult.load(out)
    assert back.meta["wob_kn"] == 15 and back.series["t"].size == 1500


def test_cli_drills_through_bouncing_and_reports_the_time_off_bottom(tmp_path, capsys):
    out = tmp_path / "c.npz"
    assert main(["--wob", "20", "--rpm", "60", "--duration", "200", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "status ok, end 200.00 s" in text
    frac = float(re.search(r"off bottom ([0-9.]+)% of the time \((\d+) lift-offs", text).group(1))
    lifts = int(re.search(r"\((\d+) lift-offs", text).group(1))
    assert frac > 0.1 and lifts > 10  # 20 kN / 60 rpm bounces (the paper's program stopped at 6 s)
    with np.load(out) as z:
        assert str(z["status"]) == "ok" and z["t"].size == 20000
        assert z["off_bottom"].mean() * 100 == pytest.approx(frac, abs=0.5)
        assert json.loads(str(z["summary"]))["liftoffs"] == lifts


def test_cli_on_bounce_stop_reports_bouncing_on_stderr_and_in_the_file(tmp_path, capsys):
    out = tmp_path / "b.npz"
    assert main(["--wob", "20", "--rpm", "120", "--duration", "60", "--on-bounce", "stop", "--out", str(out), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "bounced" in err
    with np.load(out) as z:
        assert str(z["status"]) == "bounced" and bool(z["bounced"])
        assert 5 < float(z["end_time"]) < 60 and z["t"].size > 500


def test_cli_rejects_bad_input(capsys):
    assert main(["--wob", "5", "--duration", "1", "--out", "/dev/null", "--no-progress"]) == 2
    assert "wob_kn" in capsys.readouterr().err
    assert main(["--dt", "0.01", "--duration", "1", "--out", "/dev/null", "--no-progress"]) == 2
    assert "numerics.dt" in capsys.readouterr().err


def test_api_validates_sampling_and_duration():
    with pytest.raises(ValueError, match="sample_dt"):
        simulate(duration=1, sample_dt=0.003)
    with pytest.raises(ValueError, match="duration"):
        simulate(duration=-1)


def test_lumped_model_from_cli(tmp_path):
    out = tmp_path / "l.npz"
    assert main(["--model", "lumped", "--wob", "15", "--rpm", "60", "--duration", "20", "--out", str(out), "--no-progress"]) == 0
    with np.load(out) as z:
        assert "lumped" in str(z["meta"])


@pytest.mark.parametrize("module", ["drill_env.simulate", "drill_env.modes"])
def test_help(module):
    r = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "usage" in r.stdout


def test_cli_reports_backward_rotation_and_keeps_the_torque_in_the_friction_band(tmp_path, capsys):
    # issue 12, item 4: a 10 rad perturbation used to say "status ok" with -9,359 N m held on the bit
    out = tmp_path / "back.npz"
    assert main(["--duration", "10", "--perturbation", "10", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    frac = float(re.search(r"turning backwards ([0-9.]+)%", text).group(1))
    lowest = float(re.search(r"lowest bit speed (-?[0-9.]+) rpm", text).group(1))
    assert frac > 1.0 and lowest < 0.0
    from drill_env.bit_rock import BitRockLaw
    from drill_env.config import default_config

    T_fs = BitRockLaw.from_config(default_config()).T_fs
    with np.load(out) as z:
        assert z["backward"].any()
        assert z["tob"].min() >= -T_fs * (1 + 1e-9)
        assert json.loads(str(z["summary"]))["min_tob"] >= -T_fs * (1 + 1e-9)


def test_cli_does_not_report_an_index_or_a_frequency_it_did_not_measure(tmp_path, capsys):
    """A 5 s run holds no 20 s window: the index is said to be unmeasured, not printed as 0.00x;
    a 1 s run holds no two periods of the first mode either."""
    for duration, freq_measured in (("5", True), ("1", False)):
        assert main(["--duration", duration, "--out", str(tmp_path / "r.npz"), "--no-progress"]) == 0
        line = capsys.readouterr().out.splitlines()[-1]
        assert line.startswith(f"last {float(duration):.1f} s: stick-slip index not measured (shorter than half a 20 s window)")
        assert ("dominant frequency not measured" in line) is not freq_measured
    assert main(["--duration", "60", "--out", str(tmp_path / "r.npz"), "--no-progress"]) == 0
    line = capsys.readouterr().out.splitlines()[-1]
    assert line.startswith("last 60.0 s: stick-slip index 0.") and "Hz" in line
