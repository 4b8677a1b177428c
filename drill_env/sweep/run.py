"""Running the cells: one submit/collect loop over an executor, in this process, on a local
process pool or on Ray.

An :class:`Executor` turns a chunk of tasks into a :class:`concurrent.futures.Future` of their
records (:func:`drill_env.sweep.cells.run_cells` in a worker). :func:`run_tasks` keeps at most
``window`` chunks in flight, hands each record to ``on_result`` as its chunk finishes, turns a
failed chunk into ``error`` records (or stops, for failures that end the executor), and cancels
what is left when it is interrupted. The executors differ only in how they start, submit and stop:

- in this process (``local`` with one worker or one cell): each chunk runs when submitted;
- ``local``: a :class:`~concurrent.futures.ProcessPoolExecutor` of ``forkserver`` (else ``spawn``)
  workers, one cell per chunk;
- ``ray``: Ray tasks of several cells each (:func:`ray_chunk_size`), their object references
  turned into futures (``ObjectRef.future()``).

Each cell is a pure function of its task, so every executor gives identical records.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import signal
from collections import deque
from concurrent.futures import FIRST_COMPLETED, Future, wait
from typing import Any
from collections.abc import Callable, Iterator, Mapping, Sequence

from .cells import error_record, run_cell, run_cells
from .grid import SweepError

__all__ = ["Executor", "run_tasks", "open_executor", "ray_chunk_size"]

CellFn = Callable[[Mapping[str, Any]], dict]


@dataclasses.dataclass
class Executor:
    """Where chunks of cells run (see the module docstring)."""

    name: str
    slots: int  # processes or CPUs: what the run reports as its workers
    chunk: int  # cells per submitted chunk
    window: int | None  # most chunks in flight (None: submit them all at once)
    submit: Callable[[list], Future]
    cancel: Callable[[Future], None] = lambda f: f.cancel()
    # the exception to stop with instead of recording the chunk's cells as errors (None: record)
    fatal: Callable[[BaseException], BaseException | None] = lambda exc: None


def run_tasks(tasks: Sequence[Mapping[str, Any]], executor: Executor, on_result: Callable[[dict], None]) -> None:
    """Run every task on ``executor``, calling ``on_result(record)`` once per task."""
    size = max(1, executor.chunk)
    queue = deque(list(tasks[i : i + size]) for i in range(0, len(tasks), size))
    pending: dict[Future, list] = {}  # in submission order
    try:
        while queue or pending:
            while queue and (executor.window is None or len(pending) < executor.window):
                chunk = queue.popleft()
                pending[executor.submit(chunk)] = chunk
            done, _ = wait(list(pending), timeout=0.5, return_when=FIRST_COMPLETED)
            for fut in [f for f in pending if f in done]:
                chunk = pending.pop(fut)
                try:
                    records = fut.result()
                except Exception as exc:  # the chunk failed as a whole (worker died, cannot unpickle, ...)
                    stop = executor.fatal(exc)
                    if stop is not None:
                        raise stop from exc
                    records = [error_record(t, exc) for t in chunk]
                for rec in records:
                    on_result(rec)
    except BaseException:
        for fut in pending:
            with contextlib.suppress(Exception):
                executor.cancel(fut)
        raise


def _cell_arg(cell: CellFn) -> CellFn | None:
    return None if cell is run_cell else cell  # the default needs not be pickled with every chunk


# ---------------------------------------------------------------------------- in this process
@contextlib.contextmanager
def _in_process(cell: CellFn) -> Iterator[Executor]:
    def submit(chunk: list) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(run_cells(chunk, cell))
        except Exception as exc:
            fut.set_exception(exc)
        return fut  # KeyboardInterrupt and the like propagate

    # one chunk at a time, so that each record is passed on (and checkpointed) before the next runs
    yield Executor("in-process", 1, 1, 1, submit)


# ---------------------------------------------------------------------------- local process pool
def _worker_init() -> None:
    # Ctrl-C goes to the whole process group: let the parent stop the pool cleanly
    signal.signal(signal.SIGINT, signal.SIG_IGN)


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


def _pool_fatal(exc: BaseException) -> BaseException | None:
    from concurrent.futures.process import BrokenProcessPool

    if isinstance(exc, BrokenProcessPool):
        return RuntimeError(
            "a worker process of the local pool died (killed, out of memory, or it could not "
            "re-import the main script: run sweeps from a file or with python -m, not from "
            "standard input); the finished cells are in the checkpoint, rerun to resume"
        )
    return None


@contextlib.contextmanager
def _process_pool(workers: int, cell: CellFn) -> Iterator[Executor]:
    from concurrent.futures import ProcessPoolExecutor

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=_mp_context(), initializer=_worker_init)
    arg = _cell_arg(cell)
    try:
        yield Executor("local", workers, 1, None, lambda chunk: ex.submit(run_cells, chunk, arg), fatal=_pool_fatal)
    except BaseException:
        ex.shutdown(wait=True, cancel_futures=True)
        raise
    ex.shutdown(wait=True)


# ---------------------------------------------------------------------------- Ray
def ray_chunk_size(n_tasks: int, cpus: int) -> int:
    """Cells per Ray task: about 4 tasks per CPU for load balance, at most 32 cells each."""
    return max(1, min(32, math.ceil(n_tasks / (4 * max(1, cpus)))))


@contextlib.contextmanager
def _ray(n_tasks: int, workers: int | None, address: str | None, ship_code: bool, cell: CellFn) -> Iterator[Executor]:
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
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        if address and workers:
            cpus = min(cpus, workers)
        remote = ray.remote(num_cpus=1)(run_cells)
        refs: dict[Future, Any] = {}
        arg = _cell_arg(cell)

        def submit(chunk: list) -> Future:
            ref = remote.remote(chunk, arg)
            fut = ref.future()
            refs[fut] = ref
            return fut

        # several cells per Ray task: a cell takes ~10-100 ms, comparable to Ray's per-task cost;
        # with a cluster address, --workers bounds the tasks in flight, else the CPUs decide
        yield Executor("ray", cpus, ray_chunk_size(n_tasks, cpus), workers if (address and workers) else None,
                       submit, cancel=lambda fut: ray.cancel(refs[fut]))
    finally:
        if started:
            ray.shutdown()


def open_executor(
    backend: str,
    n_tasks: int,
    workers: int,
    *,
    cell: CellFn = run_cell,
    ray_workers: int | None = None,
    ray_address: str | None = None,
    ray_ship_code: bool = False,
) -> contextlib.AbstractContextManager[Executor]:
    """The executor of ``backend`` (``"local"`` or ``"ray"``) for ``n_tasks`` tasks, as a context
    manager that stops it on exit. ``workers``: processes of the local pool (one or one task: this
    process); ``ray_workers``: CPUs of a local Ray instance, or chunks in flight on a cluster."""
    if backend == "ray":
        return _ray(n_tasks, ray_workers, ray_address, ray_ship_code, cell)
    if backend != "local":
        raise SweepError(f"backend = {backend!r}: choose local or ray")
    if workers <= 1 or n_tasks <= 1:
        return _in_process(cell)
    return _process_pool(min(workers, n_tasks), cell)
