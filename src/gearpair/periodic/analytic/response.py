"""Response diagrams of the approximate methods: continuation of the impact motions in Ω and
the per-frequency roots of type I connected into branches (the layer over the solvers of
:mod:`.multiple_scales`, :mod:`.impacts`, :mod:`.duffing`)."""

from __future__ import annotations

import math
import warnings

import numpy as np

from ...results import Branch, ResponseDiagram, SpecialPoint
from ._common import AnalyticWarning, AnalyticSteadyState, PaperParams, paper_params, warn_assumptions
from .duffing import duffing_steady_states
from .impacts import impact_steady_states, pwl_type1, segments_for, solve_impact, type4_steady_states
from .multiple_scales import linear_steady_states, type1_steady_states
from .segments import _walk

__all__ = ["METHODS", "response", "continue_impact", "all_impact_steady_states", "type2_steady_states",
           "type3_steady_states", "pwl_steady_states"]

METHODS = ("analytic", "linear", "duffing", "pwl")


def type2_steady_states(model, omega=None, *, periods=(1, 2), method="analytic", **kw):
    """Type II motions (single-sided impacts), paper sect. 3.2, n in ``periods``."""
    return impact_steady_states(model, omega, method=method, types=("II",), periods=periods, **kw)


def type3_steady_states(model, omega=None, *, periods=(1, 2), method="analytic", **kw):
    """Type III motions (double-sided impacts), paper sect. 3.3, n in ``periods``."""
    return impact_steady_states(model, omega, method=method, types=("III",), periods=periods, **kw)


def pwl_steady_states(model, omega=None, *, periods=(1, 2)) -> list[AnalyticSteadyState]:
    """All types of the piecewise-linear model eq. 28 at one frequency (exact): type I (closed
    form, kept only when valid), types II/III from the matching conditions, type IV when f0 = 0."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AnalyticWarning)
        out = [s for s in [pwl_type1(model, omega)] if s.valid]
        out += impact_steady_states(model, omega, method="pwl", periods=periods, warn=False)
        if paper_params(model, omega).f0 == 0.0:
            out += type4_steady_states(model, omega)
    return out


# ----------------------------------------------------------------------------- continuation


def continue_impact(pp: PaperParams, method: str, start: AnalyticSteadyState, lo: float, hi: float, *, model=None,
                    ds: float = 0.02, max_points: int = 400):
    """Pseudo-arclength continuation in Omega of a type II/III solution of the matching
    conditions, both directions, until the range ends, a segment leaves its region (grazing: the
    motion type changes) or Newton fails.  Returns the points in order along the branch and the
    reasons the two ends stopped."""
    regions, period = start.details["regions"], start.period

    def F(y):
        om = y[-1]
        if not om > 0:
            return np.full(len(y) - 1, np.nan)
        p = pp.with_omega(om)
        segs = segments_for(p, method, model)
        return _walk(segs, regions, y[:-1], period * 2 * math.pi / om, om)[0]

    def jac(y):
        r0 = F(y)
        J = np.empty((r0.size, y.size))
        for j in range(y.size):
            h = 1e-7 * max(1.0, abs(y[j]))
            e = np.zeros_like(y)
            e[j] = h
            J[:, j] = (F(y + e) - F(y - e)) / (2 * h)
        return J

    def tangent(y, prev=None):
        J = jac(y)
        if not np.all(np.isfinite(J)):
            raise np.linalg.LinAlgError("non-finite Jacobian")
        t = np.linalg.svd(J)[2][-1]
        if prev is not None and t @ prev < 0:
            t = -t
        return t

    y0 = np.concatenate([start.details["z"], [start.omega]])
    ends, sides = [], []
    for direction in (1.0, -1.0):
        pts, y = [], y0.copy()
        try:
            t = tangent(y)
        except np.linalg.LinAlgError:
            sides.append([])
            ends.append("no tangent at the seed")
            continue
        if t[-1] * direction < 0:
            t = -t
        h = ds
        why = "maximum number of points"
        while len(pts) < max_points:
            yp = y + h * t
            ok = False
            yc = yp.copy()
            J = None
            for it in range(16):
                r = F(yc)
                if not np.all(np.isfinite(r)):
                    break
                g = np.concatenate([r, [t @ (yc - yp)]])
                # 1e-12 is solve_impact's tolerance, so the point is accepted there without
                # another Newton step
                if np.max(np.abs(g)) < 1e-12:
                    ok = True
                    break
                if J is None or it in (4, 8, 12):  # chord iterations, refreshed now and then
                    J = np.vstack([jac(yc), t])
                try:
                    yc = yc - np.linalg.solve(J, g)
                except np.linalg.LinAlgError:
                    break
            if not ok:
                h *= 0.5
                if h < 1e-5:
                    why = "corrector failed"
                    break
                continue
            om = yc[-1]
            if om < lo or om > hi:
                why = "end of the frequency range"
                break
            s = solve_impact(pp.with_omega(om), method, regions, yc[:-1], period, model=model)
            if s is None:
                why = "matching conditions lost"
                break
            if not s.valid:
                why = f"grazing: {s.message}"
                break
            pts.append(s)
            try:
                t = tangent(yc, t)
            except np.linalg.LinAlgError:
                why = "tangent lost (singular Jacobian)"
                break
            y = yc
            h = min(ds, h * 1.5)
        sides.append(pts)
        ends.append(why)
    return sides[1][::-1] + [start] + sides[0], (ends[1], ends[0])


# ----------------------------------------------------------------------------- branches


def _branch(states, method, message, special=()) -> Branch:
    n = len(states)
    return Branch(
        parameter="omega", values=np.array([s.omega for s in states]),
        u_max=np.array([s.u_max for s in states]), u_min=np.array([s.u_min for s in states]),
        amplitude=np.array([s.amplitude for s in states]),
        types=tuple(s.type for s in states), stable=np.array([s.stable for s in states], bool),
        multipliers=(np.array([s.multipliers for s in states], complex) if n and all(s.multipliers.size == 2 for s in states)
                     else np.zeros((n, 0), complex)),
        period=states[0].period if n else 1, method=method,
        states=np.array([s.state0 for s in states]).reshape(n, 2), special_points=tuple(special), message=message)


def _grid_branches(per_omega, method):
    """Connect the roots found on an Omega grid into branches by continuity (nearest u_max and
    u_min between neighbouring grid points); invalid states split a branch."""
    branches, open_ = [], []
    for states in per_omega:
        states = [s for s in states if s.valid]
        new_open = []
        used = set()
        for cur in open_:
            last = cur[-1]
            best, bd = None, math.inf
            for j, s in enumerate(states):
                if j in used:
                    continue
                d = abs(s.u_max - last.u_max) + abs(s.u_min - last.u_min)
                if d < bd:
                    best, bd = j, d
            scale = 0.5 * max(0.1, last.amplitude) + 0.05
            if best is not None and (bd < scale or (len(states) == 1 and len(open_) == 1)):
                used.add(best)
                cur.append(states[best])
                new_open.append(cur)
            else:
                branches.append(cur)
        for j, s in enumerate(states):
            if j not in used:
                new_open.append([s])
        open_ = new_open
    branches += open_
    out = []
    for b in branches:
        sp = []
        for i in range(1, len(b)):
            if b[i].stable != b[i - 1].stable:
                sp.append(SpecialPoint("fold" if method == "duffing" else "stability", i - 1,
                                       0.5 * (b[i].omega + b[i - 1].omega), "stability changes"))
        out.append(_branch(b, method, "grid of Omega values", sp))
    return out


def response(model, method: str, omega_start: float, omega_stop: float, *, points: int = 121,
             periods=(1,), alpha: float | None = None, seeds_at: int = 12, max_points: int = 400) -> ResponseDiagram:
    """Response diagram of an approximate method over Omega in [omega_start, omega_stop].

    Parameters
    ----------
    model : GearPair or mapping of eq. 4 parameters
    method : {"analytic", "linear", "duffing", "pwl"}
    omega_start, omega_stop : float
        0 < omega_start < omega_stop.
    points : int
        Grid size for the per-frequency solutions (type I, linear, Duffing, PWL type I), >= 2.
    periods : iterable of int
        n of the impact motions (types II, III) to look for ("analytic", "pwl").
    alpha : float
        Cubic spring coefficient of eq. 26, required for "duffing".
    seeds_at : int
        Number of frequencies at which the exact seed model is integrated to find impact motions,
        which are then continued (pseudo-arclength, through folds) over the range.

    Returns
    -------
    ResponseDiagram
        ``method`` as given; Branch.method the same; type I branches on the grid, impact
        branches from continuation.  ``multipliers`` holds eigenvalues of Q (impacts, PWL) or
        exact Floquet multipliers (LTI, PWL type I); slow-flow eigenvalues are not multipliers,
        so multiple-scales branches carry shape (N, 0).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    lo = float(omega_start)
    hi = float(omega_stop)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"omega_start and omega_stop must satisfy 0 < omega_start < omega_stop, got "
                         f"{omega_start!r}, {omega_stop!r}")
    if isinstance(points, bool) or not isinstance(points, int) or points < 2:
        raise ValueError(f"points must be an integer >= 2, got {points!r}")
    if method == "duffing" and alpha is None:
        raise ValueError("alpha must be given for method 'duffing' (the cubic coefficient of eq. 26), got None")
    pp = paper_params(model, lo)
    grid = np.linspace(lo, hi, points)
    # one warning per diagram, not per grid point
    notes = []
    if method in ("analytic", "linear", "duffing") and not (method == "linear" and pp.eps == 0):
        notes = warn_assumptions(pp.with_omega(0.5 * (lo + hi)), method, stacklevel=3)
    elif method == "pwl" and (pp.eps or pp.extra):
        notes = [f"method 'pwl' solves eq. 28 (w = 1) and ignores the stiffness variation eps = {pp.eps:g}"]
        warnings.warn(notes[0], AnalyticWarning, stacklevel=2)
    branches = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AnalyticWarning)
        if method == "analytic":
            branches += _grid_branches([type1_steady_states(model, om, warn=False) for om in grid], method)
        elif method == "linear":
            branches += _grid_branches([linear_steady_states(model, om, warn=False) for om in grid], method)
        elif method == "duffing":
            branches += _grid_branches([duffing_steady_states(model, om, alpha=alpha, warn=False) for om in grid],
                                       method)
        elif method == "pwl":
            branches += _grid_branches([[pwl_type1(model, om)] for om in grid], method)
            if pp.f0 == 0.0:
                branches += _grid_branches([type4_steady_states(model, om)[1:2] for om in grid], method)
        if method in ("analytic", "pwl"):
            found = []
            traced = {}  # id of an impact branch -> the points it was made from
            m = model if hasattr(model, "stiffness_cos") else None
            for om in np.linspace(lo, hi, seeds_at + 2)[1:-1]:
                p = pp.with_omega(om)
                for s in impact_steady_states(model, om, method=method, periods=periods, warn=False):
                    if any(_on(s, b) for b in found):
                        continue
                    pts, ends = continue_impact(p, method, s, lo, hi, model=m, max_points=max_points)
                    # a branch traced earlier that lies on this one (it stopped short) is dropped
                    keep = [i for i, old in enumerate(found)
                            if not (len(old) <= len(pts) and _on(old[len(old) // 2], pts))]
                    if len(keep) < len(found):
                        drop = {id(found[i]) for i in range(len(found)) if i not in keep}
                        branches = [b for b in branches if id(traced.get(id(b))) not in drop]
                        found = [found[i] for i in keep]
                    found.append(pts)
                    sp = [SpecialPoint("grazing" if why.startswith("grazing") else "endpoint", idx, p.omega, why)
                          for idx, p, why in ((0, pts[0], ends[0]), (len(pts) - 1, pts[-1], ends[1]))]
                    for i in range(1, len(pts)):
                        if pts[i].stable != pts[i - 1].stable:
                            # the multiplier that crossed the unit circle: nearest to it
                            mu_ = pts[i].multipliers[np.argmin(np.abs(np.abs(pts[i].multipliers) - 1))]
                            kind = "period_doubling" if mu_.real < 0 else "fold"
                            sp.append(SpecialPoint(kind, i - 1, 0.5 * (pts[i].omega + pts[i - 1].omega),
                                                   f"multiplier {mu_:.4g}"))
                    br = _branch(pts, method, f"ends: {ends[0]} / {ends[1]}", sp)
                    traced[id(br)] = pts
                    branches.append(br)
    return ResponseDiagram(model=pp.model() if not hasattr(model, "stiffness_cos") else model.replace(omega=lo)
                           if model.omega != lo else model, parameter="omega", start=lo, stop=hi,
                           branches=tuple(b for b in branches if len(b)), method=method,
                           message="; ".join(notes))


def _on(s: AnalyticSteadyState, pts) -> bool:
    """s lies on an already traced branch (same cycle, same period, matching u_max nearby)."""
    if pts[0].details.get("regions") != s.details.get("regions") or pts[0].period != s.period:
        return False
    om = np.array([p.omega for p in pts])
    um = np.array([p.u_max for p in pts])
    for i in range(len(pts) - 1):
        a, b = om[i], om[i + 1]
        if min(a, b) - 1e-9 <= s.omega <= max(a, b) + 1e-9:
            w = 0.0 if b == a else (s.omega - a) / (b - a)
            if abs(um[i] + w * (um[i + 1] - um[i]) - s.u_max) < 1e-3 * max(1.0, abs(s.u_max)):
                return True
    return False


def all_impact_steady_states(model, omega=None, *, method="analytic", types=("II", "III"), periods=(1,),
                             window: float = 0.1, max_points: int = 200) -> list[AnalyticSteadyState]:
    """Type II/III steady states at one frequency including unstable ones: the stable seeds of
    `impact_steady_states` are continued over [Omega (1 - window), Omega (1 + window)], and every
    crossing of the branch with Omega (beyond folds, too) is polished by the matching conditions.

    Slower than `impact_steady_states` (one continuation per seed); an unstable motion on a branch
    with no stable stretch inside the window is still not found."""
    if not (isinstance(window, (int, float)) and 0 < window < 1):
        raise ValueError(f"window must be a number in (0, 1), got {window!r}")
    pp = paper_params(model, omega)
    om = pp.omega
    m = model if hasattr(model, "stiffness_cos") else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AnalyticWarning)
        stable = impact_steady_states(model, om, method=method, types=types, periods=periods, warn=False)
    found = list(stable)
    traced = []
    for s in stable:
        if any(_on(s, b) for b in traced):
            continue
        pts, _ends = continue_impact(pp, method, s, om * (1 - window), om * (1 + window), model=m,
                                     max_points=max_points)
        traced.append(pts)
        for a, b in zip(pts[:-1], pts[1:]):
            if (a.omega - om) * (b.omega - om) > 0 or a.omega == b.omega:
                continue
            w = (om - a.omega) / (b.omega - a.omega)
            z = (1 - w) * a.details["z"] + w * b.details["z"]
            if abs(z[0] - a.details["z"][0]) > math.pi:  # phase wrapped between the two points
                z[0] = a.details["z"][0]
            c = solve_impact(pp, method, a.details["regions"], z, a.period, model=m)
            if c is None or not c.valid:
                continue
            if not any(c.details["regions"] == f.details["regions"] and c.period == f.period
                       and abs(c.u_max - f.u_max) < 1e-6 * max(1, abs(f.u_max))
                       and abs(c.u_min - f.u_min) < 1e-6 * max(1, abs(f.u_min)) for f in found):
                found.append(c)
    if not found:
        warnings.warn(f"no type {'/'.join(types)} motion found by method {method!r} at Omega = {om:g}",
                      AnalyticWarning, stacklevel=2)
    return found
