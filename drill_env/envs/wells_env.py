"""``DrillStringWells-v0``: the drillstring environment on a new well every episode."""

from __future__ import annotations

import json
import math
from collections import OrderedDict
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import wells as W
from ..config import ConfigError, DrillConfig, load_config
from ..units import rpm_to_rad
from . import spec
from .core import Physics
from .drill_string import DrillStringEnv

__all__ = ["DrillStringWellsEnv", "as_well_config"]

#: operating-point searches on a pinned well before it falls back to the configuration's ``operation``
OPERATING_POINT_SEARCHES = 8
#: warm-up perturbation κ Ω_0/ω_1 [rad] of that fallback (the middle of the generator's κ range)
FALLBACK_KAPPA = 0.45


def as_well_config(value: Any, what: str) -> DrillConfig:
    """A :class:`DrillConfig` from a configuration, a YAML path or a :class:`drill_env.wells.Well`."""
    if isinstance(value, W.Well):
        return value.config
    if isinstance(value, DrillConfig):
        return value
    if isinstance(value, (str, Path)):
        if not Path(value).is_file():
            raise ValueError(f"{what} = {str(value)!r}: no such YAML file")
        return load_config(value)
    raise ValueError(f"{what} must be a YAML path, a DrillConfig or a drill_env.wells.Well, got {type(value).__name__}")


class DrillStringWellsEnv(DrillStringEnv):
    r"""Mitigate torsional stick-slip on a well drawn anew every episode (or on one pinned well).

    ## Description
    The physics, actions, reward, ``info`` metrics and episode end of ``DrillString-v0``
    (:class:`~drill_env.envs.drill_string.DrillStringEnv`), on a well from the generator
    :func:`drill_env.wells.draw_well` (docs/WELLS.md): a vertical string of 1–6 km of drill pipe
    above 100–300 m of drill collars from the API size tables, a bit that fits the collars, rock,
    interface and damping from documented ranges, meshed with 20 m elements and ``dt: auto``, and a
    nominal operating point (rig speed, weight-on-bit) at which the string develops torsional
    stick-slip under constant set-points: first-mode stick-slip for most wells, bit bouncing at high
    weight for a share of them. The question it asks of a controller: does it hold up on a well it
    was not tuned or trained on?

    ## Action space
    That of ``DrillString-v0``: ``Box(-1, 1, (2,), float32)``, the rig-speed set-point and the surface
    weight-on-bit within ``±rpm_band`` and ``±wob_band_kn`` of the well's nominal set-points (its
    operating point).

    ## Observation space
    That of ``DrillString-v0`` (the same ``Box``, the same entries, the same table): any policy runs
    on either id. The well-context block (entries {context_entries}; {context_entries_surface} with
    ``downhole=False``) tells the policy which well it is on: string length / 1000 m, drill-pipe
    torsional impedance ζ_p / 300 N m s/rad, first torsional natural frequency with the top held /
    0.5 Hz, BHA weight in air / 100 kN and bit radius / 0.1 m, constant over the episode; with the
    nominal set-points (entries 7–8, the well's operating point) they are what a driller knows of
    the well plan. For the paper string they are 1.2, 1.008, 0.896, 2.460 and 1.08.

    ## Rewards
    Those of ``DrillString-v0`` (``reward_rop`` relative to the steady ROP at the well's nominal
    set-points).

    ## Starting state
    Each ``reset`` draws a well from ``np_random`` (``reset(seed=s)`` gives the same well and the same
    first observation for the same ``s``), then starts from steady drilling at the well's operating
    point plus the well's own warm-up perturbation (``Well.perturbation``, ``κ Ω_0/ω_1`` rad at the
    bit; long strings need more than the 10 rad limit of ``perturbation_range``, accepted here) and
    simulates the warm-up of ``DrillString-v0`` into stick-slip. The rock and friction are the well's
    (the ``*_range`` scenario options are not used). The warm-up drills on through lift-offs (a
    well's scenario is not redrawn; the generator's high-weight wells bounce). With ``config=PATH`` (or a :class:`~drill_env.DrillConfig`) every episode is on
    that well and the generator only chooses the operating point
    (:func:`drill_env.wells.find_operating_point`, 20 % of them at high weight as the generator
    draws; after 8 searches without a stick the configuration's ``operation`` is used, regime
    ``"unknown"``). ``reset(options={"well": W})`` pins the well ``W`` (a
    YAML path, a ``DrillConfig`` — the operating point is searched — or a
    :class:`drill_env.wells.Well`, with its own operating point) for that episode; the options of
    ``DrillString-v0`` (``rpm``, ``wob_kn``, ``epsilon_mpa``, ``mu``, ``perturbation``, ``warmup``)
    override the well's values. ``info["well"]`` describes the well: ``length_m`` and the rest of
    :func:`drill_env.wells.describe_config` and ``Well.description``, ``regime``, ``rpm``,
    ``wob_kn``, ``perturbation`` and ``source`` (``"drawn"``, ``"pinned"`` or ``"option"``).
    ``env.unwrapped.physics`` is the physics of the current episode (its ``cfg`` the simulated
    configuration); controllers built from the env re-tune from it at their ``reset()``.

    Cost: a drawn well takes about 0.3 s (its operating-point search simulates warm-ups), then the
    env's warm-up; the physics of the last ``physics_cache`` wells is kept, so a pinned well is
    built once.

    ## Episode end
    That of ``DrillString-v0`` (3000 steps = 30 s at the default 0.01 s; fewer stick-slip periods on
    long strings, whose first mode is down to 0.08 Hz).

    ## Arguments
    ``gym.make("DrillStringWells-v0", **kwargs)``: every keyword of ``DrillString-v0``
    (:class:`~drill_env.envs.config.EnvConfig`; ``config`` pins the well), and

    * ``well_ranges``: a dict overriding the generator's ranges (:data:`drill_env.wells.DEFAULT_RANGES`,
      e.g. ``{"depth_m": [1000, 2000]}``);
    * ``physics_cache`` (default 4): how many wells' physics are kept.

    The native batched env (``vector_entry_point``) is not available for this id: its sub-envs would
    each simulate their own well. ``gym.make_vec`` builds a synchronous vector env of single envs,
    and ``train.py`` needs ``vec_env: dummy``.

    ## Version history
    * v0 (drill-env 0.2): initial version.
    """

    __doc__ = spec.fill_docstring(__doc__)

    def __init__(self, render_mode: str | None = None, well_ranges: Mapping[str, Any] | None = None, physics_cache: int = 4,
                 **kwargs: Any) -> None:
        if not (isinstance(physics_cache, int) and not isinstance(physics_cache, bool) and physics_cache >= 1):
            raise ConfigError(f"physics_cache = {physics_cache!r} must be a positive integer (valid: 1, 2, …)")
        if well_ranges is not None and not isinstance(well_ranges, Mapping):
            raise ConfigError(f"well_ranges must be a dict of generator ranges, got {type(well_ranges).__name__}")
        self.well_ranges = dict(well_ranges or {})
        self._ranges = W._check_ranges({k: tuple(v) if isinstance(v, list) else v for k, v in self.well_ranges.items()})
        self.physics_cache = physics_cache
        self._cache: OrderedDict[str, Physics] = OrderedDict()
        self.well: W.Well | None = None
        self._pinned: DrillConfig | None = None
        super().__init__(render_mode=render_mode, **kwargs)

    # ------------------------------------------------------------------ physics per well
    @property
    def pinned_config(self) -> DrillConfig | None:
        """The well pinned by ``config=`` (None: a drawn well every episode)."""
        return self._pinned

    def _initial_physics(self) -> Physics:
        c = self.config.config
        self._pinned = None if c is None else as_well_config(c, "config")
        # until the first reset: the pinned well, else the paper string (its physics answers the
        # questions asked before a reset, e.g. a controller's first tuning)
        return self.physics_for(self._pinned)

    def physics_for(self, cfg: DrillConfig | None) -> Physics:
        """The physics of configuration ``cfg`` (None: the paper string) with this env's options,
        from the LRU cache of the last ``physics_cache`` wells."""
        key = "" if cfg is None else json.dumps(cfg.to_dict(), sort_keys=True, default=str)
        ph = self._cache.get(key)
        if ph is None:
            ecfg = self.config.model_copy(update={"config": cfg})
            ph = Physics(ecfg, scenario_ranges=False)
            self._cache[key] = ph
            while len(self._cache) > self.physics_cache:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        return ph

    def _operating_point(self, cfg: DrillConfig) -> W.Well:
        """The generator's operating point on a given well (a :class:`Well` whose ``config`` is ``cfg``)."""
        rng = self.np_random
        r = self._ranges
        for _ in range(OPERATING_POINT_SEARCHES):
            high = bool(rng.random() < r["high_weight_share"])
            w = W.find_operating_point(cfg, rng, high_weight=high, **self.well_ranges)
            if w is not None:
                return W.Well(cfg, w.rpm, w.wob_kn, w.perturbation, w.regime, {**w.description, "operating_point": "searched"})
        rpm, wob = cfg.operation.rpm, cfg.operation.wob_kn
        f1 = self.physics_for(cfg).well_context["well_f1"]
        pert = FALLBACK_KAPPA * rpm_to_rad(rpm) / (2.0 * math.pi * f1)
        return W.Well(cfg, rpm, wob, pert, "unknown", {"length_m": float(cfg.string.length), "operating_point": "configuration (no stick found)"})

    def _choose_well(self, pin: Any) -> tuple[W.Well, str]:
        if pin is not None:
            if isinstance(pin, W.Well):
                return pin, "option"
            return self._operating_point(as_well_config(pin, "reset option well")), "option"
        pinned = self.pinned_config
        if pinned is not None:
            return self._operating_point(pinned), "pinned"
        return W.draw_well(self.np_random, **self.well_ranges), "drawn"

    # ------------------------------------------------------------------ reset
    def _reset_physics(self, options: dict[str, Any] | None) -> dict[str, Any]:
        if options is not None and not isinstance(options, Mapping):
            raise TypeError(f"reset options must be a mapping, got {type(options).__name__}")
        opts = dict(options or {})
        well, source = self._choose_well(opts.pop("well", None))
        ph = self.physics_for(well.config)
        if ph is not self.physics:
            self._use_physics(ph)
        self.well = well
        rock = well.config.rock
        scenario: dict[str, Any] = {"rpm": well.rpm, "wob_kn": well.wob_kn, "epsilon_mpa": rock.epsilon / 1e6, "mu": rock.mu,
                                    "perturbation": well.perturbation}
        scenario.update(opts)
        # every scenario quantity is the well's: a warm-up that lifts off cannot be redrawn, so it drills on
        # through the lift-offs (as episodes do; terminate_on_bounce still stops it)
        info = ph.reset_system(self.system, self._es, self._obs, self._dbuf, self.np_random, scenario, lift_ok=True)
        info["well"] = {**ph.description(), **well.description, "regime": well.regime, "rpm": float(well.rpm),
                        "wob_kn": float(well.wob_kn), "perturbation": float(well.perturbation), "source": source}
        return info
