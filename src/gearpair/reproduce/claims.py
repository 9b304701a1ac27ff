"""The paper's claims as rules on numbers.

A `Claim` pairs a sentence of the paper's sect. 6 with the numbers that decide it and a rule
written here: the verdict is computed from the values, never typed in. The measures below
(the share of the Ω range a motion type covers, a diagram's peak, how many stable motions
coexist, which way a branch bends, the gap between two methods) are what the rules are made
of, so each rule reads as the sentence does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Claim", "Shift", "claim", "above", "both", "VERDICTS", "ERROR_BARS", "points", "share", "peak",
           "coexisting", "bend", "gap_to_dots",
           "RESONANCE_SIGMA"]

RESONANCE_SIGMA = 3.0
"""Eq. 3, Ω = 1 + εσ with σ = O(1): the resonance range is taken as |Ω - 1| <= 3ε."""


VERDICTS = ("supported", "supported at a shifted value", "undecided", "contradicted")
"""The four verdicts, in the order the report lists them."""

ERROR_BARS = 2.0
"""How many error bars (standard errors) a measurement must clear a rule's threshold by to
decide it: within ±2 standard errors of the threshold the verdict is `undecided`."""


@dataclass(frozen=True)
class Shift:
    """Where the model has the phenomenon a claim puts at one value of a parameter.

    Attributes
    ----------
    parameter : str
        The parameter, as the paper writes it (Ω).
    paper : float
        The paper's value.
    model : float or None
        The model's value, found by the same measure the rule applies at the paper's value
        (None: not found in the range searched).
    how : str
        How the model's value was found, in words.
    """

    parameter: str
    paper: float
    model: float | None
    how: str = ""

    @property
    def relative(self) -> float | None:
        """(model - paper) / paper."""
        return None if self.model is None else (self.model - self.paper) / self.paper

    def as_dict(self) -> dict:
        return {"parameter": self.parameter, "paper": self.paper, "model": self.model,
                "relative_shift": self.relative, "how": self.how}


@dataclass(frozen=True)
class Claim:
    """A sentence of the paper and its verdict from the numbers.

    Attributes
    ----------
    claim : str
        The paper's sentence (sect. 6), quoted or closely paraphrased.
    rule : str
        The rule that decides it, in words (the code is the function that computed ``holds``).
    values : dict
        The numbers the rule was applied to (JSON-able).
    holds : bool or None
        The rule's outcome at the paper's value; None when a measurement's error bar straddles
        the rule's threshold (`undecided`).
    measured : str
        What was found, in words, with the deciding numbers.
    key : str
        The claim's identity: a claim shown by several panels is one claim, counted once.
    panels : tuple of str
        Every panel that shows it.
    shift : Shift or None
        Where the rule was also applied at the model's value of the paper's parameter.
    holds_shifted : bool or None
        The rule's outcome there.
    """

    claim: str
    rule: str
    values: dict = field(hash=False)
    holds: bool | None
    measured: str
    key: str = ""
    panels: tuple = ()
    shift: Shift | None = None
    holds_shifted: bool | None = None

    @property
    def verdict(self) -> str:
        """`supported` when the rule holds at the paper's value; `undecided` when an error bar
        straddles the threshold there (the paper's value not decided, whatever the model's
        says); `supported at a shifted value` only when the rule fails at the paper's value and
        holds at the model's; `undecided` when it fails at the paper's and the model's is not
        decided; `contradicted` otherwise."""
        if self.holds:
            return "supported"
        if self.holds is None:
            return "undecided"
        if self.shift is not None and self.shift.model is not None:
            if self.holds_shifted:
                return "supported at a shifted value"
            if self.holds_shifted is None:
                return "undecided"
        return "contradicted"

    def as_dict(self) -> dict:
        out = {"key": self.key, "claim": self.claim, "verdict": self.verdict, "measured": self.measured,
               "rule": self.rule, "panels": list(self.panels), "values": _jsonable(self.values)}
        if self.shift is not None:
            out["shift"] = _jsonable(self.shift.as_dict())
        return out


def claim(text: str, rule: str, values: dict, holds, measured: str, *, key: str = "", panels=(),
          shift: Shift | None = None, holds_shifted=None) -> Claim:
    """A `Claim`, its outcomes forced to plain bools (a numpy bool is not JSON) or None."""
    tri = lambda x: None if x is None else bool(x)  # noqa: E731
    return Claim(text, rule, values, tri(holds), measured, key, tuple(panels), shift, tri(holds_shifted))


def above(value: float, error: float, threshold: float = 0.0, bars: float = ERROR_BARS) -> bool | None:
    """Whether ``value`` exceeds ``threshold``, given its error bar: True when value - bars·error
    > threshold, False when value + bars·error < threshold, None (undecided) when the interval
    straddles it (or the value is not finite)."""
    if not (np.isfinite(value) and np.isfinite(error)):
        return None
    if value - bars * error > threshold:
        return True
    if value + bars * error < threshold:
        return False
    return None


def both(*outcomes) -> bool | None:
    """Three-valued 'and': False if any is False, else None if any is undecided, else True."""
    if any(x is False for x in outcomes):
        return False
    if any(x is None for x in outcomes):
        return None
    return True


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return None if not np.isfinite(x) else round(x, 10)
    return x


# Measures on response diagrams -------------------------------------------------------------------

def points(diagram, period: int | None = 1) -> dict:
    """The diagram's points as flat arrays (of the branches of ``period``; None: all)."""
    chosen = [(i, b) for i, b in enumerate(diagram.branches) if period is None or b.period == period]
    if not chosen:
        return {"omega": np.zeros(0), "u_max": np.zeros(0), "type": np.zeros(0, "U3"), "stable": np.zeros(0, bool),
                "branch": np.zeros(0, int)}
    return {
        "omega": np.concatenate([b.values for _, b in chosen]),
        "u_max": np.concatenate([b.u_max for _, b in chosen]),
        "type": np.concatenate([[str(t.value) if t is not None else "" for t in b.types] for _, b in chosen]),
        "stable": np.concatenate([b.stable for _, b in chosen]),
        "branch": np.concatenate([np.full(len(b), i) for i, b in chosen]),
    }


def _pieces(diagram, types, stable: bool | None, period: int | None = 1):
    """Ω intervals between consecutive points of a branch that both are of ``types`` (and of the
    stability asked)."""
    out = []
    for b in diagram.branches:
        if period is not None and b.period != period:
            continue
        ok = np.array([str(t.value) if t is not None else "" for t in b.types])
        ok = np.isin(ok, list(types))
        if stable is not None:
            ok &= b.stable == stable
        for k in np.flatnonzero(ok[:-1] & ok[1:]):
            out.append(tuple(sorted((float(b.values[k]), float(b.values[k + 1])))))
    return out


def share(diagram, types, stable: bool | None = True, period: int | None = 1, below: float | None = None) -> float:
    """Fraction of the diagram's Ω range (up to ``below``, if given) where a motion of one of
    ``types`` exists (stable ones only by default): the measure of the union of the branch
    pieces over the range."""
    low, high = min(diagram.start, diagram.stop), max(diagram.start, diagram.stop)
    high = high if below is None else min(high, below)
    pieces = sorted((max(a, low), min(b, high)) for a, b in _pieces(diagram, types, stable, period)
                    if a < high and b > low)  # continuation may step just past the range's ends
    total, end = 0.0, -np.inf
    for a, b in pieces:
        if b <= end:
            continue
        total += b - max(a, end)
        end = b
    return total / (high - low)


def peak(diagram, *, stable: bool | None = True, types=None, period: int | None = None) -> tuple[float, float]:
    """(Ω, u_max) of the largest u_max on the diagram's (stable) points; (nan, nan) if none."""
    p = points(diagram, period)
    ok = np.ones(len(p["omega"]), bool) if stable is None else p["stable"] == stable
    if types is not None:
        ok &= np.isin(p["type"], list(types))
    if not ok.any():
        return float("nan"), float("nan")
    k = np.flatnonzero(ok)[np.argmax(p["u_max"][ok])]
    return float(p["omega"][k]), float(p["u_max"][k])


def coexisting(diagram, samples: int = 800) -> tuple[int, float]:
    """Largest number of stable motions (of any period) at one Ω, and an Ω where it occurs."""
    grid = np.linspace(min(diagram.start, diagram.stop), max(diagram.start, diagram.stop), samples)
    counts = np.zeros(samples, int)
    for b in diagram.branches:  # pieces of one branch over one Ω (beyond a fold) are distinct motions
        for k in np.flatnonzero(b.stable[:-1] & b.stable[1:]):
            lo, hi = sorted((b.values[k], b.values[k + 1]))
            counts[(grid >= lo) & (grid < hi)] += 1
    k = int(np.argmax(counts))
    return int(counts[k]), float(grid[k])


def bend(diagram, motion: str, period: int = 1) -> float:
    """Which way the branches of a motion type lean: the correlation of u_max with Ω over
    their points (negative: the amplitude grows as Ω falls, a softening branch; positive:
    hardening). NaN when the type has fewer than 3 points."""
    p = points(diagram, period)
    ok = p["type"] == motion
    if ok.sum() < 3 or np.ptp(p["omega"][ok]) == 0:
        return float("nan")
    return float(np.corrcoef(p["omega"][ok], p["u_max"][ok])[0, 1])


def gap_to_dots(diagram, dots: dict, omega_window: tuple[float, float], reach: float | None = None) -> tuple[float, int]:
    """Largest relative gap in u_max between the direct-integration dots of period 1 inside
    ``omega_window`` and the nearest stable curve of ``diagram`` at that Ω (interpolated along
    its pieces; of any type, since at a grazing one type turns into the other continuously);
    and how many dots were compared. Where no piece spans the dot's Ω (a grazing falls between
    two of the grid the method's type I solutions are computed on, 1/120 of the range apart),
    the stable points within ``reach`` in Ω stand for the curve; a dot with neither counts as
    100 %."""
    worst, compared = 0.0, 0
    lo, hi = omega_window
    reach = abs(diagram.stop - diagram.start) / 120 if reach is None else reach
    for omega, u_max, period in zip(dots["values"], dots["u_max"], dots["period"]):
        if not (lo <= omega <= hi) or period != 1:
            continue
        compared += 1
        best = 1.0
        near = [abs(y - u_max) / abs(u_max) for b in diagram.branches
                for x, y, ok in zip(b.values, b.u_max, b.stable) if ok and abs(x - omega) <= reach]
        for b in diagram.branches:
            for k in range(len(b) - 1):
                a, c = b.values[k], b.values[k + 1]
                if min(a, c) <= omega <= max(a, c) and b.stable[k]:
                    w = 0.0 if c == a else (omega - a) / (c - a)
                    y = (1 - w) * b.u_max[k] + w * b.u_max[k + 1]
                    best = min(best, abs(y - u_max) / abs(u_max))
        if best == 1.0 and near:
            best = min(near)
        worst = max(worst, best)
    return worst, compared
