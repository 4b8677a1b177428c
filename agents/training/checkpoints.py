"""Checkpoints of a run: model + VecNormalize statistics (+ the SAC replay buffer), paired by step count."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from .config import CHECKPOINT_PREFIX

__all__ = ["checkpoint_paths", "latest_checkpoint", "save_checkpoint"]


def checkpoint_paths(ckpt_dir: Path, steps: int) -> dict[str, Path]:
    """The files of the checkpoint at ``steps``: ``model``, ``vecnormalize`` and ``replay_buffer``."""
    return {
        "model": ckpt_dir / f"{CHECKPOINT_PREFIX}_{steps}_steps.zip",
        "vecnormalize": ckpt_dir / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps}_steps.pkl",
        "replay_buffer": ckpt_dir / f"{CHECKPOINT_PREFIX}_replay_buffer_{steps}_steps.pkl",
    }


def save_checkpoint(model: Any, ckpt_dir: Path, steps: int, replay_buffer: bool) -> None:
    """Model + VecNormalize statistics (+ replay buffer, older ones deleted), written atomically enough:
    the model zip last, so a checkpoint is complete when its zip exists."""
    ckpt_dir.mkdir(parents=True, exist_ok=True)
    p = checkpoint_paths(ckpt_dir, steps)
    vn = model.get_vec_normalize_env()
    if vn is not None:
        vn.save(str(p["vecnormalize"]))
    if replay_buffer and getattr(model, "replay_buffer", None) is not None:
        tmp = ckpt_dir / f".{CHECKPOINT_PREFIX}_replay_buffer_{steps}_steps.partial.pkl"
        model.save_replay_buffer(str(tmp))
        tmp.rename(p["replay_buffer"])
        for old in ckpt_dir.glob(f"{CHECKPOINT_PREFIX}_replay_buffer_*_steps.pkl"):
            if old != p["replay_buffer"]:
                old.unlink(missing_ok=True)
    tmpz = ckpt_dir / f".{CHECKPOINT_PREFIX}_{steps}_steps.partial.zip"
    model.save(str(tmpz))
    tmpz.rename(p["model"])


def latest_checkpoint(ckpt_dir: Path) -> int | None:
    """Largest step count with a complete checkpoint (model zip present)."""
    best = None
    for f in ckpt_dir.glob(f"{CHECKPOINT_PREFIX}_*_steps.zip"):
        m = re.fullmatch(rf"{CHECKPOINT_PREFIX}_(\d+)_steps\.zip", f.name)
        if m and (best is None or int(m.group(1)) > best):
            best = int(m.group(1))
    return best
