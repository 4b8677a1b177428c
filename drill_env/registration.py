"""Registration of the drillstring environments with Gymnasium (idempotent; run on ``import drill_env``).

* ``DrillString-v0``: finite-element string (58 + 58 elements, 2 ms steps).
* ``DrillStringLumped-v0``: the lumped two-degree-of-freedom RGD model (fast variant).
* ``DrillStringWells-v0``: the finite-element string on a well drawn by :mod:`drill_env.wells` every
  episode (or one pinned well), :class:`drill_env.envs.wells_env.DrillStringWellsEnv`.

All have ``max_episode_steps = 3000`` (30 s at the default 0.01 s control interval) and a native
batched ``vector_entry_point``: :class:`drill_env.vector_env.DrillStringVectorEnv` for the first
two, :class:`drill_env.vector_env.DrillStringWellsVectorEnv` (every sub-env on its own well) for
the wells env. Subprocess workers that have not imported ``drill_env`` can use
``gym.make("drill_env:DrillString-v0")``.
"""

from __future__ import annotations

import gymnasium as gym

__all__ = ["register_envs", "ENV_IDS", "WELLS_ENV_ID", "MAX_EPISODE_STEPS"]

MAX_EPISODE_STEPS = 3000
ENV_IDS = {"DrillString-v0": {"model": "fe"}, "DrillStringLumped-v0": {"model": "lumped"}}
WELLS_ENV_ID = "DrillStringWells-v0"


def register_envs() -> None:
    """Register the ids unless they are already in Gymnasium's registry."""
    for env_id, kwargs in ENV_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="drill_env.envs.drill_string:DrillStringEnv",
            vector_entry_point="drill_env.vector_env:DrillStringVectorEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs=dict(kwargs),
        )
    if WELLS_ENV_ID not in gym.registry:
        gym.register(
            id=WELLS_ENV_ID,
            entry_point="drill_env.envs.wells_env:DrillStringWellsEnv",
            vector_entry_point="drill_env.vector_env:DrillStringWellsVectorEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs={"model": "fe"},
        )


register_envs()
