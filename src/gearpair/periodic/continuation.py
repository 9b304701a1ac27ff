"""Pseudo-arclength continuation of periodic orbits in one parameter, with special points.

Unknowns X = (u, v, λ): the orbit's state on the section and the parameter. The branch is
the curve P(y; λ) - y = 0; each step predicts along its tangent (the null vector of
[M - I | ∂P/∂λ]) and corrects by Newton's method on the curve and the plane normal to the
tangent, so folds are passed without trouble. ∂P/∂λ is a central difference of the map
(the map of a piecewise-smooth flow has no cheaper exact form in every parameter).

Special points between consecutive points: a fold where det(M - I) changes sign (a
multiplier through +1), a period doubling where det(M + I) does (through -1), and a grazing
where the motion type changes (min or max u through ±1). By Liouville's formula
det M = exp(-2ζnT) < 1, so no Neimark–Sacker bifurcation can occur. At a grazing the map is
not differentiable and the multipliers jump; a sign change there is reported as part of the
grazing, not as a smooth bifurcation.
"""

from __future__ import annotations

import numpy as np

from .._validate import count
from ..model import GearPair
from ..results import Branch, PeriodicOrbit, SpecialPoint, is_stable
from ..steady_state import motion_type
from .parameters import check_parameter, parameter_value, with_parameter
from .shooting import stroboscopic_map

__all__ = ["continuation"]


class _Point:
    """One converged point: state, parameter, monodromy and the extremes of its period."""

    __slots__ = ("y", "lam", "M", "u_min", "u_max")

    def __init__(self, y, lam, M, out):
        self.y, self.lam, self.M = y, lam, M
        self.u_min = float(np.min(out[3]))
        self.u_max = float(np.max(out[4]))

    @property
    def X(self):
        return np.array([self.y[0], self.y[1], self.lam])


class _Curve:
    """G(X) = P(y; λ) - y and its Jacobian for one model, parameter, period and phase."""

    def __init__(self, model: GearPair, parameter: str, period: int, phase: float):
        self.model, self.parameter, self.period, self.phase = model, parameter, period, phase

    def map(self, y, lam, jacobian=False):
        return stroboscopic_map(with_parameter(self.model, self.parameter, lam), y, self.period, self.phase,
                                jacobian=jacobian)

    def evaluate(self, X):
        """G, the 2x3 Jacobian [M - I | dP/dλ], M and the kernel output at X."""
        y, lam = X[:2], X[2]
        P, M, out = self.map(y, lam, jacobian=True)
        d = 1e-6 * max(1.0, abs(lam))
        dP = (self.map(y, lam + d)[0] - self.map(y, lam - d)[0]) / (2.0 * d)
        J = np.column_stack([M - np.eye(2), dP])
        return P - y, J, M, out


def _tangent(J, previous=None, direction=1.0):
    """Unit null vector of the 2x3 Jacobian, oriented along ``previous`` or ``direction``.

    On a type IV branch the two rows are dependent (free flight with zero mean load: the
    velocity condition implies the displacement one) and the null space is a plane holding
    the free shift of the mean, (1, 0, 0); the tangent is then taken in that plane
    orthogonal to the shift, i.e. the mean is held while the parameter moves.
    """
    _, sing, Vt = np.linalg.svd(J)
    if sing[1] <= 1e-8 * max(sing[0], 1e-300):
        plane = Vt[1:]
        t = plane.T @ np.linalg.lstsq(plane.T, np.array([0.0, 0.0, 1.0]), rcond=None)[0]
        t -= t[0] * np.array([1.0, 0.0, 0.0])
    else:
        t = Vt[2]
    t = t / np.linalg.norm(t)
    if previous is not None:
        return t if np.dot(t, previous) >= 0.0 else -t
    return t if t[2] * direction >= 0.0 else -t


def _closes_after(curve: _Curve, point: _Point, n: int) -> bool:
    """Whether the orbit through this point already closes after n periods."""
    model = with_parameter(curve.model, curve.parameter, point.lam)
    P = stroboscopic_map(model, point.y, n, curve.phase)[0]
    return bool(np.linalg.norm(P - point.y) < 1e-6 * max(1.0, np.linalg.norm(point.y)))


def _passes_through(a, b, c, tol):
    """Whether the segment a-b passes within tol of the point c."""
    ab = b - a
    s = min(max(np.dot(c - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0), 1.0)
    return bool(np.linalg.norm(a + s * ab - c) < tol)


def _special_points(points, types):
    """Folds, period doublings and grazings between consecutive points."""
    found = []
    fold = [np.linalg.det(p.M - np.eye(2)) for p in points]
    flip = [np.linalg.det(p.M + np.eye(2)) for p in points]
    for k in range(1, len(points)):
        a, b = points[k - 1], points[k]

        def at(f):  # parameter value where a linear interpolant of f vanishes
            s = f[k - 1] / (f[k - 1] - f[k])
            return a.lam + s * (b.lam - a.lam)

        if types[k] != types[k - 1]:
            # The extreme that crossed a boundary locates the grazing.
            value = b.lam
            for ext_a, ext_b in ((a.u_min, b.u_min), (a.u_max, b.u_max)):
                for bound in (1.0, -1.0):
                    if (ext_a - bound) * (ext_b - bound) < 0.0:
                        s = (ext_a - bound) / (ext_a - ext_b)
                        value = a.lam + s * (b.lam - a.lam)
            jump = " (multipliers jump)" if fold[k - 1] * fold[k] < 0 or flip[k - 1] * flip[k] < 0 else ""
            found.append(SpecialPoint("grazing", k - 1, float(value),
                                      f"type {types[k - 1]} -> {types[k]}{jump}"))
            continue
        if types[k] == "IV":
            continue  # det(M - I) = 0 identically: the free-flight multiplier 1 is neutral
        if fold[k - 1] * fold[k] < 0.0:
            found.append(SpecialPoint("fold", k - 1, float(at(fold)), "a multiplier through +1"))
        if flip[k - 1] * flip[k] < 0.0:
            found.append(SpecialPoint("period_doubling", k - 1, float(at(flip)), "a multiplier through -1"))
    return found


def continuation(orbit: PeriodicOrbit, parameter: str = "omega", bounds: tuple[float, float] | None = None, *,
                 direction: float = 1.0, ds: float = 0.01, ds_min: float = 1e-5, ds_max: float = 0.05,
                 max_points: int = 2000, tol: float = 1e-9, parent_period: int | None = None,
                 progress=None) -> Branch:
    """Continue a periodic orbit in ``parameter`` until it leaves ``bounds``.

    Parameters
    ----------
    orbit : PeriodicOrbit
        A converged orbit (from :func:`find_orbit`) to start from.
    parameter : str
        omega, zeta, f0, or eps, mu, f1, theta for a model in the paper's form.
    bounds : (low, high), optional
        The branch ends when the parameter leaves this interval (default: ±50 % around
        the start).
    direction : float
        Initial sense of the parameter: +1 increasing, -1 decreasing.
    ds, ds_min, ds_max : float
        Initial, smallest and largest arclength step in (u, v, λ).
    max_points : int
    tol : float
        Residual |P(y) - y| accepted by the corrector, relative to max(1, |y|).
    parent_period : int, optional
        For a branch born at a period doubling: the period n of the branch it bifurcates
        from. Continuation stops where the orbit becomes n-periodic, i.e. where it rejoins
        its parent (in the 2n-map the parent is also a curve of fixed points, and would
        otherwise be followed on as a copy).
    progress : callable, optional
        Called with each accepted point's parameter value.

    Returns
    -------
    Branch
        Columns along the branch in continuation order, special points, and in ``message``
        why it ended (range left, step size below ds_min, closed loop, point budget).
    """
    if not orbit.converged:
        raise ValueError(f"orbit must be converged to start a continuation ({orbit.message})")
    model = orbit.model
    check_parameter(model, parameter)
    count("max_points", max_points, 2)
    if not 0.0 < ds_min <= ds <= ds_max:
        raise ValueError(f"steps must satisfy 0 < ds_min <= ds <= ds_max, got {ds_min}, {ds}, {ds_max}")
    lam0 = parameter_value(model, parameter)
    if bounds is None:
        bounds = (lam0 - 0.5 * max(abs(lam0), 1e-3), lam0 + 0.5 * max(abs(lam0), 1e-3))
    low, high = min(bounds), max(bounds)
    curve = _Curve(model, parameter, orbit.period, orbit.phase)

    X = np.array([orbit.u0, orbit.v0, lam0])
    G, J, M, out = curve.evaluate(X)
    points = [_Point(X[:2].copy(), lam0, M, out)]
    t = _tangent(J, direction=direction)
    message = f"reached the limit of {max_points} points"
    while len(points) < max_points:
        X_pred = points[-1].X + ds * t
        X_new = X_pred.copy()
        converged = False
        for iteration in range(8):
            try:
                G, J, M, out = curve.evaluate(X_new)
            except (RuntimeError, ValueError):  # left the model's domain (e.g. ζ < 0)
                break
            if np.linalg.norm(G) <= tol * max(1.0, np.linalg.norm(X_new[:2])) and iteration > 0:
                converged = True
                break
            A = np.vstack([J, t])
            rhs = -np.concatenate([G, [np.dot(t, X_new - X_pred)]])
            # Least squares: minimum-norm corrections where the system is singular (the free
            # mean of a type IV motion), the plain solution elsewhere.
            X_new = X_new + np.linalg.lstsq(A, rhs, rcond=1e-13)[0]
        if not converged:
            ds *= 0.5
            if ds < ds_min:
                message = f"step size fell below {ds_min:g} at {parameter} = {points[-1].lam:.6g} (corrector failed)"
                break
            continue
        point = _Point(X_new[:2].copy(), float(X_new[2]), M, out)
        if parent_period is not None and _closes_after(curve, point, parent_period):
            message = f"rejoined its period-{parent_period} parent at {parameter} = {point.lam:.6g}"
            break
        # Orient the new tangent along the secant just travelled, not the old tangent: at a
        # grazing corner the branch may turn by more than 90 degrees, and matching the old
        # tangent would then send the continuation back the way it came.
        t = _tangent(J, previous=X_new - points[-1].X)
        points.append(point)
        if progress is not None:
            progress(point.lam)
        ds = min(ds * (1.5 if iteration <= 3 else 1.0), ds_max)
        if not low <= point.lam <= high:
            message = f"left the range [{low:g}, {high:g}]"
            break
        if len(points) > 10 and _passes_through(points[-2].X, point.X, points[0].X, tol=1e-4):
            message = "closed branch (returned to its first point)"
            break
    return _branch(points, parameter, orbit.period, message)


def _branch(points, parameter, period, message) -> Branch:
    types = tuple(motion_type(p.u_min, p.u_max) for p in points)
    multipliers = []
    for p in points:
        mu = np.linalg.eigvals(p.M).astype(complex)
        multipliers.append(mu[np.argsort(-np.abs(mu), kind="stable")])
    multipliers = np.array(multipliers)
    u_max = np.array([p.u_max for p in points])
    u_min = np.array([p.u_min for p in points])
    return Branch(
        parameter=parameter,
        values=np.array([p.lam for p in points]),
        u_max=u_max,
        u_min=u_min,
        amplitude=0.5 * (u_max - u_min),
        types=types,
        stable=is_stable(multipliers),
        multipliers=multipliers,
        period=period,
        method="exact",
        states=np.array([p.y for p in points]),
        special_points=tuple(_special_points(points, [str(t) for t in types])),
        message=message,
    )


def join(backward: Branch, forward: Branch) -> Branch:
    """One branch from two continuations of the same start point in opposite senses."""
    def cat(a, b):
        return np.concatenate([a[::-1], b[1:]])

    n_back = len(backward)
    specials = [SpecialPoint(s.kind, n_back - 2 - s.index, s.value, s.detail) for s in backward.special_points]
    specials += [SpecialPoint(s.kind, n_back - 1 + s.index, s.value, s.detail) for s in forward.special_points]
    return Branch(
        parameter=forward.parameter,
        values=cat(backward.values, forward.values),
        u_max=cat(backward.u_max, forward.u_max),
        u_min=cat(backward.u_min, forward.u_min),
        amplitude=cat(backward.amplitude, forward.amplitude),
        types=tuple(backward.types[::-1]) + tuple(forward.types[1:]),
        stable=cat(backward.stable, forward.stable),
        multipliers=cat(backward.multipliers, forward.multipliers),
        period=forward.period,
        method=forward.method,
        states=cat(backward.states, forward.states),
        special_points=tuple(sorted(specials, key=lambda s: s.index)),
        message=f"one end: {backward.message}; other end: {forward.message}",
    )
