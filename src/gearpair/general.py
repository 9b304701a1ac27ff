"""Solvers of the general piecewise-linear model (:mod:`gearpair.systems`): integration, shooting, Floquet.

Phase 1 of issue 21: the exact-switching DOP853 kernel (:mod:`gearpair._kernels.general`) on
states of any size; :func:`simulate_system`; Newton on the 2n-dimensional stroboscopic map with
the variational monodromy (:func:`find_system_orbit`), whose 2n Floquet multipliers are checked
against Liouville's formula det Φ(nT) = exp(−tr(M⁻¹C) nT) on every result. Not yet here: the
propagator for this model, continuation, orbit diagrams, Lyapunov spectra, basins, maps, stores.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import NamedTuple

import numpy as np

from . import _validate
from ._kernels.contract import COUNTER_NAMES
from ._kernels.general import integrate_general
from .encoding import Status
from .system_results import LIOUVILLE_RTOL, ContactPattern, SystemOrbit, SystemTrajectory
from .systems import PiecewiseLinearSystem, kernel_arrays

__all__ = ["integrate_system", "simulate_system", "system_map", "find_system_orbit", "SystemIntegration"]

RTOL = 1e-12  # shooting's tolerances, as for eq. 2 (periodic/shooting.py)
ATOL = 1e-12
_NO_SAMPLES = np.empty(0)


class SystemIntegration(NamedTuple):
    """One kernel call's outputs, named (:func:`gearpair._kernels.general.integrate_general`)."""

    status: Status
    y_end: np.ndarray
    strobe: np.ndarray
    z_min: np.ndarray
    z_max: np.ndarray
    samples: np.ndarray
    crossing_t: np.ndarray
    crossing_clearance: np.ndarray
    crossing_side: np.ndarray
    crossing_v: np.ndarray
    dwell: np.ndarray
    stats: np.ndarray
    h_last: float
    elapsed: float


@functools.lru_cache(maxsize=64)
def _arrays(system: PiecewiseLinearSystem, t0: float):
    return kernel_arrays(system, t0)


def _check_system(system):
    if not isinstance(system, PiecewiseLinearSystem):
        raise _validate.KindError(f"system must be a PiecewiseLinearSystem, got {type(system).__name__}")


def integrate_system(system: PiecewiseLinearSystem, y0, t0: float, n_periods: int, tail: float = 0.0, *,
                     rtol: float = 1e-10, atol: float = 1e-12, max_steps: int = 10**7, h0: float = 0.0,
                     t_eval=_NO_SAMPLES) -> SystemIntegration:
    """``n_periods`` periods and a ``tail`` from state ``y0`` (2n, or 2n + 4n² with Φ) at forcing time t0."""
    minv_c, minv_k, dirs, minv_d, gaps, four, seg_e, seg_k = _arrays(system, float(t0))
    y0 = np.ascontiguousarray(y0, dtype=float)
    out = integrate_general(y0, float(t0), int(n_periods), float(tail), system.omega, minv_c, minv_k, dirs, minv_d,
                            gaps, four, seg_e, seg_k, system.output, float(rtol), float(atol), int(max_steps),
                            float(h0), np.ascontiguousarray(t_eval, dtype=float))
    return SystemIntegration(Status.from_code(out[0]), *out[1:])


def _contact(dwell: np.ndarray) -> ContactPattern:
    """The contact pattern from the kernel's time on each side of each clearance."""
    total = dwell.sum(axis=1, keepdims=True)
    fractions = np.divide(dwell, total, out=np.zeros_like(dwell), where=total > 0)
    visited = tuple(tuple(sorted({int(s) for s, on in zip((-1, 0, 1), fractions[j]) if on > 0}))
                    for j in range(dwell.shape[0]))
    return ContactPattern(fractions=fractions, sides_visited=visited)


def simulate_system(system: PiecewiseLinearSystem, start=None, *, transient: int = 0, periods: int = 10,
                    samples_per_period: int = 64, rtol: float = 1e-10, atol: float = 1e-12,
                    max_steps: int = 10**7) -> SystemTrajectory:
    """Integrate the general model from ``start`` (2n: positions, then velocities; default the
    system's own) at t = 0 over ``transient`` + ``periods`` periods, switching exactly on every
    clearance and stopping at every breakpoint. Samples, extremes, crossings and the contact
    pattern are those of the window after the transient.
    """
    _check_system(system)
    y0 = np.array(system.start if start is None else start, dtype=float)
    if y0.shape != (system.state_dim,) or not np.all(np.isfinite(y0)):
        raise ValueError(f"start must be {system.state_dim} finite numbers (positions, then velocities), "
                         f"got {np.asarray(start).tolist()!r}")
    transient = _validate.count("transient", transient, 0)
    periods = _validate.count("periods", periods, 1)
    samples_per_period = _validate.count("samples_per_period", samples_per_period, 0)
    rtol = _validate.rtol("rtol", rtol)
    atol = _validate.positive("atol", atol)
    T = system.period
    if transient:
        pre = integrate_system(system, y0, 0.0, transient, rtol=rtol, atol=atol, max_steps=max_steps)
        if not pre.status.ok:
            raise RuntimeError(f"transient: {pre.status.value}")
        y0 = pre.y_end.copy()
    n_s = samples_per_period * periods
    t_eval = np.arange(n_s + 1) * (T / samples_per_period) if samples_per_period else _NO_SAMPLES
    out = integrate_system(system, y0, 0.0, periods, rtol=rtol, atol=atol, max_steps=max_steps, t_eval=t_eval)
    t0 = transient * T
    t = t_eval + t0
    z = (system.output_value(out.samples[:, :system.n], t_eval) if t_eval.size else np.empty(0))
    return SystemTrajectory(
        system=system, t=t, y=out.samples, z=z, strobe=out.strobe, z_min=out.z_min, z_max=out.z_max,
        crossing_t=out.crossing_t + t0, crossing_clearance=out.crossing_clearance,
        crossing_side=out.crossing_side, contact=_contact(out.dwell),
        status=out.status, stats=dict(zip(COUNTER_NAMES, (int(x) for x in out.stats))))


def system_map(system: PiecewiseLinearSystem, y, period: int = 1, phase: float = 0.0, *, jacobian: bool = False,
               rtol: float = RTOL, atol: float = ATOL, max_steps: int = 10**7):
    """P(y): the state after ``period`` periods from y on the section Ωt = phase; with ``jacobian``
    the monodromy (2n x 2n) from the variational equations too. Returns (P(y), Φ or None, integration)."""
    nn = system.state_dim
    y0 = np.zeros(nn + nn * nn if jacobian else nn)
    y0[:nn] = y
    if jacobian:
        y0[nn:] = np.eye(nn).ravel()
    out = integrate_system(system, y0, phase / system.omega, period, rtol=rtol, atol=atol, max_steps=max_steps)
    if not out.status.ok:
        raise RuntimeError(out.status.value)
    return out.y_end[:nn].copy(), (out.y_end[nn:].reshape(nn, nn).copy() if jacobian else None), out


def find_system_orbit(system: PiecewiseLinearSystem, guess=None, *, period: int = 1, phase: float = 0.0,
                      tol: float = 1e-10, max_iter: int = 40) -> SystemOrbit:
    """An n-periodic orbit near ``guess`` (2n; default the system's start) by Newton's method on
    P(y) − y with the variational monodromy, damped by halving while the residual grows;
    converged when |P(y) − y| <= tol max(1, |y|). The 2n Floquet multipliers are the
    monodromy's eigenvalues, sorted by modulus (largest first).
    """
    _check_system(system)
    nn = system.state_dim
    y = np.array(system.start if guess is None else guess, dtype=float)
    if y.shape != (nn,) or not np.all(np.isfinite(y)):
        raise ValueError(f"guess must be {nn} finite numbers (positions, then velocities), got "
                         f"{np.asarray(guess).tolist()!r}")
    period = _validate.count("period", period, 1, 64)
    phase = _validate.phase("phase", phase)
    tol = _validate.positive("tol", tol)
    max_iter = _validate.count("max_iter", max_iter, 1)
    converged = False
    message = ""
    iterations = 0
    res = math.inf
    M = np.full((nn, nn), np.nan)
    try:
        P, M, _ = system_map(system, y, period, phase, jacobian=True)
        r = P - y
        res = float(np.linalg.norm(r))
        for iterations in range(1, max_iter + 1):
            if not (math.isfinite(res) and np.all(np.isfinite(y))):
                message = f"Newton diverged (residual {res:.3e})"
                break
            if res <= tol * max(1.0, float(np.linalg.norm(y))):
                converged = True
                iterations -= 1
                break
            # Least squares: M − I is singular along a neutral direction (e.g. a free rigid-body mode).
            step = np.linalg.lstsq(M - np.eye(nn), -r, rcond=1e-13)[0]
            lam = 1.0
            while True:
                y_try = y + lam * step
                P_try, M_try, _ = system_map(system, y_try, period, phase, jacobian=True)
                res_try = float(np.linalg.norm(P_try - y_try))
                if res_try < res or lam < 1.0 / 64.0:
                    break
                lam *= 0.5
            y, P, M, r, res = y_try, P_try, M_try, P_try - y_try, res_try
        else:
            iterations = max_iter
            converged = math.isfinite(res) and res <= tol * max(1.0, float(np.linalg.norm(y)))
            if not converged:
                message = f"Newton did not converge in {max_iter} iterations (residual {res:.3e})"
    except RuntimeError as exc:
        message = f"integration failed: {exc}"
    if converged:
        message = f"converged in {iterations} Newton iterations (residual {res:.1e})"
    z_min = z_max = math.nan
    contact = ContactPattern(fractions=np.full((len(system.clearances), 3), np.nan), sides_visited=())
    if converged:
        _, M, out = system_map(system, y, period, phase, jacobian=True)
        z_min, z_max = float(np.min(out.z_min)), float(np.max(out.z_max))
        contact = _contact(out.dwell)
    if np.all(np.isfinite(M)):
        mult = np.linalg.eigvals(M).astype(complex)
        mult = mult[np.argsort(-np.abs(mult), kind="stable")]
        det = float(np.linalg.det(M))
    else:
        mult = np.full(nn, np.nan + 0j)
        det = math.nan
    liouville = math.exp(-system.trace_minv_c() * period * system.period)
    orbit = SystemOrbit(system=system, state=y, period=period, phase=phase, multipliers=mult, monodromy=M, det=det,
                        liouville=liouville, z_min=z_min, z_max=z_max, contact=contact, converged=bool(converged),
                        iterations=int(iterations), residual=float(res), message=message)
    # Liouville's formula checked on every result (the one rule: SystemOrbit.liouville_ok): a
    # monodromy that breaks it is not trusted, and the message says so.
    if converged and not orbit.liouville_ok:
        orbit = dataclasses.replace(orbit, message=message + (
            f"; Liouville check failed (det {det:.6e} against exp(-tr(M^-1 C) nT) = {liouville:.6e}, "
            f"known to {orbit.liouville_scale * LIOUVILLE_RTOL:.1e}): the multipliers are not to be trusted"))
    return orbit
