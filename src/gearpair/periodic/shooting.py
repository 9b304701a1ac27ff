"""Periodic orbits by Newton's method on the n-period stroboscopic map, with Floquet stability.

The map is P(y) = φ(nT; y) from the section Ωt = phase. Its Jacobian, the monodromy matrix,
comes from the variational equations integrated along the same piecewise trajectory: the
vector field of eq. 2 is continuous at u = ±1, so the saltation matrices are the identity
and the monodromy is the product of the segments' transition matrices (exact except at
grazing, where P is not differentiable).
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate
from ..integrate import integrate
from ..model import GearPair
from ..options import DEFAULT_INTEGRATOR, INTEGRATORS
from ..results import PeriodicOrbit
from ..steady import motion_type
from ..system import STATE_DIM, VARIATIONAL_DIM

__all__ = ["find_orbit", "stroboscopic_map", "ShootingError"]

# Shooting integrates more tightly than a simulation: the orbit is "exact" to this.
RTOL = 1e-12
ATOL = 1e-12

class ShootingError(RuntimeError):
    """Raised by ``find_orbit(..., check=True)`` when Newton's method does not converge."""


def _section_time(model: GearPair, phase: float) -> float:
    return phase / model.omega


def stroboscopic_map(model: GearPair, y, period: int = 1, phase: float = 0.0, *, jacobian: bool = False,
                     rtol: float = RTOL, atol: float = ATOL, max_steps: int = 10**7,
                     integrator: str = DEFAULT_INTEGRATOR):
    """P(y) = state after ``period`` forcing periods from y on the section Ωt = phase.

    ``integrator``: "propagator" (accurate to rounding; ``rtol``, ``atol`` then unused) or
    "dop853". Returns ``(P(y), monodromy or None, the kernel's Integration)``; raises
    RuntimeError if the integration stopped early.
    """
    y0 = np.zeros(VARIATIONAL_DIM if jacobian else STATE_DIM)
    y0[:STATE_DIM] = y
    if jacobian:
        y0[STATE_DIM:] = np.eye(STATE_DIM).ravel()  # Φ(0) = I, row-major
    out = integrate(model, y0, _section_time(model, phase), period, rtol=rtol, atol=atol, max_steps=max_steps,
                    integrator=integrator)
    if not out.status.ok:
        raise RuntimeError(out.status.value)
    y_end = out.y_end
    return (y_end[:STATE_DIM].copy(), (y_end[STATE_DIM:].reshape(STATE_DIM, STATE_DIM).copy() if jacobian else None),
            out)


def advance(model: GearPair, y, duration: float, rtol: float = RTOL, atol: float = ATOL, *,
            integrator: str = DEFAULT_INTEGRATOR) -> np.ndarray:
    """The state ``duration`` (< T) after the state y at t = 0 (mod T)."""
    out = integrate(model, np.asarray(y, dtype=float).copy(), 0.0, 0, duration, rtol=rtol, atol=atol,
                    max_steps=10**7, integrator=integrator, extremes_from=1)
    if not out.status.ok:
        raise RuntimeError(out.status.value)
    return out.y_end[:STATE_DIM].copy()


# The loosest Newton residual tolerance of shooting (relative to max(1, |y|)). The orbit-identity
# rule (system.SAME_ORBIT_RTOL = 1e-6) counts on orbits converged well below it, and a looser
# tolerance "converges" at the guess itself (tol = 1e300 at iteration 0).
MAX_NEWTON_TOL = 1e-7


def newton_tol(name: str, value) -> float:
    """The Newton residual tolerance: in (0, MAX_NEWTON_TOL]."""
    return _validate.real(name, value, f"finite and in (0, {MAX_NEWTON_TOL:g}]", lambda x: 0.0 < x <= MAX_NEWTON_TOL)


def _check(model, u0, v0, period, phase, tol, max_iter, integrator):
    if not isinstance(model, GearPair):
        raise _validate.KindError(f"model must be a GearPair, got {type(model).__name__}")
    _validate.choice("integrator", integrator, INTEGRATORS)
    _validate.state("u0", u0)
    _validate.state("v0", v0)
    _validate.count("period", period, 1, 64)
    _validate.phase("phase", phase)
    newton_tol("tol", tol)
    _validate.count("max_iter", max_iter, 1)


def find_orbit(model: GearPair, u0: float, v0: float, *, period: int = 1, phase: float = 0.0,
               tol: float = 1e-10, max_iter: int = 40, check: bool = False,
               integrator: str = DEFAULT_INTEGRATOR) -> PeriodicOrbit:
    """An n-periodic orbit of eq. 2 near the guess (u0, v0) on the section Ωt = phase.

    Newton's method on P(y) - y = 0 with the variational Jacobian, damped by halving the
    step while the residual grows. Converged means |P(y) - y| <= tol * max(1, |y|).

    Parameters
    ----------
    model : GearPair
    u0, v0 : float
        Guess of the state on the section.
    period : int
        n, in forcing periods.
    phase : float
        Section phase in radians, [0, 2π).
    tol : float
    max_iter : int
    check : bool
        Raise :class:`ShootingError` instead of returning an unconverged orbit.
    integrator : str
        Of the stroboscopic map and its monodromy: "propagator" (default) or "dop853" (at
        rtol = atol = 1e-12).

    Returns
    -------
    PeriodicOrbit
        With ``converged`` and ``message`` saying what happened; when not converged, the
        fields describe the last iterate and must not be taken for an orbit.
    """
    _check(model, u0, v0, period, phase, tol, max_iter, integrator)
    y = np.array([u0, v0], dtype=float)
    message = ""
    converged = False
    iterations = 0
    try:
        P, M, _ = stroboscopic_map(model, y, period, phase, jacobian=True, integrator=integrator)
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
            # Least squares, not a plain solve: on a type IV motion M - I is singular (the
            # neutral shift), and the minimum-norm step then leaves the free mean alone.
            step = np.linalg.lstsq(M - np.eye(2), -r, rcond=1e-13)[0]
            lam = 1.0
            while True:
                y_try = y + lam * step
                P_try, M_try, _ = stroboscopic_map(model, y_try, period, phase, jacobian=True, integrator=integrator)
                res_try = float(np.linalg.norm(P_try - y_try))
                if res_try < res or lam < 1.0 / 64.0:
                    break
                lam *= 0.5
            y, P, M, r, res = y_try, P_try, M_try, P_try - y_try, res_try
        else:
            iterations = max_iter
        if not converged and not message:
            if math.isfinite(res) and res <= tol * max(1.0, float(np.linalg.norm(y))):
                converged = True
            else:
                message = f"Newton did not converge in {max_iter} iterations (residual {res:.3e})"
    except RuntimeError as exc:
        message = f"integration failed: {exc}"
        res = math.inf
        M = np.full((2, 2), np.nan)
    if converged:
        message = f"converged in {iterations} Newton iterations (residual {res:.1e})"
    elif check:
        raise ShootingError(message)
    return orbit_at(model, y, period, phase, monodromy=M, converged=converged, message=message,
                    iterations=iterations, residual=res, integrator=integrator)


def orbit_at(model: GearPair, y, period: int, phase: float, *, monodromy=None, converged=True,
             message="", iterations=0, residual=math.nan, integrator: str = DEFAULT_INTEGRATOR) -> PeriodicOrbit:
    """A PeriodicOrbit record for the state y on the section (one more pass for its extremes)."""
    used = integrator
    try:
        _, M, out = stroboscopic_map(model, y, period, phase, jacobian=True, integrator=integrator)
        used = out.integrator
        monodromy = M
        u_min = float(np.min(out.u_min))
        u_max = float(np.max(out.u_max))
        crossing_times, crossing_boundaries = out.crossing_t, out.crossing_boundary.astype(np.int8)
    except RuntimeError as exc:
        u_min = u_max = math.nan
        crossing_times, crossing_boundaries = np.empty(0), np.empty(0, dtype=np.int8)
        converged, message = False, f"integration failed: {exc}"
    if monodromy is None or not np.all(np.isfinite(monodromy)):
        multipliers = np.full(2, np.nan + 0j)
        monodromy = np.full((2, 2), np.nan)
    else:
        multipliers = np.linalg.eigvals(monodromy).astype(complex)
        multipliers = multipliers[np.argsort(-np.abs(multipliers), kind="stable")]
    return PeriodicOrbit(
        model=model,
        u0=float(y[0]),
        v0=float(y[1]),
        period=int(period),
        phase=float(phase),
        type=motion_type(u_min, u_max) if converged and math.isfinite(u_min) else None,
        u_max=u_max,
        u_min=u_min,
        amplitude=0.5 * (u_max - u_min),
        crossing_times=crossing_times,
        crossing_boundaries=crossing_boundaries,
        multipliers=multipliers,
        monodromy=monodromy,
        converged=bool(converged),
        message=message,
        iterations=int(iterations),
        residual=float(residual),
        integrator=used,
    )
