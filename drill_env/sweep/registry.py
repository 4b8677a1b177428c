"""Which function runs a cell under ``--controller NAME``.

A controller is a *cell runner*: a function called in the worker as ``fn(cfg, *, duration,
perturbation, sample_dt, options) -> result`` with the cell's validated :class:`DrillConfig`;
``result`` has ``status`` (``"ok"``/``"bounced"``), ``end_time`` [s] and ``metrics(t_from) ->
dict`` like :class:`drill_env.simulate.SimulationResult`.

Where names come from, the first that has it winning:

1. :func:`register_controller` (at run time, from Python; the built-ins ``none`` and ``constant``
   are registered this way);
2. the entry points of the group :data:`ENTRY_POINT_GROUP` that installed packages declare in
   their ``pyproject.toml``::

       [project.entry-points."drill_env.sweep_controllers"]
       z_torque = "agents.sweep:run_z_torque"

   read from the installed metadata (nothing is imported until a cell runs; after editing the
   list, reinstall the package so that its metadata has it).

A runner is named by import path (``"module:function"``), resolved in each worker, so it works in
spawned processes and on Ray; a function object is accepted too (a module-level function for the
process pool, which pickles functions by reference; Ray also ships closures).
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.metadata
from collections.abc import Callable

from .grid import SweepError

__all__ = [
    "ENTRY_POINT_GROUP", "ControllerSpec", "Runner", "register_controller", "unregister_controller",
    "available_controllers", "get_controller", "resolve_runner", "target_name",
]

#: the entry-point group through which installed packages provide ``--controller`` names
ENTRY_POINT_GROUP = "drill_env.sweep_controllers"

Runner = Callable[..., object]


@dataclasses.dataclass(frozen=True)
class ControllerSpec:
    """A named way of running one cell: ``target`` is ``"module:function"`` or the function."""

    name: str
    target: str | Runner
    description: str = ""
    source: str = "registered"  # "registered" or "entry point (DISTRIBUTION)"

    def describe(self) -> str:
        """The description, else the first line of the runner's docstring (imports the runner)."""
        if self.description:
            return self.description
        try:
            fn = resolve_runner(self.target)
        except Exception as exc:  # a broken plug-in must not break a listing
            return f"(cannot load {target_name(self.target)}: {type(exc).__name__}: {exc})"
        doc = (getattr(fn, "__doc__", None) or "").strip()
        return doc.splitlines()[0].rstrip(".") if doc else ""


_REGISTRY: dict[str, ControllerSpec] = {}
# names of controllers that a plug-in provides (agents/ and the usual families): asked for and not
# installed, the error explains how a controller plugs in instead of reporting a typo
_PLANNED = ("soft_torque", "soft_speed", "z_torque", "ztorque", "pi", "pid", "torsional_absorber", "rl", "ppo", "sac", "td3")


def target_name(target: str | Runner) -> str:
    """``"module:function"`` for a target given either way (what the settings record)."""
    if isinstance(target, str):
        return target
    return f"{getattr(target, '__module__', '?')}:{getattr(target, '__qualname__', repr(target))}"


def register_controller(name: str, target: str | Runner, description: str = "") -> None:
    """Make ``--controller name`` (and ``sweep(controller=name)``) run cells with ``target``.

    ``target``: ``"module:function"`` (resolved in each worker) or the runner function itself (see
    the module docstring for its signature). A name registered here wins over an entry point of
    the same name. Packages that are installed should rather declare an entry point in the group
    :data:`ENTRY_POINT_GROUP`, which needs no code to run before the sweep.
    """
    if isinstance(target, str):
        if ":" not in target:
            raise ValueError(f"controller target {target!r} must be 'module:function'")
    elif not callable(target):
        raise TypeError(f"controller target must be 'module:function' or a function, got {type(target).__name__}")
    _REGISTRY[name] = ControllerSpec(name, target, description)


def unregister_controller(name: str) -> None:
    """Forget a name given to :func:`register_controller` (entry points are not affected)."""
    _REGISTRY.pop(name, None)


register_controller("none", "drill_env.sweep:run_constant", "no controller: constant rig speed and hook load (plain simulate)")
register_controller("constant", "drill_env.sweep:run_constant", "constant set-points (same as none)")


def _entry_points() -> dict[str, ControllerSpec]:
    """The controllers the installed packages declare (metadata only: nothing is imported)."""
    found: dict[str, ControllerSpec] = {}
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        if ep.name in found:
            continue  # the first distribution on the path wins, as for imports
        dist = getattr(getattr(ep, "dist", None), "name", None)
        found[ep.name] = ControllerSpec(ep.name, ep.value, "", f"entry point ({dist})" if dist else "entry point")
    return found


def available_controllers(discover: bool = True) -> dict[str, ControllerSpec]:
    """The controllers by name: those registered here and (``discover``) the entry points of
    :data:`ENTRY_POINT_GROUP`, read afresh from the installed metadata at each call."""
    out = _entry_points() if discover else {}
    out.update(_REGISTRY)
    return out


def get_controller(name: str | ControllerSpec | Runner) -> ControllerSpec:
    """The controller ``name``, or a :class:`SweepError` saying what exists and how one plugs in.

    A :class:`ControllerSpec` is returned as it is, and a function becomes an unnamed controller
    (its name in the settings is its import path, ``module:qualname``).
    """
    if isinstance(name, ControllerSpec):
        return name
    if callable(name):
        return ControllerSpec(target_name(name), name, "", "passed in")
    if name in _REGISTRY:
        return _REGISTRY[name]
    regs = available_controllers()
    if name in regs:
        return regs[name]
    avail = ", ".join(sorted(regs))
    if name.lower() in _PLANNED:
        raise SweepError(
            f"controller {name!r} is not available yet: no installed package provides it (available: {avail}). "
            f"A controller plugs in through an entry point of its package's pyproject.toml, "
            f"[project.entry-points.\"{ENTRY_POINT_GROUP}\"] {name} = \"module:function\" (then reinstall the "
            f"package: pip install -e .), or from Python with drill_env.sweep.register_controller({name!r}, "
            f"'module:function' or the function)"
        )
    raise SweepError(f"unknown controller {name!r} (available: {avail})")


def resolve_runner(target: str | Runner) -> Runner:
    """The runner function of a target (``"module:function"`` is imported here, in the caller)."""
    if callable(target):
        return target
    mod, _, fn = target.partition(":")
    obj = importlib.import_module(mod)
    for part in fn.split("."):
        obj = getattr(obj, part)
    return obj
