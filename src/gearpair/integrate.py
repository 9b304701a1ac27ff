"""Direct integration of paper eq. 2: validation in front of the compiled kernels.

Two integrators (:data:`gearpair.options.INTEGRATORS`): the propagator (default;
:mod:`gearpair._kernels.propagator`), whose tables are built once per model and start phase
and kept here, and the DOP853 kernel (:mod:`gearpair._kernels.integrator`), which also
integrates any model out of the propagator's reach.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from . import _validate
from ._kernels.contract import COUNTER_NAMES, INTEGRATORS, N_COUNTERS, REJECTED, STEPS
from ._kernels.integrator import integrate_periods
from ._kernels.propagator import prepare, propagate_tables
from .model import GearPair
from .options import DEFAULT_INTEGRATOR, WindowOptions, window_options
from .results import Crossings, Status, Trajectory
from .stopping import check, stoppable
from .system import kernel_inputs

__all__ = ["simulate", "IntegrationError", "Integration", "integrate"]

_NO_SAMPLES = np.empty(0)
_NO_LOGS = np.empty((0, 2))


class IntegrationError(RuntimeError):
    """Raised by ``simulate(..., check=True)`` when the integration did not reach its end."""


class Integration(NamedTuple):
    """What one call of the compiled integrator returns (:func:`gearpair._kernels.integrator.integrate_periods`).

    Times are elapsed from the start of the call; per-period arrays have one entry per period
    (and one more for a tail). ``integrator`` names the integrator that ran: "dop853" for a
    model out of the propagator's reach even when the propagator was asked for.
    """

    status: Status
    y_end: np.ndarray
    strobe: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    samples: np.ndarray
    crossing_t: np.ndarray
    crossing_boundary: np.ndarray
    crossing_v: np.ndarray
    stats: np.ndarray
    h_last: float
    elapsed: float
    integrator: str = "dop853"


@functools.lru_cache(maxsize=64)
def propagator_tables(model: GearPair, t0: float):
    """The propagator's tables for ``model`` and runs starting at forcing time ``t0``, or None
    when the model is out of the propagator's reach (:func:`gearpair._kernels.propagator.prepare`).

    Cached: shooting and continuation integrate the same model from the same phase many times.
    """
    par, harm = kernel_inputs(model)
    tab, degree, ok = prepare(par, harm, float(t0))
    return (tab, degree) if ok else None


def integrate(model: GearPair, y0: np.ndarray, t0: float, n_periods: int, tail: float = 0.0, *, rtol: float,
              atol: float, max_steps: int, h0: float = 0.0, t_eval=_NO_SAMPLES,
              integrator: str = DEFAULT_INTEGRATOR, extremes_from: int = 0) -> Integration:
    """``n_periods`` forcing periods and a ``tail`` of eq. 2 from state ``y0`` (u, v, and Φ row-major
    when it has 6 entries) at forcing time ``t0``: the compiled kernel, its output named.

    ``integrator`` is "propagator" or "dop853"; ``rtol``, ``atol`` and ``h0`` are DOP853's
    (the propagator is accurate to rounding). The propagator does not look for the extremes of
    u in the periods before ``extremes_from`` (their u_min, u_max are NaN); DOP853 finds them
    in every period at no extra cost.

    The arguments are not checked here: callers (simulate, shooting) have checked them.
    """
    par, harm = kernel_inputs(model)
    if integrator == "propagator":
        tables = propagator_tables(model, t0)
        if tables is not None:
            out = propagate_tables(y0, t0, n_periods, tail, par, harm, tables[0], tables[1], max_steps, t_eval,
                                   extremes_from, _NO_LOGS)
            return Integration(Status.from_code(out[0]), *out[1:], integrator="propagator")
    elif integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    out = integrate_periods(y0, t0, n_periods, tail, par, harm, rtol, atol, max_steps, h0, t_eval)
    return Integration(Status.from_code(out[0]), *out[1:], integrator="dop853")


# Runs longer than this many periods go in blocks: each kernel call's per-period arrays stay
# small, progress can be shown and a stop asked for between blocks. (Shorter runs are one call,
# bitwise the window of the same length in a sweep.)
BLOCK_PERIODS = 50_000


def simulate(model: GearPair, u0: float = 0.0, v0: float = 0.0, *, window: WindowOptions | None = None,
             samples_per_period: int | None = None, t_eval=None, max_steps: int | None = None, check: bool = False,
             progress: bool | None = None, **settings) -> Trajectory:
    """Integrate eq. 2 from (u, u') = (u0, v0) at t = 0, exactly switching at u = ±1.

    Parameters
    ----------
    model : GearPair
    u0, v0 : float
        State at t = 0, the time origin of w(t) and f(t).
    window : WindowOptions, optional
        Transient, sampled periods, Poincaré phase, tolerances, integrator; or give any of them
        as keywords (``transient=400``, ``periods=64``, ``phase=0.0``, ``rtol=1e-10``,
        ``atol=1e-12``, ``integrator="propagator"`` or ``"dop853"``). Poincaré points at
        Ωt = phase + 2πk, one per sampled period.
    samples_per_period : int, optional
        Dense-output samples per forcing period over the window (default 64; 0 for none); not
        with ``t_eval``.
    t_eval : array_like, optional
        Sorted times at which to sample instead, anywhere in [phase/Ω, t_end] (the transient
        included).
    max_steps : int, optional
        Bound on attempted steps (DOP853) or panels (propagator); default 10⁵ + 5000 per period.
    check : bool
        Raise :class:`IntegrationError` instead of returning a failed status.
    progress : bool or None
        A progress bar (tqdm) for runs longer than ``BLOCK_PERIODS`` periods: True always, False
        never, None (default) in a notebook or on a terminal.

    Returns
    -------
    Trajectory
        With ``status`` telling whether the final time was reached; a failed run keeps what
        it integrated. A run longer than ``BLOCK_PERIODS`` periods keeps the crossings of its
        window only (``crossings_from`` says from when).

    Raises
    ------
    gearpair.stopping.Interrupted
        When SIGINT or SIGTERM asked for a stop (checked between blocks of a long run).
    """
    if not isinstance(model, GearPair):
        raise _validate.KindError(f"model must be a GearPair, got {type(model).__name__}")
    window = window_options(window, **settings)
    y = np.array([_validate.state("u0", u0), _validate.state("v0", v0)])
    if t_eval is not None and samples_per_period is not None:
        raise TypeError(f"give samples_per_period or t_eval, not both (t_eval sets the samples): got "
                        f"samples_per_period={samples_per_period!r}")
    samples_per_period = _validate.count("samples_per_period", 64 if samples_per_period is None else
                                         samples_per_period, 0)
    total = window.transient + window.periods
    max_steps = _validate.count("max_steps", 100_000 + 5000 * total if max_steps is None else max_steps, 1)
    T = model.period
    t_phase = window.phase / model.omega
    t_end = t_phase + total * T
    if t_eval is None:
        _validate.memory("the sampled window", samples_per_period * window.periods * _BYTES_PER_SAMPLE
                         + window.periods * _BYTES_PER_PERIOD)
        t_eval = window.transient * T + np.arange(samples_per_period * window.periods) * (T / max(samples_per_period, 1))
    else:
        t_eval = _checked_times(t_eval, t_phase, t_end) - t_phase
        _validate.memory("the sampled window", t_eval.size * _BYTES_PER_SAMPLE + window.periods * _BYTES_PER_PERIOD)

    from .execution import announce_work

    announce_work("simulate", total, window.integrator)
    run = _Run(model, window, check)
    h = 0.0
    with stoppable():
        if t_phase > 0.0:
            # Reach the section phase first: every period after that starts on the section.
            first = integrate(model, y, 0.0, 0, t_phase, rtol=window.rtol, atol=window.atol, max_steps=max_steps,
                              integrator=window.integrator, extremes_from=1)
            run.add(first, 0.0)
            if not first.status.ok:
                return run.failed(first.status, first.elapsed, first.y_end)
            y, h = first.y_end, first.h_last
        if total <= BLOCK_PERIODS:
            out = integrate(model, y, t_phase, total, rtol=window.rtol, atol=window.atol,
                            max_steps=max_steps - run.attempted, h0=h, t_eval=t_eval, integrator=window.integrator,
                            extremes_from=window.transient)
            run.add(out, t_phase)
            if not out.status.ok:
                return run.failed(out.status, t_phase + out.elapsed, out.y_end)
            strobe, u_min, u_max, samples, y_end = out.strobe, out.u_min, out.u_max, out.samples, out.y_end
            strobe, u_min, u_max = strobe[window.transient + 1:], u_min[window.transient:], u_max[window.transient:]
        else:
            result = _in_blocks(model, y, h, t_phase, t_eval, window, max_steps, run, progress)
            if isinstance(result, Trajectory):
                return result
            strobe, u_min, u_max, samples, y_end = result
    if np.isnan(samples).any():
        raise RuntimeError("internal error: a requested sample was not produced")
    return Trajectory(
        model=model,
        t=t_phase + t_eval,
        u=samples[:, 0].copy(),
        v=samples[:, 1].copy(),
        poincare_t=t_phase + T * np.arange(window.transient + 1, total + 1),
        poincare=strobe.copy(),
        period_u_min=u_min.copy(),
        period_u_max=u_max.copy(),
        crossings=run.crossings(),
        t_end=t_end,
        y_end=y_end,
        window=window,
        stats=run.stats(),
        status=Status.SUCCESS,
        crossings_from=run.crossings_from,
        integrator=run.integrator,
    )


# Bytes kept per dense sample (t, u, v and the kernel's copy) and per sampled period (its Poincaré
# point, extremes and time), for the memory check before anything is allocated.
_BYTES_PER_SAMPLE = 48
_BYTES_PER_PERIOD = 48


def _in_blocks(model, y, h, t_phase, t_eval, window, max_steps, run, progress):
    """A long run, ``BLOCK_PERIODS`` periods a kernel call: (strobe, u_min, u_max, samples, y_end)
    of the window, or a failed Trajectory."""
    from .execution import Progress

    T = model.period
    total = window.transient + window.periods
    strobe = np.empty((window.periods, 2))
    u_min = np.empty(window.periods)
    u_max = np.empty(window.periods)
    samples = np.full((t_eval.size, 2), np.nan)
    run.keep_crossings_from(window.transient * T)
    done = 0
    with Progress(total, "simulate", enabled=progress, unit="periods") as bar:
        while done < total:
            n = min(BLOCK_PERIODS, total - done)
            start = done * T  # elapsed from the section at t_phase
            lo, hi = np.searchsorted(t_eval, [start, start + n * T], side="left")
            hi = t_eval.size if done + n == total else hi
            out = integrate(model, y, t_phase, n, rtol=window.rtol, atol=window.atol,
                            max_steps=max_steps - run.attempted, h0=h, t_eval=t_eval[lo:hi] - start,
                            integrator=window.integrator, extremes_from=max(0, window.transient - done))
            run.add(out, t_phase + start)
            if not out.status.ok:
                return run.failed(out.status, t_phase + start + out.elapsed, out.y_end)
            samples[lo:hi] = out.samples
            # Periods done .. done + n of the run; the window is periods transient .. total.
            first = max(done, window.transient)
            if first < done + n:
                k = first - window.transient
                m = done + n - first
                strobe[k:k + m] = out.strobe[first - done + 1:]
                u_min[k:k + m] = out.u_min[first - done:]
                u_max[k:k + m] = out.u_max[first - done:]
            y, h = out.y_end, out.h_last
            done += n
            bar.update(n)
            check("nothing was written")
    return strobe, u_min, u_max, samples, y


def _checked_times(t_eval, t_phase: float, t_end: float) -> np.ndarray:
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or not np.all(np.isfinite(t_eval)) or np.any(np.diff(t_eval) < 0):
        raise ValueError("t_eval must be a sorted 1-dimensional array of finite times")
    if t_eval.size and (t_eval[0] < t_phase or t_eval[-1] > t_end * (1 + 1e-15)):
        raise ValueError(f"t_eval must lie in [{t_phase:.6g}, {t_end:.6g}] (phase/Ω to the end), "
                         f"got [{t_eval[0]:.6g}, {t_eval[-1]:.6g}]")
    return t_eval


class _Run:
    """What the kernel calls of one simulation have produced: crossings and counters."""

    def __init__(self, model, window, check):
        self.model, self.window, self.check = model, window, check
        self.parts = []
        self.counters = np.zeros(N_COUNTERS, dtype=np.int64)
        self.crossings_from = 0.0
        self.integrator = window.integrator  # the one that ran (DOP853 for a model out of the propagator's reach)

    def keep_crossings_from(self, t: float) -> None:
        """Record only the crossings at t or later (a long run keeps its window's)."""
        self.crossings_from = t

    def add(self, out: Integration, t_start: float):
        """Record a kernel call that began at time ``t_start``."""
        t = out.crossing_t + t_start
        keep = t >= self.crossings_from
        self.parts.append((t[keep], out.crossing_boundary[keep], out.crossing_v[keep]))
        self.counters += out.stats
        self.integrator = out.integrator

    @property
    def attempted(self) -> int:
        return int(self.counters[STEPS] + self.counters[REJECTED])

    def crossings(self) -> Crossings:
        t, b, v = (np.concatenate([p[i] for p in self.parts]) for i in range(3))
        return Crossings(t, b.astype(np.int8), v)

    def stats(self) -> dict:
        return {name: int(c) for name, c in zip(COUNTER_NAMES, self.counters)}

    def failed(self, status: Status, t_end: float, y_end) -> Trajectory:
        """A Trajectory for a run that stopped early: no window, but the state where it stopped."""
        if self.check:
            raise IntegrationError(f"{status.value} (at t = {t_end:.6g})")
        empty = np.empty(0)
        return Trajectory(self.model, empty, empty, empty, empty, np.empty((0, 2)), empty, empty,
                          self.crossings(), t_end, y_end, self.window, self.stats(), status, self.crossings_from,
                          self.integrator)
