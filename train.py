"""Train PPO or SAC on ``DrillString-v0`` / ``DrillStringLumped-v0`` (Stable-Baselines3).

    python train.py --algo ppo                                   # configs/train/ppo.yaml, DrillString-v0
    python train.py --algo sac --config configs/train/sac.yaml --total-timesteps 500000 --out runs/sac_stiff
    python train.py --resume runs/sac_stiff                      # continue from the last checkpoint

Hyperparameters come from a YAML file in the rl-zoo3 layout (top-level key = env id; ``n_timesteps``,
``n_envs``, ``policy``, ``normalize``, ``policy_kwargs``, ``env_kwargs`` and the algorithm's
constructor arguments); command-line flags override it. The same file works with
``python -m rl_zoo3.train --algo ppo --env DrillString-v0 --gym-packages drill_env --conf-file
configs/train/ppo.yaml``.

Training runs on the native batched environment through its SB3 adapter
(:func:`drill_env.sb3.make_sb3_vec_env`, ``--vec-env batched``, the fastest; ``dummy`` and
``subproc`` are the SB3 alternatives) wrapped in ``VecMonitor`` and ``VecNormalize``. An
``EvalCallback`` on held-out scenario seeds (``--eval-seed``, the same scenarios at every
evaluation) keeps the best model with its normalisation statistics; checkpoints (model +
VecNormalize statistics + SAC replay buffer, paired by step count) go to ``checkpoints/``;
TensorBoard logs to ``tb/``. Ctrl-C or ``kill PID`` (SIGTERM; a background job started from a
script ignores SIGINT) saves a checkpoint before exiting, so an interrupted run loses nothing;
``--resume`` continues from the latest checkpoint (a crash loses at most one checkpoint interval).

Run folder (``--out``)::

    config.yaml              resolved configuration (algo, env, hyperparameters, seeds, versions, status)
    hyperparams.yaml         the same hyperparameters in the rl-zoo3 layout (``--conf-file`` of rl_zoo3.train)
    model.zip                final model           vecnormalize.pkl              its statistics
    best_model.zip           best on the eval seeds best_model_vecnormalize.pkl  its statistics
    checkpoints/             model_<N>_steps.zip, model_vecnormalize_<N>_steps.pkl, model_replay_buffer_<N>_steps.pkl (SAC, latest only)
    tb/                      TensorBoard logs (tensorboard --logdir runs)
    evaluations.npz          eval curve (timesteps, results, ep_lengths)   eval_curve.png  its plot
    evaluation.json/.csv/.png/.txt   final evaluation against the classical controllers (agents.evaluate)

Exit codes: 0 done, 2 invalid arguments or configuration, 130 interrupted (checkpoint saved).
"""

from __future__ import annotations

import os

# Both numba (the batched env, OpenMP threading layer) and torch use OpenMP; with the default
# active wait, idle worker threads spin and slow the other library down by 10-50x on a loaded
# 2-core machine (measured). Must be set before either library loads its OpenMP runtime.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import argparse  # noqa: E402
import ast  # noqa: E402
import copy  # noqa: E402
import datetime as _dt  # noqa: E402
import inspect  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402
import shlex  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import yaml  # noqa: E402

ROOT = Path(__file__).resolve().parent
ALGOS = ("ppo", "sac")
VEC_ENVS = ("batched", "dummy", "subproc")
DEFAULT_ENV_ID = "DrillString-v0"
EVAL_SEED = 5_000  # EvalCallback scenarios (model selection): sub-env i is seeded EVAL_SEED + i
FINAL_EVAL_SEED = 10_000  # final evaluation (test) scenarios, distinct from training and EvalCallback seeds
DEFAULT_FINAL_EVAL_EPISODES = 20
CHECKPOINT_PREFIX = "model"

# rl-zoo3 keys that are not constructor arguments of the algorithm
ZOO_KEYS = ("n_timesteps", "n_envs", "policy", "normalize", "policy_kwargs", "env_kwargs")
# constructor arguments that the YAML may not set (the CLI sets them, or they take Python objects)
_RESERVED = {
    "self": None,
    "env": "the environment is built by train.py",
    "_init_setup_model": "internal",
    "tensorboard_log": "train.py logs to <out>/tb",
    "verbose": "use --verbose",
    "seed": "use --seed",
    "device": "use --device",
    "rollout_buffer_class": "Python classes are not supported in the YAML",
    "replay_buffer_class": "Python classes are not supported in the YAML",
    "action_noise": "Python objects are not supported in the YAML",
}
_SCHEDULE_KEYS = ("learning_rate", "clip_range", "clip_range_vf")
_KWARGS_KEYS = ("policy_kwargs", "replay_buffer_kwargs", "rollout_buffer_kwargs")
_NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon")
# names allowed in policy_kwargs strings (``dict(activation_fn=nn.Tanh)``), resolved lazily
_TORCH_NAMES = {
    **{f"nn.{n}": ("torch.nn", n) for n in ("ReLU", "Tanh", "ELU", "LeakyReLU", "GELU", "SiLU", "Sigmoid", "Softplus", "Identity")},
    **{f"optim.{n}": ("torch.optim", n) for n in ("Adam", "AdamW", "RMSprop", "SGD")},
}


class UsageError(Exception):
    """Invalid argument or configuration: reported as ``train.py: error: ...``, exit code 2."""


class TorchName(str):
    """A whitelisted torch name (``nn.Tanh``) kept as text in the config, resolved when building the model."""

    def resolve(self):
        import importlib

        mod, attr = _TORCH_NAMES[str(self)]
        return getattr(importlib.import_module(mod), attr)


def _canonical_torch_name(dotted: str) -> str | None:
    for prefix in ("torch.", "th."):
        if dotted.startswith(prefix):
            dotted = dotted[len(prefix):]
            break
    if dotted.startswith("nn.") or dotted.startswith("optim."):
        return dotted if dotted in _TORCH_NAMES else None
    return None


# ----------------------------------------------------------------------------------------------------
# safe parsing of rl-zoo3 strings ("dict(net_arch=[64, 64], activation_fn=nn.Tanh)")
# ----------------------------------------------------------------------------------------------------
def parse_python_literal(text: str, key: str) -> Any:
    """Parse an rl-zoo3 Python-expression string without ``eval``.

    Allowed: literals (numbers, strings, booleans, None, lists, tuples, dicts), ``dict(k=v, ...)``,
    unary minus, and the torch names ``nn.ReLU``/``nn.Tanh``/... and ``optim.Adam``/... (also with a
    ``th.`` or ``torch.`` prefix), which are kept as :class:`TorchName`.
    """
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise UsageError(f"{key}: cannot parse {text!r}: {exc.msg}") from None

    def dotted(node) -> str | None:
        if isinstance(node, ast.Name):
            return node.id
        if isinstance(node, ast.Attribute):
            base = dotted(node.value)
            return None if base is None else f"{base}.{node.attr}"
        return None

    def ev(node):
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, (ast.List, ast.Tuple)):
            vals = [ev(e) for e in node.elts]
            return vals if isinstance(node, ast.List) else tuple(vals)
        if isinstance(node, ast.Dict):
            if any(k is None for k in node.keys):
                raise UsageError(f"{key}: '**' is not allowed in {text!r}")
            return {ev(k): ev(v) for k, v in zip(node.keys, node.values)}
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":
            if node.args or any(kw.arg is None for kw in node.keywords):
                raise UsageError(f"{key}: only dict(name=value, ...) is allowed in {text!r}")
            return {kw.arg: ev(kw.value) for kw in node.keywords}
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                return -v if isinstance(node.op, ast.USub) else v
        name = dotted(node)
        if name is not None:
            canon = _canonical_torch_name(name)
            if canon is not None:
                return TorchName(canon)
            if name in ("true", "false"):
                return name == "true"
        allowed = ", ".join(sorted(_TORCH_NAMES))
        raise UsageError(f"{key}: unsupported expression {ast.unparse(node)!r} in {text!r} "
                         f"(allowed: literals, dict(name=value, ...), and the names {allowed})")

    return ev(tree.body)


def _torch_names_in(obj: Any, key: str) -> Any:
    """Turn strings naming whitelisted torch objects (in YAML mappings) into :class:`TorchName`."""
    if isinstance(obj, dict):
        return {k: _torch_names_in(v, key) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(_torch_names_in(v, key) for v in obj)
    if isinstance(obj, str) and not isinstance(obj, TorchName):
        canon = _canonical_torch_name(obj)
        if canon is not None:
            return TorchName(canon)
    return obj


def _resolve_torch_names(obj: Any) -> Any:
    if isinstance(obj, TorchName):
        return obj.resolve()
    if isinstance(obj, dict):
        return {k: _resolve_torch_names(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_resolve_torch_names(v) for v in obj]
    if isinstance(obj, tuple):
        return tuple(_resolve_torch_names(v) for v in obj)
    return obj


def to_zoo_string(obj: Any) -> str:
    """Inverse of :func:`parse_python_literal` for dicts: ``dict(net_arch=[64, 64], activation_fn=nn.Tanh)``."""
    if isinstance(obj, TorchName):
        return str(obj)
    if isinstance(obj, dict):
        if all(isinstance(k, str) and k.isidentifier() for k in obj):
            return "dict(" + ", ".join(f"{k}={to_zoo_string(v)}" for k, v in obj.items()) + ")"
        return "{" + ", ".join(f"{to_zoo_string(k)}: {to_zoo_string(v)}" for k, v in obj.items()) + "}"
    if isinstance(obj, list):
        return "[" + ", ".join(to_zoo_string(v) for v in obj) + "]"
    if isinstance(obj, tuple):
        return "(" + ", ".join(to_zoo_string(v) for v in obj) + ("," if len(obj) == 1 else "") + ")"
    return repr(obj)


def _plain(obj: Any) -> Any:
    """YAML/JSON-safe copy (TorchName -> str, tuple -> list)."""
    if isinstance(obj, str):  # also TorchName and torch's TorchVersion
        return str(obj)
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalars
        return obj.item()
    return obj


# ----------------------------------------------------------------------------------------------------
# configuration
# ----------------------------------------------------------------------------------------------------
def algo_class(algo: str):
    from stable_baselines3 import PPO, SAC

    return {"ppo": PPO, "sac": SAC}[algo]


def algo_hyperparameter_names(algo: str) -> list[str]:
    """Constructor arguments of the algorithm that the YAML may set."""
    params = inspect.signature(algo_class(algo).__init__).parameters
    return [p for p in params if p not in _RESERVED and p != "policy"]


def default_config_path(algo: str) -> Path:
    return ROOT / "configs" / "train" / f"{algo}.yaml"


def read_config_file(path: str | Path, env_id: str) -> dict[str, Any]:
    """The section of ``env_id`` (or ``default``) of an rl-zoo3-layout YAML file."""
    p = Path(path)
    if not p.is_file():
        raise UsageError(f"config file {str(path)!r} not found")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise UsageError(f"config file {str(path)!r} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not data:
        raise UsageError(f"config file {str(path)!r} must map env ids to hyperparameter mappings (rl-zoo3 layout)")
    if env_id in data:
        section = data[env_id]
    elif "default" in data:
        section = data["default"]
    else:
        raise UsageError(f"config file {str(path)!r} has no section for {env_id!r} (sections: {', '.join(map(str, data))})")
    if section is None:
        section = {}
    if not isinstance(section, dict):
        raise UsageError(f"config file {str(path)!r}: section {env_id!r} must be a mapping")
    return dict(section)


def parse_normalize(value: Any) -> dict[str, Any] | None:
    """rl-zoo3 ``normalize``: bool, mapping or ``"dict(norm_obs=True, norm_reward=False)"``; None = off."""
    if isinstance(value, str):
        low = value.strip().lower()
        if low in ("true", "false"):
            value = low == "true"
        else:
            value = parse_python_literal(value, "normalize")
    if value is None or value is False:
        return None
    if value is True:
        return {"norm_obs": True, "norm_reward": True}
    if not isinstance(value, dict):
        raise UsageError(f"normalize = {value!r} must be true/false or a mapping of {', '.join(_NORMALIZE_KEYS)}")
    bad = [k for k in value if k not in _NORMALIZE_KEYS]
    if bad:
        raise UsageError(f"normalize: unknown key {bad[0]!r} (valid: {', '.join(_NORMALIZE_KEYS)})")
    out = {"norm_obs": True, "norm_reward": True}
    out.update(value)
    return out


def parse_schedule(key: str, value: Any) -> Any:
    """A number or the rl-zoo3 ``"lin_<start>"`` linear schedule (to 0 at the end of training)."""
    if isinstance(value, bool):
        raise UsageError(f"{key} = {value!r} must be a number or 'lin_<value>'")
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, str):
        m = re.fullmatch(r"lin_([-+0-9.eE]+)", value.strip())
        if m:
            try:
                float(m.group(1))
                return value.strip()
            except ValueError:
                pass
        try:
            return float(value)
        except ValueError:
            pass
    raise UsageError(f"{key} = {value!r} must be a number or 'lin_<value>' (linear schedule to 0)")


def build_schedule(value: Any):
    from stable_baselines3.common.utils import ConstantSchedule, LinearSchedule

    if isinstance(value, str):
        return LinearSchedule(float(value.split("_", 1)[1]), 0.0, 1.0)
    if value < 0:  # e.g. clip_range_vf = -1 (disabled) is passed through
        return value
    return ConstantSchedule(float(value))


def validate_section(algo: str, section: dict[str, Any], source: str) -> dict[str, Any]:
    """Check keys and parse the rl-zoo3 string forms; returns a normalised (plain) copy."""
    valid_hp = algo_hyperparameter_names(algo)
    valid = list(ZOO_KEYS) + [k for k in valid_hp if k not in ZOO_KEYS]
    out: dict[str, Any] = {}
    for key, value in section.items():
        if key in _RESERVED and _RESERVED[key] is not None:
            raise UsageError(f"{source}: key {key!r} cannot be set in the config ({_RESERVED[key]})")
        if key not in valid:
            raise UsageError(f"{source}: unknown key {key!r} for {algo} (valid keys: {', '.join(valid)})")
        if key in ("n_timesteps", "n_envs"):
            try:
                iv = int(float(value))
            except (TypeError, ValueError):
                raise UsageError(f"{source}: {key} = {value!r} must be a positive integer") from None
            if iv < 1 or iv != float(value):
                raise UsageError(f"{source}: {key} = {value!r} must be a positive integer")
            value = iv
        elif key == "policy":
            if value not in ("MlpPolicy",):
                raise UsageError(f"{source}: policy = {value!r} is not supported (valid: 'MlpPolicy'; the observation is a vector)")
        elif key == "normalize":
            value = parse_normalize(value)
            value = False if value is None else value
        elif key == "env_kwargs":
            if isinstance(value, str):
                value = parse_python_literal(value, key)
            if value is None:
                value = {}
            if not isinstance(value, dict):
                raise UsageError(f"{source}: env_kwargs must be a mapping")
        elif key in _KWARGS_KEYS:
            if isinstance(value, str):
                value = parse_python_literal(value, key)
            if value is None:
                value = {}
            if not isinstance(value, dict):
                raise UsageError(f"{source}: {key} must be a mapping or a 'dict(...)' string")
            value = _torch_names_in(value, key)
        elif key in _SCHEDULE_KEYS:
            value = parse_schedule(key, value)
        elif key == "train_freq" and isinstance(value, list):
            value = tuple(value)
        out[key] = value
    return out


def zoo_section(resolved: dict[str, Any]) -> dict[str, Any]:
    """The resolved configuration as one rl-zoo3 section (``hyperparams.yaml``)."""
    sec: dict[str, Any] = {"n_timesteps": resolved["total_timesteps"], "n_envs": resolved["n_envs"], "policy": resolved["policy"]}
    norm = resolved["normalize"]
    sec["normalize"] = False if not norm else to_zoo_string({k: v for k, v in norm.items() if k != "gamma"})
    if resolved.get("policy_kwargs"):
        sec["policy_kwargs"] = to_zoo_string(resolved["policy_kwargs"])
    if resolved.get("env_kwargs"):
        sec["env_kwargs"] = _plain(resolved["env_kwargs"])
    for k, v in resolved["hyperparams"].items():
        sec[k] = to_zoo_string(v) if k in _KWARGS_KEYS else _plain(v)
    return sec


def versions() -> dict[str, str]:
    import gymnasium
    import numba
    import numpy
    import stable_baselines3
    import torch

    import drill_env

    v = {"python": sys.version.split()[0], "numpy": numpy.__version__, "torch": torch.__version__,
         "stable_baselines3": stable_baselines3.__version__, "gymnasium": gymnasium.__version__,
         "numba": numba.__version__, "drill_env": drill_env.__version__}
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        if commit.returncode == 0:
            v["git_commit"] = commit.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    return v


def resolve_config(args: argparse.Namespace) -> dict[str, Any]:
    """YAML section + CLI overrides -> the resolved configuration (plain data, saved as config.yaml)."""
    from drill_env.envs.core import observation_names

    algo = args.algo
    env_id = args.env_id or DEFAULT_ENV_ID
    cfg_path = Path(args.config) if args.config else default_config_path(algo)
    section = validate_section(algo, read_config_file(cfg_path, env_id), str(cfg_path))
    if args.hyperparams:
        section.update(validate_section(algo, args.hyperparams, "--hyperparams"))
    env_kwargs = dict(section.pop("env_kwargs", {}) or {})
    if args.env_kwargs:
        env_kwargs.update(args.env_kwargs)
    _check_env_kwargs(env_id, env_kwargs)
    total = args.total_timesteps or section.pop("n_timesteps", None)
    section.pop("n_timesteps", None)
    if total is None:
        raise UsageError(f"no total timesteps: set n_timesteps in {cfg_path} or pass --total-timesteps")
    n_envs = args.n_envs or section.pop("n_envs", None) or 1
    section.pop("n_envs", None)
    policy = section.pop("policy", "MlpPolicy")
    normalize = section.pop("normalize", False)
    if normalize and "gamma" in section and "gamma" not in normalize:
        normalize = dict(normalize, gamma=section["gamma"])  # as rl-zoo3: reward normalisation uses the algorithm's gamma
    policy_kwargs = section.pop("policy_kwargs", {}) or {}
    eval_freq = args.eval_freq if args.eval_freq is not None else max(n_envs, _round_to(total // 40, n_envs))
    ckpt_freq = args.checkpoint_freq if args.checkpoint_freq is not None else max(n_envs, _round_to(total // 20, n_envs))
    return {
        "algo": algo,
        "env_id": env_id,
        "env_kwargs": _plain(env_kwargs),
        # the observation layout the model learns on (a later env version may add entries)
        "observation_names": observation_names(bool(env_kwargs.get("downhole", True))),
        "seed": args.seed,
        "total_timesteps": int(total),
        "n_envs": int(n_envs),
        "vec_env": args.vec_env,
        "policy": policy,
        "normalize": _plain(normalize) if normalize else False,
        "policy_kwargs": policy_kwargs,
        "hyperparams": section,
        "eval": {"freq": int(eval_freq), "episodes": args.eval_episodes, "seed": args.eval_seed},
        "checkpoint_freq": int(ckpt_freq),
        "final_eval": {"enabled": args.final_eval is not False,
                       "episodes": args.final_eval_episodes if args.final_eval_episodes is not None else DEFAULT_FINAL_EVAL_EPISODES,
                       "seed": args.final_eval_seed if args.final_eval_seed is not None else FINAL_EVAL_SEED},
        "time_limit_min": args.time_limit,
        "device": args.device,
        "torch_threads": args.torch_threads,
        "numba_threads": args.numba_threads,
        "source_config": _rel(cfg_path),
    }


def _rel(p: Path) -> str:
    try:
        return str(p.resolve().relative_to(ROOT))
    except ValueError:
        return str(p)


def _round_to(x: int, n: int) -> int:
    return max(n, int(round(x / n)) * n)


def _check_env_kwargs(env_id: str, env_kwargs: dict[str, Any]) -> None:
    import gymnasium as gym

    import drill_env  # noqa: F401
    from drill_env.envs.config import make_env_config

    if env_id not in gym.registry:
        ids = [k for k in gym.registry if k.startswith("DrillString")]
        raise UsageError(f"--env-id {env_id!r} is not registered (drill-env ids: {', '.join(ids)})")
    kw = dict(env_kwargs)
    mes = kw.pop("max_episode_steps", None)
    if mes is not None and (not isinstance(mes, int) or isinstance(mes, bool) or mes < 1):
        raise UsageError(f"env_kwargs: max_episode_steps = {mes!r} must be a positive integer")
    kw.pop("render_mode", None)
    spec_kwargs = dict(gym.spec(env_id).kwargs)
    spec_kwargs.update(kw)
    try:
        make_env_config(**spec_kwargs)
    except Exception as exc:  # drill_env.ConfigError
        raise UsageError(f"env_kwargs: {exc}") from None


def config_to_yaml(resolved: dict[str, Any]) -> str:
    out = copy.deepcopy(resolved)
    out["policy_kwargs"] = to_zoo_string(resolved["policy_kwargs"]) if resolved["policy_kwargs"] else {}
    hp = {}
    for k, v in resolved["hyperparams"].items():
        hp[k] = to_zoo_string(v) if k in _KWARGS_KEYS else _plain(v)
    out["hyperparams"] = hp
    return yaml.safe_dump(_plain(out), sort_keys=False)


def load_run_config(run_dir: Path) -> dict[str, Any]:
    """Read ``config.yaml`` of a run and parse its zoo strings back (for --resume)."""
    p = run_dir / "config.yaml"
    if not p.is_file():
        raise UsageError(f"--resume {str(run_dir)!r}: no config.yaml in the run folder (not a train.py run?)")
    cfg = yaml.safe_load(p.read_text())
    algo = cfg["algo"]
    hp = validate_section(algo, cfg.get("hyperparams") or {}, f"{p} (hyperparams)")
    cfg["hyperparams"] = hp
    pk = cfg.get("policy_kwargs") or {}
    cfg["policy_kwargs"] = _torch_names_in(parse_python_literal(pk, "policy_kwargs") if isinstance(pk, str) else pk, "policy_kwargs")
    return cfg


# ----------------------------------------------------------------------------------------------------
# environments
# ----------------------------------------------------------------------------------------------------
def _make_single(env_id: str, env_kwargs: dict[str, Any]):
    import gymnasium as gym

    import drill_env  # noqa: F401  (registration in subprocess workers)

    return gym.make(env_id, **env_kwargs)


def make_vec_env(kind: str, env_id: str, n_envs: int, seed: int, env_kwargs: dict[str, Any]):
    """Training / evaluation VecEnv (``batched`` native adapter, or SB3 ``dummy`` / ``subproc``), seeded."""
    from functools import partial

    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    if kind == "batched":
        from drill_env.sb3 import make_sb3_vec_env

        return make_sb3_vec_env(env_id, num_envs=n_envs, seed=seed, **env_kwargs)
    fns = [partial(_make_single, env_id, dict(env_kwargs)) for _ in range(n_envs)]
    venv = DummyVecEnv(fns) if kind == "dummy" else SubprocVecEnv(fns)
    venv.seed(seed)
    return venv


def _reseed_wrapper():
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class ReseedOnReset(VecEnvWrapper):
        """Re-seed at every ``reset()``: each evaluation replays the same held-out scenarios."""

        def __init__(self, venv, seed: int):
            super().__init__(venv)
            self._eval_seed = seed

        def reset(self):
            self.venv.seed(self._eval_seed)
            return self.venv.reset()

        def step_wait(self):
            return self.venv.step_wait()

    return ReseedOnReset


def build_envs(cfg: dict[str, Any], seed: int, eval_env: bool = True):
    """(training env, evaluation env or None), both VecMonitor + VecNormalize when configured."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    kw = cfg["env_kwargs"]
    venv = VecMonitor(make_vec_env(cfg["vec_env"], cfg["env_id"], cfg["n_envs"], seed, kw))
    norm = cfg["normalize"]
    if norm:
        venv = VecNormalize(venv, training=True, **norm)
    ev = None
    if eval_env and cfg["eval"]["freq"] > 0:
        n_eval = max(1, min(cfg["eval"]["episodes"], 16))
        base = make_vec_env(cfg["vec_env"], cfg["env_id"], n_eval, cfg["eval"]["seed"], kw)
        ev = VecMonitor(_reseed_wrapper()(base, cfg["eval"]["seed"]))
        if norm:
            ev = VecNormalize(ev, training=False, norm_obs=norm.get("norm_obs", True), norm_reward=False,
                              clip_obs=norm.get("clip_obs", 10.0), epsilon=norm.get("epsilon", 1e-8))
    return venv, ev


# ----------------------------------------------------------------------------------------------------
# callbacks
# ----------------------------------------------------------------------------------------------------
def _callbacks(cfg: dict[str, Any], run_dir: Path, eval_env, progress_bar: bool, resumed: bool):
    import numpy as np
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback, EvalCallback

    n_envs = cfg["n_envs"]

    class PrunedCheckpoint(CheckpointCallback):
        """CheckpointCallback that keeps only the latest replay buffer (it is large) and can save on demand."""

        def _on_step(self) -> bool:
            if self.n_calls % self.save_freq == 0:
                self.save_now()
            return True

        def save_now(self) -> None:
            self.num_timesteps = self.model.num_timesteps
            save_checkpoint(self.model, Path(self.save_path), self.num_timesteps, self.save_replay_buffer)

    class SaveStatsOnBest(BaseCallback):
        def _on_step(self) -> bool:
            vn = self.model.get_vec_normalize_env()
            if vn is not None:
                vn.save(str(run_dir / "best_model_vecnormalize.pkl"))
            return True

    class Eval(EvalCallback):
        """EvalCallback that also evaluates before training (step 0) and survives --resume."""

        def _on_training_start(self) -> None:
            f = run_dir / "evaluations.npz"
            if resumed and f.is_file():
                d = np.load(f)
                self.evaluations_timesteps = [int(t) for t in d["timesteps"]]
                self.evaluations_results = [list(r) for r in d["results"]]
                self.evaluations_length = [list(r) for r in d["ep_lengths"]]
                if len(self.evaluations_results):
                    self.best_mean_reward = float(max(np.mean(r) for r in self.evaluations_results))
            elif self.model.num_timesteps == 0:
                self._on_step()  # n_calls == 0: evaluates the initial policy

    class EpisodeMetrics(BaseCallback):
        """Mean per-interval drilling metrics of each rollout, to TensorBoard (drill/...)."""

        KEYS = ("stick_slip_index", "stuck_fraction", "rop_m_per_h", "bit_rpm_mean")

        def _on_training_start(self) -> None:
            self._sums = dict.fromkeys(self.KEYS, 0.0)
            self._n = 0

        def _on_step(self) -> bool:
            for info in self.locals.get("infos", ()):
                for k in self.KEYS:
                    v = info.get(k)
                    if v is not None:
                        self._sums[k] += v
                self._n += 1
            return True

        def _on_rollout_end(self) -> None:  # PPO: every rollout; SAC: every ~20k env steps
            if cfg["algo"] != "sac" or self._n >= 20_000:
                self._flush()

        def _flush(self) -> None:
            if self._n:
                for k in self.KEYS:
                    self.logger.record(f"drill/{k}", self._sums[k] / self._n)
            self._sums = dict.fromkeys(self.KEYS, 0.0)
            self._n = 0

    class TimeLimit(BaseCallback):
        """Stop training (as finished: final model saved) after ``time_limit_min`` minutes of learning."""

        def _on_training_start(self) -> None:
            self._t_end = time.perf_counter() + 60.0 * cfg["time_limit_min"]

        def _on_step(self) -> bool:
            if time.perf_counter() < self._t_end:
                return True
            print(f"\ntime limit of {cfg['time_limit_min']:g} min reached at {self.model.num_timesteps:,} steps", flush=True)
            cfg["time_limit_reached"] = True
            return False

    ckpt = PrunedCheckpoint(save_freq=max(1, cfg["checkpoint_freq"] // n_envs), save_path=str(run_dir / "checkpoints"),
                            name_prefix=CHECKPOINT_PREFIX, save_replay_buffer=cfg["algo"] == "sac", save_vecnormalize=True)
    cbs = [ckpt, EpisodeMetrics()]
    if cfg.get("time_limit_min"):
        cbs.append(TimeLimit())
    if eval_env is not None:
        cbs.append(Eval(eval_env, n_eval_episodes=cfg["eval"]["episodes"], eval_freq=max(1, cfg["eval"]["freq"] // n_envs),
                        log_path=str(run_dir), best_model_save_path=str(run_dir), deterministic=True, verbose=1,
                        callback_on_new_best=SaveStatsOnBest()))
    if progress_bar:
        try:
            from stable_baselines3.common.callbacks import ProgressBarCallback

            cbs.append(ProgressBarCallback())
        except ImportError as exc:  # tqdm / rich missing
            print(f"train.py: no progress bar ({exc})", file=sys.stderr)
    return CallbackList(cbs), ckpt


def checkpoint_paths(ckpt_dir: Path, steps: int) -> dict[str, Path]:
    return {
        "model": ckpt_dir / f"{CHECKPOINT_PREFIX}_{steps}_steps.zip",
        "vecnormalize": ckpt_dir / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps}_steps.pkl",
        "replay_buffer": ckpt_dir / f"{CHECKPOINT_PREFIX}_replay_buffer_{steps}_steps.pkl",
    }


def save_checkpoint(model, ckpt_dir: Path, steps: int, replay_buffer: bool) -> None:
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


# ----------------------------------------------------------------------------------------------------
# outputs
# ----------------------------------------------------------------------------------------------------
def plot_eval_curve(run_dir: Path, title: str = "") -> Path | None:
    """``eval_curve.png`` from ``evaluations.npz`` (mean ± std and min–max over the eval episodes)."""
    import numpy as np

    f = run_dir / "evaluations.npz"
    if not f.is_file():
        return None
    d = np.load(f)
    t, r = d["timesteps"], d["results"]
    if len(t) == 0:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mean, std = r.mean(axis=1), r.std(axis=1)
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    ax.fill_between(t, r.min(axis=1), r.max(axis=1), color="C0", alpha=0.12, label="min–max")
    ax.fill_between(t, mean - std, mean + std, color="C0", alpha=0.25, label="± std")
    ax.plot(t, mean, "o-", color="C0", ms=3, label=f"mean over {r.shape[1]} held-out scenarios")
    i = int(np.argmax(mean))
    ax.plot(t[i], mean[i], "*", color="C3", ms=12, label=f"best {mean[i]:.1f} at {t[i]:,} steps")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return (deterministic)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out = run_dir / "eval_curve.png"
    fig.savefig(out)
    plt.close(fig)
    return out


# options that define how the agent acts (its drive, interval, time limit): the classical controllers
# are evaluated on their own drive (the stiff one) at the default interval; every other option
# (scenario ranges, physics, observations, reward weights) is shared so the scenarios are paired
AGENT_ONLY_ENV_KEYS = ("max_episode_steps", "drive", "control_dt", "action_mode")


def final_evaluation(run_dir: str | Path, episodes: int = 20, seed: int = FINAL_EVAL_SEED, controllers: str = "all",
                     quiet: bool = False) -> dict[str, Any] | None:
    """Evaluate the run's model against the classical controllers with ``python -m agents.evaluate``.

    The model is the one :func:`agents.sb3_policy.load_policy` picks for the folder (``best_model.zip``
    with its statistics), on the env it was trained on; the controllers (``all`` = every classical
    controller the observations allow) run on the run's env options less ``AGENT_ONLY_ENV_KEYS``.
    Episodes are seeded ``seed, seed + 1, ...`` (held out from training and from the EvalCallback,
    ``EVAL_SEED``). Writes ``evaluation.json``, ``evaluation.csv`` and ``evaluation.png`` in
    ``run_dir`` and prints the table; returns the parsed JSON, or None when ``agents.evaluate`` is
    not available or fails (with a message; training results are kept either way).
    """
    import importlib.util

    run_dir = Path(run_dir)
    try:
        available = importlib.util.find_spec("agents.evaluate") is not None
    except (ImportError, ValueError):
        available = False
    if not available:
        print("train.py: final evaluation skipped: agents.evaluate is not available", file=sys.stderr)
        return None
    cfg = yaml.safe_load((run_dir / "config.yaml").read_text())
    ctrl_kwargs = {k: v for k, v in (cfg.get("env_kwargs") or {}).items() if k not in AGENT_ONLY_ENV_KEYS}
    cmd = [sys.executable, "-m", "agents.evaluate", "--controllers", controllers, "--model", str(run_dir), "--algo", cfg["algo"],
           "--episodes", str(episodes), "--seed", str(seed), "--env-id", cfg["env_id"],
           "--json", str(run_dir / "evaluation.json"), "--csv", str(run_dir / "evaluation.csv"),
           "--plot", str(run_dir / "evaluation.png")]
    if ctrl_kwargs:
        cmd += ["--env-kwargs", json.dumps(ctrl_kwargs)]
    if quiet:
        cmd.append("--no-progress")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.setdefault("MPLBACKEND", "Agg")
    if not quiet:
        print("final evaluation:", shlex.join(cmd), flush=True)
    res = subprocess.run(cmd, env=env, cwd=str(ROOT), capture_output=True, text=True)
    if res.returncode != 0:
        print(f"train.py: final evaluation failed (exit code {res.returncode}): {res.stderr.strip()[-3000:]}", file=sys.stderr)
        return None
    (run_dir / "evaluation.txt").write_text(res.stdout)
    if not quiet:
        print(res.stdout, flush=True)
    f = run_dir / "evaluation.json"
    return json.loads(f.read_text()) if f.is_file() else {}


# ----------------------------------------------------------------------------------------------------
# training
# ----------------------------------------------------------------------------------------------------
def _derived_seed(seed: int, steps: int) -> int:
    """Env / model seed of a session: ``seed`` for a fresh run, a derived one for a resumed run (new scenarios)."""
    if steps == 0:
        return seed
    import numpy as np

    return int(np.random.SeedSequence([seed, steps]).generate_state(1)[0] % (2**31 - 1))


def _set_threads(cfg: dict[str, Any]) -> None:
    import torch

    torch.set_num_threads(cfg["torch_threads"])
    try:
        import numba

        numba.set_num_threads(max(1, min(cfg["numba_threads"], numba.config.NUMBA_NUM_THREADS)))
    except (ImportError, ValueError):
        pass


def _model_kwargs(cfg: dict[str, Any]) -> dict[str, Any]:
    hp = {}
    for k, v in cfg["hyperparams"].items():
        if k in _SCHEDULE_KEYS:
            hp[k] = build_schedule(v)
        elif k in _KWARGS_KEYS:
            hp[k] = _resolve_torch_names(v)
        else:
            hp[k] = v
    return hp


def _write_config(run_dir: Path, cfg: dict[str, Any]) -> None:
    (run_dir / "config.yaml").write_text(config_to_yaml(cfg))
    zoo = {cfg["env_id"]: zoo_section(cfg)}
    header = ("# Resolved hyperparameters of this run in the rl-zoo3 layout:\n"
              f"#   python -m rl_zoo3.train --algo {cfg['algo']} --env {cfg['env_id']} --gym-packages drill_env "
              f"--conf-file {run_dir / 'hyperparams.yaml'}\n")
    (run_dir / "hyperparams.yaml").write_text(header + yaml.safe_dump(zoo, sort_keys=False))


class _Interrupted(Exception):
    pass


def train(cfg: dict[str, Any], run_dir: Path, resume: bool = False, progress_bar: bool = True, final_eval: bool = True,
          verbose: int = 0) -> int:
    """Run (or continue) a training described by a resolved configuration; returns the exit code."""
    import numpy as np
    from stable_baselines3.common.vec_env import VecNormalize

    _set_threads(cfg)
    cls = algo_class(cfg["algo"])
    ckpt_dir = run_dir / "checkpoints"
    start_steps = 0
    if resume:
        start_steps = latest_checkpoint(ckpt_dir) or 0
    sess_seed = _derived_seed(cfg["seed"], start_steps)
    venv, eval_env = build_envs(cfg, sess_seed)
    if resume:
        p = checkpoint_paths(ckpt_dir, start_steps)
        if cfg["normalize"]:
            if not p["vecnormalize"].is_file():
                raise UsageError(f"--resume: {p['vecnormalize']} is missing (statistics of the checkpoint at {start_steps} steps)")
            venv = VecNormalize.load(str(p["vecnormalize"]), venv.venv)
            venv.training = True
        custom = {k: build_schedule(v) for k, v in cfg["hyperparams"].items() if k in _SCHEDULE_KEYS}
        if "learning_rate" in custom:
            custom["lr_schedule"] = custom["learning_rate"]
        model = cls.load(str(p["model"]), env=venv, device=cfg["device"], custom_objects=custom,
                         tensorboard_log=str(run_dir / "tb"), verbose=verbose)
        model.set_random_seed(sess_seed)
        if cfg["algo"] == "sac":
            if p["replay_buffer"].is_file():
                model.load_replay_buffer(str(p["replay_buffer"]))
            else:
                print(f"train.py: warning: no replay buffer for the checkpoint at {start_steps} steps; continuing with an empty one",
                      file=sys.stderr)
        print(f"resuming {run_dir} at {model.num_timesteps:,} / {cfg['total_timesteps']:,} steps", flush=True)
    else:
        model = cls(cfg["policy"], venv, seed=cfg["seed"], device=cfg["device"], verbose=verbose,
                    tensorboard_log=str(run_dir / "tb"), policy_kwargs=_resolve_torch_names(cfg["policy_kwargs"]) or None,
                    **_model_kwargs(cfg))
    remaining = cfg["total_timesteps"] - model.num_timesteps
    callbacks, ckpt = _callbacks(cfg, run_dir, eval_env, progress_bar, resumed=resume)
    status = {"started": _dt.datetime.now().isoformat(timespec="seconds"), "start_timesteps": int(model.num_timesteps)}
    t0 = time.perf_counter()

    def on_sigterm(signum, frame):  # turn `kill` into a clean checkpointed stop
        raise _Interrupted()

    old = signal.signal(signal.SIGTERM, on_sigterm) if _is_main_thread() else None
    code = 0
    try:
        if remaining > 0:
            model.learn(remaining, callback=callbacks, reset_num_timesteps=not resume and model.num_timesteps == 0,
                        tb_log_name=cfg["algo"].upper(), progress_bar=False)
        else:
            print(f"{run_dir}: already at {model.num_timesteps:,} >= total {cfg['total_timesteps']:,} steps", flush=True)
    except (KeyboardInterrupt, _Interrupted):
        code = 130
        print(f"\ninterrupted at {model.num_timesteps:,} steps: saving a checkpoint", file=sys.stderr, flush=True)
    finally:
        if old is not None:
            signal.signal(signal.SIGTERM, old)
    save_checkpoint(model, ckpt_dir, model.num_timesteps, cfg["algo"] == "sac")
    elapsed = time.perf_counter() - t0
    sps = (model.num_timesteps - status["start_timesteps"]) / max(elapsed, 1e-9)
    if code == 0:
        model.save(str(run_dir / "model.zip"))
        vn = model.get_vec_normalize_env()
        if vn is not None:
            vn.save(str(run_dir / "vecnormalize.pkl"))
    sessions = cfg.setdefault("sessions", [])
    sessions.append({**status, "end_timesteps": int(model.num_timesteps), "wall_time_s": round(elapsed, 1),
                     "env_steps_per_s": round(sps, 1), "finished": code == 0,
                     "stopped_by": "interrupt" if code else ("time_limit" if cfg.pop("time_limit_reached", False) else "total_timesteps")})
    cfg["num_timesteps"] = int(model.num_timesteps)
    _write_config(run_dir, cfg)
    plot_eval_curve(run_dir, title=f"{cfg['algo'].upper()} on {cfg['env_id']} ({run_dir.name})")
    venv.close()
    if eval_env is not None:
        eval_env.close()
    print(f"{'stopped' if code else 'done'}: {model.num_timesteps:,} steps in {elapsed:.0f} s ({sps:,.0f} env steps/s); run folder {run_dir}",
          flush=True)
    if code == 0 and final_eval:
        fe = cfg["final_eval"]
        final_evaluation(run_dir, episodes=fe["episodes"], seed=fe["seed"])
    return code


def _is_main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


# ----------------------------------------------------------------------------------------------------
# command line
# ----------------------------------------------------------------------------------------------------
def _positive_int(text: str) -> int:
    try:
        v = int(float(text))
        if v != float(text):
            raise ValueError
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text} must be a positive integer (>= 1)")
    return v


def _nonneg_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"{text} must be >= 0")
    return v


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"{text} must be a positive number")
    return v


def _json_mapping(text: str) -> dict[str, Any]:
    try:
        v = json.loads(text)
    except json.JSONDecodeError as exc:
        raise argparse.ArgumentTypeError(f"not valid JSON ({exc.msg}): {text!r}") from None
    if not isinstance(v, dict):
        raise argparse.ArgumentTypeError(f"must be a JSON object, e.g. '{{\"drive\": \"z_torque\"}}', got {text!r}")
    return v


def _hyperparam(text: str) -> tuple[str, Any]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"{text!r} must be KEY=VALUE")
    k, v = text.split("=", 1)
    k = k.strip()
    try:
        val = parse_python_literal(v, k)
    except UsageError:
        val = v  # a plain string (e.g. lin_3e-4, MlpPolicy)
    if isinstance(val, TorchName):
        val = str(val)
    return k, val


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="train.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_argument_group("what to train")
    g.add_argument("--algo", choices=ALGOS, help="algorithm (required unless --resume)")
    g.add_argument("--config", metavar="YAML", help="hyperparameters, rl-zoo3 layout (default: configs/train/<algo>.yaml)")
    g.add_argument("--env-id", metavar="ID", help=f"environment id, also the YAML section (default: {DEFAULT_ENV_ID})")
    g.add_argument("--env-kwargs", type=_json_mapping, metavar="JSON",
                   help="env options merged over the YAML env_kwargs, e.g. '{\"drive\": \"z_torque\", \"control_dt\": 0.1}' "
                        "(max_episode_steps is accepted too)")
    g.add_argument("--hyperparams", type=_hyperparam, nargs="+", metavar="KEY=VALUE",
                   help="override YAML keys, e.g. learning_rate=1e-4 n_steps=128 'policy_kwargs=dict(net_arch=[32, 32])'")
    g.add_argument("--total-timesteps", type=_positive_int, metavar="N", help="env steps in total (default: n_timesteps of the YAML)")
    g.add_argument("--n-envs", type=_positive_int, metavar="K", help="parallel environments (default: n_envs of the YAML)")
    g.add_argument("--seed", type=_nonneg_int, help="seed of the model and of the training scenarios (env i: seed + i) (default: 0)")
    g.add_argument("--vec-env", choices=VEC_ENVS,
                   help="batched: native numba batch through drill_env.sb3 (fastest); dummy: SB3 DummyVecEnv; subproc: SB3 "
                        "SubprocVecEnv, one process per env (slow on 2 cores) (default: batched)")
    g = ap.add_argument_group("run folder")
    g.add_argument("--out", metavar="DIR", help="run folder (default: runs/<algo>_<env-id>_s<seed>); must not hold a run already")
    g.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its latest checkpoint (its config.yaml is used; "
                                                   "only --total-timesteps and the display/eval flags may change)")
    g = ap.add_argument_group("evaluation and checkpoints")
    g.add_argument("--eval-freq", type=_nonneg_int, metavar="N", help="EvalCallback every N env steps, 0 = off (default: total/40)")
    g.add_argument("--eval-episodes", type=_positive_int, metavar="N", help="held-out scenarios per evaluation (default: 16)")
    g.add_argument("--eval-seed", type=_nonneg_int, metavar="S",
                   help=f"seed of the EvalCallback scenarios, the same at every evaluation (default: {EVAL_SEED})")
    g.add_argument("--checkpoint-freq", type=_positive_int, metavar="N", help="checkpoint every N env steps (default: total/20)")
    g.add_argument("--final-eval", action=argparse.BooleanOptionalAction, default=None,
                   help="run (or, --no-final-eval, skip) the final evaluation against the classical controllers when training "
                        "ends (default: run it; on --resume: as the run was started)")
    g.add_argument("--final-eval-episodes", type=_positive_int, default=None, metavar="N",
                   help=f"scenarios of the final evaluation (default: {DEFAULT_FINAL_EVAL_EPISODES}; on --resume: the run's)")
    g.add_argument("--final-eval-seed", type=_nonneg_int, default=None, metavar="S",
                   help=f"first scenario seed of the final evaluation (default: {FINAL_EVAL_SEED}; on --resume: the run's)")
    g = ap.add_argument_group("execution")
    g.add_argument("--time-limit", type=_positive_float, metavar="MIN",
                   help="stop learning after MIN minutes of this session (saved like a finished run; --resume continues)")
    g.add_argument("--device", default="cpu", help="torch device (default: cpu)")
    g.add_argument("--torch-threads", type=_positive_int, default=1, metavar="N", help="torch intra-op threads (default: 1)")
    g.add_argument("--numba-threads", type=_positive_int, default=1, metavar="N",
                   help="numba threads of the batched env (default: 1; 2 helps only on an idle 2-core machine)")
    g.add_argument("--no-progress-bar", action="store_true", help="no progress bar (it needs tqdm and rich)")
    g.add_argument("--verbose", type=int, default=0, choices=(0, 1, 2), help="SB3 verbosity (default: 0)")
    return ap


def output_dir_problem(path: Path, option: str) -> str | None:
    """Why the run folder cannot be created or written (drill_env._cli, the check every command line uses)."""
    from drill_env._cli import output_dir_problem as problem

    return problem(path, option)


def _resume_fixed(cfg: dict[str, Any]) -> dict[str, Any]:
    """Options fixed by the run's config.yaml on --resume (None: may not be given at all)."""
    return {"algo": cfg["algo"], "env_id": cfg["env_id"], "n_envs": cfg["n_envs"], "vec_env": cfg["vec_env"], "seed": cfg["seed"],
            "eval_seed": cfg["eval"]["seed"], "config": None, "env_kwargs": None, "hyperparams": None}


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.hyperparams:
        args.hyperparams = dict(args.hyperparams)
    try:
        if args.resume:
            run_dir = Path(args.resume)
            if not run_dir.is_dir():
                raise UsageError(f"--resume {args.resume!r}: no such run folder")
            cfg = load_run_config(run_dir)
            for name, fixed in _resume_fixed(cfg).items():
                val = getattr(args, name)
                if val is not None and (fixed is None or val != fixed):
                    raise UsageError(f"--{name.replace('_', '-')} cannot be changed on --resume (the run's config.yaml is used)")
            if args.out and Path(args.out).resolve() != run_dir.resolve():
                raise UsageError("--out and --resume name different folders (a resumed run stays in its folder)")
            if latest_checkpoint(run_dir / "checkpoints") is None:
                raise UsageError(f"--resume {args.resume!r}: no checkpoint in {run_dir / 'checkpoints'}")
            problem = output_dir_problem(run_dir, "--resume")
            if problem:
                raise UsageError(problem)
            if args.total_timesteps:
                cfg["total_timesteps"] = args.total_timesteps
            if args.eval_freq is not None:
                cfg["eval"]["freq"] = args.eval_freq
            if args.eval_episodes is not None:
                cfg["eval"]["episodes"] = args.eval_episodes
            # the final evaluation as the run was started (saved in config.yaml), unless given again
            fe = {"enabled": True, "episodes": DEFAULT_FINAL_EVAL_EPISODES, "seed": FINAL_EVAL_SEED, **(cfg.get("final_eval") or {})}
            if args.final_eval is not None:
                fe["enabled"] = args.final_eval
            if args.final_eval_episodes is not None:
                fe["episodes"] = args.final_eval_episodes
            if args.final_eval_seed is not None:
                fe["seed"] = args.final_eval_seed
            cfg["final_eval"] = fe
            if args.checkpoint_freq:
                cfg["checkpoint_freq"] = args.checkpoint_freq
            for name in ("device", "torch_threads", "numba_threads"):
                cfg[name] = getattr(args, name)
            cfg["time_limit_min"] = args.time_limit
            resume = True
        else:
            if args.algo is None:
                raise UsageError("--algo is required (ppo or sac), unless --resume")
            args.seed = 0 if args.seed is None else args.seed
            args.vec_env = args.vec_env or "batched"
            args.eval_seed = EVAL_SEED if args.eval_seed is None else args.eval_seed
            args.eval_episodes = args.eval_episodes or 16
            cfg = resolve_config(args)
            run_dir = Path(args.out or f"runs/{args.algo}_{cfg['env_id']}_s{args.seed}")
            if run_dir.is_dir() and any(run_dir.iterdir()):
                raise UsageError(f"--out {str(run_dir)!r} already holds files; use --resume {run_dir} or another --out")
            problem = output_dir_problem(run_dir, "--out")  # before anything is built or trained
            if problem:
                raise UsageError(problem)
            run_dir.mkdir(parents=True, exist_ok=True)
            cfg["versions"] = versions()
            cfg["command"] = shlex.join(["python", "train.py"] + (sys.argv[1:] if argv is None else list(argv)))
            cfg["created"] = _dt.datetime.now().isoformat(timespec="seconds")
            _write_config(run_dir, cfg)
            resume = False
        return train(cfg, run_dir, resume=resume, progress_bar=not args.no_progress_bar, final_eval=cfg["final_eval"]["enabled"],
                     verbose=args.verbose)
    except UsageError as exc:
        ap.print_usage(sys.stderr)
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
