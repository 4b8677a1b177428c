"""Native batched drillstring environments: ``N`` simulations stepped by one numba call, one after
the other by default or over ``num_threads`` cores
(``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``).

* :class:`DrillStringVectorEnv`: ``DrillString-v0`` / ``DrillStringLumped-v0``, every sub-env on the
  configured string;
* :class:`DrillStringWellsVectorEnv`: ``DrillStringWells-v0``, every sub-env on its own well (drawn,
  pooled or pinned per episode as the single env does), strings of different sizes in one call.

Sub-environment ``i`` owns its ``np_random`` (seeded ``seed + i`` like Gymnasium's sync vector env)
and runs exactly the floating-point operations of a single env, so for the same seeds the batch
reproduces ``N`` single environments bit for bit (with a manual reset after each episode end). The
systems share padded storage (:func:`drill_env.envs.kernel.env_step_batch`): a row per sub-env, as
long as the largest string met so far (it grows when a longer well comes). Autoreset:
``AutoresetMode.SAME_STEP`` — a sub-environment whose episode ends is reset within the same
``step``; the returned observation is the first of the new episode, the last one of the old episode
is in ``info["final_obs"]`` and its info in ``info["final_info"]`` (masks ``info["_final_obs"]``).
The time limit (``max_episode_steps``, from the registration) truncates inside the batch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import integrator as ig
from .envs import kernel as K
from .envs.config import make_env_config
from .envs.core import Physics
from .envs.drill_string import bad_action_message
from .envs.spec import INFO_ALIASES, TERM_KEYS

if TYPE_CHECKING:
    from collections.abc import Sequence

    from .system import DrillSystem

__all__ = ["DrillStringVectorEnv", "DrillStringWellsVectorEnv"]


def check_num_threads(num_threads: Any) -> int:
    """``num_threads`` of a batched env, checked: an integer from 1 to numba's thread count."""
    import numba

    top = numba.config.NUMBA_NUM_THREADS
    if not isinstance(num_threads, (int, np.integer)) or isinstance(num_threads, bool) or not 1 <= num_threads <= top:
        raise ValueError(f"num_threads = {num_threads!r} must be an integer from 1 to {top} (numba's thread count, "
                         f"NUMBA_NUM_THREADS; 1 = no thread pool, the default)")
    return int(num_threads)


class DrillStringVectorEnv(VectorEnv):
    """``num_envs`` drillstrings in one batch (options: those of :class:`~drill_env.envs.DrillStringEnv`).

    ``num_threads``: numba threads that step the sub-envs. 1 (the default) steps them one after the
    other on the calling thread and starts no thread pool: next to a PyTorch learner nothing spins, so
    any Stable-Baselines3 / sb3-contrib algorithm runs at full speed whatever was imported first and
    however OpenMP is configured. More threads spread the sub-envs over cores (the same bits): it pays
    only when stepping the batch is nearly all the work on an otherwise idle machine
    (benchmarks/bench_env.py); next to a learner on a loaded machine it was several times slower
    (benchmarks/bench_sb3.py).
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 1, max_episode_steps: int | None = None, render_mode: str | None = None,
                 num_threads: int = 1, **kwargs: Any) -> None:
        if not isinstance(num_envs, (int, np.integer)) or isinstance(num_envs, bool) or num_envs < 1:
            raise ValueError(f"num_envs = {num_envs!r} must be a positive integer")
        self.num_threads = check_num_threads(num_threads)
        if max_episode_steps is not None and (not isinstance(max_episode_steps, (int, np.integer)) or max_episode_steps < 1):
            raise ValueError(f"max_episode_steps = {max_episode_steps!r} must be a positive integer or None")
        if render_mode is not None:
            raise ValueError("the batched environment does not render (render_mode must be None); render a single env")
        self.num_envs = n = int(num_envs)
        self.config = make_env_config(**kwargs)
        self.physics = ph = self._initial_physics()
        self.max_episode_steps = max_episode_steps
        self.render_mode = None
        self.single_observation_space = ph.observation_space()
        self.single_action_space = ph.action_space()
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        t = ph.template
        # per sub-env, the same size whatever the string
        self._acc = np.zeros((n, ig.N_ACC))
        self._p = np.zeros((n, ig.P_SIZE))
        self._law = np.zeros((n, t.law_arr.size))
        self._ep = np.zeros((n, K.E_SIZE))
        self._es = np.zeros((n, ph.es_size))
        self._obs = np.zeros((n, ph.n_obs), np.float32)
        self._dbuf = np.zeros((n, ph.dbuf_rows, K.N_DOWN))
        self._terms = np.zeros((n, K.N_TERMS + 1))
        self._metrics = np.zeros((n, K.N_METRICS))
        self._ctrl = np.zeros((n, 4))
        self._act = np.zeros((n, 2))
        self._codes = np.zeros(n, np.int64)
        self._out = np.zeros((0, ig.N_CHANNELS))
        self._elapsed = np.zeros(n, np.int64)
        self._rngs = [np.random.default_rng() for _ in range(n)]
        # padded per string size: (axial nodes, torsion nodes, state length, surface length) of each row
        self._dims = np.zeros((n, 4), np.int64)
        self._axial = np.zeros((n, 0))
        self._torsion = np.zeros((n, 0))
        self._state = np.zeros((n, 0))
        self._surf = np.zeros((n, 0))
        self.sub_env_physics: list[Physics] = [ph] * n
        self.systems: list[DrillSystem] = [None] * n  # type: ignore[list-item]
        for i in range(n):
            self._install(i, ph)
        self._needs_reset = True

    def _parallel_kernel(self):
        """The threaded batch kernel, with numba's thread count set to ``num_threads`` for this call's thread."""
        import numba

        numba.set_num_threads(self.num_threads)
        return K.env_step_batch_parallel

    # ------------------------------------------------------------------ storage
    def _initial_physics(self) -> Physics:
        """The physics every sub-env starts on (``DrillString-v0``: the one it keeps)."""
        return Physics(self.config)

    @staticmethod
    def _sizes(ph: Physics) -> tuple[int, int, int, int]:
        t = ph.template
        return t.na, t.nt, t.state.size, t.surface.size

    def _grow(self, sizes: tuple[int, int, int, int]) -> None:
        """Widen the padded rows to hold a string of ``sizes`` (copying the rows, re-pointing the systems)."""
        na, nt, ss, sf = sizes
        want = (ig.M_ROWS * na, ig.M_ROWS * nt, ss, sf)
        names = ("_axial", "_torsion", "_state", "_surf")
        if all(getattr(self, nm).shape[1] >= w for nm, w in zip(names, want)):
            return
        for nm, w in zip(names, want):
            old = getattr(self, nm)
            if old.shape[1] < w:
                new = np.zeros((self.num_envs, w))
                new[:, : old.shape[1]] = old
                setattr(self, nm, new)
        for i, s in enumerate(self.systems):
            if s is not None:
                s.state = self._state[i, : self._dims[i, 2]]
                s.surface = self._surf[i, : self._dims[i, 3]]

    def _install(self, i: int, ph: Physics) -> None:
        """Put sub-env ``i`` on the string of ``ph``: its chains and parameters into row ``i``, a new system on views of it."""
        sizes = self._sizes(ph)
        self._grow(sizes)
        na, nt, ss, sf = sizes
        t = ph.template
        self._axial[i, : ig.M_ROWS * na] = t.axial_arr.ravel()
        self._torsion[i, : ig.M_ROWS * nt] = t.torsion_arr.ravel()
        self._dims[i] = sizes
        self._ep[i] = ph.ep
        self._state[i] = 0.0
        self._surf[i] = 0.0
        self.systems[i] = ph.new_system(self._state[i, :ss], self._surf[i, :sf], self._acc[i], self._p[i], self._law[i])
        self.sub_env_physics[i] = ph

    # ------------------------------------------------------------------ helpers
    @property
    def sub_env_np_random(self) -> list[np.random.Generator]:
        """The generators of the sub-environments (``i``-th seeded ``seed + i`` at a seeded reset):
        every scenario draw and observation noise of sub-environment ``i`` comes from the ``i``-th."""
        return self._rngs

    def _reset_sub(self, i: int, options: dict[str, Any] | None) -> dict[str, Any]:
        """Draw sub-env ``i``'s episode, warm up and write its first observation; the reset info."""
        return self.physics.reset_system(self.systems[i], self._es[i], self._obs[i], self._dbuf[i], self._rngs[i], options)

    def _reset_one(self, i: int, options):
        info = self._reset_sub(i, options)
        self._elapsed[i] = 0
        return info

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | list[int | None] | None = None,
              options: dict[str, Any] | list[dict[str, Any] | None] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every sub-environment. ``seed``: an int (sub-environment ``i`` gets ``seed + i``) or
        one per sub-environment; it also seeds the batch's own :attr:`np_random` (as Gymnasium's
        vector envs do). ``options``: one dict for all, or one dict (or None) per sub-environment."""
        n = self.num_envs
        if isinstance(options, (list, tuple)):
            if len(options) != n:
                raise ValueError(f"options list has {len(options)} entries, expected num_envs = {n}")
            per_env = list(options)
        else:
            per_env = [options] * n
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed list has {len(seeds)} entries, expected num_envs = {n}")
        if seed is not None or self._needs_reset:
            for i, sd in enumerate(seeds):
                if sd is not None or self._needs_reset:
                    self._rngs[i], _ = seeding.np_random(sd)
        if seed is not None:
            self._np_random, self._np_random_seed = seeding.np_random(seeds[0] if seeds[0] is not None else None)
        infos: dict[str, Any] = {}
        for i in range(n):
            infos = self._add_info(infos, self._reset_one(i, per_env[i] or None), i)
        self._needs_reset = False
        return self._obs.copy(), infos

    def step(self, actions: np.ndarray | Sequence[Sequence[float]]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self._needs_reset:
            raise ResetNeeded("step() was called before reset(): call reset(seed=...) to start the episodes of the batch")
        a = self._act
        try:
            arr = np.asarray(actions)
            if arr.dtype.kind not in "fiu":  # complex, boolean, text: refused rather than converted
                raise TypeError
            a[:] = arr.astype(np.float64, copy=False).reshape(self.num_envs, 2)
        except (ValueError, TypeError):
            raise ValueError(bad_action_message(actions, (self.num_envs, 2), "actions")) from None
        kernel = K.env_step_batch if self.num_threads == 1 else self._parallel_kernel()
        kernel(self._p, self._law, self._axial, self._torsion, self._dims, self._state, self._surf, self._acc, self._ctrl,
               self._es, self._ep, a, self._obs, self._terms, self._metrics, self._dbuf, self._out, self._codes)
        codes = self._codes
        if (codes < 0).any():
            bad = np.flatnonzero(codes < 0).tolist()
            raise ValueError(f"actions of sub-environments {bad} are not finite (NaN or infinite values are not allowed); "
                             f"the batch is now inconsistent, reset it")
        if self.physics.noisy:  # the same for every sub-env's physics (one EnvConfig)
            for i, ph in enumerate(self.sub_env_physics):
                ph.add_noise(self._obs[i], self._rngs[i], self._es[i])
        tm = self._terms
        rewards = tm[:, K.R_TOTAL].copy()
        terminated = codes == 1
        self._elapsed += 1
        if self.max_episode_steps is not None:
            truncated = self._elapsed >= self.max_episode_steps  # as Gymnasium's TimeLimit: both may be set
        else:
            truncated = np.zeros(self.num_envs, bool)
        infos: dict[str, Any] = {k: tm[:, j].copy() for j, k in enumerate(TERM_KEYS)}
        for j, k in enumerate(K.METRICS):
            infos[k] = self._metrics[:, j].copy()
        infos["bounced"] = self._metrics[:, K.M_BOUNCED] > 0.0
        infos["backward_rotation"] = self._metrics[:, K.M_BACKWARD] > 0.0
        for alias, name in INFO_ALIASES.items():
            infos[alias] = infos[name].copy()
        obs = self._obs.copy()
        done = terminated | truncated
        if done.any():
            idx = np.flatnonzero(done)
            final_obs = np.empty(self.num_envs, dtype=object)
            final_obs[:] = None
            mask = np.zeros(self.num_envs, bool)
            finfo: dict[str, Any] = {}
            step_info_single = [{k: (v[i].item() if isinstance(v, np.ndarray) else v) for k, v in infos.items()} for i in idx]
            for i, si in zip(idx, step_info_single):
                final_obs[i] = obs[i].copy()
                mask[i] = True
                finfo = self._add_info(finfo, si, int(i))
                rinfo = self._reset_one(int(i), None)
                obs[i] = self._obs[i]
                infos = self._add_info(infos, {"reset": rinfo}, int(i))
            infos["final_obs"] = final_obs
            infos["_final_obs"] = mask
            infos["final_info"] = finfo
            infos["_final_info"] = mask.copy()
        return obs, rewards, terminated, truncated, infos

    def close_extras(self, **kwargs: Any) -> None:
        pass

    def __getstate__(self):
        d = self.__dict__.copy()
        d.pop("systems")  # views into the batch storage: rebuilt on it
        return d

    def __setstate__(self, d):
        self.__dict__.update(d)
        self.systems = []
        for i, ph in enumerate(self.sub_env_physics):
            _, _, ss, sf = self._dims[i]
            s = ph.new_system(self._state[i, :ss], self._surf[i, :sf], self._acc[i], self._p[i].copy(), self._law[i])
            s.p = self._p[i]
            s.law_arr = self._law[i]
            self.systems.append(s)


class DrillStringWellsVectorEnv(DrillStringVectorEnv):
    """``num_envs`` sub-envs of ``DrillStringWells-v0`` in one batch, each on its own well (options:
    those of :class:`~drill_env.envs.wells_env.DrillStringWellsEnv`; the well source, its pool and its
    physics cache are shared by the sub-envs, the random numbers are each sub-env's own)."""

    def __init__(self, num_envs: int = 1, max_episode_steps: int | None = None, render_mode: str | None = None,
                 well_ranges: Any = None, physics_cache: int = 4, well_pool: Any = None, well_pool_seed: int = 0,
                 start_phases: int = 8, num_threads: int = 1, **kwargs: Any) -> None:
        self._source_args = dict(well_ranges=well_ranges, physics_cache=physics_cache, well_pool=well_pool,
                                 well_pool_seed=well_pool_seed, start_phases=start_phases)
        super().__init__(num_envs, max_episode_steps, render_mode, num_threads, **kwargs)

    def _initial_physics(self) -> Physics:
        from .envs.wells_env import WellSource

        args = self._source_args
        del self._source_args
        self.source = WellSource(self.config, **args, keep_at_least=2 * self.num_envs)
        return self.source.initial_physics()

    def _reset_sub(self, i: int, options: dict[str, Any] | None) -> dict[str, Any]:
        rng = self._rngs[i]
        ph, scenario, phases, desc = self.source.choose(options, rng)
        if ph is not self.sub_env_physics[i]:
            self._install(i, ph)
        return self.source.reset(ph, self.systems[i], self._es[i], self._obs[i], self._dbuf[i], rng, scenario, phases, desc)
