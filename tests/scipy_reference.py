"""Independent scipy reference integrator for the gear-pair oscillator.

This module deliberately does *not* import :mod:`gearpair`.  It integrates the
normalized equation of motion (Theodossiades & Natsiavas 2000)

    u'' + 2 zeta u' + w(t) g(u) = f(t),

    g(u) = u - 1   (u >= 1,  "contact" region, label +1)
         = 0       (|u| < 1, "free flight" inside the backlash, label 0)
         = u + 1   (u <= -1, "back contact" region, label -1)

    w(t) = 1  + sum_{n=1..H} (p_n cos n Omega t + q_n sin n Omega t)
    f(t) = f0 + sum_{n=1..H} (a_n cos n Omega t + b_n sin n Omega t)

with :func:`scipy.integrate.solve_ivp` the way a careful user would:

* region by region: in each region the right-hand side is the *smooth linear*
  one of that region (``g`` replaced by ``u-1``, ``0`` or ``u+1``), so no kink
  of ``g`` ever lies inside an integration step;
* terminal events on ``u-1`` / ``u+1`` with the direction that means *leaving*
  the current region;
* restart at each event from the event state (``sol.y_events``), the new region
  being chosen from the sign of the velocity at the boundary (or, if the
  velocity is negligible, from the sign of the acceleration
  ``f(t) - 2 zeta v``, which is the same on both sides of the boundary because
  ``g(+-1) = 0``; if that vanishes too, from the sign of the jerk ``f'(t)``);
* zero-length restarts (an event found at the start time of a segment) are
  stepped over by a tiny event-free step, so a restart can never stall.

It is meant to be correct, not fast.  :func:`solve_reference_naive` is the
naive alternative (one ``solve_ivp`` call over the whole interval with the
piecewise ``g`` inside the RHS), kept for showing how accuracy is lost at the
kinks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

__all__ = [
    "ReferenceResult",
    "Crossing",
    "solve_reference",
    "solve_reference_model",
    "solve_reference_naive",
    "make_coefficient_functions",
    "region_of",
]


# --------------------------------------------------------------------------
# result containers
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Crossing:
    """One boundary crossing: time, boundary (+1 or -1) and velocity there."""

    t: float
    boundary: int
    v: float

    def __iter__(self):  # allows ``t, b, v = crossing``
        return iter((self.t, self.boundary, self.v))


@dataclass
class ReferenceResult:
    """Result of a reference integration.

    Attributes
    ----------
    t0, t_end : float
        Integration interval.
    u, v : float
        Final state at ``t_end``.
    crossings : list of Crossing
        Every boundary crossing ``(t, boundary, v)`` in time order
        (``boundary`` is +1 for ``u = 1`` and -1 for ``u = -1``).
    nfev : int
        Total number of right-hand-side evaluations (all segments).
    t, y : ndarray or None
        ``t_eval`` (shape ``(N,)``) and the dense samples ``y`` (shape
        ``(2, N)``: rows ``u`` and ``v``) if ``t_eval`` was given, else None.
    n_segments : int
        Number of ``solve_ivp`` calls (regions visited, plus step-overs).
    n_step_overs : int
        Number of zero-length restarts that had to be stepped over.
    regions : list of int
        Region label (+1, 0, -1) of each segment, in order.
    method, rtol, atol : as passed.
    """

    t0: float
    t_end: float
    u: float
    v: float
    crossings: list = field(default_factory=list)
    nfev: int = 0
    t: np.ndarray | None = None
    y: np.ndarray | None = None
    n_segments: int = 0
    n_step_overs: int = 0
    regions: list = field(default_factory=list)
    method: str = "DOP853"
    rtol: float = 1e-12
    atol: float = 1e-12

    # dict-like access, so callers may treat the result as a mapping
    def __getitem__(self, key: str) -> Any:
        return getattr(self, key)

    def keys(self):
        return self.as_dict().keys()

    @property
    def state(self) -> np.ndarray:
        """Final state as an array ``[u, v]``."""
        return np.array([self.u, self.v])

    @property
    def crossing_times(self) -> np.ndarray:
        return np.array([c.t for c in self.crossings], dtype=float)

    @property
    def crossing_boundaries(self) -> np.ndarray:
        return np.array([c.boundary for c in self.crossings], dtype=int)

    @property
    def crossing_velocities(self) -> np.ndarray:
        return np.array([c.v for c in self.crossings], dtype=float)

    def as_dict(self) -> dict:
        return {
            "t0": self.t0,
            "t_end": self.t_end,
            "u": self.u,
            "v": self.v,
            "crossings": [tuple(c) for c in self.crossings],
            "nfev": self.nfev,
            "t": self.t,
            "y": self.y,
            "n_segments": self.n_segments,
            "n_step_overs": self.n_step_overs,
            "regions": list(self.regions),
            "method": self.method,
            "rtol": self.rtol,
            "atol": self.atol,
        }


# --------------------------------------------------------------------------
# coefficients
# --------------------------------------------------------------------------


def _as_harmonics(p, q, a, b):
    arrs = [np.atleast_1d(np.asarray([] if x is None else x, dtype=float)).ravel()
            for x in (p, q, a, b)]
    H = max((x.size for x in arrs), default=0)
    out = []
    for x in arrs:
        y = np.zeros(H)
        y[: x.size] = x
        out.append(y)
    return H, out


def make_coefficient_functions(omega, f0, p, q, a, b):
    """Return ``(w, f, fdot)`` as plain scalar functions of ``t``.

    ``w(t) = 1 + sum p_n cos(n omega t) + q_n sin(n omega t)``,
    ``f(t) = f0 + sum a_n cos(n omega t) + b_n sin(n omega t)``,
    ``fdot(t) = df/dt``.
    """
    H, (p, q, a, b) = _as_harmonics(p, q, a, b)
    omega = float(omega)
    f0 = float(f0)
    nw = omega * np.arange(1, H + 1, dtype=float)

    if H == 0:
        def w(t):
            return 1.0

        def f(t):
            return f0

        def fdot(t):
            return 0.0

        return w, f, fdot

    def w(t):
        x = nw * t
        return 1.0 + float(p @ np.cos(x) + q @ np.sin(x))

    def f(t):
        x = nw * t
        return f0 + float(a @ np.cos(x) + b @ np.sin(x))

    def fdot(t):
        x = nw * t
        return float((nw * b) @ np.cos(x) - (nw * a) @ np.sin(x))

    return w, f, fdot


def region_of(u: float) -> int | None:
    """Region label of a displacement strictly inside a region, else None."""
    if u > 1.0:
        return 1
    if u < -1.0:
        return -1
    if -1.0 < u < 1.0:
        return 0
    return None  # exactly on a boundary


def _sign(x: float) -> int:
    return 1 if x > 0 else (-1 if x < 0 else 0)


# --------------------------------------------------------------------------
# region-by-region reference
# --------------------------------------------------------------------------


def _make_rhs(region: int, zeta: float, w, f):
    two_zeta = 2.0 * float(zeta)
    if region == 0:
        def rhs(t, y):
            return [y[1], f(t) - two_zeta * y[1]]
    else:
        shift = float(region)  # g(u) = u - 1 (region +1) or u + 1 (region -1)

        def rhs(t, y):
            return [y[1], f(t) - two_zeta * y[1] - w(t) * (y[0] - shift)]
    return rhs


def _make_events(region: int):
    """Terminal events that mean *leaving* ``region``; returns (events, boundaries)."""

    def hit_upper(t, y):  # u - 1
        return y[0] - 1.0

    def hit_lower(t, y):  # u + 1
        return y[0] + 1.0

    hit_upper.terminal = True
    hit_lower.terminal = True
    if region == 1:  # leave contact through u = 1 moving down
        hit_upper.direction = -1
        return [hit_upper], [1]
    if region == -1:  # leave back contact through u = -1 moving up
        hit_lower.direction = 1
        return [hit_lower], [-1]
    # free flight: leave through u = 1 upward or u = -1 downward
    hit_upper.direction = 1
    hit_lower.direction = -1
    return [hit_upper, hit_lower], [1, -1]


def _region_at_boundary(boundary: int, t: float, v: float, zeta: float, f, fdot,
                        v_tiny: float, excursion_tol: float) -> int:
    """Region entered from a point ``u = boundary`` (+-1) with velocity ``v``.

    The direction of motion is the sign of ``v``; when ``|v|`` is negligible
    it is the sign of the acceleration ``f(t) - 2 zeta v`` (identical in both
    neighbouring regions because ``g(+-1) = 0``), then of the jerk ``f'(t)``
    (also identical on both sides when ``v = 0``).  "Negligible" means that an
    excursion against the acceleration would reach at most ``excursion_tol``
    beyond the boundary (``v^2 / (2|acc|) <= excursion_tol``).
    """
    acc = f(t) - 2.0 * zeta * v
    s = _sign(v)
    if abs(v) <= v_tiny and acc != 0.0 and (v == 0.0 or v * v <= 2.0 * abs(acc) * excursion_tol):
        s = _sign(acc)
    if s == 0:
        s = _sign(fdot(t))
    if s == 0:
        return 0  # fully degenerate tangency: stay in free flight
    if boundary == 1:
        return 1 if s > 0 else 0
    return -1 if s < 0 else 0


def solve_reference(zeta, omega, f0, p, q, a, b, u0, v0, t_end, *, t0=0.0,
                    rtol=1e-12, atol=1e-12, method="DOP853", t_eval=None,
                    v_tiny=1e-10, excursion_tol=1e-14, step_over=1e-10,
                    max_segments=1_000_000):
    """Region-by-region ``solve_ivp`` reference solution.

    Parameters
    ----------
    zeta, omega, f0 : float
        Damping ratio, fundamental forcing/mesh frequency, mean load.
    p, q : array_like
        Cosine / sine mesh-stiffness harmonics (``w = 1 + sum ...``).
    a, b : array_like
        Cosine / sine forcing harmonics (``f = f0 + sum ...``).
        The four arrays are zero-padded to a common length ``H``.
    u0, v0 : float
        Initial state at ``t0``.
    t_end : float
        Final time (``t_end >= t0``).
    t0 : float
        Initial time (absolute: ``w`` and ``f`` are evaluated at absolute t).
    rtol, atol, method :
        Passed to :func:`scipy.integrate.solve_ivp` for every segment.
    t_eval : array_like, optional
        Sorted times in ``[t0, t_end]`` at which dense samples are returned
        (from each segment's dense output).
    v_tiny, excursion_tol :
        Thresholds for "negligible velocity" at a boundary (see
        :func:`_region_at_boundary`).
    step_over : float
        Relative length ``step_over * max(1, |t|)`` of the event-free step
        used to step over a zero-length restart.  Near a boundary both
        neighbouring RHS differ by ``w (u -+ 1) = O(|v| h)``, so the error
        of such a step is ``O(|v| h^2)``: negligible.
    max_segments : int
        Safety limit on the number of segments.

    Returns
    -------
    ReferenceResult
    """
    zeta = float(zeta)
    t0 = float(t0)
    t_end = float(t_end)
    if not np.isfinite(t_end) or t_end < t0:
        raise ValueError("t_end must be finite and >= t0")
    w, f, fdot = make_coefficient_functions(omega, f0, p, q, a, b)

    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float).ravel()
        if t_eval.size and (np.any(np.diff(t_eval) < 0) or t_eval[0] < t0 or t_eval[-1] > t_end):
            raise ValueError("t_eval must be sorted and lie within [t0, t_end]")
        y_eval = np.full((2, t_eval.size), np.nan)
    else:
        y_eval = None
    i_eval = 0  # first t_eval index not yet sampled

    def sample(sol, ta, tb):
        nonlocal i_eval
        if t_eval is None or i_eval >= t_eval.size:
            return
        j = int(np.searchsorted(t_eval, tb, side="right"))
        if j > i_eval:
            tt = t_eval[i_eval:j]
            if sol.sol is None:  # zero-length segment: constant
                y_eval[:, i_eval:j] = sol.y[:, -1:]
            else:
                y_eval[:, i_eval:j] = np.atleast_2d(sol.sol(tt)).reshape(2, -1)
            i_eval = j

    t = t0
    y = np.array([float(u0), float(v0)])
    reg = region_of(y[0])
    if reg is None:
        reg = _region_at_boundary(int(np.sign(y[0])), t, y[1], zeta, f, fdot, v_tiny, excursion_tol)

    crossings: list[Crossing] = []
    regions: list[int] = []
    nfev = 0
    n_segments = 0
    n_step_overs = 0
    tiny = 1e-13  # relative "zero-length" threshold on segment duration

    if t_end == t0:
        if y_eval is not None:
            y_eval[:, :] = y[:, None]
        return ReferenceResult(t0, t_end, y[0], y[1], crossings, 0,
                               t_eval, y_eval, 0, 0, [reg], method, rtol, atol)

    while t < t_end:
        if n_segments >= max_segments:
            raise RuntimeError(f"solve_reference: more than {max_segments} segments")
        rhs = _make_rhs(reg, zeta, w, f)
        events, bounds = _make_events(reg)
        sol = solve_ivp(rhs, (t, t_end), y, method=method, rtol=rtol, atol=atol,
                        events=events, dense_output=True)
        n_segments += 1
        regions.append(reg)
        nfev += int(sol.nfev)
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed in region {reg} at t={t}: {sol.message}")

        if sol.status == 0:  # reached t_end
            sample(sol, t, t_end)
            y = sol.y[:, -1].copy()
            t = t_end
            break

        # terminal event: find which one fired (the earliest, if several)
        k_best, t_ev, y_ev = None, np.inf, None
        for k, (te, ye) in enumerate(zip(sol.t_events, sol.y_events)):
            if len(te) and te[0] < t_ev:
                k_best, t_ev, y_ev = k, float(te[0]), np.array(ye[0], dtype=float)
        boundary = bounds[k_best]

        if t_ev - t <= tiny * max(1.0, abs(t)):
            # zero-length restart: the event was found at (numerically) the
            # start time.  Step over it with a short event-free step in the
            # current region, then classify by position (off the boundary).
            n_step_overs += 1
            h = min(step_over * max(1.0, abs(t)), t_end - t)
            sol2 = solve_ivp(rhs, (t, t + h), y, method=method, rtol=rtol, atol=atol,
                             dense_output=True)
            n_segments += 1
            regions.append(reg)
            nfev += int(sol2.nfev)
            sample(sol2, t, t + h)
            t_new = float(sol2.t[-1])
            y_new = sol2.y[:, -1].copy()
            new_reg = region_of(y_new[0])
            if new_reg is None:
                new_reg = _region_at_boundary(int(np.sign(y_new[0])), t_new, y_new[1],
                                              zeta, f, fdot, v_tiny, excursion_tol)
            if new_reg != reg:
                # record the (tiny) crossing that happened during the step-over
                crossings.append(Crossing(t_ev, boundary, float(y_ev[1])))
            t, y, reg = t_new, y_new, new_reg
            continue

        sample(sol, t, t_ev)
        # restart from the event state, exactly on the boundary
        y = y_ev
        y[0] = float(boundary)
        t = t_ev
        crossings.append(Crossing(t_ev, boundary, float(y[1])))
        reg = _region_at_boundary(boundary, t, y[1], zeta, f, fdot, v_tiny, excursion_tol)

    return ReferenceResult(t0, t_end, float(y[0]), float(y[1]), crossings, nfev,
                           t_eval, y_eval, n_segments, n_step_overs, regions,
                           method, rtol, atol)


def solve_reference_model(model, u0, v0, t_end, **kw):
    """:func:`solve_reference` for a model-like object.

    Reads ``model.zeta``, ``model.omega``, ``model.f0`` and
    ``model.harmonics() -> (p, q, a, b)``.
    """
    p, q, a, b = model.harmonics()
    return solve_reference(model.zeta, model.omega, model.f0, p, q, a, b,
                           u0, v0, t_end, **kw)


# --------------------------------------------------------------------------
# naive alternative
# --------------------------------------------------------------------------


def _g(u: float) -> float:
    if u >= 1.0:
        return u - 1.0
    if u <= -1.0:
        return u + 1.0
    return 0.0


def solve_reference_naive(zeta, omega, f0, p, q, a, b, u0, v0, t_end, *, t0=0.0,
                          rtol=1e-12, atol=1e-12, method="DOP853", t_eval=None,
                          record_crossings=False):
    """One ``solve_ivp`` call over ``[t0, t_end]`` with the piecewise ``g`` in the RHS.

    No restarts: the kinks of ``g`` at ``u = +-1`` lie inside integration
    steps, which degrades the accuracy of the high-order method (the local
    error estimate assumes smoothness).  Same signature and result type as
    :func:`solve_reference`; ``crossings`` is empty unless
    ``record_crossings=True`` (then non-terminal events are used only to
    *record* crossings -- note this forces dense output at every step, which
    with DOP853 costs extra RHS evaluations).
    """
    zeta = float(zeta)
    two_zeta = 2.0 * zeta
    t0 = float(t0)
    t_end = float(t_end)
    w, f, _ = make_coefficient_functions(omega, f0, p, q, a, b)

    def rhs(t, y):
        return [y[1], f(t) - two_zeta * y[1] - w(t) * _g(y[0])]

    events = None
    if record_crossings:
        def e_up(t, y):
            return y[0] - 1.0

        def e_lo(t, y):
            return y[0] + 1.0

        events = [e_up, e_lo]
    t_req = None
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float).ravel()
        # append t_end so the final state is available (stepping is unaffected
        # by t_eval, so this does not change the solution)
        t_req = np.append(t_eval, t_end) if (t_eval.size == 0 or t_eval[-1] != t_end) else t_eval
    sol = solve_ivp(rhs, (t0, t_end), [float(u0), float(v0)], method=method,
                    rtol=rtol, atol=atol, t_eval=t_req, events=events)
    if sol.status < 0:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    crossings = []
    if record_crossings:
        for bnd, te, ye in ((1, sol.t_events[0], sol.y_events[0]),
                            (-1, sol.t_events[1], sol.y_events[1])):
            crossings += [Crossing(float(tt), bnd, float(yy[1])) for tt, yy in zip(te, ye)]
        crossings.sort(key=lambda c: c.t)
    u_end, v_end = sol.y[0, -1], sol.y[1, -1]
    if t_eval is not None:
        t_out, y_out = t_eval, sol.y[:, : t_eval.size]
    else:
        t_out, y_out = None, None
    return ReferenceResult(t0, t_end, float(u_end), float(v_end), crossings, int(sol.nfev),
                           t_out, y_out, 1, 0, [], method, rtol, atol)
