"""Grids of independent windows of the stroboscopic map, computed chunk by chunk into a store.

A :class:`GridJob` is a two-dimensional grid (basins: initial states; maps: two parameters)
of independent points, each one window of the stroboscopic map from its own initial state
with its own parameters. It is cut into chunks of whole rows of the first axis;
:func:`compute_chunk` turns one chunk into the stored variables (period, motion type,
extremes, final state, last Poincaré points, Lyapunov exponents), and :func:`run_grid`
drives the chunks through an executor of :mod:`gearpair.execution` into a Zarr store,
skipping the chunks a previous, interrupted run already finished.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._kernels._jit import jit
from .stroboscopic import batch_kernel

__all__ = ["GridJob", "ChunkTask", "compute_chunk", "run_grid", "classify_kernel", "DEFAULT_CHUNK_POINTS"]

DEFAULT_CHUNK_POINTS = 256


@jit
def classify_kernel(P, u_min, u_max, tol, max_period):
    """The rule of :func:`gearpair.dynamics.stroboscopic.classify_window`, compiled.

    Returns period (0: not periodic), motion-type code (0 none, 1..4 I..IV), deviation.
    """
    K = P.shape[0]
    scale = 1.0
    for k in range(K):
        for j in range(2):
            if not math.isfinite(P[k, j]):
                return 0, 0, np.inf
            scale = max(scale, abs(P[k, j]))
    abs_tol = tol * scale
    best = np.inf
    for n in range(1, min(max_period, K // 2) + 1):
        dev = 0.0
        for k in range(K - n):
            du = P[k + n, 0] - P[k, 0]
            dv = P[k + n, 1] - P[k, 1]
            dev = max(dev, math.sqrt(du * du + dv * dv))
        best = min(best, dev)
        if dev <= abs_tol:
            if u_min >= 1.0 or u_max <= -1.0:
                code = 1
            elif u_max > 1.0 and u_min < -1.0:
                code = 3
            elif u_max > 1.0 or u_min < -1.0:
                code = 2
            else:
                code = 4
            return n, code, dev
    return 0, 0, best


@jit
def _classify_batch(lo, hi, POINTS, U_MIN, U_MAX, tol, max_period, PERIOD, TYPE, DEV):
    for i in range(lo, hi):
        n, code, dev = classify_kernel(POINTS[i], U_MIN[i], U_MAX[i], tol, max_period)
        PERIOD[i] = n
        TYPE[i] = code
        DEV[i] = dev


@dataclass(frozen=True)
class ChunkTask:
    """The points of one chunk and the window settings: all a worker needs (picklable)."""

    Y0: np.ndarray
    PAR: np.ndarray
    HARM: np.ndarray
    transient: int
    periods: int
    phase: float
    rtol: float
    atol: float
    max_steps: int
    variational: bool
    tol: float
    max_period: int
    keep: int
    blocks: int


def compute_chunk(task: ChunkTask, workers: int = 1, pool=None) -> dict:
    """Integrate and classify the points of ``task``; the result depends on the points only.

    With ``pool`` (a thread pool of ``workers`` threads) the points are cut into blocks
    that the threads integrate concurrently, each writing only its own rows.
    """
    # Writable C arrays: ones unpickled on a Dask worker may be read-only, a different numba
    # type, which would compile (and cache) the kernels once more.
    Y0, PAR, HARM = (np.require(a, dtype=np.float64, requirements=["C", "W"]) for a in (task.Y0, task.PAR, task.HARM))
    n = Y0.shape[0]
    P = task.periods
    status = np.zeros(n, dtype=np.int64)
    y_end = np.full((n, 2), np.nan)
    u_min = np.full(n, np.nan)
    u_max = np.full(n, np.nan)
    points = np.full((n, P, 2), np.nan)
    logs = np.full((n, P if task.variational else 0, 2), np.nan)
    steps = np.zeros(n, dtype=np.int64)
    period = np.zeros(n, dtype=np.int64)
    code = np.zeros(n, dtype=np.int64)
    dev = np.full(n, np.nan)

    def block(lo, hi):
        batch_kernel(lo, hi, Y0, PAR, HARM, task.transient, P, task.phase, task.rtol, task.atol,
                     task.max_steps, task.variational, status, y_end, u_min, u_max, points, logs, steps)
        _classify_batch(lo, hi, points, u_min, u_max, task.tol, task.max_period, period, code, dev)

    if pool is None or workers <= 1 or n < 2:
        block(0, n)
    else:
        # Small blocks, taken in turn by the threads: chaotic points cost more than periodic ones.
        size = max(1, math.ceil(n / (32 * workers)))
        bounds = [(lo, min(n, lo + size)) for lo in range(0, n, size)]
        for _ in pool.map(lambda b: block(*b), bounds):
            pass
    failed = status != 0
    period[failed] = 0
    code[failed] = 0
    out = {
        "status": status.astype(np.int8),
        "period": period.astype(np.int16),
        "type": code.astype(np.int8),
        "u_max": u_max,
        "u_min": u_min,
        "deviation": dev,
        "final_u": y_end[:, 0],
        "final_v": y_end[:, 1],
        "poincare_u": points[:, P - task.keep:, 0].copy(),
        "poincare_v": points[:, P - task.keep:, 1].copy(),
        "steps": steps.astype(np.int32),
    }
    if task.variational:
        from .lyapunov import exponents_from_logs

        lam = np.full((n, 2), np.nan)
        err = np.full((n, 2), np.nan)
        T = 2.0 * math.pi / PAR[:, 1]
        for i in np.flatnonzero(~failed):
            lam[i], err[i], _ = exponents_from_logs(logs[i], T[i], task.blocks)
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
        Packed model parameters per point, shapes (N, 3) and (N, 4, H).
    transient, periods, phase, rtol, atol, max_steps, variational, tol, max_period, keep, blocks
        Window settings shared by all points (``keep``: last Poincaré points stored).
    attrs : dict
        Extra attributes for the store (the model, the kind of job).
    """

    dims: tuple
    Y0: np.ndarray
    PAR: np.ndarray
    HARM: np.ndarray
    transient: int
    periods: int
    phase: float
    rtol: float
    atol: float
    max_steps: int
    variational: bool
    tol: float
    max_period: int
    keep: int
    blocks: int
    attrs: dict

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.dims[0][1]), len(self.dims[1][1]))

    def task(self, lo: int, hi: int) -> ChunkTask:
        return ChunkTask(self.Y0[lo:hi].copy(), self.PAR[lo:hi].copy(), self.HARM[lo:hi].copy(), self.transient,
                         self.periods, self.phase, self.rtol, self.atol, self.max_steps, self.variational,
                         self.tol, self.max_period, self.keep, self.blocks)

    def fingerprint(self) -> str:
        """Identifies the job: a store made for another job is never resumed."""
        h = hashlib.sha256()
        for name, values in self.dims:
            h.update(name.encode())
            h.update(np.ascontiguousarray(values, dtype=float).tobytes())
        for a in (self.Y0, self.PAR, self.HARM):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
        h.update(repr((self.transient, self.periods, self.phase, self.rtol, self.atol, self.max_steps,
                       self.variational, self.tol, self.max_period, self.keep, self.blocks)).encode())
        return h.hexdigest()


# --------------------------------------------------------------------------- the store



def _variables(job: GridJob) -> dict:
    """Name -> (trailing dims, dtype) of the stored variables."""
    v = {name: ((), np.float64) for name in ("u_max", "u_min", "deviation", "final_u", "final_v")}
    v |= {"status": ((), np.int8), "period": ((), np.int16), "type": ((), np.int8), "steps": ((), np.int32)}
    v |= {"poincare_u": (("section",), np.float64), "poincare_v": (("section",), np.float64)}
    if job.variational:
        v |= {"lyapunov": (("exponent",), np.float64), "lyapunov_error": (("exponent",), np.float64)}
    return v


_ATTRS = {
    "status": {"long_name": "0: integration reached the end; else the kernel's stop code"},
    "period": {"long_name": "period n of the Poincaré sequence, 0 if not periodic"},
    "type": {"long_name": "motion type", "flag_values": np.arange(5, dtype=np.int8),
             "flag_meanings": "none I II III IV"},
    "lyapunov": {"long_name": "Lyapunov exponents, largest first, per unit time"},
}


def _template(job: GridJob, rows: int):
    import xarray as xr

    (a, av), (b, bv) = job.dims
    n1, n2 = job.shape
    data = {}
    encoding = {}
    for name, (trailing, dtype) in _variables(job).items():
        size = {"section": job.keep, "exponent": 2}
        shape = (n1, n2) + tuple(size[d] for d in trailing)
        fill = 0 if np.issubdtype(dtype, np.integer) else np.nan
        data[name] = ((a, b) + trailing, np.full(shape, fill, dtype=dtype), _ATTRS.get(name, {}))
        encoding[name] = {"chunks": (rows, n2) + tuple(size[d] for d in trailing)}
    n_chunks = math.ceil(n1 / rows)
    data["chunk_done"] = ("chunk", np.zeros(n_chunks, dtype=np.int8),
                          {"long_name": f"1 when rows [k*{rows}, (k+1)*{rows}) of {a} are stored"})
    encoding["chunk_done"] = {"chunks": (1,)}
    attrs = {k: v for k, v in job.attrs.items()} | {
        "job_fingerprint": job.fingerprint(), "rows_per_chunk": rows, "transient": job.transient,
        "periods": job.periods, "phase": job.phase, "rtol": job.rtol, "atol": job.atol, "tol": job.tol,
        "max_period": job.max_period}
    ds = xr.Dataset(data, coords={a: av, b: bv}, attrs=attrs)
    return ds, encoding


def _write_rows(group, result: dict, r0: int, r1: int, n2: int) -> None:
    for name, values in result.items():
        arr = group[name]
        arr[r0:r1] = values.reshape((r1 - r0, n2) + values.shape[1:])


def run_grid(job: GridJob, executor, *, store=None, resume: bool = False, chunk_size: int | None = None,
             progress: bool = True, label: str = "grid", on_chunk=None):
    """Compute every chunk of ``job`` not yet in ``store`` and return the full dataset.

    Parameters
    ----------
    job : GridJob
    executor : SerialExecutor, ThreadExecutor or DaskExecutor
    store : path, optional
        ``.zarr``: written chunk by chunk, resumable; ``.nc``: written at the end. None: in
        memory only.
    resume : bool
        Continue the store at ``store`` (made for this same job), computing only the chunks
        not flagged done. Without it an existing store is refused, never overwritten.
    chunk_size : int, optional
        Points per chunk, rounded down to whole rows (at least one row); default 256.
    progress : bool
        Progress bar on a terminal.
    on_chunk : callable, optional
        Called with the chunk index after each chunk is stored (tests use it).

    Returns
    -------
    xarray.Dataset
        Loaded in memory, with one variable per stored quantity over the two grid axes.
    """
    import xarray as xr

    from ..execution import Progress

    n1, n2 = job.shape
    if chunk_size is not None and (isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size must be an integer >= 1, got {chunk_size!r}")
    rows = max(1, (chunk_size or DEFAULT_CHUNK_POINTS) // n2)
    path = Path(store) if store is not None else None
    zarr_store = path is not None and path.suffix.lower() == ".zarr"
    if path is not None and path.suffix.lower() not in (".zarr", ".nc"):
        raise ValueError(f"store must end in .zarr or .nc, got {str(path)!r}")
    if resume and not zarr_store:
        raise ValueError(f"--resume needs a .zarr store, got {str(path)!r}")
    if path is not None and path.exists() and not resume:
        raise ValueError(f"store {str(path)!r} exists: pass --resume to continue it, or remove it")

    done = None
    if zarr_store and path.exists():
        old = xr.open_zarr(path, consolidated=False)
        if old.attrs.get("job_fingerprint") != job.fingerprint():
            raise ValueError(f"store {str(path)!r} holds a different job (other grid, model or settings): "
                             "cannot resume it")
        rows = int(old.attrs["rows_per_chunk"])  # the store's chunking, whatever chunk_size says now
        done = old["chunk_done"].values.astype(bool)
        old.close()
    template, encoding = _template(job, rows)
    n_chunks = template.sizes["chunk"]
    group = None
    if zarr_store:
        import zarr

        if done is None:
            template.to_zarr(path, mode="w-", encoding=encoding, consolidated=False)
            done = np.zeros(n_chunks, dtype=bool)
        group = zarr.open_group(str(path), mode="r+")
        memory = None
    else:
        done = np.zeros(n_chunks, dtype=bool)
        memory = {name: template[name].values.copy() for name in _variables(job)}

    def chunk_rows(k):
        return k * rows, min(n1, (k + 1) * rows)

    todo = [k for k in range(n_chunks) if not done[k]]
    bar = Progress(n1 * n2, label, enabled=None if progress else False)
    bar.skip(sum(n2 * (chunk_rows(k)[1] - chunk_rows(k)[0]) for k in range(n_chunks) if done[k]))
    with bar:
        tasks = ((k, job.task(chunk_rows(k)[0] * n2, chunk_rows(k)[1] * n2)) for k in todo)
        for k, result in executor.map_chunks(compute_chunk, tasks):
            r0, r1 = chunk_rows(k)
            if group is not None:
                _write_rows(group, result, r0, r1, n2)
                group["chunk_done"][k] = 1  # only after the data: a chunk cut short is redone
            else:
                for name, values in result.items():
                    memory[name][r0:r1] = values.reshape((r1 - r0, n2) + values.shape[1:])
            bar.update(n2 * (r1 - r0))
            if on_chunk is not None:
                on_chunk(k)
    if group is not None:
        ds = xr.open_zarr(path, consolidated=False).load()
        ds.close()
        return ds
    ds = template.copy()
    for name, values in memory.items():
        ds[name] = (template[name].dims, values, template[name].attrs)
    ds["chunk_done"][:] = 1
    if path is not None:
        ds.to_netcdf(path, engine="scipy")
    return ds
