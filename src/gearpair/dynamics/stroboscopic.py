"""The stroboscopic (Poincaré) map of eq. 2: the one interface every global analysis reuses.

A state (u, u') is given on the section Ωt ≡ φ (mod 2π), the section phase. One iterate of
the map is one forcing period T = 2π/Ω of the exact-switching integrator, whose strobe points
are step ends, not interpolations. A *window* is ``transient`` discarded iterates followed by
``periods`` sampled ones (:class:`gearpair.options.WindowOptions`), optionally with the
variational equations integrated along the sampled part for the Lyapunov exponents
(:mod:`gearpair.dynamics.lyapunov`). The compiled windows are in :mod:`gearpair._kernels.window`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._kernels.window import window_kernel
from ..encoding import Status
from ..model import GearPair
from ..options import WindowOptions, window_options
from ..system import kernel_inputs

__all__ = ["StroboscopicMap", "Window", "check_memory"]


def check_memory(points: int, window: WindowOptions, kept: int | None = None) -> None:
    """Refuse, before anything is allocated, windows of ``points`` points that would not fit in
    memory: ``kept`` Poincaré points each (default all the sampled ones) and, in the kernel, a
    record of every period of one window."""
    kept = window.periods if kept is None else kept
    _validate.memory(f"{points} windows of {kept} Poincaré points", points * (kept * 16 + 96))
    _validate.memory(f"a window of {window.transient + window.periods} periods",
                     (window.transient + window.periods) * 48)


@dataclass(frozen=True)
class Window:
    """One window of the stroboscopic map (see :meth:`StroboscopicMap.window`).

    ``points`` (periods, 2) are the sampled section points; ``u_min``, ``u_max`` the extremes
    of u over the sampled periods; ``logs`` (periods, 2) log R11, log R22 of the
    re-orthonormalized state transition matrix of each period, with ``variational``.
    """

    status: Status
    y_end: np.ndarray
    points: np.ndarray
    u_min: float
    u_max: float
    logs: np.ndarray | None
    steps: int


class StroboscopicMap:
    """The period-T map of eq. 2 on the section Ωt ≡ ``options.phase`` (mod 2π).

    Parameters
    ----------
    model : GearPair
    window : WindowOptions, optional
        Section phase, tolerances, integrator and the default transient and periods of
        :meth:`window`; or any of them as keywords.
    max_steps_per_period : int
        Bound on attempted steps (or the propagator's panels), per iterate, on top of 10⁵ for
        the whole window.

    Notes
    -----
    Every global analysis of :mod:`gearpair.dynamics` (orbit diagram, Lyapunov exponents,
    basins, parameter maps) is a set of windows of this map; it holds the packed parameters
    for the compiled kernels.
    """

    def __init__(self, model: GearPair, window: WindowOptions | None = None, *, max_steps_per_period: int = 5000,
                 **settings):
        if not isinstance(model, GearPair):
            raise _validate.KindError(f"model must be a GearPair, got {type(model).__name__}")
        self.model = model
        self.options = window_options(window, **settings)
        self.max_steps_per_period = _validate.count("max_steps_per_period", max_steps_per_period, 1)
        self.par, self.harm = kernel_inputs(model)

    def max_steps(self, n_periods: int) -> int:
        return 100_000 + self.max_steps_per_period * n_periods

    def window(self, u0: float, v0: float, *, transient: int | None = None, periods: int | None = None,
               variational: bool = False) -> Window:
        """``transient`` discarded iterates from (u0, v0), then ``periods`` sampled ones
        (default: those of the map's options)."""
        opts = self.options
        transient = opts.transient if transient is None else _validate.count("transient", transient, 0)
        periods = opts.periods if periods is None else _validate.count("periods", periods, 1)
        y0 = np.array([_validate.state("u0", u0), _validate.state("v0", v0)])
        points = np.full((periods, 2), np.nan)
        logs = np.full((periods if variational else 0, 2), np.nan)
        status, y_end, u_min, u_max, steps = window_kernel(
            y0, transient, periods, self.par, self.harm, opts.phase, opts.rtol, opts.atol,
            self.max_steps(transient + periods), bool(variational), opts.integrator_code, points, logs)
        return Window(Status.from_code(status), np.array(y_end), points, float(u_min), float(u_max),
                      logs if variational else None, int(steps))

    def __call__(self, u: float, v: float, n: int = 1) -> np.ndarray:
        """The state n iterates after (u, v)."""
        n = _validate.count("n", n, 1)
        return self.window(u, v, transient=n - 1, periods=1).points[0].copy()
