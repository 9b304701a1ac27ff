"""Steady state of a direct integration: period of the Poincaré sequence and motion type.

The rule is the compiled one of :mod:`gearpair._kernels.classify`, which the orbit diagram,
basins and parameter maps apply too: a window is classified the same way wherever it is read.
"""

from __future__ import annotations

import numpy as np

from . import _validate
from ._kernels.classify import classify_window, motion_type_code
from .encoding import MotionType, period_or_none, type_from_code
from .results import SteadyState, Trajectory

__all__ = ["steady_state", "motion_type", "classify_poincare"]


def motion_type(u_min: float, u_max: float) -> MotionType:
    """The paper's motion type (sect. 3) from the extremes of u over a period.

    I: always in contact (u >= 1, or u <= -1 under a negative mean load); II: one-sided
    impacts (contact on one side only, and free flight); III: two-sided impacts
    (u > 1 and u < -1 both reached); IV: never in contact (|u| <= 1).
    """
    # NaN compares false with everything: the kernel would return a type for a missing value.
    u_min, u_max = _validate.real("u_min", u_min), _validate.real("u_max", u_max)
    if u_min > u_max:
        raise ValueError(f"u_min must be <= u_max, got u_min = {u_min!r}, u_max = {u_max!r}")
    return type_from_code(motion_type_code(u_min, u_max))


def classify_poincare(P, u_min: float = 0.0, u_max: float = 0.0, *, tol: float = 1e-6, max_period: int = 32):
    """Period, motion type and settling of Poincaré points ``P`` (shape (K, 2)) by the one rule.

    Returns
    -------
    period : int or None
        n, or None when not periodic to ``tol`` (or still converging onto a lower period).
    type : MotionType or None
        From ``u_min`` and ``u_max``, for a periodic window.
    deviation : float
        max_k |P_{k+n} - P_k| for the period, or for the best candidate.
    best_period : int
    abs_tol : float
        The absolute tolerance applied, tol · max(1, max |P|).
    """
    P = np.ascontiguousarray(P, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 2:
        raise ValueError(f"P must have shape (K, 2), got {P.shape}")
    tol = _validate.period_tol("tol", tol)
    max_period = _validate.count("max_period", max_period, 1)
    n, code, dev, best, abs_tol = classify_window(P, float(u_min), float(u_max), tol, max_period)
    return period_or_none(n), type_from_code(code), float(dev), int(best), float(abs_tol)


def steady_state(trajectory: Trajectory, *, max_period: int | None = None, tol: float | None = None) -> SteadyState:
    """Period and motion type of the window of ``trajectory``.

    The Poincaré sequence P_k is called n-periodic when max_k |P_{k+n} - P_k| <= tol * scale
    over the whole window (scale = max(1, max |P|)), with the window holding at least two
    repetitions (2n points); the smallest such n is the period. A window still converging onto
    a lower period (near a period doubling) is unsettled, whatever its length: the period is
    None and ``deviation`` says how far the best candidate was from settled. A claim of
    periodicity is never made from a window that has not settled
    (:mod:`gearpair._kernels.classify`).

    Parameters
    ----------
    trajectory : Trajectory
    max_period : int, optional
        Largest period tried (at most half the window); default the trajectory's window setting.
    tol : float, optional
        Relative tolerance on the Poincaré points; default the trajectory's window setting.
    """
    if not isinstance(trajectory, Trajectory):
        raise _validate.KindError(f"trajectory must be a Trajectory (from gearpair.simulate), got "
                                  f"{type(trajectory).__name__}")
    if not trajectory.status.ok:
        raise ValueError(f"trajectory did not finish: {trajectory.message}")
    window = trajectory.window
    u_min = float(np.min(trajectory.period_u_min))
    u_max = float(np.max(trajectory.period_u_max))
    period, mtype, dev, best, abs_tol = classify_poincare(
        trajectory.poincare, u_min, u_max, tol=window.tol if tol is None else tol,
        max_period=window.max_period if max_period is None else max_period)
    return SteadyState(period=period, type=mtype, u_max=u_max, u_min=u_min, amplitude=0.5 * (u_max - u_min),
                       deviation=dev, best_period=best, tol=abs_tol)
