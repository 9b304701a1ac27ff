"""Independent scipy reference for the general piecewise-linear model (issue 21). Does not import gearpair.

    M q'' + C q' + K q + Σ_j d_j k_j(t) g_j(d_j·q − e_j(t)) = F(t)

integrated as a careful user would with :func:`scipy.integrate.solve_ivp` (DOP853,
rtol = atol = 1e-12): period by period, segment by segment between the stiffness laws'
breakpoints (each segment a separate call, so a jump of k is never inside a step), in one
contact pattern at a time (the smooth linear right-hand side of that pattern), with terminal
events on every bound the current pattern can leave by, restarting at each event in the side
chosen from the sign of z' there. The laws are evaluated here from their raw parameters.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def fourier(mean=0.0, cos=(), sin=()):
    """(value(t), derivative(t)) callables of a Fourier series in Ωt (Ω bound later)."""
    cos = np.asarray(cos, dtype=float)
    sin = np.asarray(sin, dtype=float)

    def make(omega):
        n = np.arange(1, max(cos.size, sin.size) + 1)
        c = np.pad(cos, (0, n.size - cos.size))
        s = np.pad(sin, (0, n.size - sin.size))

        def value(t):
            return mean + np.sum(c * np.cos(n * omega * t) + s * np.sin(n * omega * t))

        def deriv(t):
            return np.sum(n * omega * (s * np.cos(n * omega * t) - c * np.sin(n * omega * t)))

        return value, deriv

    return make


def rectangular(low, high, high_fraction, phase=0.0):
    def make(omega):
        T = 2 * np.pi / omega

        def value(t):
            return high if ((t / T - phase) % 1.0) < high_fraction else low

        return value, None

    breaks = sorted({0.0, phase % 1.0, (phase + high_fraction) % 1.0})
    return make, breaks


def sampled(values):
    values = np.asarray(values, dtype=float)
    n = values.size

    def make(omega):
        T = 2 * np.pi / omega

        def value(t):
            x = ((t / T) % 1.0) * n
            return float(np.interp(x, np.arange(n + 1), np.append(values, values[0])))

        return value, None

    return make, [i / n for i in range(n)]


def integrate(M, C, K, omega, forcing, clearances, y0, n_periods, rtol=1e-12, atol=1e-12):
    """State after n_periods from y0 at t = 0, and the crossings (t, j, side entered).

    ``forcing``: list (one per dof) of ``fourier(...)`` makers; ``clearances``: list of dicts
    with ``d``, ``lo``, ``hi``, ``k`` (a maker, or (maker, breaks) for a piecewise law) and
    optionally ``e`` (a fourier maker).
    """
    M = np.asarray(M, float)
    Minv = np.linalg.inv(M)
    C = np.asarray(C, float)
    K = np.asarray(K, float)
    n = M.shape[0]
    T = 2 * np.pi / omega
    Fs = [f(omega)[0] for f in forcing]
    cls = []
    breaks = {0.0}
    for cl in clearances:
        k = cl["k"]
        if isinstance(k, tuple):
            k, b = k
            breaks |= set(b)
        kv = k(omega)[0]
        e = cl.get("e", fourier())
        ev, ed = e(omega)
        cls.append((np.asarray(cl["d"], float), float(cl["lo"]), float(cl["hi"]), kv, ev, ed))
    breaks = sorted(breaks) + [1.0]

    def z_of(j, t, y):
        d, _, _, _, ev, _ = cls[j]
        return d @ y[:n] - ev(t)

    def zd_of(j, t, y):
        d, _, _, _, _, ed = cls[j]
        return d @ y[n:] - ed(t)

    def rhs_factory(sides, t_mid):
        # Laws evaluated at the segment's inside (a rectangular wave is constant there; a sampled
        # one is linear, evaluated at t itself).
        def rhs(t, y):
            q = y[:n]
            v = y[n:]
            force = np.array([f(t) for f in Fs]) - C @ v - K @ q
            for j, (d, lo, hi, kv, ev, _) in enumerate(cls):
                s = sides[j]
                if s == 0:
                    continue
                z = d @ q - ev(t)
                tt = t_mid if kv.__qualname__.startswith("rectangular") else t
                force = force - d * kv(tt) * (z - (hi if s > 0 else lo))
            return np.concatenate([v, Minv @ force])

        return rhs

    def events_for(sides):
        evs = []
        for j, (d, lo, hi, _, _, _) in enumerate(cls):
            for bound, direction, active in ((hi, +1, sides[j] == 0), (hi, -1, sides[j] == 1),
                                             (lo, -1, sides[j] == 0), (lo, +1, sides[j] == -1)):
                if active and np.isfinite(bound):
                    def ev(t, y, j=j, bound=bound):
                        return z_of(j, t, y) - bound

                    ev.terminal = True
                    ev.direction = direction
                    ev.info = (j, bound, direction)
                    evs.append(ev)
        return evs

    y = np.asarray(y0, float).copy()
    sides = []
    for j, (d, lo, hi, _, _, _) in enumerate(cls):
        z = z_of(j, 0.0, y)
        sides.append(1 if z > hi else (-1 if z < lo else 0))
    crossings = []
    for p in range(n_periods):
        for a, b in zip(breaks[:-1], breaks[1:]):
            ta, tb = (p + a) * T, (p + b) * T
            t_mid = 0.5 * (ta + tb)
            t = ta
            while t < tb:
                evs = events_for(sides)
                sol = solve_ivp(rhs_factory(sides, t_mid), (t, tb), y, method="DOP853", rtol=rtol, atol=atol,
                                events=evs or None)
                if sol.status == 1:
                    hit = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
                    te, i = min(hit)
                    y = sol.y_events[i][0].copy()
                    j, bound, direction = evs[i].info
                    zd = zd_of(j, te, y)
                    if sides[j] == 0:
                        sides[j] = 1 if zd > 0 else -1
                    else:
                        sides[j] = 0
                    crossings.append((te, j, sides[j]))
                    t = te
                else:
                    y = sol.y[:, -1].copy()
                    t = tb
    return y, crossings
