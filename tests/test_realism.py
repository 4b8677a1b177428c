"""Realism options of the env: set-point latency (``setpoint_latency``) and the downhole telemetry
rate (``telemetry_period``, sample-and-hold, on top of ``telemetry_delay``)."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

from drill_env import integrator as ig
from drill_env.config import ConfigError
from drill_env.envs import kernel as K

LUMPED = "DrillStringLumped-v0"
N_SURF = K.N_SURFACE


def _acts(seed, n):
    return np.random.default_rng(seed).uniform(-1, 1, (n, 2)).astype(np.float32)


def _run(env, seed, acts):
    """Observations (reset first), rewards, and per step the commanded and the applied set-points."""
    u = env.unwrapped
    o, info = env.reset(seed=seed)
    obs, rew = [o], []
    cmd = [(u._es[K.X_SP_OM], u._es[K.X_SP_W])]
    drv = [(u.system.scalars[ig.S_SP_OMEGA], u.system.scalars[ig.S_SP_HOOK])]
    for a in acts:
        o, r, te, tr, _ = env.step(a)
        assert not (te or tr)
        obs.append(o)
        rew.append(r)
        cmd.append((u._es[K.X_SP_OM], u._es[K.X_SP_W]))
        drv.append((u.system.scalars[ig.S_SP_OMEGA], u.system.scalars[ig.S_SP_HOOK]))
    return np.array(obs), np.array(rew), np.array(cmd), np.array(drv), info


# ------------------------------------------------------------------ set-point latency
@pytest.mark.parametrize("control_dt, latency", [(0.01, 0.05), (0.02, 0.3)])
def test_applied_setpoints_are_the_commanded_ones_latency_earlier(control_dt, latency):
    L = round(latency / control_dt)
    acts = _acts(1, 3 * L + 20)
    env = gym.make(LUMPED, control_dt=control_dt, setpoint_latency=latency)
    obs, _, cmd, drv, _ = _run(env, 3, acts)
    u = env.unwrapped
    weight = u.physics.weight
    nom_om, nom_w = u._es[K.X_NOM_OM], u._es[K.X_NOM_W]
    assert tuple(cmd[0]) == (nom_om, nom_w)
    for k in range(1, len(acts) + 1):
        j = k - L  # the interval whose command the rig follows at the end of interval k
        om, w = cmd[j] if j >= 0 else (nom_om, nom_w)
        assert drv[k][0] == om, k
        assert drv[k][1] == weight - w, k  # the hook load the kernel ramps to, the same operations
        assert u.physics.ep[K.E_LATENCY] == L
    # the commanded set-points (and the observed one) do not depend on the latency
    _, _, cmd0, drv0, _ = _run(gym.make(LUMPED, control_dt=control_dt), 3, acts)
    np.testing.assert_array_equal(cmd, cmd0)
    np.testing.assert_array_equal(drv0[:, 0], cmd0[:, 0])
    np.testing.assert_array_equal(obs[:, 4], (cmd0[:, 0] / 10.0).astype(np.float32))
    # the rig lags: its applied speed is the undelayed run's, shifted by L intervals
    np.testing.assert_array_equal(drv[L:, 0], drv0[: len(drv0) - L, 0])


def test_latency_buffer_primed_with_the_nominal_setpoints():
    acts = np.zeros((60, 2), np.float32)  # absolute mode: the nominal set-points throughout
    a = _run(gym.make(LUMPED), 4, acts)
    b = _run(gym.make(LUMPED, setpoint_latency=0.2), 4, acts)
    assert a[4] == b[4]  # the reset (scenario, warm-up) does not see the latency
    np.testing.assert_array_equal(a[0][0], b[0][0])  # first observation
    for x, y in zip(a[:4], b[:4]):  # the same trajectory: the buffer held the nominal set-points
        np.testing.assert_array_equal(x, y)
    env = gym.make(LUMPED, setpoint_latency=0.2)
    env.reset(seed=4)
    es = env.unwrapped._es
    assert es.size == K.X_SIZE + 2 * 20
    np.testing.assert_array_equal(es[K.X_SIZE::2], es[K.X_NOM_OM])
    np.testing.assert_array_equal(es[K.X_SIZE + 1::2], es[K.X_NOM_W])
    assert (es[K.X_DRV_OM], es[K.X_DRV_W]) == (es[K.X_NOM_OM], es[K.X_NOM_W])


def test_latency_differs_from_none_and_pickles_mid_episode():
    acts = _acts(2, 80)
    a = _run(gym.make(LUMPED), 5, acts)
    b = _run(gym.make(LUMPED, setpoint_latency=0.1), 5, acts)
    assert not np.array_equal(a[0][1:], b[0][1:])
    env = gym.make(LUMPED, setpoint_latency=0.1)
    env.reset(seed=5)
    for x in acts[:37]:
        env.step(x)
    clone = pickle.loads(pickle.dumps(env))
    for x in acts[37:]:
        o1, r1, *_ = env.step(x)
        o2, r2, *_ = clone.step(x)
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"setpoint_latency": 0.015}, r"setpoint_latency = 0\.015 s must be a whole multiple of control_dt = 0\.01 s"),
        ({"setpoint_latency": 0.1, "control_dt": 0.04}, "setpoint_latency = 0.1 s must be a whole multiple of control_dt = 0.04"),
        ({"setpoint_latency": -0.01}, r"setpoint_latency.*valid range: >= 0 and <= 5"),
        ({"setpoint_latency": 5.01}, r"setpoint_latency.*valid range: >= 0 and <= 5"),
        ({"setpoint_latency": float("nan")}, "setpoint_latency"),
        ({"telemetry_period": 0.005}, r"telemetry_period = 0\.005 s must be a whole multiple of control_dt"),
        ({"telemetry_period": -1.0}, r"telemetry_period.*valid range: >= 0 and <= 60"),
        ({"telemetry_period": 61.0}, r"telemetry_period.*valid range: >= 0 and <= 60"),
        ({"telemetry_delay": 0.015}, r"telemetry_delay = 0\.015 s must be a whole multiple of control_dt"),
    ],
)
def test_invalid_realism_options(kwargs, match):
    with pytest.raises(ConfigError, match=match):
        gym.make(LUMPED, **kwargs)


# ------------------------------------------------------------------ telemetry rate
@pytest.mark.parametrize("delay", [0.0, 0.03, 0.12])
def test_telemetry_period_samples_and_holds_the_delayed_downhole_entries(delay):
    acts = _acts(3, 60)
    m = 5
    a = _run(gym.make(LUMPED, telemetry_delay=delay), 6, acts)
    b = _run(gym.make(LUMPED, telemetry_delay=delay, telemetry_period=0.05), 6, acts)
    np.testing.assert_array_equal(a[1], b[1])  # rewards: the observation does not act on the physics
    np.testing.assert_array_equal(a[0][:, :N_SURF], b[0][:, :N_SURF])
    for t in range(len(acts) + 1):
        np.testing.assert_array_equal(b[0][t, N_SURF:], a[0][m * (t // m), N_SURF:])
    # the entries do change at the updates (they are not frozen)
    assert not np.array_equal(b[0][-1, N_SURF:], b[0][0, N_SURF:])
    # telemetry_period = control_dt (or 0) is every interval
    c = _run(gym.make(LUMPED, telemetry_delay=delay, telemetry_period=0.01), 6, acts)
    np.testing.assert_array_equal(a[0], c[0])


def test_telemetry_period_holds_the_noise_of_each_update():
    acts = _acts(4, 45)
    kw = {"obs_noise": 0.1, "telemetry_delay": 0.02}
    a = _run(gym.make(LUMPED, **kw), 7, acts)
    b = _run(gym.make(LUMPED, telemetry_period=0.1, **kw), 7, acts)
    # the same normals are drawn: surface entries and the downhole ones at the updates are the same
    np.testing.assert_array_equal(a[0][:, :N_SURF], b[0][:, :N_SURF])
    for t in range(len(acts) + 1):
        np.testing.assert_array_equal(b[0][t, N_SURF:], a[0][10 * (t // 10), N_SURF:])


def test_telemetry_period_with_surface_observations_only():
    acts = _acts(5, 30)
    a = _run(gym.make(LUMPED, downhole=False, obs_noise=0.1), 8, acts)
    b = _run(gym.make(LUMPED, downhole=False, obs_noise=0.1, telemetry_period=0.5), 8, acts)
    np.testing.assert_array_equal(a[0], b[0])


# ------------------------------------------------------------------ batched == single, defaults unchanged
REALISM = {"setpoint_latency": 0.05, "telemetry_period": 0.04, "telemetry_delay": 0.02, "obs_noise": 0.05}


@pytest.mark.parametrize("eid", ["DrillString-v0", LUMPED])
def test_batched_equals_single_with_latency_and_telemetry_rate(eid):
    n, T, limit = 2, 90, 35
    venv = gym.make_vec(eid, num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=limit, warmup_max=40.0, **REALISM)
    acts = np.random.default_rng(9).uniform(-1, 1, (T, n, 2)).astype(np.float32)
    obs, _ = venv.reset(seed=30)
    vo, vr, vd = [obs], [], []
    for t in range(T):
        o, r, te, tr, inf = venv.step(acts[t])
        vo.append(o), vr.append(r), vd.append(te | tr)
    for i in range(n):
        env = gym.make(eid, max_episode_steps=limit, warmup_max=40.0, **REALISM)
        o, _ = env.reset(seed=30 + i)
        np.testing.assert_array_equal(o, vo[0][i])
        for t in range(T):
            o, r, te, tr, _ = env.step(acts[t][i])
            assert r == vr[t][i] and (te or tr) == vd[t][i]
            if te or tr:
                o, _ = env.reset()
            np.testing.assert_array_equal(o, vo[t + 1][i])
    venv.close()


def test_explicit_defaults_are_the_defaults():
    acts = _acts(6, 50)
    kw = {"obs_noise": 0.05, "telemetry_delay": 0.03}
    a = _run(gym.make(LUMPED, **kw), 9, acts)
    b = _run(gym.make(LUMPED, setpoint_latency=0.0, telemetry_period=0.0, **kw), 9, acts)
    for x, y in zip(a[:4], b[:4]):
        np.testing.assert_array_equal(x, y)
    ep = gym.make(LUMPED).unwrapped.physics.ep
    assert ep[K.E_LATENCY] == 0 and ep[K.E_TELEMETRY_EVERY] == 1
