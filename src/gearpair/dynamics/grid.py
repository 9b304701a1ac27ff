"""Grids of independent windows of the stroboscopic map, computed chunk by chunk into a store.

A :class:`GridJob` is a two-dimensional grid (basins: initial states; maps: two parameters)
of independent points, each one window of the stroboscopic map from its own initial state
with its own parameters. It is cut into chunks of whole rows of the first axis;
:func:`compute_chunk` turns one chunk into the stored variables (period, motion type,
extremes, final state, last Poincaré points, Lyapunov exponents) with the compiled windows
and classification of :mod:`gearpair._kernels`, and :func:`run_grid` drives the chunks
through an executor of :mod:`gearpair.execution` into a resumable store
(:class:`gearpair.stores.GridStore`), skipping the chunks an interrupted run finished.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._kernels.classify import classify_batch
from .._kernels.contract import OMEGA, SUCCESS, TYPE_NONE
from .._kernels.window import batch_kernel
from ..encoding import NOT_PERIODIC, describe
from ..options import WindowOptions
from ..stopping import Interrupted, check, stoppable
from ..stores import VARIABLE_ATTRS, GridStore, as_output

__all__ = ["GridJob", "ChunkSettings", "ChunkTask", "compute_chunk", "run_grid", "DEFAULT_CHUNK_POINTS"]

DEFAULT_CHUNK_POINTS = 256


@dataclass(frozen=True)
class ChunkSettings:
    """What every point of a grid shares: the window, the step budget, what to compute and keep.

    ``keep``: the last Poincaré points stored per point; ``blocks``: blocks of the Lyapunov
    convergence estimate (with ``variational``).
    """

    window: WindowOptions
    max_steps: int
    variational: bool
    keep: int
    blocks: int


@dataclass(frozen=True)
class ChunkTask:
    """The points of one chunk and the shared settings: all a worker needs (picklable)."""

    Y0: np.ndarray
    PAR: np.ndarray
    HARM: np.ndarray
    settings: ChunkSettings


def compute_chunk(task: ChunkTask, workers: int = 1, pool=None) -> dict:
    """Integrate and classify the points of ``task``; the result depends on the points only.

    With ``pool`` (a thread pool of ``workers`` threads) the points are cut into blocks
    that the threads integrate concurrently, each writing only its own rows.
    """
    # Writable C arrays: ones unpickled on a Dask worker may be read-only, a different numba
    # type, which would compile (and cache) the kernels once more.
    Y0, PAR, HARM = (np.require(a, dtype=np.float64, requirements=["C", "W"]) for a in (task.Y0, task.PAR, task.HARM))
    s = task.settings
    w = s.window
    n = Y0.shape[0]
    P = w.periods
    status = np.zeros(n, dtype=np.int64)
    y_end = np.full((n, 2), np.nan)
    u_min = np.full(n, np.nan)
    u_max = np.full(n, np.nan)
    points = np.full((n, P, 2), np.nan)
    logs = np.full((n, P if s.variational else 0, 2), np.nan)
    steps = np.zeros(n, dtype=np.int64)
    period = np.zeros(n, dtype=np.int64)
    code = np.zeros(n, dtype=np.int64)
    dev = np.full(n, np.nan)

    def block(lo, hi):
        batch_kernel(lo, hi, Y0, PAR, HARM, w.transient, P, w.phase, w.rtol, w.atol, s.max_steps, s.variational,
                     w.integrator_code, status, y_end, u_min, u_max, points, logs, steps)
        classify_batch(lo, hi, points, u_min, u_max, w.tol, w.max_period, period, code, dev)

    if pool is None or workers <= 1 or n < 2:
        block(0, n)
    else:
        # Small blocks, taken in turn by the threads: chaotic points cost more than periodic ones.
        size = max(1, math.ceil(n / (32 * workers)))
        bounds = [(lo, min(n, lo + size)) for lo in range(0, n, size)]
        for _ in pool.map(lambda b: block(*b), bounds):
            pass
    failed = status != SUCCESS
    period[failed] = NOT_PERIODIC
    code[failed] = TYPE_NONE
    out = {
        "status": status.astype(np.int8),
        "period": period.astype(np.int32),
        "type": code.astype(np.int8),
        "u_max": u_max,
        "u_min": u_min,
        "deviation": dev,
        "final_u": y_end[:, 0],
        "final_v": y_end[:, 1],
        "poincare_u": points[:, P - s.keep:, 0].copy(),
        "poincare_v": points[:, P - s.keep:, 1].copy(),
        "steps": steps.astype(np.int32),
    }
    if s.variational:
        from .lyapunov import exponents_from_logs

        lam = np.full((n, 2), np.nan)
        err = np.full((n, 2), np.nan)
        T = 2.0 * math.pi / PAR[:, OMEGA]
        for i in np.flatnonzero(~failed):
            lam[i], err[i], _ = exponents_from_logs(logs[i], T[i], s.blocks)
        out["lyapunov"] = lam
        out["lyapunov_error"] = err
    return out


@dataclass(frozen=True)
class GridJob:
    """A grid of independent windows, row-major over (``dims[0]``, ``dims[1]``).

    Attributes
    ----------
    dims : tuple of (str, ndarray)
        Names and values of the two axes.
    Y0 : ndarray, shape (N, 2)
        Initial state of each point on the section.
    PAR, HARM : ndarray
        Packed model parameters per point (:func:`gearpair.system.kernel_inputs`), shapes
        (N, 3) and (N, 4, H).
    settings : ChunkSettings
        Shared by all points.
    attrs : dict
        Extra attributes for the store (the model, the kind of job).
    """

    dims: tuple
    Y0: np.ndarray
    PAR: np.ndarray
    HARM: np.ndarray
    settings: ChunkSettings
    attrs: dict

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.dims[0][1]), len(self.dims[1][1]))

    def task(self, lo: int, hi: int) -> ChunkTask:
        return ChunkTask(self.Y0[lo:hi].copy(), self.PAR[lo:hi].copy(), self.HARM[lo:hi].copy(), self.settings)

    def fingerprint(self) -> str:
        """Identifies the job: a store made for another job is never resumed."""
        h = hashlib.sha256()
        for name, values in self.dims:
            h.update(name.encode())
            h.update(np.ascontiguousarray(values, dtype=float).tobytes())
        for a in (self.Y0, self.PAR, self.HARM):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
        h.update(repr(self.settings).encode())
        return h.hexdigest()


def _variables(job: GridJob) -> dict:
    """Name -> (trailing dims, dtype) of the stored variables."""
    v = {name: ((), np.float64) for name in ("u_max", "u_min", "deviation", "final_u", "final_v")}
    v |= {"status": ((), np.int8), "period": ((), np.int32), "type": ((), np.int8), "steps": ((), np.int32)}
    v |= {"poincare_u": (("section",), np.float64), "poincare_v": (("section",), np.float64)}
    if job.settings.variational:
        v |= {"lyapunov": (("exponent",), np.float64), "lyapunov_error": (("exponent",), np.float64)}
    return v


def template(job: GridJob, rows: int):
    """The job's dataset filled with fill values, and its Zarr encoding for chunks of ``rows`` rows."""
    import xarray as xr

    (a, av), (b, bv) = job.dims
    n1, n2 = job.shape
    size = {"section": job.settings.keep, "exponent": 2}
    data = {}
    encoding = {}
    for name, (trailing, dtype) in _variables(job).items():
        shape = (n1, n2) + tuple(size[d] for d in trailing)
        fill = 0 if np.issubdtype(dtype, np.integer) else np.nan
        data[name] = ((a, b) + trailing, np.full(shape, fill, dtype=dtype), VARIABLE_ATTRS.get(name, {}))
        encoding[name] = {"chunks": (rows, n2) + tuple(size[d] for d in trailing)}
    n_chunks = math.ceil(n1 / rows)
    data["chunk_done"] = ("chunk", np.zeros(n_chunks, dtype=np.int8),
                          {"long_name": f"1 when rows [k*{rows}, (k+1)*{rows}) of {a} are stored and verified"})
    data["chunk_digest"] = (("chunk", "variable"), np.zeros((n_chunks, len(_variables(job))), dtype=np.uint64),
                            {"long_name": "blake2b-64 of each variable's rows of the chunk",
                             "variables": " ".join(_variables(job))})
    encoding["chunk_done"] = {"chunks": (1,)}
    encoding["chunk_digest"] = {"chunks": (1, len(_variables(job)))}
    ds = xr.Dataset(data, coords={a: av, b: bv})
    return describe(ds, None, job.settings.window, **job.attrs, job_fingerprint=job.fingerprint()), encoding


def run_grid(job: GridJob, executor=None, *, store=None, resume: bool = False, chunk_size: int | None = None,
             progress: bool | None = None, label: str = "grid", on_chunk=None):
    """Compute every chunk of ``job`` not yet in ``store`` and return the full dataset.

    Parameters
    ----------
    job : GridJob
    executor : SerialExecutor, ThreadExecutor or DaskExecutor, optional
        Default: threads on all cores, closed at the end.
    store : path or Output, optional
        ``.zarr``: written chunk by chunk, resumable; ``.nc``: written at the end. None: in
        memory only. A path is checked by :class:`gearpair.output.Output` (nothing may be there).
    resume : bool
        Continue the store at ``store`` (made for this same job), computing only the chunks
        not flagged done, after verifying the ones that are (:mod:`gearpair.stores`).
    chunk_size : int, optional
        Points per chunk, rounded down to whole rows (at least one row); default 256.
    progress : bool or None
        A progress bar (tqdm): True always, False never, None (default) in a notebook or on a terminal.
    on_chunk : callable, optional
        Called with the chunk index after each chunk is stored (tests use it).

    Returns
    -------
    xarray.Dataset
        Loaded in memory, with one variable per stored quantity over the two grid axes.
    """
    from ..execution import Progress, executor as make_executor

    if executor is None:
        with make_executor() as own:
            return run_grid(job, own, store=store, resume=resume, chunk_size=chunk_size, progress=progress,
                            label=label, on_chunk=on_chunk)
    n1, n2 = job.shape
    if chunk_size is not None:
        _validate.count("chunk_size", chunk_size, 1)
    rows = max(1, (chunk_size or DEFAULT_CHUNK_POINTS) // n2)
    if resume and store is None:
        raise ValueError("resume needs a store")
    output = as_output(store, (".zarr", ".nc"), resume=resume) if store is not None else None
    try:
        return _run(job, executor, output, rows, progress, label, on_chunk, resume, chunk_size)
    finally:
        if output is not None and output is not store:  # the lock of an Output made here (a path given)
            output.release()


def _run(job, executor, output, rows, progress, label, on_chunk, resume, chunk_size):
    from ..execution import Progress

    n1, n2 = job.shape
    ds, encoding = template(job, rows)
    grid_store = GridStore(output, ds, encoding, rows) if output is not None and output.store else None
    if grid_store is not None:
        if resume and chunk_size is not None and max(1, chunk_size // n2) != grid_store.rows:
            # The store keeps its chunking: a new chunk_size would change nothing.
            raise ValueError(f"chunk_size {chunk_size} would chunk the grid in {max(1, chunk_size // n2)} rows, but "
                             f"{grid_store.path} is chunked in {grid_store.rows} rows, which --resume keeps: give "
                             f"chunk_size {grid_store.rows * n2} or none")
        rows = grid_store.rows  # the store's chunking
        done = grid_store.done
    else:
        done = np.zeros(ds.sizes["chunk"], dtype=bool)
        memory = {name: ds[name].values.copy() for name in _variables(job)}

    def chunk_rows(k):
        return k * rows, min(n1, (k + 1) * rows)

    todo = [k for k in range(done.size) if not done[k]]
    from ..execution import announce_work

    w = job.settings.window
    points = sum(n2 * (chunk_rows(k)[1] - chunk_rows(k)[0]) for k in todo)
    announce_work(label or "the grid", points * (w.transient + w.periods), w.integrator,
                  getattr(executor, "workers", 1) or 1)
    bar = Progress(n1 * n2, label, enabled=progress)
    bar.skip(sum(n2 * (chunk_rows(k)[1] - chunk_rows(k)[0]) for k in range(done.size) if done[k]))

    def stored():
        if grid_store is None:
            return "nothing was stored (give a .zarr store to keep finished chunks)"
        return (f"{int(done.sum())} of {done.size} chunks are stored in {grid_store.path}: run the same command "
                "with --resume to continue")

    with stoppable(), bar:
        tasks = ((k, job.task(chunk_rows(k)[0] * n2, chunk_rows(k)[1] * n2)) for k in todo)
        try:
            for k, result in executor.map_chunks(compute_chunk, tasks):
                r0, r1 = chunk_rows(k)
                if grid_store is not None:
                    grid_store.write(k, r0, r1, result, n2)
                else:
                    for name, values in result.items():
                        memory[name][r0:r1] = values.reshape((r1 - r0, n2) + values.shape[1:])
                bar.update(n2 * (r1 - r0))
                if on_chunk is not None:
                    on_chunk(k)
                check(stored)
        except Interrupted as exc:  # also a stop taken inside a chunk (the kernels' first compilation)
            raise Interrupted(exc.signum, stored()) from None
    if grid_store is not None:
        grid_store.finish()
        return grid_store.load()
    for name, values in memory.items():
        ds[name] = (ds[name].dims, values, ds[name].attrs)
    ds["chunk_done"][:] = 1
    if output is not None:
        with output.writing() as temp:
            ds.drop_vars("chunk_digest").to_netcdf(temp, engine="scipy")  # NetCDF-3 holds no uint64
        output.commit()
    return ds
