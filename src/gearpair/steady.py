"""Steady state of a direct integration: period of the Poincaré sequence and motion type."""

from __future__ import annotations

import numpy as np

from .results import MotionType, SteadyState, Trajectory

__all__ = ["steady_state", "motion_type", "classify_poincare"]


def motion_type(u_min: float, u_max: float) -> MotionType:
    """The paper's motion type (sect. 3) from the extremes of u over a period.

    I: always in contact (u >= 1, or u <= -1 under a negative mean load); II: one-sided
    impacts (contact on one side only, and free flight); III: two-sided impacts
    (u > 1 and u < -1 both reached); IV: never in contact (|u| <= 1).
    """
    if u_min >= 1.0 or u_max <= -1.0:
        return MotionType.I
    touches_upper = u_max > 1.0
    touches_lower = u_min < -1.0
    if touches_upper and touches_lower:
        return MotionType.III
    if touches_upper or touches_lower:
        return MotionType.II
    return MotionType.IV


# A window still converging onto a lower period shrinks by at least this factor from its first
# quarter to its last; a settled n-periodic orbit keeps |P_{k+d} - P_k| constant to rounding.
_SHRINKING = 0.95


def classify_poincare(P: np.ndarray, *, tol: float = 1e-6, max_period: int = 32):
    """Period of a Poincaré sequence: (period or None, best candidate n, its deviation, abs tol).

    n-periodic means max_k |P_{k+n} - P_k| <= tol·max(1, max |P|) over the whole window
    (which must hold at least 2n points); the smallest such n is the period. Near a period
    doubling an orbit of period d approaches slowly along its flip direction: the window then
    passes as 2d-periodic while |P_{k+d} - P_k| is still shrinking. Such a window is called
    unsettled (period None; best candidate d, deviation its last-quarter value), not 2d.
    """
    P = np.asarray(P, dtype=float)
    if P.shape[0] < 2 or not np.all(np.isfinite(P)):
        return None, 1, float("inf"), tol
    abs_tol = tol * max(1.0, float(np.max(np.abs(P))))
    best_n, best_dev = 1, float("inf")
    for n in range(1, min(max_period, P.shape[0] // 2) + 1):
        dev = float(np.max(np.linalg.norm(P[n:] - P[:-n], axis=1)))
        if dev < best_dev:
            best_n, best_dev = n, dev
        if dev <= abs_tol:
            for d in range(1, n):
                if n % d:
                    continue
                gaps = np.linalg.norm(P[d:] - P[:-d], axis=1)
                quarter = max(1, gaps.size // 4)
                first, last = gaps[:quarter].mean(), gaps[-quarter:].mean()
                if gaps.size >= 8 and last < _SHRINKING * first:
                    return None, d, float(gaps[-quarter:].max()), abs_tol
            return n, n, dev, abs_tol
    return None, best_n, best_dev, abs_tol


def steady_state(trajectory: Trajectory, *, max_period: int = 32, tol: float = 1e-6) -> SteadyState:
    """Period and motion type of the window of ``trajectory``.

    The Poincaré sequence P_k is called n-periodic when max_k |P_{k+n} - P_k| <= tol * scale
    over the whole window (scale = max(1, max |P|)), with the window holding at least two
    repetitions (2n points). The smallest such n is the period. Near a period doubling the
    sequence settles slowly; then no n passes, the period is None and ``deviation`` says
    how far the best candidate was from settled. A claim of periodicity is never made from
    a window that has not settled, nor from one still converging onto a lower period
    (see :func:`classify_poincare`).

    Parameters
    ----------
    trajectory : Trajectory
    max_period : int
        Largest period tried (at most half the window).
    tol : float
        Relative tolerance on the Poincaré points.
    """
    if not trajectory.status.ok:
        raise ValueError(f"trajectory did not finish: {trajectory.message}")
    if not isinstance(max_period, int) or max_period < 1:
        raise ValueError(f"max_period must be an integer >= 1, got {max_period!r}")
    if not tol > 0.0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    period, best_n, best_dev, abs_tol = classify_poincare(trajectory.poincare, tol=tol, max_period=max_period)
    u_min = float(np.min(trajectory.period_u_min))
    u_max = float(np.max(trajectory.period_u_max))
    return SteadyState(
        period=period,
        type=motion_type(u_min, u_max) if period is not None else None,
        u_max=u_max,
        u_min=u_min,
        amplitude=0.5 * (u_max - u_min),
        deviation=best_dev,
        best_period=best_n,
        tol=abs_tol,
    )
