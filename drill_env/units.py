"""Rotary-speed units, in one place: rev/min ↔ rad/s.

``RPM`` is the factor ``2π/60`` (rad/s per rev/min), a plain module-level float so numba kernels
can read it as a compile-time constant (``omega = rpm * RPM``, ``rpm = omega / RPM``): the
environment kernel, the environment's set-point limits and the controllers' tuning use it.

:func:`rpm_to_rad` and :func:`rad_to_rpm` evaluate ``rpm · 2π / 60`` and ``ω · 60 / 2π`` in that
order, as the simulation API always has; they equal ``rpm * RPM`` and ``omega / RPM`` to within
one rounding. Both orders are kept because the reference trajectories of the simulation and of the
environment (``tests/test_bounce.py``) depend on the last bit.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

__all__ = ["RPM", "rpm_to_rad", "rad_to_rpm"]

#: rad/s per rev/min
RPM: float = 2.0 * math.pi / 60.0

_X = TypeVar("_X", float, np.ndarray)


def rpm_to_rad(rpm: _X) -> _X:
    """Rotary speed in rad/s from rev/min (scalars or arrays)."""
    return rpm * 2.0 * math.pi / 60.0


def rad_to_rpm(omega: _X) -> _X:
    """Rotary speed in rev/min from rad/s (scalars or arrays)."""
    return omega * 60.0 / (2.0 * math.pi)
