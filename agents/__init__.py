"""Stick-slip agents with one interface: classical controllers (:mod:`agents.controllers`) and
trained Stable-Baselines3 models (:mod:`agents.sb3_policy`), compared by :mod:`agents.evaluate`.

    from agents import make_controller
    ctrl = make_controller("z_torque", env)          # tuned from env's drillstring and options
    action, _ = ctrl.predict(obs, episode_start=...)  # like an SB3 policy
"""

from .base import DOWNHOLE, SURFACE, Controller, ObservationSetError, Tuning
from .controllers import CONTROLLERS, make_controller

__all__ = ["CONTROLLERS", "Controller", "DOWNHOLE", "ObservationSetError", "SURFACE", "Tuning", "make_controller"]
