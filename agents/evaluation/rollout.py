"""One deterministic episode of a policy on an env, as the per-interval series the metrics read.

:func:`rollout` is the one loop that runs a policy: the evaluations (``agents.evaluate``,
``agents.benchmark``, training's final evaluation) and the controller runs of the stability maps
(``agents.sweep``) all call it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from drill_env.envs.core import REALISM_KEYS

__all__ = ["IntervalSeries", "rollout", "make_env"]


@dataclasses.dataclass
class IntervalSeries:
    """An episode, one value per control interval (from ``info``): the interval-mean bit speed
    [rpm], the fractions of the interval stuck, off bottom and turning backwards, ROP [m/h], MSE
    [MPa], the reward, the commanded rig speed [rpm] and surface weight-on-bit [kN]; and the episode's
    seed, control interval [s], scenario (``info["scenario"]`` at reset), warm-up status, realism knobs and whether
    the bit left the rock at least once (``bounced``) or the episode terminated (``terminated``)."""

    seed: int
    control_dt: float
    bit_rpm: np.ndarray
    stuck: np.ndarray
    off_bottom: np.ndarray
    backward: np.ndarray
    rop: np.ndarray
    mse: np.ndarray
    rewards: np.ndarray
    setpoint_rpm: np.ndarray
    surface_wob_kn: np.ndarray
    bounced: bool
    terminated: bool
    scenario: dict = dataclasses.field(default_factory=dict)
    warmup_status: str = ""
    #: the episode's set-point latency [s], telemetry delay [s] and sensor noise σ (reset ``info``;
    #: drawn per episode when the env has their ranges)
    realism: dict = dataclasses.field(default_factory=dict)

    @property
    def t(self) -> np.ndarray:
        """Interval mid-points [s]."""
        return self.control_dt * (np.arange(self.bit_rpm.size) + 0.5)

    def __len__(self) -> int:
        return int(self.bit_rpm.size)


#: ``info`` key of each per-interval series
_KEYS = {"bit_rpm": "bit_rpm_mean", "stuck": "stuck_fraction", "off_bottom": "off_bottom_fraction", "backward": "backward_fraction",
         "rop": "rop_m_per_h", "mse": "mse_mpa", "setpoint_rpm": "rig_rpm_setpoint", "surface_wob_kn": "surface_wob_kn"}


def make_env(env_id: str, env_kwargs: Mapping[str, Any]):
    """``gym.make(env_id, **env_kwargs)`` with the ids registered; a Gymnasium error becomes a ``ValueError``."""
    import gymnasium as gym

    import drill_env  # noqa: F401  (registers the ids)

    try:
        return gym.make(env_id, **dict(env_kwargs))
    except gym.error.Error as exc:
        raise ValueError(f"--env-id {env_id!r}: {exc}") from None


def _action(action: Any) -> np.ndarray:
    a = np.asarray(action, dtype=np.float32)
    if a.shape != (2,):
        if a.size != 2:
            raise ValueError(f"policy returned an action of shape {a.shape}; expected (2,) (or (1, 2))")
        a = a.reshape(2)
    return a


def rollout(env: Any, policy: Any, seed: int, options: Mapping[str, Any] | None = None) -> IntervalSeries:
    """One deterministic episode of ``policy`` (``predict``, ``reset``) from ``env.reset(seed=seed,
    options=options)`` until it terminates or is truncated."""
    obs, info = env.reset(seed=seed, options=dict(options) if options else None)
    policy.reset()
    cdt = float(env.unwrapped.config.control_dt)
    cols: dict[str, list[float]] = {k: [] for k in _KEYS}
    rewards: list[float] = []
    state = None
    start = np.ones(1, bool)
    bounced = terminated = False
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, bool)
        obs, r, term, trunc, inf = env.step(_action(action))
        for k, key in _KEYS.items():
            cols[k].append(float(inf[key]))
        rewards.append(float(r))
        bounced = bounced or bool(inf["bounced"])
        terminated = terminated or bool(term)
        if term or trunc:
            break
    arrays = {k: np.asarray(v, float) for k, v in cols.items()}
    return IntervalSeries(int(seed), cdt, rewards=np.asarray(rewards, float), bounced=bounced, terminated=terminated,
                          scenario=dict(info.get("scenario", {})), warmup_status=str(info.get("warmup_status", "")),
                          realism={k: float(info[k]) for k in REALISM_KEYS if k in info}, **arrays)
