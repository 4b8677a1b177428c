"""Parameter sweeps and stability maps, on all local cores or on a Ray cluster.

Command line::

    python -m drill_env.sweep --config configs/paper.yaml --wob 10:25:16 --rpm 30:210:19 \\
        --out map.json --plot map.png
    python -m drill_env.sweep --wob 12.5,15 --param rock.epsilon=40e6:80e6:9 --model lumped --out eps.json
    python -m drill_env.sweep ... --backend ray [--ray-address auto] --workers 8

Python::

    from drill_env.sweep import sweep
    res = sweep("configs/paper.yaml", {"wob": "10:25:16", "rpm": "30:210:19"}, out="map.json")
    res.plot("map.png", metric="stuck_fraction")

What a sweep does
-----------------
Every cell of the grid (the Cartesian product of the swept axes, the first axis varying slowest)
is one fixed-control run of :func:`drill_env.simulate.simulate` from steady drilling plus the
default first-mode perturbation, for ``duration`` seconds (default :data:`DEFAULT_DURATION`).

Axes: ``--wob`` (``operation.wob_kn``, kN), ``--rpm`` (``operation.rpm``, rev/min) and any number
of ``--param PATH=VALUES`` for any configuration field by its dotted path (``rock.epsilon``,
``string.sections.1.length``, ``top.mode``). ``VALUES`` is ``START:STOP:N`` (``N`` evenly spaced
values from ``START`` to ``STOP``, both included, ``START < STOP``; ``N = 1`` needs
``START = STOP``), a comma-separated list (``12.5,15,17.5``; also text values:
``imposed,top_drive``) or a single value. Integer fields accept only whole values.

Metrics (one definition for the project: :meth:`SimulationResult.metrics`) are computed over the
second half of what was simulated, ``t_from = 0.5 × end time`` (the whole duration, or the time
of the bounce for a run stopped there with ``numerics.on_bounce: stop``): ``stick_slip_index``
(mean over 20 s windows of (max − min)/(2 mean) of bit speed), ``stuck_fraction`` (fraction of
samples in torsional stick), ``off_bottom_fraction`` (of samples off bottom: bit bouncing),
``liftoffs``, ``backward_fraction`` (of samples turning backwards), ``rop_m_per_h`` (mean rate of
penetration), ``mse_mpa``, ``dominant_frequency_hz`` and ``bit_rpm_min/max/mean``. ``onset_s`` is the time of the first
torsional stick over the whole run (``null`` if none; the ``onset_time`` map shows ``duration``
for those cells). Non-finite values are written as ``null``.

Cell status: ``"ok"`` (a cell whose bit bounces is drilled through its bounces and measured like
any other); ``"bounced"`` (only with ``--param numerics.on_bounce=stop`` or a configuration that
says so: the bit left the rock, depth of cut < 0, and the run stopped there, as in the paper; the
metrics are those of what was simulated); ``"invalid"`` (the
cell's configuration is rejected by validation, e.g. a weight-on-bit not above the wear-flat
threshold ``W_fs = a ℓ σ`` (7.776 kN in the paper case): not run, ``error`` says why; a sweep in
which every cell is invalid, or any cell with ``--strict``, is an error before anything runs);
``"error"`` (an unexpected failure while running: recorded, and retried when the sweep resumes).

Stick-slip boundary (the dashed contour on the map): the 0.5 level of the indicator that is 1 for
a cell whose bit sticks torsionally or leaves the rock in the second half of the run
(``stuck_fraction > 0`` or ``off_bottom_fraction > 0``), and 0 otherwise
(:func:`stick_slip_indicator`). The bouncing region is drawn as contours of the time off bottom
(0.1 %, 1 % and 10 % of the second half, :data:`OFF_BOTTOM_LEVELS`).

Resume: each finished cell is appended (one JSON object a line) to the checkpoint
``OUT.partial.jsonl``, whose first line holds the settings. A restarted sweep reads the
checkpoint and any existing ``OUT`` and skips every cell already computed. A cell is identified
by the configuration it runs (:func:`cell_physics`: the base configuration with the cell's swept
values set), so a value is the same physics whether it comes from ``--config``, from a one-value
``--param`` or from a swept axis. The settings common to all cells (model, duration,
perturbation, sampling, controller, drill-env version and :func:`code_fingerprint`, a hash of the
simulation modules, so that cells computed by different physics code are never mixed) must match,
and every finished cell must be a cell of the new grid: the grid may be extended, but a smaller or
shifted grid, or other physics (through ``--config`` or ``--param``), would drop finished cells
from ``OUT``, so the sweep refuses, naming what differs; ``--restart`` discards the old results.
``OUT`` is rewritten atomically when the sweep finishes and the checkpoint is then removed.

Backends (``--backend``): ``local`` (default), a :class:`concurrent.futures.ProcessPoolExecutor`
of long-lived ``spawn`` workers, one per core (``--workers 1`` runs in this process); ``ray``
(optional extra ``pip install "drill-env[ray]"``): Ray tasks on a local instance of ``--workers``
CPUs or on the cluster at ``--ray-address``. Each cell is a pure function of its inputs, so both
give identical cells.

Controllers (``--controller``): a registry maps a name to the import path of a cell runner
(``"module:function"``, resolved in the worker so it works in spawned processes and on Ray). Now
only ``none`` and ``constant`` (constant set-points, i.e. plain :func:`simulate`) exist; see
:func:`register_controller` for how the Gymnasium controllers plug in.
"""

from __future__ import annotations

import argparse
import dataclasses
import difflib
import importlib
import itertools
import json
import math
import os
import signal
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

# numba's on-disk cache must be writable in every worker (spawned processes and Ray workers
# inherit this environment; the kernels are imported lazily, after this line)
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "drill_env_numba_cache"))

from ._cli import HelpFormatter, figure_problem, output_file_problem  # noqa: E402
from .config import ConfigError, DrillConfig, load_config  # noqa: E402

__all__ = [
    "SweepError",
    "Axis",
    "SweepResult",
    "sweep",
    "parse_values",
    "parse_param",
    "make_axis",
    "register_controller",
    "available_controllers",
    "get_controller",
    "run_constant",
    "run_cell",
    "run_cells",
    "cell_key",
    "cell_physics",
    "checkpoint_path",
    "code_fingerprint",
    "stick_slip_indicator",
    "plot_sweep",
    "main",
    "DEFAULT_DURATION",
    "T_FROM_FRACTION",
    "METRICS",
]

FORMAT = "drill_env.sweep/1"
DEFAULT_DURATION = 400.0  # s: the paper-case trend is settled (first sticks at 36-96 s; metrics over 200-400 s)
T_FROM_FRACTION = 0.5  # metrics over the second half of the simulated time
AXIS_ALIASES = {"wob": "operation.wob_kn", "rpm": "operation.rpm"}
AXIS_ALIASES_INV = {v: k for k, v in AXIS_ALIASES.items()}
# --metric name -> cell key
METRICS = {
    "stick_slip_index": "stick_slip_index",
    "stuck_fraction": "stuck_fraction",
    "rop": "rop_m_per_h",
    "onset_time": "onset_s",
    "off_bottom": "off_bottom_fraction",
    "backward": "backward_fraction",
}
METRIC_LABELS = {
    "stick_slip_index": "stick-slip index (max − min)/(2 mean) of bit speed [-]",
    "stuck_fraction": "fraction of time in torsional stick [-]",
    "rop": "rate of penetration [m/h]",
    "onset_time": "first torsional stick [s] (none: duration)",
    "off_bottom": "fraction of time off bottom (bit bouncing) [-]",
    "backward": "fraction of time turning backwards [-]",
}
CELL_KEYS = (
    "stick_slip_index", "stuck_fraction", "rop_m_per_h", "onset_s", "mse_mpa",
    "dominant_frequency_hz", "bit_rpm_min", "bit_rpm_max", "bit_rpm_mean",
    "off_bottom_fraction", "liftoffs", "backward_fraction",
)
# time off bottom [fraction] at which the map draws the contours of the bouncing region
OFF_BOTTOM_LEVELS = (0.001, 0.1)
STALLED_COLOR = "#b2182b"  # cells whose metric is not finite: the bit stalled (mean speed <= 0 in a window)
DONE_STATUSES = ("ok", "bounced")  # what a resumed sweep keeps ("error" cells are retried)
BOUNCED_COLOR = "#f4a582"  # bounced cells on the map


class SweepError(ValueError):
    """A sweep cannot be set up or resumed (the message says what and how to fix it)."""


# ============================================================================ axes
@dataclasses.dataclass(frozen=True)
class Axis:
    """One swept configuration field: its dotted path and its values."""

    path: str
    values: tuple

    @property
    def name(self) -> str:
        for alias, path in AXIS_ALIASES.items():
            if path == self.path:
                return alias
        return self.path

    @property
    def label(self) -> str:
        return {
            "operation.wob_kn": "weight-on-bit W0 [kN]",
            "operation.rpm": "rotary speed Ω0 [rpm]",
        }.get(self.path, self.path)

    @property
    def numeric(self) -> bool:
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in self.values)


_FORMAT_HELP = "START:STOP:N (N values from START to STOP inclusive), a comma-separated list, or one value"


def _number(text: str, what: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise SweepError(f"{what}: {text!r} is not a number (expected {_FORMAT_HELP})") from None
    if not math.isfinite(x):
        raise SweepError(f"{what}: {text!r} is not a finite number")
    return x


def parse_values(spec: str | float | Sequence, name: str = "values") -> list:
    """Values of an axis from ``START:STOP:N``, ``a,b,c``, one value, or a sequence.

    ``START:STOP:N`` gives ``N`` evenly spaced floats (``numpy.linspace``); numbers in a list are
    floats and anything else stays text. Raises :class:`SweepError` for a malformed range, a
    non-positive or fractional ``N``, ``START >= STOP`` with ``N > 1``, or repeated values.
    """
    what = f"{name} = {spec!r}"
    if isinstance(spec, (int, float)) and not isinstance(spec, bool):
        vals: list = [_number(repr(float(spec)), what)]
    elif isinstance(spec, str):
        s = spec.strip()
        if not s:
            raise SweepError(f"{what}: empty (expected {_FORMAT_HELP})")
        if ":" in s:
            parts = s.split(":")
            if len(parts) != 3:
                raise SweepError(f"{what}: a range is START:STOP:N with three fields, got {len(parts)}")
            a, b = _number(parts[0], what), _number(parts[1], what)
            try:
                n = int(parts[2])
            except ValueError:
                raise SweepError(f"{what}: N = {parts[2]!r} must be a whole number of points >= 1") from None
            if n < 1:
                raise SweepError(f"{what}: N = {n} must be at least 1")
            if n == 1:
                if a != b:
                    raise SweepError(f"{what}: N = 1 gives one value, so START and STOP must be equal (got {a:g} and {b:g})")
                vals = [a]
            else:
                if not a < b:
                    raise SweepError(f"{what}: START = {a:g} must be below STOP = {b:g} when N = {n} > 1")
                import numpy as np

                vals = [float(v) for v in np.linspace(a, b, n)]
        else:
            vals = []
            for tok in s.split(","):
                tok = tok.strip()
                if not tok:
                    raise SweepError(f"{what}: empty item in the list")
                try:
                    vals.append(_number(tok, what))
                except SweepError:
                    if tok.lower() in ("nan", "inf", "+inf", "-inf", "infinity"):
                        raise
                    vals.append(tok)
    else:
        vals = []
        for v in spec:
            if isinstance(v, bool):
                vals.append(v)
            elif isinstance(v, (int, float)):
                vals.append(_number(repr(float(v)), what))
            else:
                vals.append(str(v))
    if not vals:
        raise SweepError(f"{what}: no values")
    if len(set(map(repr, vals))) != len(vals):
        raise SweepError(f"{what}: values repeat")
    return vals


def parse_param(text: str) -> tuple[str, str]:
    """``"rock.epsilon=40e6:80e6:9"`` -> ``("rock.epsilon", "40e6:80e6:9")``."""
    path, sep, spec = text.partition("=")
    path = path.strip()
    if not sep or not path or not spec.strip():
        raise SweepError(f"--param {text!r}: expected PATH=VALUES, e.g. rock.epsilon=40e6:80e6:9 ({_FORMAT_HELP})")
    return AXIS_ALIASES.get(path, path), spec.strip()


def _leaf_paths(node: Any, prefix: str = "") -> list[str]:
    if isinstance(node, dict):
        out = []
        for k, v in node.items():
            out += _leaf_paths(v, f"{prefix}{k}.")
        return out
    if isinstance(node, (list, tuple)):
        out = []
        for i, v in enumerate(node):
            out += _leaf_paths(v, f"{prefix}{i}.")
        return out
    return [prefix[:-1]]


def _get_path(data: dict, dotted: str) -> Any:
    node: Any = data
    for part in dotted.split("."):
        try:
            node = node[int(part)] if isinstance(node, (list, tuple)) else node[part]
        except (KeyError, IndexError, ValueError, TypeError):
            leaves = _leaf_paths(data)
            close = difflib.get_close_matches(dotted, leaves, n=3, cutoff=0.6)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ConfigError(
                f"unknown configuration path {dotted!r}{hint} (a path names one field, e.g. rock.epsilon, "
                f"string.sections.1.length; aliases: wob, rpm)"
            ) from None
    return node


def make_axis(path: str, spec: str | float | Sequence, base: DrillConfig) -> Axis:
    """A validated axis for the configuration field ``path`` (alias ``wob``/``rpm`` allowed)."""
    path = AXIS_ALIASES.get(path, path)
    data = base.to_dict()
    current = _get_path(data, path)  # raises ConfigError for an unknown path
    if isinstance(current, (dict, list)):
        leaves = _leaf_paths(current, path + ".")
        example = next((q for q in leaves if isinstance(_get_path(data, q), (int, float))), leaves[0])
        raise ConfigError(f"configuration path {path!r} is a group, not one field; sweep one of its fields, e.g. {example}")
    name = next((a for a, p in AXIS_ALIASES.items() if p == path), path)
    vals = parse_values(spec, name)
    if isinstance(current, bool):
        conv = []
        for v in vals:
            if isinstance(v, str) and v.lower() in ("true", "false"):
                conv.append(v.lower() == "true")
            elif isinstance(v, bool):
                conv.append(v)
            else:
                raise SweepError(f"{name} = {spec!r}: {path} is a true/false field")
        vals = conv
    elif isinstance(current, int):
        conv = []
        for v in vals:
            if not isinstance(v, float) or v != int(v):
                raise SweepError(f"{name} = {spec!r}: {path} is an integer field, and {v!r} is not a whole number")
            conv.append(int(v))
        vals = conv
    elif isinstance(current, float) or current is None:
        bad = [v for v in vals if isinstance(v, str)]
        if bad:
            raise SweepError(f"{name} = {spec!r}: {path} is a numeric field; {bad[0]!r} is not a number")
    elif isinstance(current, str):
        if any(not isinstance(v, str) for v in vals) and ":" in str(spec):
            raise SweepError(f"{name} = {spec!r}: {path} is a text field; give a comma-separated list of values")
        vals = [v if isinstance(v, str) else f"{v:g}" for v in vals]
    return Axis(path, tuple(vals))


# ============================================================================ controllers
@dataclasses.dataclass(frozen=True)
class ControllerSpec:
    """A named way of running one cell: ``target`` is ``"module:function"`` (see :func:`register_controller`)."""

    name: str
    target: str
    description: str = ""


_REGISTRY: dict[str, ControllerSpec] = {}
# names the controllers package (agents/) is planned to provide: a clearer error until it exists
_PLANNED = ("soft_torque", "soft_speed", "z_torque", "ztorque", "pi", "pid", "torsional_absorber", "rl", "ppo", "sac", "td3")


def register_controller(name: str, target: str, description: str = "") -> None:
    """Make ``--controller name`` run cells with ``target = "module:function"``.

    The function is called in the worker as ``fn(cfg, *, duration, perturbation, sample_dt,
    options) -> result`` with the cell's validated :class:`DrillConfig`; ``result`` must have
    ``status`` (``"ok"``/``"bounced"``), ``end_time`` [s] and ``metrics(t_from) -> dict`` like
    :class:`drill_env.simulate.SimulationResult` (return one). It is given by import path, not as a
    function object, so spawned processes and Ray workers resolve it themselves.

    A package can also declare its controllers without calling this: the importable package
    ``agents`` may define ``SWEEP_CONTROLLERS = {"z_torque": "agents.sweep:run_z_torque", ...}``
    (values: target strings, or ``(target, description)`` pairs); they are picked up on first use.
    """
    if ":" not in target:
        raise ValueError(f"controller target {target!r} must be 'module:function'")
    _REGISTRY[name] = ControllerSpec(name, target, description)


register_controller("none", "drill_env.sweep:run_constant", "no controller: constant rig speed and hook load (plain simulate)")
register_controller("constant", "drill_env.sweep:run_constant", "constant set-points (same as none)")

_discovered = False


def _discover() -> None:
    global _discovered
    if _discovered:
        return
    _discovered = True
    try:
        mod = importlib.import_module("agents")
    except ImportError:
        return
    for name, entry in (getattr(mod, "SWEEP_CONTROLLERS", None) or {}).items():
        target, desc = (entry, "") if isinstance(entry, str) else (entry[0], entry[1])
        if name not in _REGISTRY:
            register_controller(name, target, desc)


def available_controllers(discover: bool = True) -> dict[str, ControllerSpec]:
    """Registered controllers (``discover``: also those ``agents.SWEEP_CONTROLLERS`` declares;
    importing ``agents`` may be slow, so a built-in name never triggers it)."""
    if discover:
        _discover()
    return dict(_REGISTRY)


def get_controller(name: str) -> ControllerSpec:
    """The registered controller ``name``, or a :class:`SweepError` saying what exists."""
    if name in _REGISTRY:
        return _REGISTRY[name]
    regs = available_controllers()
    if name in regs:
        return regs[name]
    avail = ", ".join(sorted(regs))
    if name.lower() in _PLANNED:
        raise SweepError(
            f"controller {name!r} is not available yet: the controllers package (agents/) is not installed "
            f"or does not register it (available: {avail}). A controller plugs in with "
            f"drill_env.sweep.register_controller({name!r}, 'module:function') or agents.SWEEP_CONTROLLERS"
        )
    raise SweepError(f"unknown controller {name!r} (available: {avail})")


def _resolve(target: str) -> Callable:
    mod, _, fn = target.partition(":")
    return getattr(importlib.import_module(mod), fn)


def run_constant(cfg: DrillConfig, *, duration: float, perturbation: float, sample_dt: float, options: Mapping | None = None):
    """Cell runner of the ``none``/``constant`` controllers: :func:`drill_env.simulate.simulate`."""
    from .simulate import simulate

    if options:
        raise ValueError(f"the constant controller takes no options, got {sorted(options)}")
    return simulate(cfg, duration=duration, perturbation=perturbation, sample_dt=sample_dt)


# ============================================================================ one cell
def _finite(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _rpm(w):
    return None if w is None else float(w) * 60.0 / (2.0 * math.pi)


def run_cell(task: Mapping[str, Any]) -> dict:
    """Run one cell (in a worker) and return its record. ``task``: ``index``, ``params``, ``cfg``,
    ``target``, ``duration``, ``perturbation``, ``sample_dt``, ``options``."""
    cfg: DrillConfig = task["cfg"]
    rec: dict[str, Any] = {
        "index": task["index"],
        "wob_kn": cfg.operation.wob_kn,
        "rpm": cfg.operation.rpm,
        "params": dict(task["params"]),
    }
    try:
        runner = _resolve(task["target"])
        res = runner(cfg, duration=task["duration"], perturbation=task["perturbation"], sample_dt=task["sample_dt"], options=task.get("options") or None)
        t_from = T_FROM_FRACTION * float(res.end_time)
        m = res.metrics(t_from=t_from) or {}
    except Exception as exc:  # recorded, not fatal: one bad cell must not end a long sweep
        rec.update({k: None for k in CELL_KEYS})
        rec.update(status="error", end_s=None, t_from_s=None, error=f"{type(exc).__name__}: {exc}")
        return rec
    rec.update(
        status=str(res.status),
        stick_slip_index=_finite(m.get("stick_slip_index")),
        stuck_fraction=_finite(m.get("stuck_fraction")),
        rop_m_per_h=_finite(m.get("rop_m_per_h")),
        onset_s=_finite(m.get("onset_s")),
        mse_mpa=_finite(m.get("mse_mpa")),
        dominant_frequency_hz=_finite(m.get("dominant_frequency_hz")),
        bit_rpm_min=_finite(_rpm(m.get("omega_min"))),
        bit_rpm_max=_finite(_rpm(m.get("omega_max"))),
        bit_rpm_mean=_finite(_rpm(m.get("omega_mean"))),
        off_bottom_fraction=_finite(m.get("off_bottom_fraction")),
        liftoffs=None if m.get("liftoffs") is None else int(m["liftoffs"]),
        backward_fraction=_finite(m.get("backward_fraction")),
        end_s=float(res.end_time),
        t_from_s=t_from,
        error=None,
    )
    return rec


def run_cells(tasks: Sequence[Mapping[str, Any]]) -> list[dict]:
    """:func:`run_cell` for each task (one Ray task runs a chunk of cells)."""
    return [run_cell(t) for t in tasks]


def ray_chunk_size(n_tasks: int, cpus: int) -> int:
    """Cells per Ray task: about 4 tasks per CPU for load balance, at most 32 cells each."""
    return max(1, min(32, math.ceil(n_tasks / (4 * max(1, cpus)))))


def _worker_init() -> None:
    # Ctrl-C goes to the whole process group: let the parent stop the pool cleanly
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# ============================================================================ backends
def _run_local(tasks: list[dict], workers: int, on_result: Callable[[dict], None]) -> int:
    """Run the tasks on a process pool of ``workers`` (in this process for 1); returns the pool size."""
    if workers <= 1 or len(tasks) <= 1:
        for t in tasks:
            on_result(run_cell(t))
        return 1
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ex = ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=_mp_context(), initializer=_worker_init)
    try:
        futs = {ex.submit(run_cell, t): t for t in tasks}
        for f in as_completed(futs):
            try:
                rec = f.result()
            except Exception as exc:
                from concurrent.futures.process import BrokenProcessPool

                if isinstance(exc, BrokenProcessPool):
                    raise RuntimeError(
                        "a worker process of the local pool died (killed, out of memory, or it could not "
                        "re-import the main script: run sweeps from a file or with python -m, not from "
                        "standard input); the finished cells are in the checkpoint, rerun to resume"
                    ) from exc
                rec = _error_record(futs[f], exc)
            on_result(rec)
    except BaseException:
        ex.shutdown(wait=True, cancel_futures=True)
        raise
    ex.shutdown(wait=True)
    return min(workers, len(tasks))


def _mp_context():
    """``forkserver`` where it exists (workers fork from a server that has already imported the
    simulation modules: about 1 s less start-up per worker), else ``spawn``; never plain ``fork``
    (unsafe with threads in the parent)."""
    import multiprocessing as mp

    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["drill_env.simulate"])
        return ctx
    return mp.get_context("spawn")


def _error_record(task: Mapping, exc: BaseException) -> dict:
    cfg = task["cfg"]
    rec = {"index": task["index"], "wob_kn": cfg.operation.wob_kn, "rpm": cfg.operation.rpm, "params": dict(task["params"])}
    rec.update({k: None for k in CELL_KEYS})
    rec.update(status="error", end_s=None, t_from_s=None, error=f"{type(exc).__name__}: {exc}")
    return rec


def _run_ray(
    tasks: list[dict],
    workers: int | None,
    address: str | None,
    ship_code: bool,
    on_result: Callable[[dict], None],
) -> int:
    """Run the tasks as Ray tasks (chunks of cells); returns the CPUs used."""
    try:
        import ray
    except ImportError:
        raise SweepError("the ray backend needs Ray: pip install 'drill-env[ray]' (or pip install 'ray>=2.40')") from None
    started = False
    if not ray.is_initialized():
        runtime_env: dict[str, Any] = {}
        if ship_code:
            import drill_env

            runtime_env["py_modules"] = [os.path.dirname(os.path.abspath(drill_env.__file__))]
        if address:
            # on a cluster the workers get the cache directory from here (local workers inherit it)
            runtime_env.setdefault("env_vars", {})["NUMBA_CACHE_DIR"] = os.environ["NUMBA_CACHE_DIR"]
        kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if runtime_env:
            kw["runtime_env"] = runtime_env
        if address:
            try:
                ray.init(address=address, **kw)
            except (ConnectionError, RuntimeError) as exc:
                raise SweepError(f"cannot connect to the Ray cluster at {address!r}: {str(exc).splitlines()[0]}") from exc
        else:
            ray.init(num_cpus=workers or os.cpu_count(), **kw)
        started = True
    pending: dict = {}
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        if address and workers:
            cpus = min(cpus, workers)
        # several cells per Ray task: a cell takes ~10-100 ms, comparable to Ray's per-task cost
        size = ray_chunk_size(len(tasks), cpus)
        chunks = [tasks[i : i + size] for i in range(0, len(tasks), size)]
        remote = ray.remote(num_cpus=1)(run_cells)
        # with a cluster address, --workers bounds the tasks in flight; else the CPUs decide
        window = workers if (address and workers) else len(chunks)
        queue = list(chunks)

        def submit():
            while queue and len(pending) < window:
                c = queue.pop(0)
                pending[remote.remote(c)] = c

        submit()
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=len(pending), timeout=0.2)
            for ref in ready:
                chunk = pending.pop(ref)
                try:
                    recs = ray.get(ref)
                except Exception as exc:  # the task failed as a whole (worker died, import error)
                    recs = [_error_record(t, exc) for t in chunk]
                for rec in recs:
                    on_result(rec)
            submit()
    except BaseException:
        for ref in list(pending):
            try:
                ray.cancel(ref)
            except Exception:
                pass
        raise
    else:
        return cpus
    finally:
        if started:
            ray.shutdown()


# ============================================================================ resume files
def _json_default(o):
    import numpy as np

    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"{type(o).__name__} is not JSON serialisable")


def cell_key(params: Mapping[str, Any]) -> str:
    """Identity of a cell: its swept values (exact float repr), by path."""
    return json.dumps({k: params[k] for k in sorted(params)}, sort_keys=True)


def cell_physics(config: Mapping, params: Mapping[str, Any]) -> dict:
    """The configuration a cell runs, as plain data: the sweep's base ``config`` (``to_dict()``
    form) with the cell's swept values set. Two cells are the same computation when this (and the
    settings other than the grid) agree, whether a value came from ``--config``, from a one-value
    ``--param`` or from a swept axis."""
    from .config import set_path

    d = json.loads(json.dumps(config, default=_json_default))
    for path, v in params.items():
        set_path(d, path, v)
    return d


def _physics_key(config: Mapping, params: Mapping[str, Any]) -> str:
    return json.dumps(cell_physics(config, params), sort_keys=True, default=_json_default)


def _config_diffs(old: Mapping, new: Mapping) -> list[str]:
    a, b = _leaf_values(old), _leaf_values(new)
    return [f"config {p}: {a.get(p)!r} before, {b.get(p)!r} now" for p in sorted(set(a) | set(b)) if a.get(p) != b.get(p)]


def _compare_settings(old: Mapping, new: Mapping) -> list[str]:
    """Differences of the settings that apply to every cell (duration, sampling, controller, code,
    ...). The grid and the configuration are compared cell by cell (:func:`cell_physics`)."""
    diffs = []
    keys = sorted((set(old) | set(new)) - {"axes", "config"})
    for k in keys:
        if old.get(k) != new.get(k):
            why = " (the simulation code changed since)" if k == "code_fingerprint" else ""
            diffs.append(f"{k}: {old.get(k)!r} before, {new.get(k)!r} now{why}")
    return diffs


def _leaf_values(d: Any, prefix: str = "") -> dict:
    if isinstance(d, dict):
        out = {}
        for k, v in d.items():
            out.update(_leaf_values(v, f"{prefix}{k}."))
        return out
    if isinstance(d, list):
        out = {}
        for i, v in enumerate(d):
            out.update(_leaf_values(v, f"{prefix}{i}."))
        return out
    return {prefix[:-1]: d}


def checkpoint_path(out: str | Path) -> Path:
    out = Path(out)
    return out.with_name(out.name + ".partial.jsonl")


def _fmt_params(params: Mapping[str, Any]) -> str:
    return ", ".join(f"{AXIS_ALIASES_INV.get(k, k)}={v!r}" for k, v in params.items()) or "(no swept values)"


def _load_previous(out: Path, settings: Mapping, tasks: Sequence[Mapping]) -> dict[str, dict]:
    """Finished cells of ``OUT`` and its checkpoint that this grid runs again, by physics key.

    Refuses (:class:`SweepError`) when the settings common to all cells differ, or when a finished
    cell is not in this grid (a smaller or shifted grid, or other physics through ``--config`` or a
    one-value ``--param``): the new ``OUT`` would drop it, so ``--restart`` must say so.
    """
    sources = []
    if out.exists():
        try:
            data = json.loads(out.read_text())
            old = data["settings"]
            cells = data["cells"]
        except (ValueError, KeyError, TypeError) as exc:
            raise SweepError(f"{out} exists but is not a sweep result ({exc}); remove it or pass --restart") from None
        sources.append((out, old, cells))
    ck = checkpoint_path(out)
    if ck.exists():
        lines = ck.read_text().splitlines()
        try:
            old = json.loads(lines[0])["settings"]
        except (IndexError, ValueError, KeyError, TypeError):
            raise SweepError(f"checkpoint {ck} has no settings header; remove it or pass --restart") from None
        cells = []
        for ln in lines[1:]:
            try:
                cells.append(json.loads(ln))
            except ValueError:
                continue  # a line cut short by the interruption
        sources.append((ck, old, cells))
    if not sources:
        return {}
    new_config = settings["config"]
    wanted = {_physics_key(new_config, t["params"]) for t in tasks}
    done: dict[str, dict] = {}
    dropped: list[tuple[Path, dict, dict]] = []  # (source, cell, its physics)
    for path, old, cells in sources:
        if old.get("format") != FORMAT:
            raise SweepError(f"refusing to resume from {path}: format {old.get('format')!r}, expected {FORMAT!r}; pass --restart to start over")
        diffs = _compare_settings(old, settings)
        if diffs:
            raise SweepError(
                f"refusing to resume from {path}: the settings differ ({'; '.join(diffs[:6])}"
                f"{'; ...' if len(diffs) > 6 else ''}). Use another --out, or --restart to discard the old results"
            )
        for c in cells:
            if not (isinstance(c, dict) and c.get("status") in DONE_STATUSES and isinstance(c.get("params"), dict)):
                continue
            try:
                phys = cell_physics(old.get("config") or {}, c["params"])
            except (ConfigError, ValueError, IndexError, TypeError):
                phys = {"params": c["params"]}  # not comparable: counts as a cell this grid does not hold
            key = json.dumps(phys, sort_keys=True, default=_json_default)
            if key in wanted:
                done[key] = c
            elif key not in done:
                dropped.append((path, c, phys))
    dropped = [d for d in dropped if json.dumps(d[2], sort_keys=True, default=_json_default) not in done]
    if dropped:
        path, cell, phys = dropped[0]
        # what separates the first of them from the nearest cell of this grid
        best: list[str] | None = None
        for t in tasks:
            dd = _config_diffs(phys, cell_physics(new_config, t["params"]))
            if best is None or len(dd) < len(best):
                best = dd
        why = f" (the nearest cell of this grid differs in {'; '.join((best or [])[:4])})" if best else ""
        n = len({json.dumps(d[2], sort_keys=True, default=_json_default) for d in dropped})
        raise SweepError(
            f"refusing to resume from {path}: it holds {n} finished cell{'s' if n != 1 else ''} that this grid does not "
            f"contain, which the new {out.name} would drop; e.g. {_fmt_params(cell['params'])}{why}. A physics change "
            f"(--config or a one-value --param) makes every old cell a different one. Rerun with a grid that "
            f"contains them, use another --out, or pass --restart to discard them"
        )
    return done


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


# ============================================================================ the sweep
@dataclasses.dataclass
class SweepResult:
    """Cells (grid order), settings, and how the run went (backend, workers, timing)."""

    cells: list[dict]
    settings: dict
    run: dict

    def to_dict(self) -> dict:
        return {"format": FORMAT, "settings": self.settings, "run": self.run, "cells": self.cells}

    @classmethod
    def load(cls, path: str | Path) -> "SweepResult":
        d = json.loads(Path(path).read_text())
        return cls(d["cells"], d["settings"], d.get("run", {}))

    @property
    def axes(self) -> list[Axis]:
        return [Axis(a["path"], tuple(a["values"])) for a in self.settings["axes"]]

    def cell(self, **values) -> dict:
        """The cell at the given values (``wob=15, rpm=60`` or paths as keywords via ``**{...}``)."""
        want = {AXIS_ALIASES.get(k, k): v for k, v in values.items()}
        for c in self.cells:
            if all(c["params"].get(k) == v for k, v in want.items()):
                return c
        raise KeyError(values)

    def plot(self, path: str | Path | None = None, metric: str = "stick_slip_index", title: str | None = None):
        return plot_sweep(self, path, metric, title)


# the modules whose code decides a cell's numbers (a change to any of them invalidates old cells)
_PHYSICS_MODULES = ("bit_rock", "config", "fem", "integrator", "metrics", "simulate", "system")


def code_fingerprint() -> str:
    """Short hash of the simulation code (:data:`_PHYSICS_MODULES`), kept in the settings so a
    sweep is not resumed across a change of the physics."""
    import hashlib

    h = hashlib.sha256()
    here = Path(__file__).resolve().parent
    for name in _PHYSICS_MODULES:
        f = here / f"{name}.py"
        h.update(name.encode())
        h.update(f.read_bytes() if f.exists() else b"")
    return h.hexdigest()[:16]


def _settings(base: DrillConfig, axes: list[Axis], duration, perturbation, sample_dt, controller, options) -> dict:
    from . import __version__

    return {
        "format": FORMAT,
        "drill_env_version": __version__,
        "code_fingerprint": code_fingerprint(),
        "model": base.model,
        "duration_s": float(duration),
        "perturbation_rad": float(perturbation),
        "sample_dt_s": float(sample_dt),
        "controller": controller,
        "controller_options": dict(options or {}),
        "metrics_window": f"t_from = {T_FROM_FRACTION} x end time (second half of what was simulated)",
        "boundary": "stuck_fraction > 0 or off_bottom_fraction > 0 (second half)",
        "axes": [{"path": a.path, "name": a.name, "values": list(a.values)} for a in axes],
        "config": base.to_dict(),
    }


def sweep(
    config: DrillConfig | str | Path | None = None,
    axes: Mapping[str, Any] | Sequence[Axis] | None = None,
    *,
    duration: float = DEFAULT_DURATION,
    model: str | None = None,
    controller: str = "none",
    controller_options: Mapping | None = None,
    perturbation: float | None = None,
    sample_dt: float = 0.01,
    backend: str = "local",
    workers: int | None = None,
    ray_address: str | None = None,
    ray_ship_code: bool = False,
    out: str | Path | None = None,
    restart: bool = False,
    strict: bool = False,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> SweepResult:
    """Run every cell of the grid and return the cells (see the module docstring for the rules).

    ``axes``: ``{"wob": "10:25:16", "rpm": [60, 120], "rock.epsilon": "40e6:80e6:9"}`` (any spec
    :func:`parse_values` accepts) or a list of :class:`Axis`. ``out``: JSON result file, with the
    resume checkpoint beside it (``None``: nothing written, nothing resumed). ``workers``: processes
    (``local``, default all cores) or CPUs of the local Ray instance (``ray``).
    """
    from .simulate import DEFAULT_PERTURBATION  # noqa: F401  (imports the kernels once, here)

    log = log or (lambda s: None)
    perturbation = DEFAULT_PERTURBATION if perturbation is None else float(perturbation)
    base = config if isinstance(config, DrillConfig) else load_config(config)
    if model is not None:
        if model not in ("fe", "lumped"):
            raise SweepError(f"model = {model!r}: choose fe or lumped")
        base = base.replace(model=model)
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise SweepError(f"duration = {duration!r} s must be a positive finite number")
    if not math.isfinite(perturbation):
        raise SweepError(f"perturbation = {perturbation!r} rad must be finite")
    every = round(sample_dt / base.numerics.dt)
    if every < 1 or abs(every * base.numerics.dt - sample_dt) > 1e-9 * max(sample_dt, 1.0):
        raise SweepError(f"sample_dt = {sample_dt} s must be a whole multiple of the step numerics.dt = {base.numerics.dt} s")
    if sample_dt > duration / 2:
        raise SweepError(
            f"sample_dt = {sample_dt:g} s is too long for duration = {duration:g} s: a cell would hold fewer than two "
            f"samples (valid range: numerics.dt <= sample_dt <= duration / 2 = {duration / 2:g} s)"
        )
    if backend not in ("local", "ray"):
        raise SweepError(f"backend = {backend!r}: choose local or ray")
    if workers is not None and workers < 1:
        raise SweepError(f"workers = {workers} must be at least 1")
    spec = get_controller(controller)
    if axes is None or len(axes) == 0:
        raise SweepError("nothing to sweep: give at least one axis (--wob, --rpm or --param PATH=VALUES)")
    if isinstance(axes, Mapping):
        axis_list = [make_axis(p, s, base) for p, s in axes.items()]
    else:
        axis_list = list(axes)
    paths = [a.path for a in axis_list]
    dup = sorted({p for p in paths if paths.count(p) > 1})
    if dup:
        raise SweepError(f"configuration path {dup[0]!r} is swept twice (--wob is operation.wob_kn, --rpm is operation.rpm)")

    settings = _settings(base, axis_list, duration, perturbation, sample_dt, controller, controller_options)

    # ---- plan: one validated configuration per cell
    cells: list[dict] = []
    tasks: list[dict] = []
    invalid = 0
    first_err = None
    for index, combo in enumerate(itertools.product(*(a.values for a in axis_list))):
        params = dict(zip(paths, combo))
        try:
            cfg = base.replace(**params) if params else base
        except ConfigError as exc:
            invalid += 1
            first_err = first_err or (params, str(exc))
            d = base.to_dict()
            op = d["operation"]
            rec = {
                "index": index,
                "wob_kn": params.get("operation.wob_kn", op["wob_kn"]),
                "rpm": params.get("operation.rpm", op["rpm"]),
                "params": params,
                **{k: None for k in CELL_KEYS},
                "status": "invalid",
                "end_s": None,
                "t_from_s": None,
                "error": str(exc),
            }
            cells.append(rec)
            continue
        cells.append({"index": index, "params": params})
        tasks.append({
            "index": index, "params": params, "cfg": cfg, "target": spec.target, "duration": float(duration),
            "perturbation": perturbation, "sample_dt": float(sample_dt), "options": dict(controller_options or {}),
        })
    n_total = len(cells)
    if invalid:
        msg = f"{invalid} of {n_total} cells have an invalid configuration, e.g. {first_err[0]}: {first_err[1]}"
        if invalid == n_total:
            raise SweepError(f"every cell is invalid: {msg}")
        if strict:
            raise SweepError(msg)
        log(f"warning: {msg}; they are recorded with status 'invalid' and not run")

    # ---- resume
    done: dict[str, dict] = {}
    ck = None
    if out is not None:
        out = Path(out)
        problem = output_file_problem(out, "out", make_parents=True)
        if problem:
            raise SweepError(problem)
        out.parent.mkdir(parents=True, exist_ok=True)
        ck = checkpoint_path(out)
        if restart:
            for p in (out, ck):
                if p.exists():
                    p.unlink()
        else:
            done = _load_previous(out, settings, tasks)
    by_index = {c["index"]: c for c in cells}
    todo = []
    resumed = 0
    for t in tasks:
        old = done.get(_physics_key(settings["config"], t["params"])) if done else None
        if old is not None:
            rec = dict(old)
            rec["index"] = t["index"]
            rec["params"] = dict(t["params"])  # the old cell, placed in this grid (its axes may differ)
            by_index[t["index"]] = rec
            resumed += 1
        else:
            todo.append(t)
    if resumed:
        log(f"resuming: {resumed} of {len(tasks)} cells already computed, {len(todo)} to run")

    # ---- run
    n_workers = workers or (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
    fh = None
    if ck is not None and todo:
        new_file = not ck.exists()
        fh = open(ck, "a")
        if new_file:
            fh.write(json.dumps({"settings": settings}, default=_json_default) + "\n")
            fh.flush()
    bar = None
    if progress and todo:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo), unit="cell", desc=f"sweep {base.model} {duration:g} s ({backend}, {n_workers if backend == 'local' or not ray_address else 'cluster'})", file=sys.stderr)
    counts = {"ok": 0, "bounced": 0, "error": 0}

    def on_result(rec: dict) -> None:
        by_index[rec["index"]] = rec
        counts[rec["status"]] = counts.get(rec["status"], 0) + 1
        if fh is not None:
            fh.write(json.dumps(rec, default=_json_default) + "\n")
            fh.flush()
        if bar is not None:
            bar.update(1)
            bar.set_postfix(counts, refresh=False)

    t0 = time.perf_counter()
    used = None
    try:
        if todo:
            if backend == "local":
                used = _run_local(todo, n_workers, on_result)
            else:
                used = _run_ray(todo, workers, ray_address, ray_ship_code, on_result)
    finally:
        if bar is not None:
            bar.close()
        if fh is not None:
            fh.close()
    wall = time.perf_counter() - t0
    result_cells = [by_index[i] for i in range(n_total)]
    run = {
        "backend": backend,
        "workers": used,
        "ray_address": ray_address,
        "cells": n_total,
        "cells_run": len(todo),
        "cells_resumed": resumed,
        "cells_invalid": invalid,
        "wall_s": round(wall, 3),
        "cells_per_min": round(60.0 * len(todo) / wall, 1) if todo and wall > 0 else None,
        "status_counts": _status_counts(result_cells),
    }
    res = SweepResult(result_cells, settings, run)
    if out is not None:
        _atomic_write(out, json.dumps(res.to_dict(), indent=1, default=_json_default) + "\n")
        if ck is not None and ck.exists():
            ck.unlink()
    return res


def _status_counts(cells: Iterable[dict]) -> dict:
    out: dict[str, int] = {}
    for c in cells:
        out[c["status"]] = out.get(c["status"], 0) + 1
    return out


# ============================================================================ maps
def stick_slip_indicator(cell: Mapping) -> float:
    """1 if the cell sticks torsionally or leaves the rock in the second half of its run
    (``stuck_fraction > 0`` or ``off_bottom_fraction > 0``) or stopped at a bounce
    (``on_bounce: stop``), 0 if it does neither, NaN if it was not computed (invalid/error)."""
    st = cell.get("status")
    if st == "bounced":
        return 1.0
    if st != "ok" or cell.get("stuck_fraction") is None:
        return float("nan")
    return 1.0 if cell["stuck_fraction"] > 0 or (cell.get("off_bottom_fraction") or 0.0) > 0 else 0.0


def off_bottom_value(cell: Mapping) -> float:
    """The cell's fraction of time off bottom over the second half (1 for a run stopped at a bounce,
    NaN if not computed)."""
    st = cell.get("status")
    if st == "bounced":
        return 1.0
    v = cell.get("off_bottom_fraction")
    return float("nan") if st != "ok" or v is None else float(v)


def _metric_value(cell: Mapping, metric: str, duration: float) -> float:
    if cell.get("status") not in DONE_STATUSES:
        return float("nan")
    v = cell.get(METRICS[metric])
    if metric == "onset_time" and v is None:
        return float(duration)
    return float("nan") if v is None else float(v)


def _edges(v):
    import numpy as np

    v = np.asarray(v, float)
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _fixed_label(a: Axis) -> str:
    v = a.values[0]
    if a.path == "operation.wob_kn":
        return f"W0 = {v:g} kN"
    if a.path == "operation.rpm":
        return f"Ω0 = {v:g} rpm"
    return f"{a.name} = {v:g}" if a.numeric else f"{a.name} = {v}"


def _swept(axes: list[Axis]) -> list[Axis]:
    return [a for a in axes if len(a.values) > 1]


def plot_sweep(res: SweepResult | Mapping | str | Path, path: str | Path | None = None, metric: str = "stick_slip_index", title: str | None = None):
    """The map of ``metric`` over the two swept axes (heat map, stick-slip boundary contour,
    bounced cells hatched, invalid cells grey), or a line plot for one swept axis. Returns the
    matplotlib Figure (Agg canvas, no pyplot) and saves it when ``path`` is given."""
    import numpy as np
    from matplotlib import patheffects
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    if isinstance(res, (str, Path)):
        res = SweepResult.load(res)
    elif isinstance(res, Mapping):
        res = SweepResult(res["cells"], res["settings"], res.get("run", {}))
    if metric not in METRICS:
        raise SweepError(f"metric = {metric!r}: choose one of {', '.join(METRICS)}")
    axes = res.axes
    swept = _swept(axes)
    if not 1 <= len(swept) <= 2:
        raise SweepError(f"a plot needs one or two axes with several values; this sweep has {len(swept)} ({', '.join(a.name for a in swept) or 'none'})")
    if not all(a.numeric for a in swept):
        raise SweepError(f"a plot needs numeric axes; {', '.join(a.name for a in swept if not a.numeric)} is not")
    s = res.settings
    dur = s["duration_s"]
    fixed = [_fixed_label(a) for a in axes if len(a.values) == 1]
    head = title or (
        f"{METRIC_LABELS[metric].split(' [')[0]}: {s['model'].upper()} model, {dur:g} s, controller {s['controller']}"
        + (f", {', '.join(fixed)}" if fixed else "")
    )
    fig = Figure(figsize=(8.2, 6.2) if len(swept) == 2 else (7.5, 4.8), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    cells = res.cells
    # the cells' position on the swept axes (other axes hold one value)
    pos = [{v: i for i, v in enumerate(a.values)} for a in swept]

    if len(swept) == 1:
        a = swept[0]
        x = np.array(a.values, float)
        y = np.full(x.size, np.nan)
        ind = np.full(x.size, np.nan)
        status = [""] * x.size
        for c in cells:
            i = pos[0][c["params"][a.path]]
            y[i] = _metric_value(c, metric, dur)
            ind[i] = stick_slip_indicator(c)
            status[i] = c["status"]
        ax.plot(x, y, "-", color="C0", lw=1.2)
        b = np.array([st == "bounced" for st in status])
        ss = (ind == 1) & ~b
        calm = (ind == 0) & ~b
        ax.plot(x[calm], y[calm], "o", color="C0", label="no stick-slip")
        ax.plot(x[ss], y[ss], "o", color="C3", label="stick-slip (stuck_fraction > 0)")
        if b.any():
            ax.plot(x[b], y[b], "x", color="k", ms=10, mew=2, label="bit bounced")
        bad = np.array([st in ("invalid", "error") for st in status])
        for xi in x[bad]:
            ax.axvline(xi, color="0.6", ls=":", lw=1)
        if bad.any():
            ax.plot([], [], ls=":", color="0.6", label="invalid / error")
        ax.set_xlabel(a.label)
        ax.set_ylabel(METRIC_LABELS[metric])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(head, fontsize=10)
    else:
        ax_x, ax_y = swept
        xv, yv = np.array(ax_x.values, float), np.array(ax_y.values, float)
        Z = np.full((yv.size, xv.size), np.nan)
        S = np.full((yv.size, xv.size), np.nan)
        OB = np.full((yv.size, xv.size), np.nan)
        st = np.full((yv.size, xv.size), "", dtype=object)
        for c in cells:
            i = pos[0][c["params"][ax_x.path]]
            j = pos[1][c["params"][ax_y.path]]
            Z[j, i] = _metric_value(c, metric, dur)
            S[j, i] = stick_slip_indicator(c)
            OB[j, i] = off_bottom_value(c)
            st[j, i] = c["status"]
        xe, ye = _edges(xv), _edges(yv)
        finite = Z[np.isfinite(Z)]
        kw: dict[str, Any] = {"cmap": "viridis", "shading": "flat"}
        if metric == "stick_slip_index" and finite.size:
            kw.update(vmin=0.0, vmax=max(1.5, float(np.nanpercentile(finite, 98))))
        elif metric == "stuck_fraction":
            kw.update(vmin=0.0, vmax=max(0.05, float(finite.max()) if finite.size else 1.0))
        elif metric == "onset_time":
            kw.update(vmin=0.0, vmax=dur, cmap="viridis_r")
        elif metric in ("off_bottom", "backward"):
            kw.update(vmin=0.0, vmax=max(0.01, float(finite.max()) if finite.size else 1.0), cmap="magma")
        im = ax.pcolormesh(xe, ye, np.ma.masked_invalid(Z), **kw)
        ax.set_facecolor("0.75")  # invalid / error cells
        fig.colorbar(im, ax=ax, label=METRIC_LABELS[metric])
        handles = []
        if np.isfinite(S).sum() >= 4 and np.nanmin(S) < 0.5 < np.nanmax(S) and xv.size >= 2 and yv.size >= 2:
            ax.contour(xv, yv, np.ma.masked_invalid(S), levels=[0.5], colors="white", linewidths=2.2)
            ax.contour(xv, yv, np.ma.masked_invalid(S), levels=[0.5], colors="k", linewidths=0.8, linestyles="--")
            handles.append(Line2D([], [], color="k", lw=0.8, ls="--", label="boundary of the stick-slip-free region",
                                  path_effects=[patheffects.withStroke(linewidth=3.0, foreground="0.85")]))
        # the bouncing region: contours of the time off bottom (second half of each run)
        obf = np.where(np.isfinite(OB), OB, 0.0)
        if xv.size >= 2 and yv.size >= 2 and np.nanmax(obf) > OFF_BOTTOM_LEVELS[0]:
            levels = [lv for lv in OFF_BOTTOM_LEVELS if lv < np.nanmax(obf)]
            cs = ax.contour(xv, yv, np.ma.masked_invalid(OB), levels=levels, colors=BOUNCED_COLOR, linewidths=[2.4, 1.0][: len(levels)])
            ax.clabel(cs, fmt=lambda v: f"{100 * v:g} %", fontsize=7, colors=BOUNCED_COLOR)
            handles.append(Line2D([], [], color=BOUNCED_COLOR, lw=2.0,
                                  label="time off bottom (bit bouncing): " + " / ".join(f"{100 * lv:g}" for lv in OFF_BOTTOM_LEVELS) + " % contours"))
        # mark the cells' class: hatch = stopped at a bounce (on_bounce: stop; its metrics cover
        # only the run until then, so the colour would mislead: a fixed colour instead), cross = the
        # bit left the rock in the second half, dot = torsional stick in the second half
        for j in range(yv.size):
            for i in range(xv.size):
                w, h = xe[i + 1] - xe[i], ye[j + 1] - ye[j]
                if st[j, i] == "bounced":
                    ax.add_patch(Rectangle((xe[i], ye[j]), w, h, facecolor=BOUNCED_COLOR, hatch="///", edgecolor="0.45", lw=0))
                    continue
                if st[j, i] == "ok" and not np.isfinite(Z[j, i]):
                    ax.add_patch(Rectangle((xe[i], ye[j]), w, h, facecolor=STALLED_COLOR, hatch="xx", edgecolor="0.3", lw=0))
                if OB[j, i] > 0:
                    ax.plot(xv[i], yv[j], "x", color=BOUNCED_COLOR, ms=3.5, mew=1.0)
                elif S[j, i] == 1:
                    ax.plot(xv[i], yv[j], ".", color="white", ms=3)
        if (st == "bounced").any():
            handles.append(Patch(facecolor=BOUNCED_COLOR, hatch="///", edgecolor="0.45", label="bit bounced: run stopped (on_bounce: stop)"))
        if ((st == "ok") & ~np.isfinite(Z)).any():
            handles.append(Patch(facecolor=STALLED_COLOR, hatch="xx", edgecolor="0.3", label="not finite: the bit stalled (mean speed <= 0 in a window)"))
        if (obf > 0).any():
            handles.append(Line2D([], [], ls="", marker="x", color=BOUNCED_COLOR, label="bit off bottom in the 2nd half"))
        if (S == 1).any():
            handles.append(Line2D([], [], ls="", marker=".", color="0.2", label="torsional stick in the 2nd half"))
        if np.isin(st, ["invalid", "error"]).any():
            handles.append(Patch(facecolor="0.75", label="invalid configuration / error"))
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(ye[0], ye[-1])
        ax.set_xlabel(ax_x.label)
        ax.set_ylabel(ax_y.label)
        ax.set_title(head, fontsize=10)
        if handles:
            ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


# ============================================================================ command line
_HelpFormatter = HelpFormatter  # shared with the other command lines (drill_env._cli)


def _parser() -> argparse.ArgumentParser:
    ctrl = "; ".join(f"{n}: {s.description}" for n, s in sorted(available_controllers(discover=False).items()))
    ctrl += "; more when the agents package declares SWEEP_CONTROLLERS"
    p = argparse.ArgumentParser(
        prog="python -m drill_env.sweep",
        description=(
            "Run a grid of fixed-control simulations in parallel and write every cell's metrics "
            "(stick-slip index, stuck fraction, ROP, onset of stick-slip, status) to JSON; optionally "
            "draw the stability map. VALUES for an axis: " + _FORMAT_HELP + ", e.g. 10:25:16 or 12.5,15."
        ),
        epilog=(
            "Metrics are taken over the second half of what was simulated (t_from = 0.5 x end time); "
            "onset_s is the first torsional stick over the whole run (null if none; the onset_time map "
            "shows the duration there). Status: ok (bouncing cells are drilled through and measured: "
            "off_bottom_fraction, liftoffs) | bounced (only with --param numerics.on_bounce=stop: the run stopped at the "
            "first lift-off and its metrics cover what was simulated) | invalid (configuration rejected, e.g. weight-on-bit "
            "not above W_fs = a l sigma = 7.776 kN in the paper case; not run) | error (retried on "
            "resume). Map: dashed, the 0.5 contour of [stuck_fraction > 0 or off_bottom_fraction > 0]; orange, the time off bottom (0.1/1/10 per cent). Resume: rerun "
            "the same command; finished cells are kept in OUT.partial.jsonl (and OUT) and skipped if the "
            "settings match. A cell is the configuration it runs, whether a value comes from --config or --param. "
            "The grid may grow, but a run that would drop finished cells from OUT (a smaller or other grid, "
            "other physics) is refused: pass --restart to discard them, or use another --out. Controllers: " + ctrl + "."
        ),
        formatter_class=_HelpFormatter,
    )
    g = p.add_argument_group("grid")
    g.add_argument("--config", default=None, help="YAML configuration (default: the paper case, as configs/paper.yaml)")
    g.add_argument("--wob", metavar="VALUES", default=None, help="weight-on-bit W0 values [kN] (operation.wob_kn); must exceed W_fs")
    g.add_argument("--rpm", metavar="VALUES", default=None, help="rig rotary speed values [rev/min] (operation.rpm)")
    g.add_argument("--param", metavar="PATH=VALUES", action="append", default=[],
                   help="sweep any configuration field by dotted path, e.g. rock.epsilon=40e6:80e6:9, "
                        "string.sections.1.length=150,200, top.mode=imposed,top_drive (repeatable)")
    r = p.add_argument_group("each cell")
    r.add_argument("--duration", type=float, default=DEFAULT_DURATION, help="simulated time per cell [s]")
    r.add_argument("--model", choices=["fe", "lumped"], default=None, help="finite-element or lumped 2-DOF model (default: from the config)")
    r.add_argument("--controller", default="none", metavar="NAME", help="controller of every cell (built in: " + ", ".join(sorted(available_controllers(discover=False))) + "; see below)")
    r.add_argument("--perturbation", type=float, default=None, help="initial first-torsional-mode perturbation [rad at the bit] (default: simulate's, 0.01)")
    r.add_argument("--sample-dt", type=float, default=0.01, help="sampling interval of the series the metrics use [s], a multiple of numerics.dt")
    r.add_argument("--strict", action="store_true", help="make any invalid cell an error instead of recording it as 'invalid'")
    x = p.add_argument_group("execution")
    x.add_argument("--backend", choices=["local", "ray"], default="local", help="local process pool, or Ray (pip install 'drill-env[ray]')")
    x.add_argument("--workers", type=int, default=None, help="worker processes (local; default: all cores), CPUs of the local Ray instance, or max cells in flight on a Ray cluster (default: its CPUs)")
    x.add_argument("--ray-address", default=None, help="Ray cluster to connect to ('auto' or ray://host:10001; default: start a local instance)")
    x.add_argument("--ray-ship-code", action="store_true", help="send the drill_env package to the Ray workers (runtime_env py_modules) when the cluster does not have it installed")
    x.add_argument("--restart", action="store_true",
                   help="discard the results in OUT and its checkpoint instead of resuming (needed when the new grid "
                        "or physics would drop finished cells of OUT)")
    x.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    o = p.add_argument_group("output")
    o.add_argument("--out", default="sweep.json", help="result JSON (checkpoint while running: OUT.partial.jsonl)")
    o.add_argument("--plot", default=None, metavar="PNG", help="draw the map (2 swept axes) or a line plot (1 swept axis) of --metric")
    o.add_argument("--metric", choices=list(METRICS), default="stick_slip_index",
                   help="metric of the plot and the summary (rop is rop_m_per_h, onset_time is onset_s)")
    o.add_argument("--title", default=None, help="title of the plot (default: metric, model, duration, controller)")
    return p


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)

    def log(msg: str) -> None:
        print(msg, file=sys.stderr)

    try:
        base = load_config(args.config)
        if args.model is not None:
            base = base.replace(model=args.model)
        axes: list[Axis] = []
        if args.wob is not None:
            axes.append(make_axis("wob", args.wob, base))
        if args.rpm is not None:
            axes.append(make_axis("rpm", args.rpm, base))
        for text in args.param:
            path, spec = parse_param(text)
            axes.append(make_axis(path, spec, base))
        if args.plot:
            swept = _swept(axes)
            if not 1 <= len(swept) <= 2 or not all(a.numeric for a in swept):
                raise SweepError(f"--plot needs one or two numeric axes with several values; this grid has {len(swept)} ({', '.join(a.name for a in swept) or 'none'})")
        # the outputs must be writable before any cell runs (OUT's directory is created if missing)
        problem = output_file_problem(args.out, "--out", make_parents=True) or (figure_problem(args.plot, "--plot") if args.plot else None)
        if problem:
            parser.error(problem)
        res = sweep(
            base, axes, duration=args.duration, controller=args.controller, perturbation=args.perturbation,
            sample_dt=args.sample_dt, backend=args.backend, workers=args.workers, ray_address=args.ray_address,
            ray_ship_code=args.ray_ship_code, out=args.out, restart=args.restart, strict=args.strict,
            progress=not args.no_progress, log=log,
        )
    except (ConfigError, SweepError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        ck = checkpoint_path(args.out)
        print(f"\ninterrupted: the finished cells are in {ck}; run the same command again to resume", file=sys.stderr)
        return 130
    r = res.run
    counts = ", ".join(f"{k} {v}" for k, v in sorted(r["status_counts"].items()))
    n_ss = sum(1 for c in res.cells if stick_slip_indicator(c) == 1 and c["status"] == "ok")
    speed = f"; {r['cells_per_min']:g} cells/min on {r['workers']} workers ({r['backend']})" if r["cells_per_min"] else ""
    print(
        f"wrote {args.out}: {r['cells']} cells ({r['cells_run']} run, {r['cells_resumed']} resumed) in {r['wall_s']:.1f} s{speed}; "
        f"status: {counts}; torsional stick-slip in {n_ss} ok cells"
    )
    if args.plot:
        try:
            res.plot(args.plot, metric=args.metric, title=args.title)
        except SweepError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    # run the importable module's main, so that workers (spawned processes, Ray) refer to
    # drill_env.sweep.run_cell rather than to a function of __main__
    from drill_env import sweep as _sweep

    sys.exit(_sweep.main())
