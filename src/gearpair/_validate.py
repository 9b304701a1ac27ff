"""Argument checks shared by every public function, the TOML reader and the command line.

Each error names the parameter, the rule and the value received: :class:`KindError` when the
value is not of the right kind (not a number, not an integer), ValueError when it breaks the rule.
"""

from __future__ import annotations

import math
import numbers

TWO_PI = 2.0 * math.pi


class KindError(TypeError, ValueError):
    """A parameter of the wrong kind (a string where a number belongs, a float for a count).

    Both a TypeError, as Python has it, and a ValueError, so that whoever catches bad input as
    ValueError (the command line does) catches this too.
    """


def real(name: str, value, rule: str = "finite", ok=None) -> float:
    """``value`` as a float, or TypeError (not a number) / ValueError (breaks ``rule``).

    ``ok`` is an extra predicate on the finite value; ``rule`` describes the whole condition.
    """
    if type(value) is not float:  # the common case skips the slow abstract-class check
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise KindError(f"{name} must be a real number, got {value!r}")
        value = float(value)
    if not math.isfinite(value) or (ok is not None and not ok(value)):
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return value


def positive(name: str, value) -> float:
    """A finite real number > 0."""
    return real(name, value, "finite and > 0", lambda x: x > 0.0)


def nonnegative(name: str, value) -> float:
    """A finite real number >= 0."""
    return real(name, value, "finite and >= 0", lambda x: x >= 0.0)


def phase(name: str, value) -> float:
    """A section phase in radians, in [0, 2π)."""
    return real(name, value, "in [0, 2π)", lambda x: 0.0 <= x < TWO_PI)


# Upper bounds of the numerical settings. The state is in units of the half backlash b and the
# contact boundaries are at u = ±1, so an error of a percent of b per step already moves the
# impacts visibly (measured: atol = 1e300 "succeeds" with u_max = 35.1 where 2.47 is right);
# a tolerance above a percent is never a setting, only a mistake.
MAX_RTOL = 1e-2
MAX_ATOL = 1e-2
# The classification calls a window n-periodic when its points repeat to tol · max(1, max |P|)
# (_kernels/classify.py). The points of a period-doubled motion separate continuously from
# zero at the doubling, and a window still settling drifts by a few percent of b: above 1e-2
# both are called periodic (tol = 1e300 declares period 1 on any window).
MAX_PERIOD_TOL = 1e-2


# No number of a normalized model (ζ, f0, the harmonics, θ) and no state (u, u' in half
# backlashes) is larger than this. The paper's are of order 1 and a gear pair's reach a few
# hundred (a static deflection of a hundred half backlashes); a start 1e6 b away from contact
# is metres for any gear, and at 1e300 the first step overflows (lyapunov --u0 1e300 "found"
# λ1 = λ2 = -ζ for any model, simulate --f0 1e300 a deviation of inf).
MAX_MAGNITUDE = 1e6


def bounded(name: str, value, rule: str = "finite", ok=None) -> float:
    """:func:`real` (``rule``, ``ok``), and of magnitude <= MAX_MAGNITUDE."""
    value = real(name, value, rule, ok)
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"{name} must be of magnitude <= {MAX_MAGNITUDE:g}, got {value!r}")
    return value


def state(name: str, value) -> float:
    """A coordinate of the state (u or u', in half backlashes): finite, |x| <= MAX_MAGNITUDE."""
    return bounded(name, value)


def rtol(name: str, value) -> float:
    """A relative tolerance of the integrator: double precision bounds it below, MAX_RTOL above."""
    return real(name, value, f"finite and in [1e-14, {MAX_RTOL:g}]", lambda x: 1e-14 <= x <= MAX_RTOL)


def atol(name: str, value) -> float:
    """An absolute tolerance of the integrator (units of the half backlash): in (0, MAX_ATOL]."""
    return real(name, value, f"finite and in (0, {MAX_ATOL:g}]", lambda x: 0.0 < x <= MAX_ATOL)


def period_tol(name: str, value) -> float:
    """The relative tolerance of the periodicity rule: in (0, MAX_PERIOD_TOL]."""
    return real(name, value, f"finite and in (0, {MAX_PERIOD_TOL:g}]", lambda x: 0.0 < x <= MAX_PERIOD_TOL)


def count(name: str, value, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an int in [minimum, maximum], or TypeError / ValueError naming the rule."""
    if type(value) is int and value >= minimum and (maximum is None or value <= maximum):
        return value
    rule = f">= {minimum}" if maximum is None else f"in {minimum}..{maximum}"
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise KindError(f"{name} must be an integer {rule}, got {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        raise ValueError(f"{name} must be an integer {rule}, got {value!r}")
    return int(value)


def flag(name: str, value) -> bool:
    """A boolean (True or False, not a number standing for one)."""
    if not isinstance(value, bool):
        raise KindError(f"{name} must be True or False, got {value!r}")
    return value


def choice(name: str, value, choices) -> str:
    """One of ``choices``."""
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def interval(name: str, start, stop) -> tuple[float, float]:
    """A range (START, STOP) of two finite numbers that differ (either order)."""
    start = real(f"{name} START", start)
    stop = real(f"{name} STOP", stop)
    if start == stop:
        raise ValueError(f"{name} must not be empty: START = STOP = {start!r}")
    return start, stop


def _physical_memory() -> int:
    import os

    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # not POSIX: assume a generous machine
        return 1 << 40


# What a computation may keep in memory: half of what the machine has.
MEMORY_SHARE = 0.5


def memory(what: str, nbytes: float) -> None:
    """Refuse, before allocating, ``what`` needing more than half the machine's memory."""
    limit = MEMORY_SHARE * _physical_memory()
    if nbytes > limit:
        raise ValueError(f"{what} would need {nbytes / 2**30:.3g} GiB of memory, more than the "
                         f"{limit / 2**30:.3g} GiB allowed (half of this machine's): ask for fewer points or periods")
