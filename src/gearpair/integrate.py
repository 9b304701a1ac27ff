"""Direct integration of paper eq. 2: validation in front of the compiled kernel."""

from __future__ import annotations

import functools
import math

import numpy as np

from ._kernels.integrator import integrate_periods
from ._validate import count, real
from .model import GearPair
from .results import STATUS_BY_CODE, Crossings, Trajectory

__all__ = ["simulate", "IntegrationError"]


class IntegrationError(RuntimeError):
    """Raised by ``simulate(..., check=True)`` when the integration did not reach its end."""


def _tolerance(name: str, value) -> float:
    return real(name, value, "finite and > 0", lambda x: x > 0.0)


@functools.lru_cache(maxsize=1024)
def _kernel_inputs(model: GearPair) -> tuple[np.ndarray, np.ndarray]:
    """The packed (par, harm) arrays the kernels take (cached: sweeps and Newton iterations
    ask for the same model many times; the kernels never write to them)."""
    par = np.array([model.zeta, model.omega, model.f0])
    harm = np.ascontiguousarray(np.vstack(model.harmonics()))
    return par, harm


def simulate(
    model: GearPair,
    u0: float = 0.0,
    v0: float = 0.0,
    *,
    transient: int = 400,
    periods: int = 64,
    phase: float = 0.0,
    samples_per_period: int = 64,
    t_eval=None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int | None = None,
    check: bool = False,
) -> Trajectory:
    """Integrate eq. 2 from (u, u') = (u0, v0) at t = 0, exactly switching at u = ±1.

    Parameters
    ----------
    model : GearPair
    u0, v0 : float
        State at t = 0, the time origin of w(t) and f(t).
    transient : int
        Forcing periods T = 2π/Ω integrated and discarded before the window.
    periods : int
        Forcing periods in the sampled window (>= 1).
    phase : float
        Poincaré phase in radians, in [0, 2π): section points at Ωt = phase + 2πk.
    samples_per_period : int
        Dense-output samples per forcing period over the window (0 for none).
    t_eval : array_like, optional
        Sorted times at which to sample instead, anywhere in [phase/Ω, t_end] (the transient
        included).
    rtol, atol : float
        Local error tolerances of the DOP853 steps (Hairer's norm).
    max_steps : int, optional
        Bound on attempted steps; default 10⁵ + 5000 per period.
    check : bool
        Raise :class:`IntegrationError` instead of returning a failed status.

    Returns
    -------
    Trajectory
        With ``status`` telling whether the final time was reached; a failed run keeps what
        it integrated.
    """
    if not isinstance(model, GearPair):
        raise TypeError(f"model must be a GearPair, got {type(model).__name__}")
    u0 = real("u0", u0)
    v0 = real("v0", v0)
    transient = count("transient", transient, 0)
    periods = count("periods", periods, 1)
    samples_per_period = count("samples_per_period", samples_per_period, 0)
    phase = real("phase", phase, "in [0, 2π)", lambda x: 0.0 <= x < 2.0 * math.pi)
    rtol = _tolerance("rtol", rtol)
    atol = _tolerance("atol", atol)
    if rtol < 1e-14:
        raise ValueError(f"rtol must be >= 1e-14 (double precision), got {rtol!r}")
    total = transient + periods
    max_steps = count("max_steps", 100_000 + 5000 * total if max_steps is None else max_steps, 1)

    par, harm = _kernel_inputs(model)
    T = model.period
    t_phase = phase / model.omega
    y = np.array([u0, v0])
    no_samples = np.empty(0)
    stats = np.zeros(5, dtype=np.int64)
    crossing_parts = []
    h = 0.0
    if t_phase > 0.0:
        # Reach the section phase first: every period after that starts on the section.
        code, y, _, _, _, _, ct, cb, cv, st, h, reached = integrate_periods(
            y, 0.0, 0, t_phase, par, harm, rtol, atol, max_steps, h, no_samples)
        stats += st
        crossing_parts.append((ct, cb, cv))
        if code != 0:
            return _failed(model, STATUS_BY_CODE[code], reached, y, crossing_parts, stats, transient,
                           periods, phase, rtol, atol, check)
    t_end = t_phase + total * T
    if t_eval is None:
        n_samples = samples_per_period * periods
        t_eval = transient * T + np.arange(n_samples) * (T / max(samples_per_period, 1))
    else:
        t_eval = np.asarray(t_eval, dtype=float)
        if t_eval.ndim != 1 or not np.all(np.isfinite(t_eval)) or np.any(np.diff(t_eval) < 0):
            raise ValueError("t_eval must be a sorted 1-dimensional array of finite times")
        if t_eval.size and (t_eval[0] < t_phase or t_eval[-1] > t_end * (1 + 1e-15)):
            raise ValueError(f"t_eval must lie in [{t_phase:.6g}, {t_end:.6g}] (phase/Ω to the end), "
                             f"got [{t_eval[0]:.6g}, {t_eval[-1]:.6g}]")
        t_eval = t_eval - t_phase
    code, y_end, strobe, u_min, u_max, samples, ct, cb, cv, st, h, reached = integrate_periods(
        y, t_phase, total, 0.0, par, harm, rtol, atol, max_steps - int(stats[:2].sum()), h, t_eval)
    stats += st
    crossing_parts.append((ct + t_phase, cb, cv))
    status = STATUS_BY_CODE[code]
    if not status.ok:
        return _failed(model, status, t_phase + reached, y_end, crossing_parts,
                       stats, transient, periods, phase, rtol, atol, check)
    if np.isnan(samples).any():
        raise RuntimeError("internal error: a requested sample was not produced")
    return Trajectory(
        model=model,
        t=t_phase + t_eval,
        u=samples[:, 0].copy(),
        v=samples[:, 1].copy(),
        poincare_t=t_phase + T * np.arange(transient + 1, total + 1),
        poincare=strobe[transient + 1:].copy(),
        period_u_min=u_min[transient:].copy(),
        period_u_max=u_max[transient:].copy(),
        crossings=_crossings(crossing_parts),
        t_end=t_end,
        y_end=y_end,
        transient=transient,
        periods=periods,
        phase=phase,
        rtol=rtol,
        atol=atol,
        stats=_stats(stats),
        status=status,
    )


def _crossings(parts) -> Crossings:
    t, b, v = (np.concatenate([p[i] for p in parts]) for i in range(3))
    return Crossings(t, b.astype(np.int8), v)


def _stats(counters: np.ndarray) -> dict:
    names = ("steps", "rejected", "rhs_evals", "crossings", "dense")
    return {name: int(c) for name, c in zip(names, counters)}


def _failed(model, status, t_end, y_end, parts, stats, transient, periods, phase, rtol, atol, check):
    """A Trajectory for a run that stopped early: no window, but the state where it stopped."""
    if check:
        raise IntegrationError(f"{status.value} (at t = {t_end:.6g})")
    empty = np.empty(0)
    return Trajectory(model, empty, empty, empty, empty, np.empty((0, 2)), empty, empty,
                      _crossings(parts), t_end, y_end, transient, periods, phase, rtol, atol,
                      _stats(stats), status)
