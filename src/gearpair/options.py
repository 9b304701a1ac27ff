"""The window settings of every computation that integrates and reads a steady state.

A *window* is ``transient`` forcing periods integrated and discarded, then ``periods``
sampled ones, with Poincaré (section) points at Ωt ≡ ``phase`` (mod 2π), the integrator's
tolerances, and the rule that classifies the sampled points (``tol``, ``max_period``).
:class:`WindowOptions` holds them, validated once; every function that integrates windows
(:func:`gearpair.simulate`, the orbit diagram, Lyapunov exponents, basins, maps) takes one
as ``window=`` or builds one from the same names given as keywords, and every result carries
the one it was made with, so a result always says how it was computed, the integrator
included.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from . import _validate
from ._kernels.contract import INTEGRATORS

__all__ = ["WindowOptions", "window_options", "MAX_PERIODS", "INTEGRATORS", "DEFAULT_INTEGRATOR"]

# No window is longer than this (10^12 periods would take months at 10^5 periods a second, and
# larger counts overflow the kernels' step budgets).
MAX_PERIODS = 10**12

# The propagator is the default: measured faster than the DOP853 kernel on every case of the
# paper and as exact (docs/propagator.md); DOP853 stays as the independent check.
DEFAULT_INTEGRATOR = "propagator"


@dataclass(frozen=True)
class WindowOptions:
    """How a window of the stroboscopic map is integrated and classified.

    Parameters
    ----------
    transient : int
        Forcing periods T = 2π/Ω integrated and discarded first (>= 0).
    periods : int
        Forcing periods sampled after them (>= 1); one Poincaré point each.
    phase : float
        Section phase φ in [0, 2π): Poincaré points at Ωt = φ + 2πk.
    rtol, atol : float
        Local error tolerances of the DOP853 integrator (Hairer's norm): rtol in [1e-14, 1e-2],
        atol in (0, 1e-2] (u is in units of the half backlash: a larger error per step moves the
        impacts themselves; the bounds and their reasons are in :mod:`gearpair._validate`). The propagator is accurate to rounding whatever they are (its tables are
        built to a few ulp, its crossings located to the last bit of the panel variable); it
        uses them only for a model out of its reach, which it leaves to DOP853.
    tol : float
        Relative tolerance for calling the Poincaré sequence periodic
        (:mod:`gearpair._kernels.classify`), in (0, 1e-2]: above it the points of a motion just
        past a period doubling, and a window still settling, would be called periodic.
    max_period : int
        Largest period n looked for, 1..64.
    integrator : str
        "propagator" (default: the exact propagators of the linear regions,
        :mod:`gearpair._kernels.propagator`) or "dop853" (the adaptive DOP853 kernel,
        :mod:`gearpair._kernels.integrator`).

    Raises
    ------
    TypeError, ValueError
        Naming the setting, the rule and the value.
    """

    transient: int = 400
    periods: int = 64
    phase: float = 0.0
    rtol: float = 1e-10
    atol: float = 1e-12
    tol: float = 1e-6
    max_period: int = 32
    integrator: str = DEFAULT_INTEGRATOR

    def __post_init__(self):
        checked = {
            "transient": _validate.count("transient", self.transient, 0, MAX_PERIODS),
            "periods": _validate.count("periods", self.periods, 1, MAX_PERIODS),
            "phase": _validate.phase("phase", self.phase),
            "rtol": _validate.rtol("rtol", self.rtol),
            "atol": _validate.atol("atol", self.atol),
            "tol": _validate.period_tol("tol", self.tol),
            "max_period": _validate.count("max_period", self.max_period, 1, 64),
            "integrator": _validate.choice("integrator", self.integrator, INTEGRATORS),
        }
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    def replace(self, **changes) -> WindowOptions:
        """A validated copy with some settings changed; unknown names are refused."""
        unknown = sorted(set(changes) - set(FIELDS))
        if unknown:
            raise TypeError(f"unknown window setting(s) {', '.join(unknown)}; the settings are "
                            f"{', '.join(FIELDS)}")
        return dataclasses.replace(self, **changes)

    def classifying(self) -> WindowOptions:
        """These settings, refused when the window is too short for a period to be told (periods < 2)."""
        if self.periods < 2:
            raise ValueError(f"periods must be >= 2 for the window to be classified, got {self.periods}")
        return self

    @property
    def integrator_code(self) -> int:
        """The integrator's code in the kernel contract."""
        return INTEGRATORS.index(self.integrator)

    def as_dict(self) -> dict:
        """The settings by name, as plain numbers and the integrator's name (for documents and
        file attributes)."""
        return dataclasses.asdict(self)


FIELDS = tuple(f.name for f in dataclasses.fields(WindowOptions))


def window_options(window: WindowOptions | None = None, defaults: dict | None = None, **settings) -> WindowOptions:
    """The settings of a call: ``window`` (or ``WindowOptions(**defaults)``) with ``settings`` over it.

    A function with its own defaults (e.g. a longer transient for an orbit diagram) passes them
    as ``defaults``; a user passes either a whole ``window`` or single settings as keywords, and
    both at once is a TypeError (which of ``window=WindowOptions(transient=7), transient=5``
    was meant cannot be told).
    """
    if window is not None and not isinstance(window, WindowOptions):
        raise TypeError(f"window must be a WindowOptions, got {type(window).__name__}")
    if window is not None and settings:
        raise TypeError(f"give the window settings either as window= or as keywords, not both: got window= and "
                        f"{', '.join(f'{k}={v!r}' for k, v in settings.items())}")
    base = window if window is not None else WindowOptions(**(defaults or {}))
    return base.replace(**settings) if settings else base
