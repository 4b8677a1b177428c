"""Gymnasium environments of drill-env (``DrillString-v0``, ``DrillStringLumped-v0``, ``DrillStringWells-v0``)."""

from .config import EnvConfig, default_env_config, make_env_config
from .drill_string import DrillStringEnv
from .wells_env import DrillStringWellsEnv

__all__ = ["DrillStringEnv", "DrillStringWellsEnv", "EnvConfig", "default_env_config", "make_env_config"]
