"""Controllers in stability maps: drill_env.sweep --controller NAME runs agents' controllers."""

import json

from drill_env.sweep import available_controllers, main


def test_agents_controllers_are_registered(sweep_entry_points):
    regs = available_controllers()
    for name in ("top_drive", "z_torque", "soft_torque", "soft_speed", "z_torque_drive"):
        assert name in regs, name
    assert regs["z_torque"].describe() == "agents controller 'z_torque' on the stiff top drive"


def test_pyproject_declares_every_runner_of_agents_sweep(sweep_entry_points):
    import agents.sweep as runners

    # sweep_entry_points reads the [project.entry-points."drill_env.sweep_controllers"] table with tomllib
    assert sweep_entry_points == {n: f"agents.sweep:run_{n}" for n in runners._names()}
    assert set(sweep_entry_points) == set(runners.SWEEP_CONTROLLERS)
    for name, target in sweep_entry_points.items():
        fn = getattr(runners, target.partition(":")[2])
        assert callable(fn) and fn.__doc__.startswith(runners.SWEEP_CONTROLLERS[name][1]), name


def test_z_torque_map_cell_beats_constant_set_points(tmp_path, sweep_entry_points):
    out = {}
    for ctrl in ("top_drive", "z_torque"):
        p = tmp_path / f"{ctrl}.json"
        rc = main(["--wob", "14.5", "--rpm", "60", "--duration", "150", "--controller", ctrl, "--workers", "1", "--out", str(p), "--no-progress"])
        assert rc == 0
        cells = json.loads(p.read_text())["cells"]
        assert len(cells) == 1 and cells[0]["status"] in ("ok", "bounced")
        out[ctrl] = cells[0]
    # the stiff top drive sticks at 14.5 kN / 60 rpm from a 0.01 rad perturbation (first stick at 67 s)
    assert out["top_drive"]["stuck_fraction"] > 0
    assert out["z_torque"]["stick_slip_index"] < 0.5 * out["top_drive"]["stick_slip_index"]
