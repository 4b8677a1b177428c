"""Training and evaluation vector envs: the native batched adapter or SB3's ``DummyVecEnv`` /
``SubprocVecEnv``, wrapped in ``VecMonitor`` and ``VecNormalize``."""

from __future__ import annotations

from functools import partial
from typing import Any

import gymnasium as gym
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecEnvWrapper, VecFrameStack, VecMonitor, VecNormalize

__all__ = ["ReseedOnReset", "build_envs", "make_vec_env", "stack_frames"]


def _make_single(env_id: str, env_kwargs: dict[str, Any]) -> gym.Env:
    import drill_env  # noqa: F401  (registration in subprocess workers)

    return gym.make(env_id, **env_kwargs)


def make_vec_env(kind: str, env_id: str, n_envs: int, seed: int, env_kwargs: dict[str, Any], num_threads: int = 1) -> VecEnv:
    """Training / evaluation VecEnv (``batched`` native adapter on ``num_threads`` numba threads, or SB3
    ``dummy`` / ``subproc``), seeded."""
    if kind == "batched":
        from drill_env.sb3 import make_sb3_vec_env

        return make_sb3_vec_env(env_id, num_envs=n_envs, seed=seed, num_threads=num_threads, **env_kwargs)
    fns = [partial(_make_single, env_id, dict(env_kwargs)) for _ in range(n_envs)]
    venv = DummyVecEnv(fns) if kind == "dummy" else SubprocVecEnv(fns)
    venv.seed(seed)
    return venv


class ReseedOnReset(VecEnvWrapper):
    """Re-seed at every ``reset()``: each evaluation replays the same held-out scenarios."""

    def __init__(self, venv: VecEnv, seed: int) -> None:
        super().__init__(venv)
        self._eval_seed = seed

    def reset(self) -> Any:
        self.venv.seed(self._eval_seed)
        return self.venv.reset()

    def step_wait(self) -> Any:
        return self.venv.step_wait()


def stack_frames(cfg: dict[str, Any], venv: VecEnv) -> VecEnv:
    """``VecFrameStack`` of the configured ``frame_stack`` over ``venv`` (rl-zoo3's order: over the
    normalisation, so each frame is normalised with the statistics of one observation); else ``venv``."""
    k = cfg.get("frame_stack")
    return VecFrameStack(venv, k) if k else venv


def _mixture_parts(cfg: dict[str, Any], n_total: int, main_kwargs: dict[str, Any]) -> list[tuple[str, int, dict[str, Any]]]:
    """(env id, rows, options) of each part of the batch: the main id first, then ``env_mix``'s ids,
    with ``n_total`` rows shared in the configured proportions (each part at least one row)."""
    mix = cfg.get("env_mix") or {}
    if not mix:
        return [(cfg["env_id"], n_total, main_kwargs)]
    rows = {k: max(1, round(n_total * p["n_envs"] / cfg["n_envs"])) for k, p in mix.items()}  # the configured rows at n_envs
    n_main = max(1, n_total - sum(rows.values()))
    return [(cfg["env_id"], n_main, main_kwargs)] + [(k, rows[k], mix[k]["env_kwargs"]) for k in mix]


def _make_batch(cfg: dict[str, Any], n_total: int, seed: int, main_kwargs: dict[str, Any], num_threads: int = 1) -> VecEnv:
    """The batch of the main env id, or with ``env_mix`` a ``ConcatVecEnv`` of its parts (row ``i`` seeded ``seed + i``)."""
    parts = _mixture_parts(cfg, n_total, main_kwargs)
    if len(parts) == 1:
        return make_vec_env(cfg["vec_env"], cfg["env_id"], n_total, seed, main_kwargs, num_threads)
    from drill_env.sb3 import ConcatVecEnv

    built, start = [], 0
    for env_id, n, kw in parts:
        built.append(make_vec_env(cfg["vec_env"], env_id, n, seed + start, kw, num_threads))
        start += n
    return ConcatVecEnv(built)


def build_envs(cfg: dict[str, Any], seed: int, eval_env: bool = True) -> tuple[VecEnv, VecEnv | None]:
    """(training env, evaluation env or None), both VecMonitor + VecNormalize when configured, then
    VecFrameStack when ``frame_stack`` is set. With ``env_mix`` each is a ``ConcatVecEnv`` of the main
    id's rows and the other ids' (the evaluation batch in the same proportions; ``eval.env_kwargs``
    apply to the main id's rows)."""
    kw = cfg["env_kwargs"]
    venv: VecEnv = VecMonitor(_make_batch(cfg, cfg["n_envs"], seed, kw, cfg["numba_threads"]))
    norm = cfg["normalize"]
    if norm:
        venv = VecNormalize(venv, training=True, **norm)
    ev: VecEnv | None = None
    if eval_env and cfg["eval"]["freq"] > 0:
        n_eval = max(1, min(cfg["eval"]["episodes"], 16))
        eval_kw = {**kw, **(cfg["eval"].get("env_kwargs") or {})}
        base = _make_batch(cfg, n_eval, cfg["eval"]["seed"], eval_kw)
        ev = VecMonitor(ReseedOnReset(base, cfg["eval"]["seed"]))
        if norm:
            ev = VecNormalize(ev, training=False, norm_obs=norm.get("norm_obs", True), norm_reward=False,
                              clip_obs=norm.get("clip_obs", 10.0), epsilon=norm.get("epsilon", 1e-8))
        ev = stack_frames(cfg, ev)
    return stack_frames(cfg, venv), ev
