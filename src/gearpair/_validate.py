"""Argument checks shared by the public functions: each error names the parameter, the rule
and the value received."""

from __future__ import annotations

import math
import numbers


def real(name: str, value, rule: str = "finite", ok=None) -> float:
    """``value`` as a float, or TypeError (not a number) / ValueError (breaks ``rule``).

    ``ok`` is an extra predicate on the finite value; ``rule`` describes the whole condition.
    """
    if type(value) is not float:  # the common case skips the slow abstract-class check
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"{name} must be a real number, got {value!r}")
        value = float(value)
    if not math.isfinite(value) or (ok is not None and not ok(value)):
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return value


def count(name: str, value, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an int in [minimum, maximum], or ValueError naming the rule."""
    if type(value) is int and value >= minimum and (maximum is None or value <= maximum):
        return value
    rule = f">= {minimum}" if maximum is None else f"in {minimum}..{maximum}"
    if (isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum
            or (maximum is not None and value > maximum)):
        raise ValueError(f"{name} must be an integer {rule}, got {value!r}")
    return int(value)
