"""Compare stick-slip controllers and trained agents on the same scenarios.

    python -m agents.evaluate --controllers constant,soft_torque,soft_speed,z_torque \\
        [--model PATH.zip --algo ppo] --episodes 20 --seed 0 [--env-id DrillString-v0] \\
        [--env-kwargs '{"downhole": false}'] [--json out.json] [--csv out.csv] [--plot out.png]

Pairing: episode ``i`` of every controller is reset with seed ``seed + i``; the scenario (nominal
speed and weight-on-bit, rock, friction, perturbation) and the warm-up into stick-slip depend on that
seed only, so every controller meets the same scenarios from the same initial state (checked: the
scenario of each episode is compared across controllers). Policies are evaluated one episode at a
time on a single environment (``gym.make(env_id, **env_kwargs)``), deterministically.

Per-episode metrics (``info`` of every 0.01 s control interval):

* ``stick_slip_index``: ``(max − min) / (2 mean)`` of the bit speed (interval means) over 20 s
  windows (:func:`drill_env.metrics.stick_slip_index`), computed on
  the episode after the first ``--settle`` seconds (default 10 s). Every episode starts in developed
  stick-slip (the env's warm-up), so for a 30 s episode this is the one full 20 s window 10–30 s:
  the vibration a controller leaves, not the one it inherited. An episode that ended early
  (``terminate_on_bounce``) less than half a window after ``settle`` is measured over its last 20 s (all of it if shorter).
  ``stick_slip_index_episode`` is the same index over the whole episode (one 30 s window).
* ``stuck_fraction``: fraction of the episode's time the bit is in torsional stick.
* ``rop_m_per_h``: mean rate of penetration (drilled depth / duration).
* ``mse_mpa``: mechanical specific energy, bit work / drilled volume, summed over the control
  intervals that drilled (per-interval ``mse × depth``; ``inf`` when none drilled, left out of the
  summary like every non-finite value).
* ``off_bottom_fraction``: fraction of the episode's time the bit is off bottom (bit bouncing).
* ``bounces``: 1 if the bit left the rock at least once in the episode (its mean is the fraction
  of episodes); with ``terminate_on_bounce=True`` such an episode ends there.
* ``backward_fraction``: fraction of the episode's time the bit turns backwards.
* ``return``: sum of the rewards.

The definitions and their edge cases are those of :mod:`drill_env.metrics` (one function each).

Summary: mean over episodes and a 95 % interval (Student t over episodes, ``scipy.stats.ttest_1samp``;
Wilson score interval for the bounce fraction, ``scipy.stats.binomtest``). Paired differences
against the baseline (``constant`` when evaluated, else the first policy) use the t interval of the
per-episode differences (``ttest_1samp`` of the differences, the interval of ``ttest_rel``).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any
from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np
from drill_env.envs.wells_env import WELLS_OPTIONS

if TYPE_CHECKING:
    import gymnasium as gym

__all__ = [
    "METRICS",
    "Entry",
    "Evaluation",
    "controller_entry",
    "policy_entry",
    "model_entry",
    "model_env_kwargs",
    "AGENT_OPTIONS",
    "evaluate",
    "episode_metrics",
    "interval95",
    "format_table",
    "main",
]

METRICS = ("stick_slip_index", "stuck_fraction", "off_bottom_fraction", "rop_m_per_h", "mse_mpa", "bounces", "return")
EXTRA_METRICS = ("stick_slip_index_episode", "backward_fraction", "duration_s", "return_scaled")
REFERENCE_DT = 0.01  # [s] the default control interval: ``return_scaled`` counts rewards per 0.01 s
LABELS = {
    "stick_slip_index": "stick-slip index",
    "stuck_fraction": "stuck fraction",
    "rop_m_per_h": "ROP [m/h]",
    "mse_mpa": "MSE [MPa]",
    "off_bottom_fraction": "time off bottom",
    "backward_fraction": "time turning backwards",
    "bounces": "episodes with bit bounce",
    "return": "return",
    "stick_slip_index_episode": "index, whole episode",
    "return_scaled": "return per 0.01 s intervals",
}
DEFAULT_ENV_ID = "DrillString-v0"
DEFAULT_SETTLE = 10.0  # [s] left out of the stick-slip index (the CLI's default)
DEFAULT_CONTROLLERS = "constant,soft_torque,soft_speed,z_torque"
SCENARIO_KEYS = ("rpm", "wob_kn", "epsilon_mpa", "mu", "perturbation")


# ---------------------------------------------------------------------------------------- entries
@dataclasses.dataclass
class Entry:
    """One policy to evaluate: its name, the env it runs on, and how to build it for that env."""

    name: str
    make: Callable[[Any], Any]  # env -> policy with predict() and reset()
    env_id: str = DEFAULT_ENV_ID
    env_kwargs: dict = dataclasses.field(default_factory=dict)
    kind: str = "controller"


def controller_entry(name: str, env_id: str = DEFAULT_ENV_ID, env_kwargs: Mapping[str, Any] | None = None,
                     tune_env_kwargs: Mapping[str, Any] | None = None, **overrides: Any) -> Entry:
    """A classical controller of :mod:`agents.controllers`, tuned from the env it is built for, or,
    with ``tune_env_kwargs``, from that env with these options changed (a *mistuned* controller:
    e.g. tuned for the paper string while the simulated string is longer)."""
    from .base import Tuning
    from .controllers import CONTROLLERS, make_controller

    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r} (available: {', '.join(CONTROLLERS)})")
    if tune_env_kwargs:
        import gymnasium as gym

        import drill_env  # noqa: F401  (registers the ids)

        registered = dict(gym.spec(env_id).kwargs or {})  # e.g. the model of the id
        merged = {**registered, **dict(env_kwargs or {}), **dict(tune_env_kwargs)}
        believed = env_options(merged)
        tuning = Tuning.from_env_kwargs(**believed)
        return Entry(name, lambda env: make_controller(name, tuning=tuning, **overrides), env_id, dict(env_kwargs or {}), "controller")
    return Entry(name, lambda env: make_controller(name, env, **overrides), env_id, dict(env_kwargs or {}), "controller")


def policy_entry(policy: Any, name: str | None = None, env_id: str | None = None, env_kwargs: Mapping[str, Any] | None = None) -> Entry:
    """Any object with the policy interface (``predict``, ``reset``); ``env_id`` / ``env_kwargs``
    default to the policy's own attributes (a trained model knows the env it was trained on)."""
    for attr in ("predict", "reset"):
        if not callable(getattr(policy, attr, None)):
            raise TypeError(f"policy {policy!r} has no {attr}() method")
    nm = name or getattr(policy, "name", None) or type(policy).__name__
    eid = env_id or getattr(policy, "env_id", None) or DEFAULT_ENV_ID
    kw = dict(env_kwargs if env_kwargs is not None else (getattr(policy, "env_kwargs", None) or {}))
    return Entry(str(nm), lambda env: policy, str(eid), kw, "model")


#: the options of a trained model's env that belong to the agent (how it acts and what it observes),
#: kept when the model runs on another env id or well (:func:`model_env_kwargs`)
AGENT_OPTIONS = ("drive", "control_dt", "max_episode_steps", "action_mode", "downhole", "rpm_band", "wob_band_kn", "rpm_rate",
                 "wob_rate_kn")
#: keywords of gym.make / the wells env that are not EnvConfig options
NON_ENV_OPTIONS = ("max_episode_steps", "render_mode") + WELLS_OPTIONS


def env_options(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """The :class:`~drill_env.envs.config.EnvConfig` options among ``gym.make`` keywords."""
    return {k: v for k, v in env_kwargs.items() if k not in NON_ENV_OPTIONS}


def model_env_kwargs(model_kwargs: Mapping[str, Any], env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """The env keywords of a model run on another env: its own agent-side options
    (:data:`AGENT_OPTIONS`: its drive, control interval, episode length, action mode, observation set,
    bands and rate limits) ∪ ``env_kwargs``, the given ones winning."""
    return {**{k: model_kwargs[k] for k in AGENT_OPTIONS if k in model_kwargs}, **dict(env_kwargs)}


def model_entry(path: str, algo: str | None = None, env_id: str | None = None, env_kwargs: Mapping[str, Any] | None = None) -> Entry:
    """A trained SB3 model (with its VecNormalize statistics) loaded by :mod:`agents.sb3_policy`, on
    its training env, or, with ``env_id`` and/or ``env_kwargs``, on that env id (default: its own)
    with :func:`model_env_kwargs` (its agent-side options kept unless given). The observation entries
    are matched by name and the action space checked when the env is built (``ValueError``: the
    spaces are incompatible)."""
    import importlib

    try:  # optional: the loader of trained models and stable-baselines3 (sys.modules first, so tests can fake it)
        sb3_policy = importlib.import_module(f"{__package__ or 'agents'}.sb3_policy")
    except ModuleNotFoundError as exc:
        raise RuntimeError(
            f"--model needs agents/sb3_policy.py (the trained-model loader) and stable-baselines3; "
            f"importing it failed: {exc}"
        ) from None
    if not Path(path).exists():
        raise FileNotFoundError(f"--model {path}: no such file")
    pol = sb3_policy.load_policy(path, algo=algo)
    if env_id is None and env_kwargs is None:
        return policy_entry(pol)
    eid = env_id or getattr(pol, "env_id", None) or DEFAULT_ENV_ID
    kw = model_env_kwargs(getattr(pol, "env_kwargs", None) or {}, env_kwargs or {})
    entry = policy_entry(pol, env_id=eid, env_kwargs=kw)

    def make(env: Any) -> Any:
        fit = getattr(pol, "fit_env", None)
        if callable(fit):
            try:
                fit(env)
            except ValueError as exc:
                raise ValueError(f"--model {path} on {eid} with {kw}: {exc}") from None
        return pol

    entry.make = make
    return entry


# ---------------------------------------------------------------------------------------- metrics
def episode_metrics(bit_rpm: Sequence[float], stuck: Sequence[float], rop: Sequence[float], mse: Sequence[float],
                    rewards: Sequence[float], bounced: bool, control_dt: float, settle: float = 10.0,
                    off_bottom: Sequence[float] | None = None, backward: Sequence[float] | None = None) -> dict[str, float]:
    """Metrics of one episode from its per-interval ``info`` values (see the module docstring and,
    for the definitions and their edge cases, :mod:`drill_env.metrics`); ``off_bottom`` and
    ``backward`` are the per-interval fractions (default: not recorded, counted as 0)."""
    from drill_env.metrics import WINDOW_S, fraction, interval_mse, interval_rop, stick_slip_index

    om = np.asarray(bit_rpm, float)
    n = om.size
    if n == 0:
        raise ValueError("an episode needs at least one step")
    t = control_dt * (np.arange(n) + 0.5)  # interval mid-points
    dur = n * control_dt
    if dur >= settle + 0.5 * WINDOW_S:
        m = t >= settle
    else:
        m = t >= dur - WINDOW_S
    return {
        "stick_slip_index": stick_slip_index(t[m], om[m]),
        "stuck_fraction": fraction(stuck),
        "rop_m_per_h": interval_rop(rop),
        "mse_mpa": interval_mse(mse, rop),
        "off_bottom_fraction": fraction(off_bottom) if off_bottom is not None and len(off_bottom) else 0.0,
        "bounces": 1.0 if bounced else 0.0,
        "return": float(np.sum(rewards)),
        "backward_fraction": fraction(backward) if backward is not None and len(backward) else 0.0,
        "stick_slip_index_episode": stick_slip_index(t, om),
        "duration_s": float(dur),
        # the env's reward is per control interval: weight each by its length so that policies
        # acting every 0.1 s and every 0.01 s compare on the same scale
        "return_scaled": float(np.sum(rewards)) * control_dt / REFERENCE_DT,
    }


def interval95(x: Sequence[float]) -> tuple[float, float, float]:
    """Mean and 95 % Student-t interval over episodes (non-finite values dropped):
    ``scipy.stats.ttest_1samp(x, 0).confidence_interval(0.95)``; ``nan`` bounds with fewer than two
    values, all ``nan`` with none."""
    from scipy import stats

    a = np.asarray(x, float)
    a = a[np.isfinite(a)]
    if a.size == 0:
        return float("nan"), float("nan"), float("nan")
    m = float(a.mean())
    if a.size < 2:
        return m, float("nan"), float("nan")
    if np.all(a == a[0]):  # no spread: the interval is the value (scipy's t statistic would be 0/0)
        return m, m, m
    ci = stats.ttest_1samp(a, 0.0).confidence_interval(0.95)
    return m, float(ci.low), float(ci.high)


def wilson95(k: int, n: int) -> tuple[float, float, float]:
    """Fraction ``k/n`` and its 95 % Wilson score interval
    (``scipy.stats.binomtest(k, n).proportion_ci(0.95, method="wilson")``); all ``nan`` for ``n = 0``."""
    from scipy import stats

    if n == 0:
        return float("nan"), float("nan"), float("nan")
    ci = stats.binomtest(int(k), int(n)).proportion_ci(0.95, method="wilson")
    return k / n, float(ci.low), float(ci.high)


# ---------------------------------------------------------------------------------------- evaluation
@dataclasses.dataclass
class Evaluation:
    """Per-episode results of every policy (same seeds), the traces of one shared episode, summaries."""

    names: list[str]
    seeds: list[int]
    episodes: dict[str, list[dict[str, Any]]]
    traces: dict[str, dict[str, np.ndarray]]
    info: dict[str, dict[str, Any]]
    settle: float
    baseline: str | None

    def values(self, name: str, metric: str) -> np.ndarray:
        return np.array([e[metric] for e in self.episodes[name]], float)

    def summary(self) -> dict[str, dict[str, Any]]:
        out: dict[str, dict[str, Any]] = {}
        for nm in self.names:
            d: dict[str, Any] = {}
            for k in METRICS + EXTRA_METRICS:
                v = self.values(nm, k)
                if k == "bounces":
                    mean, lo, hi = wilson95(int(v.sum()), v.size)
                else:
                    mean, lo, hi = interval95(v)
                d[k] = mean
                d[f"{k}_ci95"] = [lo, hi]
            d["bounce_count"] = int(self.values(nm, "bounces").sum())
            d["episodes"] = len(self.episodes[nm])
            d.update(self.info.get(nm, {}))
            if self.baseline and nm != self.baseline:
                d[f"paired_vs_{self.baseline}"] = self.paired(nm, self.baseline)
            out[nm] = d
        return out

    def paired(self, name: str, base: str) -> dict[str, dict[str, float]]:
        """Mean per-episode difference ``name − base`` with its 95 % t interval, and the relative
        change of the means [%], per metric."""
        res = {}
        for k in METRICS:
            a, b = self.values(name, k), self.values(base, k)
            mean, lo, hi = interval95(a - b)
            mb = float(np.nanmean(b)) if np.isfinite(b).any() else float("nan")
            rel = 100.0 * (float(np.nanmean(a)) - mb) / abs(mb) if mb not in (0.0,) and math.isfinite(mb) else float("nan")
            res[k] = {"diff": mean, "diff_ci95": [lo, hi], "relative_pct": rel}
        return res


def _make_env(env_id: str, env_kwargs: Mapping[str, Any]):
    import gymnasium as gym

    import drill_env  # noqa: F401  (registers the ids)

    try:
        return gym.make(env_id, **dict(env_kwargs))
    except gym.error.Error as exc:
        raise ValueError(f"--env-id {env_id!r}: {exc}") from None


def run_episode(env: gym.Env, policy: Any, seed: int, settle: float = 10.0, record: bool = False) -> tuple[dict[str, Any], dict[str, np.ndarray] | None]:
    """One deterministic episode of ``policy`` from ``env.reset(seed=seed)``: metrics (+ trace)."""
    obs, info = env.reset(seed=seed)
    policy.reset()
    cdt = float(env.unwrapped.config.control_dt)
    bit, stuck, rop, mse, rew, sp, wob, off, back = [], [], [], [], [], [], [], [], []
    state = None
    start = np.ones(1, bool)
    bounced = False
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, bool)
        action = np.asarray(action, dtype=np.float32)
        if action.shape != (2,):
            if action.size != 2:
                raise ValueError(f"policy returned an action of shape {action.shape}; expected (2,) (or (1, 2))")
            action = action.reshape(2)
        obs, r, term, trunc, inf = env.step(action)
        bit.append(inf["bit_rpm_mean"])
        stuck.append(inf["stuck_fraction"])
        rop.append(inf["rop_m_per_h"])
        mse.append(inf["mse_mpa"])
        off.append(inf["off_bottom_fraction"])
        back.append(inf["backward_fraction"])
        bounced = bounced or bool(inf["bounced"])
        rew.append(float(r))
        if record:
            sp.append(inf["rig_rpm_setpoint"])
            wob.append(inf["surface_wob_kn"])
        if term or trunc:
            break
    m = episode_metrics(bit, stuck, rop, mse, rew, bounced, cdt, settle, off, back)
    m["seed"] = int(seed)
    sc = info.get("scenario", {})
    for k in SCENARIO_KEYS:
        if k in sc:
            m[k] = float(sc[k])
    m["warmup_status"] = info.get("warmup_status", "")
    trace = None
    if record:
        trace = {"t": cdt * (np.arange(len(bit)) + 1.0), "bit_rpm": np.array(bit), "setpoint_rpm": np.array(sp),
                 "surface_wob_kn": np.array(wob), "nominal_rpm": float(sc.get("rpm", np.nan))}
    return m, trace


def evaluate(entries: Sequence[Entry], episodes: int = 20, seed: int = 0, settle: float = 10.0, progress: bool = True,
             trace_episode: int = 0) -> Evaluation:
    """Run every entry on episodes seeded ``seed, seed + 1, …`` (paired) and collect the metrics."""
    if episodes < 1:
        raise ValueError(f"episodes = {episodes} must be at least 1")
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed = {seed!r} must be a non-negative integer (episode i is reset with seed + i)")
    if not (math.isfinite(settle) and settle >= 0):
        raise ValueError(f"settle = {settle:g} s must be a non-negative number of seconds (valid range: 0 <= settle < episode length)")
    names = [e.name for e in entries]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"policy names must be unique, got {sorted(dup)} twice")
    envs: dict[str, Any] = {}
    policies, info = [], {}
    for e in entries:
        key = json.dumps([e.env_id, e.env_kwargs], sort_keys=True, default=str)
        if key not in envs:
            envs[key] = _make_env(e.env_id, e.env_kwargs)
        env = envs[key]
        pol = e.make(env)
        policies.append((e, env, pol))
        desc = pol.describe() if callable(getattr(pol, "describe", None)) else {}
        info[e.name] = {"kind": e.kind, "env_id": e.env_id, "env_kwargs": e.env_kwargs, "seed": seed, "settle_s": settle, **desc}
        info[e.name].pop("name", None)
    seeds = [seed + i for i in range(episodes)]
    results: dict[str, list] = {e.name: [] for e in entries}
    traces: dict[str, dict] = {}
    try:
        from tqdm import tqdm

        bar = tqdm(total=len(entries) * episodes, desc="evaluating", unit="ep", file=sys.stderr, disable=not progress, leave=False)
    except ImportError:  # pragma: no cover
        bar = None
    for e, env, pol in policies:
        if bar is not None:
            bar.set_postfix_str(e.name)
        for i, sd in enumerate(seeds):
            m, tr = run_episode(env, pol, sd, settle, record=(i == trace_episode))
            results[e.name].append(m)
            if tr is not None:
                traces[e.name] = tr
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    # pairing check: the same seed must give the same scenario for every policy
    ref = results[names[0]]
    for nm in names[1:]:
        for a, b in zip(ref, results[nm]):
            if any(abs(a.get(k, 0.0) - b.get(k, 0.0)) > 1e-12 for k in SCENARIO_KEYS):
                warnings.warn(f"episodes of {nm!r} and {names[0]!r} with seed {a['seed']} drew different scenarios "
                              f"(their envs differ in the scenario options): the comparison is not paired", stacklevel=2)
                break
    base = "constant" if "constant" in names else (names[0] if len(names) > 1 else None)
    return Evaluation(names, seeds, results, traces, info, settle, base)


# ---------------------------------------------------------------------------------------- output
def _fmt(m: float, lo: float, hi: float, digits: int) -> str:
    if not math.isfinite(m):
        return "n/a"
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def format_table(ev: Evaluation, markdown: bool = False) -> str:
    """The comparison table: mean [95 % interval] per policy and metric."""
    s = ev.summary()
    cols = [("stick_slip_index", 3), ("stuck_fraction", 4), ("off_bottom_fraction", 4), ("rop_m_per_h", 2), ("mse_mpa", 1),
            ("bounces", 0), ("return", 0),
            ("stick_slip_index_episode", 3)]
    if any(not np.allclose(ev.values(nm, "return"), ev.values(nm, "return_scaled")) for nm in ev.names):
        cols.append(("return_scaled", 0))
    head = ["policy"] + [LABELS[c] for c, _ in cols]
    rows = []
    for nm in ev.names:
        d = s[nm]
        r = [nm]
        for c, dg in cols:
            if c == "bounces":
                r.append(f"{d['bounce_count']}/{d['episodes']}")
            else:
                r.append(_fmt(d[c], *d[f"{c}_ci95"], dg))
        rows.append(r)
    lines = []
    if markdown:
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "|".join("---" for _ in head) + "|")
        lines += ["| " + " | ".join(r) + " |" for r in rows]
    else:
        w = [max(len(x[j]) for x in [head] + rows) for j in range(len(head))]
        lines.append("  ".join(h.ljust(w[j]) for j, h in enumerate(head)))
        lines.append("  ".join("-" * w[j] for j in range(len(head))))
        lines += ["  ".join(x.ljust(w[j]) for j, x in enumerate(r)) for r in rows]
    if ev.baseline and len(ev.names) > 1:
        lines.append("")
        lines.append(f"paired change of the mean against {ev.baseline!r} (same seeds), with the 95 % interval of the per-episode differences:")
        for nm in ev.names:
            if nm == ev.baseline:
                continue
            p = s[nm][f"paired_vs_{ev.baseline}"]
            si, rp = p["stick_slip_index"], p["rop_m_per_h"]
            lines.append(f"  {nm}: stick-slip index {si['relative_pct']:+.0f} % (Δ {si['diff']:+.3f} [{si['diff_ci95'][0]:+.3f}, {si['diff_ci95'][1]:+.3f}]), "
                         f"ROP {rp['relative_pct']:+.1f} % (Δ {rp['diff']:+.2f} [{rp['diff_ci95'][0]:+.2f}, {rp['diff_ci95'][1]:+.2f}] m/h)")
    return "\n".join(lines)


def describe_metrics(ev: Evaluation) -> str:
    n = len(ev.seeds)
    return (f"{n} episodes per policy, seeds {ev.seeds[0]}..{ev.seeds[-1]} (paired: same scenarios); mean [95 % t interval]. "
            f"stick-slip index = (max - min)/(2 mean) of bit speed over 20 s windows (drill_env.metrics), after the first "
            f"{ev.settle:g} s of each episode (the env starts every episode in developed stick-slip); stuck fraction = time in "
            f"torsional stick; time off bottom = time the bit is off the rock (bouncing); ROP = mean rate of penetration; "
            f"MSE = bit work / drilled volume; episodes with bit bounce = episodes in which the bit left the rock at least once; "
            f"return = sum of rewards.")


def write_json(ev: Evaluation, path: str | Path) -> None:
    Path(path).write_text(json.dumps(_jsonable(ev.summary()), indent=2, allow_nan=False) + "\n")


def write_csv(ev: Evaluation, path: str | Path) -> None:
    keys = ["policy", "episode", "seed", *SCENARIO_KEYS, *METRICS, *EXTRA_METRICS, "warmup_status"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for nm in ev.names:
            for i, m in enumerate(ev.episodes[nm]):
                w.writerow({"policy": nm, "episode": i, **m})


def plot(ev: Evaluation, path: str | Path) -> None:
    """Bit speed of the shared first episode per policy (left) and the metric bars with 95 % intervals (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = ev.summary()
    n = len(ev.names)
    fig = plt.figure(figsize=(15, max(7.0, 1.35 * n + 1.5)))
    outer = fig.add_gridspec(1, 2, width_ratios=[1.6, 1.4], wspace=0.28)
    left = outer[0].subgridspec(n, 1, hspace=0.65)
    right = outer[1].subgridspec(4, 2, hspace=0.55, wspace=0.12)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    col = [colors[i % len(colors)] for i in range(n)]
    ax0 = None
    for i, nm in enumerate(ev.names):
        ax = fig.add_subplot(left[i], sharex=ax0, sharey=ax0)
        ax0 = ax0 or ax
        tr = ev.traces.get(nm)
        if tr is not None:
            ax.plot(tr["t"], tr["bit_rpm"], lw=0.7, color=col[i], label="bit speed")
            ax.plot(tr["t"], tr["setpoint_rpm"], lw=0.6, color="k", alpha=0.6, label="rig set-point")
            ax.axvline(ev.settle, color="0.7", lw=0.8, ls="--")
        ep = ev.episodes[nm][0]
        ax.set_title(f"{nm}: index {ep['stick_slip_index']:.2f}, stuck {100 * ep['stuck_fraction']:.1f} %"
                     + (f", off bottom {100 * ep['off_bottom_fraction']:.1f} %" if ep["bounces"] else ""), fontsize=8.5, loc="left")
        ax.set_ylabel("rpm", fontsize=8)
        ax.tick_params(labelsize=7)
        if i == 0:
            ax.legend(fontsize=7, loc="upper right", ncol=2, frameon=False)
        if i < n - 1:
            ax.tick_params(labelbottom=False)
        else:
            ax.set_xlabel(f"time [s] — episode seed {ev.seeds[0]} ({ep.get('rpm', float('nan')):.0f} rpm, "
                          f"{ep.get('wob_kn', float('nan')):.1f} kN); dashed: start of the index window", fontsize=8)
    mets = ["stick_slip_index", "stuck_fraction", "off_bottom_fraction", "rop_m_per_h", "mse_mpa", "bounces", "return"]
    y = np.arange(n)[::-1]
    for j, k in enumerate(mets):
        ax = fig.add_subplot(right[j // 2, j % 2])
        means = np.array([s[nm][k] for nm in ev.names], float)
        ci = np.array([s[nm][f"{k}_ci95"] for nm in ev.names], float)
        err = np.vstack([means - ci[:, 0], ci[:, 1] - means])
        err = np.where(np.isfinite(err), np.maximum(err, 0), 0)
        ax.barh(y, np.nan_to_num(means), xerr=err, color=col, capsize=2, height=0.7)
        ax.set_yticks(y)
        ax.set_yticklabels(ev.names if j % 2 == 0 else [], fontsize=7.5)
        ax.set_title(LABELS[k] + (" (fraction of episodes)" if k == "bounces" else ""), fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(axis="x", lw=0.3, alpha=0.5)
    fig.suptitle(f"{len(ev.seeds)} paired episodes per policy (seeds {ev.seeds[0]}–{ev.seeds[-1]}); stick-slip index = "
                 f"(max − min)/(2 mean) of bit speed over 20 s windows after {ev.settle:g} s; bars: mean and 95 % interval",
                 fontsize=9.5, y=0.995)
    fig.subplots_adjust(top=0.95 if n > 4 else 0.92)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def _jsonable(x):
    """Plain JSON types; NaN and infinities become null."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (str, int, bool)) or x is None:
        return x
    return str(x)


# ---------------------------------------------------------------------------------------- CLI
def _parse_env_kwargs(text: str | None, option: str = "--env-kwargs") -> dict:
    if not text:
        return {}
    try:
        v = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{option} must be a JSON object, e.g. '{{\"downhole\": false}}': {exc}") from None
    if not isinstance(v, dict):
        raise ValueError(f"{option} must be a JSON object (a dict of env options), got {type(v).__name__}: {text}")
    return v


def episode_seconds(env_id: str, env_kwargs: Mapping[str, Any], control_dt: float) -> float | None:
    """Length [s] of an episode of ``gym.make(env_id, **env_kwargs)``: its time limit times the
    control interval (None without a time limit)."""
    import gymnasium as gym

    import drill_env  # noqa: F401  (registers the ids)

    steps = env_kwargs.get("max_episode_steps")
    if steps is None:
        try:
            steps = gym.spec(env_id).max_episode_steps
        except gym.error.Error:
            return None
    return None if steps is None else float(steps) * float(control_dt)




def build_parser() -> argparse.ArgumentParser:
    from .controllers import CONTROLLERS

    lines = [f"  {k:<18} [{c.observation_set}] {c.summary}" for k, c in CONTROLLERS.items()]
    p = argparse.ArgumentParser(
        prog="python -m agents.evaluate",
        description="Evaluate stick-slip controllers and trained agents on the same (paired) scenarios of the drillstring env; "
                    "prints mean and 95 % interval per policy of the stick-slip index ((max - min)/(2 mean) of bit speed over "
                    "20 s windows, after --settle s), stuck fraction, ROP, MSE, bounces and return.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="controllers ([observation set needed] law):\n" + "\n".join(lines),
    )
    p.add_argument("--controllers", default=DEFAULT_CONTROLLERS,
                   help=f"comma-separated controller names, or 'all' (default: {DEFAULT_CONTROLLERS}); '' for none")
    p.add_argument("--model", action="append", default=[], metavar="PATH.zip",
                   help="a trained SB3 model saved by train.py (repeatable); evaluated on the env it was trained on, or, "
                        "when --env-id or --env-kwargs is given, on that env with the model's own agent-side options "
                        "(drive, control_dt, max_episode_steps, action_mode, downhole, bands, rate limits) unless given")
    p.add_argument("--algo", action="append", default=[], metavar="ALGO",
                   help="algorithm of --model (ppo, sac, td3, ...): once for all models or once per model (default: from the file)")
    p.add_argument("--episodes", type=int, default=20, help="episodes per policy (default: 20)")
    p.add_argument("--seed", type=int, default=0, help="episode i is reset with seed + i, seed >= 0 (default: 0)")
    p.add_argument("--env-id", default=None,
                   help=f"Gymnasium id (default: {DEFAULT_ENV_ID}; DrillStringLumped-v0 is faster, DrillStringWells-v0 a new well "
                        f"every episode)")
    p.add_argument("--env-kwargs", default=None, metavar="JSON",
                   help="env options as a JSON object, e.g. '{\"downhole\": false}' (see drill_env.envs.config.EnvConfig; "
                        "\"max_episode_steps\" changes the 3000-step time limit)")
    p.add_argument("--tune-env-kwargs", default=None, metavar="JSON",
                   help="tune the controllers for an env with these options changed, e.g. '{\"config\": \"configs/paper.yaml\"}' "
                        "while --env-kwargs simulates another string: mistuned controllers (default: tuned for the simulated env)")
    p.add_argument("--settle", type=float, default=None,
                   help=f"seconds at the start of each episode left out of the stick-slip index, 0 <= settle < episode "
                        f"length (default: {DEFAULT_SETTLE:g}; an episode too short for it is measured over its last 20 s)")
    p.add_argument("--json", default=None, metavar="OUT.json", help="write {policy: {metric: mean, metric_ci95: [lo, hi], ...}}")
    p.add_argument("--csv", default=None, metavar="OUT.csv", help="write one row per policy and episode")
    p.add_argument("--plot", default=None, metavar="OUT.png", help="bit-speed traces of the first (shared) episode and metric bars")
    p.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def main(argv: Iterable[str] | None = None) -> int:
    from .controllers import CONTROLLERS, applicable_controllers, controller_class

    from drill_env._cli import figure_problem, output_file_problem
    from drill_env.config import ConfigError

    p = build_parser()
    a = p.parse_args(None if argv is None else list(argv))
    # checked before any episode runs: the seeds, the settle time, and that every output can be written
    if a.seed < 0:
        p.error(f"--seed {a.seed}: must be >= 0 (episode i is reset with seed + i; Gymnasium seeds are non-negative)")
    settle_given = a.settle is not None
    if not settle_given:
        a.settle = DEFAULT_SETTLE
    if not (math.isfinite(a.settle) and a.settle >= 0):
        p.error(f"--settle {a.settle:g}: must be >= 0 s (valid range: 0 <= settle < episode length)")
    problem = ((output_file_problem(a.json, "--json") if a.json else None) or (output_file_problem(a.csv, "--csv") if a.csv else None)
               or (figure_problem(a.plot, "--plot") if a.plot else None))
    if problem:
        p.error(problem)
    try:
        env_kwargs = _parse_env_kwargs(a.env_kwargs)
        env_id = a.env_id or DEFAULT_ENV_ID
        from drill_env.envs.config import make_env_config

        # validate the env options with a clear message (max_episode_steps is gym.make's time limit, not an env option)
        try:
            ecfg = make_env_config(**env_options(env_kwargs))
        except ConfigError as exc:
            raise ValueError(f"--env-kwargs: {exc}") from None
        names = [c.strip() for c in a.controllers.split(",") if c.strip()]
        if names == ["all"]:
            names = applicable_controllers(ecfg)
            if not ecfg.downhole:
                print("note: 'all' leaves out the controllers that need the downhole observation set (downhole=False)", file=sys.stderr)
            if ecfg.rig == "top_drive" and ecfg.drive != "stiff":
                print(f"note: drive={ecfg.drive!r}: 'all' keeps only the controllers that do not act through the stiff drive", file=sys.stderr)
        unknown = [c for c in names if c not in CONTROLLERS]
        if unknown:
            raise ValueError(f"unknown controller(s) {', '.join(map(repr, unknown))} (available: {', '.join(CONTROLLERS)})")
        for c in names:
            controller_class(c).check_env_config(ecfg)
        tune_kwargs = _parse_env_kwargs(a.tune_env_kwargs, "--tune-env-kwargs") if a.tune_env_kwargs else None
        if tune_kwargs:
            try:
                make_env_config(**env_options({**env_kwargs, **tune_kwargs}))
            except ConfigError as exc:
                raise ValueError(f"--tune-env-kwargs: {exc}") from None
        entries = [controller_entry(c, env_id, env_kwargs, tune_kwargs) for c in names]
        if a.algo and len(a.algo) not in (1, len(a.model)):
            raise ValueError(f"give --algo once or once per --model ({len(a.model)} models, {len(a.algo)} --algo)")
        for i, path in enumerate(a.model):
            algo = a.algo[i] if len(a.algo) == len(a.model) else (a.algo[0] if a.algo else None)
            if a.env_id is None and a.env_kwargs is None:
                entries.append(model_entry(path, algo))  # on its own training env
            else:
                entries.append(model_entry(path, algo, a.env_id, env_kwargs))
        if not entries:
            raise ValueError("nothing to evaluate: give --controllers and/or --model")
        if settle_given:  # a --settle as long as the episodes would leave nothing to measure
            for e in entries:
                cdt = make_env_config(**env_options(e.env_kwargs)).control_dt
                length = episode_seconds(e.env_id, e.env_kwargs, cdt)
                if length is not None and a.settle >= length:
                    p.error(f"--settle {a.settle:g}: leaves nothing of the {length:g} s episodes{'' if e.kind == 'controller' else ' of ' + e.name} "
                            f"to measure (valid range: 0 <= settle < {length:g} s, the episode length)")
        if a.episodes < 1:
            raise ValueError(f"--episodes {a.episodes} must be at least 1")
        ev = evaluate(entries, a.episodes, a.seed, a.settle, progress=not a.no_progress)
    except (ValueError, TypeError, FileNotFoundError, RuntimeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(describe_metrics(ev))
    print()
    print(format_table(ev, markdown=a.markdown))
    if a.json:
        write_json(ev, a.json)
    if a.csv:
        write_csv(ev, a.csv)
    if a.plot:
        plot(ev, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
