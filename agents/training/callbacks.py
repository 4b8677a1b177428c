"""Callbacks of a training run (module level, so they can be reused, tested and pickled by reference).

* :class:`PrunedCheckpointCallback`: ``CheckpointCallback`` that keeps only the latest replay buffer
  and can save on demand (Ctrl-C, ``kill``).
* :class:`ResumableEvalCallback`: ``EvalCallback`` that also evaluates the initial policy and, on
  ``--resume``, continues the curve of ``evaluations.npz``.
* :class:`SaveVecNormalizeOnBest`: the statistics beside ``best_model.zip``.
* :class:`EpisodeMetricsCallback`: per-interval drilling metrics to TensorBoard (``drill/...``).
* :class:`TimeLimitCallback`: stops learning after a wall-clock budget, as a finished run.
"""

from __future__ import annotations

import math

import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback, EvalCallback
from stable_baselines3.common.vec_env import VecEnv

from .checkpoints import save_checkpoint
from .config import CHECKPOINT_PREFIX

__all__ = ["EpisodeMetricsCallback", "PrunedCheckpointCallback", "ResumableEvalCallback", "SaveVecNormalizeOnBest",
           "TimeLimitCallback", "make_callbacks"]


class PrunedCheckpointCallback(CheckpointCallback):
    """CheckpointCallback that keeps only the latest replay buffer (it is large) and can save on demand."""

    def _on_step(self) -> bool:
        if self.n_calls % self.save_freq == 0:
            self.save_now()
        return True

    def save_now(self) -> None:
        self.num_timesteps = self.model.num_timesteps
        save_checkpoint(self.model, Path(self.save_path), self.num_timesteps, self.save_replay_buffer)


class SaveVecNormalizeOnBest(BaseCallback):
    """Saves the VecNormalize statistics to ``path`` (``callback_on_new_best`` of the EvalCallback)."""

    def __init__(self, path: str | Path, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.path = Path(path)

    def _on_step(self) -> bool:
        vn = self.model.get_vec_normalize_env()
        if vn is not None:
            vn.save(str(self.path))
        return True


class ResumableEvalCallback(EvalCallback):
    """EvalCallback that also evaluates before training (step 0) and, with ``resumed=True``, continues
    the evaluations (and the best mean reward) saved in ``<log_path>/evaluations.npz``."""

    def __init__(self, *args: Any, resumed: bool = False, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.resumed = resumed

    def _on_training_start(self) -> None:
        f = Path(f"{self.log_path}.npz") if self.log_path else None
        if self.resumed and f is not None and f.is_file():
            d = np.load(f)
            self.evaluations_timesteps = [int(t) for t in d["timesteps"]]
            self.evaluations_results = [list(r) for r in d["results"]]
            self.evaluations_length = [list(r) for r in d["ep_lengths"]]
            if len(self.evaluations_results):
                self.best_mean_reward = float(max(np.mean(r) for r in self.evaluations_results))
        elif self.model.num_timesteps == 0:
            self._on_step()  # n_calls == 0: evaluates the initial policy


class EpisodeMetricsCallback(BaseCallback):
    """Mean per-interval drilling metrics of each rollout, to TensorBoard (``drill/...``).

    PPO: written at every rollout end; off-policy algorithms (a "rollout" is one step): once at
    least ``min_steps`` env steps have been collected. Each metric is averaged over the intervals
    where it is finite (the interval index is infinite while the bit is stuck through a whole
    interval: that time shows in ``stuck_fraction``), and the time off bottom is logged too.
    """

    KEYS = ("interval_stick_slip_index", "stuck_fraction", "off_bottom_fraction", "rop_m_per_h", "bit_rpm_mean")

    def __init__(self, min_steps: int = 0, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.min_steps = min_steps
        self._reset()

    def _reset(self) -> None:
        self._sums = dict.fromkeys(self.KEYS, 0.0)
        self._counts = dict.fromkeys(self.KEYS, 0)
        self._n = 0

    def _on_training_start(self) -> None:
        self._reset()

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", ()):
            for k in self.KEYS:
                v = info.get(k)
                if v is not None and math.isfinite(v):
                    self._sums[k] += v
                    self._counts[k] += 1
            self._n += 1
        return True

    def _on_rollout_end(self) -> None:
        if self._n >= self.min_steps:
            self._flush()

    def _flush(self) -> None:
        if self._n:
            for k in self.KEYS:
                if self._counts[k]:
                    self.logger.record(f"drill/{k}", self._sums[k] / self._counts[k])
        self._reset()


class TimeLimitCallback(BaseCallback):
    """Stops training (as finished: the final model is saved) after ``minutes`` of learning; ``reached``
    tells whether it did."""

    def __init__(self, minutes: float, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.minutes = minutes
        self.reached = False
        self._t_end = float("inf")

    def _on_training_start(self) -> None:
        self._t_end = time.perf_counter() + 60.0 * self.minutes

    def _on_step(self) -> bool:
        if time.perf_counter() < self._t_end:
            return True
        print(f"\ntime limit of {self.minutes:g} min reached at {self.model.num_timesteps:,} steps", flush=True)
        self.reached = True
        return False


def make_callbacks(cfg: dict[str, Any], run_dir: Path, eval_env: VecEnv | None, progress_bar: bool,
                   resumed: bool) -> tuple[CallbackList, PrunedCheckpointCallback, TimeLimitCallback | None]:
    """The callbacks of a run: (all of them, the checkpoint callback, the time-limit callback or None)."""
    n_envs = cfg["n_envs"]
    sac = cfg["algo"] == "sac"
    ckpt = PrunedCheckpointCallback(save_freq=max(1, cfg["checkpoint_freq"] // n_envs), save_path=str(run_dir / "checkpoints"),
                                    name_prefix=CHECKPOINT_PREFIX, save_replay_buffer=sac, save_vecnormalize=True)
    cbs: list[BaseCallback] = [ckpt, EpisodeMetricsCallback(min_steps=20_000 if sac else 0)]
    time_limit = TimeLimitCallback(cfg["time_limit_min"]) if cfg.get("time_limit_min") else None
    if time_limit is not None:
        cbs.append(time_limit)
    if eval_env is not None:
        cbs.append(ResumableEvalCallback(eval_env, n_eval_episodes=cfg["eval"]["episodes"],
                                         eval_freq=max(1, cfg["eval"]["freq"] // n_envs), log_path=str(run_dir),
                                         best_model_save_path=str(run_dir), deterministic=True, verbose=1,
                                         callback_on_new_best=SaveVecNormalizeOnBest(run_dir / "best_model_vecnormalize.pkl"),
                                         resumed=resumed))
    if progress_bar:
        try:
            from stable_baselines3.common.callbacks import ProgressBarCallback

            cbs.append(ProgressBarCallback())
        except ImportError as exc:  # tqdm / rich missing
            print(f"train.py: no progress bar ({exc})", file=sys.stderr)
    return CallbackList(cbs), ckpt, time_limit
