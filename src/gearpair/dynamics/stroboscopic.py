"""The stroboscopic (Poincaré) map of eq. 2: the one interface every global analysis reuses.

A state (u, u') is given on the section Ωt ≡ φ (mod 2π), the section phase. One iterate
of the map is one forcing period T = 2π/Ω of the exact-switching integrator
(:func:`gearpair._kernels.integrator.integrate_periods`), whose strobe points are step
ends, not interpolations. A *window* is ``transient`` discarded iterates followed by
``periods`` sampled ones, optionally with the variational equations integrated along the
sampled part for the Lyapunov exponents (:mod:`gearpair.dynamics.lyapunov`).

The compiled :func:`window_kernel` works on plain arrays and releases the GIL, so the
bifurcation sweep calls it point after point and the execution layer
(:mod:`gearpair.execution`) calls :func:`batch_kernel` from several threads, or on Dask
workers, on disjoint slices of a grid of independent points.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from .._kernels._jit import jit, refresh_stale_cache
from .._kernels.integrator import integrate_periods
from ..integrate import _kernel_inputs
from ..model import GearPair
from ..results import STATUS_BY_CODE, MotionType
from ..steady import classify_poincare, motion_type

__all__ = ["StroboscopicMap", "WindowState", "classify_window", "vary", "SCALAR_PARAMETERS",
           "window_kernel", "batch_kernel"]

# Parameters a sweep or a map may vary: the normalized ones of eq. 2, and those of the
# paper's eq. 4 when the model was built from it.
MODEL_PARAMETERS = ("omega", "zeta", "f0")
PAPER_PARAMETERS = ("eps", "mu", "f1", "theta")
SCALAR_PARAMETERS = MODEL_PARAMETERS + PAPER_PARAMETERS


def vary(model: GearPair, name: str, value: float) -> GearPair:
    """``model`` with one scalar parameter set to ``value``.

    ``omega``, ``zeta`` and ``f0`` are fields of the model; ``eps``, ``mu``, ``f1`` and
    ``theta`` are parameters of eq. 4 and need a model built by :meth:`GearPair.paper`
    (its record is kept up to date, so ζ = εμ follows a change of ε or μ).

    Raises
    ------
    ValueError
        If ``name`` is not a scalar parameter of this model, or ``value`` breaks its rule.
    """
    if name not in SCALAR_PARAMETERS:
        raise ValueError(f"parameter must be one of {', '.join(SCALAR_PARAMETERS)}, got {name!r}")
    value = float(value)
    if model.paper:
        if name == "omega":
            return model.replace(omega=value)
        record = {k: v for k, v in model.paper.items() if v is not None}
        if name == "zeta" or "mu" not in record:
            record.pop("mu", None)
            record["zeta"] = model.zeta
        if name == "mu":
            record.pop("zeta", None)
        if name == "eps" and "eps_n" in record:
            record["eps_n"] = (value,) + tuple(record["eps_n"][1:])
        if name == "f1" and "f_n" in record:
            record["f_n"] = (value,) + tuple(record["f_n"][1:])
        record[name] = value
        return GearPair.paper(**record, omega=model.omega)
    if name in PAPER_PARAMETERS:
        raise ValueError(f"parameter {name!r} is one of the paper's eq. 4 and needs a model built from it "
                         f"(--preset or [paper]); this model only has {', '.join(MODEL_PARAMETERS)}")
    return model.replace(**{name: value})


def _count(name: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _real(name: str, value, rule: str = "finite", ok=lambda x: True) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or not ok(value):
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return float(value)


# --------------------------------------------------------------------------- kernels


@jit
def window_kernel(y0, transient, periods, par, harm, phase, rtol, atol, max_steps, variational,
                  points_out, logs_out):
    """Iterate the stroboscopic map from ``y0`` (on the section Ωt = ``phase``).

    ``transient`` iterates are discarded, then ``periods`` are sampled into ``points_out``
    (shape (periods, 2)). With ``variational`` the sampled iterates carry the state
    transition matrix, re-orthonormalized (Gram–Schmidt) at every section, and
    ``logs_out[k]`` receives log R11, log R22 of period k (shape (periods, 2)).
    Without it the whole window is one kernel call, exactly as
    :func:`gearpair.integrate.simulate` makes it.

    Returns
    -------
    status, y_end (2,), u_min, u_max over the sampled window, steps attempted
    """
    t0 = phase / par[1]
    no_samples = np.empty(0)
    y = np.empty(2)
    y[0] = y0[0]
    y[1] = y0[1]
    u_min = np.inf
    u_max = -np.inf
    if not variational:
        status, y_end, strobe, pmin, pmax, _, _, _, _, st, _, _ = integrate_periods(
            y, t0, transient + periods, 0.0, par, harm, rtol, atol, max_steps, 0.0, no_samples)
        steps = st[0] + st[1]
        if status != 0:
            return status, y_end, u_min, u_max, steps
        for k in range(periods):
            points_out[k, 0] = strobe[transient + 1 + k, 0]
            points_out[k, 1] = strobe[transient + 1 + k, 1]
            u_min = min(u_min, pmin[transient + k])
            u_max = max(u_max, pmax[transient + k])
        return status, y_end, u_min, u_max, steps
    steps = 0
    h = 0.0
    if transient > 0:
        status, y, _, _, _, _, _, _, _, st, h, _ = integrate_periods(
            y, t0, transient, 0.0, par, harm, rtol, atol, max_steps, 0.0, no_samples)
        steps += st[0] + st[1]
        if status != 0:
            return status, y, u_min, u_max, steps
    z = np.zeros(6)
    z[0] = y[0]
    z[1] = y[1]
    z[2] = 1.0
    z[5] = 1.0
    for k in range(periods):
        status, z_end, _, pmin, pmax, _, _, _, _, st, h, _ = integrate_periods(
            z, t0, 1, 0.0, par, harm, rtol, atol, max_steps - steps, h, no_samples)
        steps += st[0] + st[1]
        if status != 0:
            y[0] = z_end[0]
            y[1] = z_end[1]
            return status, y, u_min, u_max, steps
        u_min = min(u_min, pmin[0])
        u_max = max(u_max, pmax[0])
        points_out[k, 0] = z_end[0]
        points_out[k, 1] = z_end[1]
        # Columns of Φ (row-major in z[2:6]): c0 = (Φ00, Φ10), c1 = (Φ01, Φ11).
        a0 = z_end[2]
        b0 = z_end[4]
        a1 = z_end[3]
        b1 = z_end[5]
        r11 = math.sqrt(a0 * a0 + b0 * b0)
        q0a = a0 / r11
        q0b = b0 / r11
        r12 = q0a * a1 + q0b * b1
        a1 -= r12 * q0a
        b1 -= r12 * q0b
        r22 = math.sqrt(a1 * a1 + b1 * b1)
        logs_out[k, 0] = math.log(r11)
        logs_out[k, 1] = math.log(r22)
        z[0] = z_end[0]
        z[1] = z_end[1]
        z[2] = q0a
        z[3] = a1 / r22
        z[4] = q0b
        z[5] = b1 / r22
    y[0] = z[0]
    y[1] = z[1]
    return 0, y, u_min, u_max, steps


@jit
def batch_kernel(lo, hi, Y0, PAR, HARM, transient, periods, phase, rtol, atol, max_steps, variational,
                 STATUS, Y_END, U_MIN, U_MAX, POINTS, LOGS, STEPS):
    """:func:`window_kernel` for the independent points ``lo <= i < hi`` of a batch.

    Point i starts from ``Y0[i]`` with parameters ``PAR[i]``, ``HARM[i]`` and writes row i
    of the output arrays only, so threads given disjoint ranges never share a write.
    """
    for i in range(lo, hi):
        status, y_end, u_min, u_max, steps = window_kernel(
            Y0[i], transient, periods, PAR[i], HARM[i], phase, rtol, atol, max_steps, variational,
            POINTS[i], LOGS[i])
        STATUS[i] = status
        Y_END[i, 0] = y_end[0]
        Y_END[i, 1] = y_end[1]
        U_MIN[i] = u_min
        U_MAX[i] = u_max
        STEPS[i] = steps


refresh_stale_cache(window_kernel, batch_kernel)


# --------------------------------------------------------------------------- classification


@dataclass(frozen=True)
class WindowState:
    """Period and motion type of a sampled window of the stroboscopic map.

    The rule is that of :func:`gearpair.steady.steady_state`: the sequence is
    n-periodic when max_k |P_{k+n} - P_k| <= tol * max(1, max |P|) over the whole window,
    n the smallest such (at most half the window); otherwise ``period`` is None and
    ``deviation`` says how far the best candidate was from settled.
    """

    period: int | None
    type: MotionType | None
    deviation: float
    best_period: int


def classify_window(points: np.ndarray, u_min: float, u_max: float, *, tol: float = 1e-6,
                    max_period: int = 32) -> WindowState:
    """Period (or None) and motion type of the Poincaré points ``points`` (shape (K, 2)),
    by the rule of :func:`gearpair.steady.classify_poincare`."""
    period, best_n, dev, _ = classify_poincare(points, tol=tol, max_period=max_period)
    return WindowState(period, motion_type(u_min, u_max) if period is not None else None, dev, best_n)


# --------------------------------------------------------------------------- Python interface


@dataclass(frozen=True)
class Window:
    """One window of the stroboscopic map (see :meth:`StroboscopicMap.window`)."""

    status: object
    y_end: np.ndarray
    points: np.ndarray
    u_min: float
    u_max: float
    logs: np.ndarray | None
    steps: int


class StroboscopicMap:
    """The period-T map of eq. 2 on the section Ωt ≡ ``phase`` (mod 2π).

    Parameters
    ----------
    model : GearPair
    phase : float
        Section phase φ in [0, 2π); a state is given at an instant t with Ωt ≡ φ.
    rtol, atol : float
        Integrator tolerances (DOP853, Hairer's norm).
    max_steps_per_period : int
        Bound on attempted steps, per iterate, on top of 10⁵ for the whole window.

    Notes
    -----
    Every global analysis of :mod:`gearpair.dynamics` (orbit diagram, Lyapunov exponents,
    basins, parameter maps) is a set of windows of this map; it holds the packed parameters
    for the compiled kernels.
    """

    def __init__(self, model: GearPair, *, phase: float = 0.0, rtol: float = 1e-10, atol: float = 1e-12,
                 max_steps_per_period: int = 5000):
        if not isinstance(model, GearPair):
            raise TypeError(f"model must be a GearPair, got {type(model).__name__}")
        self.model = model
        self.phase = _real("phase", phase, "in [0, 2π)", lambda x: 0.0 <= x < 2.0 * math.pi)
        self.rtol = _real("rtol", rtol, "finite and in [1e-14, 1)", lambda x: 1e-14 <= x < 1.0)
        self.atol = _real("atol", atol, "finite and > 0", lambda x: x > 0.0)
        self.max_steps_per_period = _count("max_steps_per_period", max_steps_per_period, 1)
        self.par, self.harm = _kernel_inputs(model)

    def max_steps(self, n_periods: int) -> int:
        return 100_000 + self.max_steps_per_period * n_periods

    def window(self, u0: float, v0: float, *, transient: int, periods: int, variational: bool = False) -> Window:
        """``transient`` discarded iterates from (u0, v0), then ``periods`` sampled ones."""
        transient = _count("transient", transient, 0)
        periods = _count("periods", periods, 1)
        y0 = np.array([_real("u0", u0), _real("v0", v0)])
        points = np.full((periods, 2), np.nan)
        logs = np.full((periods if variational else 0, 2), np.nan)
        status, y_end, u_min, u_max, steps = window_kernel(
            y0, transient, periods, self.par, self.harm, self.phase, self.rtol, self.atol,
            self.max_steps(transient + periods), bool(variational), points, logs)
        return Window(STATUS_BY_CODE[status], np.array(y_end), points, float(u_min), float(u_max),
                      logs if variational else None, int(steps))

    def __call__(self, u: float, v: float, n: int = 1) -> np.ndarray:
        """The state n iterates after (u, v)."""
        return self.window(u, v, transient=n - 1, periods=1).points[0].copy()
