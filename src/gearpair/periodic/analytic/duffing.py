"""Mathieu-Duffing model, paper sect. 5.2, eq. 26:

    u'' + 2 eps mu u' + (1 + 2 eps cos Omega t)(u + eps alpha u^3) = f0 + eps f1 cos(Omega t + theta),

first-order multiple scales: u = f0 + a cos(Omega t - gamma) + O(eps), with the slow flow (in the
slow time eps t)

    a'      = -mu a - f0 sin g + f1/2 sin(g + theta),
    a gamma' = (sigma - 3/2 alpha f0^2) a - 3/8 alpha a^3 - f0 cos g + f1/2 cos(g + theta),

steady states from eq. 27 (linear in sin g, cos g), whose elimination gives a cubic in a^2.  The
derivation of the slow flow was checked by hand against the first-order terms of eqs. 6-7 (the
same parametric term -f0 sin g) and the usual Duffing backbone 3/8 alpha a^2 plus the static
stiffening 3/2 alpha f0^2 from u^3 about the offset f0.
"""

from __future__ import annotations

import math

import numpy as np

from ... import _validate
from ._common import AnalyticSteadyState, paper_params, warn_assumptions

__all__ = ["duffing_slow_flow", "duffing_steady_states"]


def duffing_slow_flow(pp, alpha, a, g):
    """(a', a gamma') of the slow flow (slow time eps t)."""
    mu, f0, f1, th, sig = pp.mu, pp.f0, pp.f1, pp.theta, pp.sigma
    da = -mu * a - f0 * np.sin(g) + 0.5 * f1 * np.sin(g + th)
    adg = (sig - 1.5 * alpha * f0**2) * a - 0.375 * alpha * a**3 - f0 * np.cos(g) + 0.5 * f1 * np.cos(g + th)
    return da, adg


def duffing_steady_states(model, omega=None, *, alpha, warn=True) -> list[AnalyticSteadyState]:
    """All steady states of eq. 26 at one frequency: every positive real root of the cubic in
    a^2 from eq. 27, gamma by back-substitution, stability from the eigenvalues of the slow-flow
    Jacobian (in ``eigenvalues``, slow time eps t).  ``alpha`` (the cubic spring coefficient of
    eq. 26) has no default: the paper gives none."""
    alpha = _validate.real("alpha", alpha)
    pp = paper_params(model, omega)
    notes = warn_assumptions(pp, "duffing", stacklevel=3) if warn else []
    if pp.eps == 0.0:
        return []
    mu, f0, f1, th, sig = pp.mu, pp.f0, pp.f1, pp.theta, pp.sigma
    ct, st = math.cos(th), math.sin(th)
    e1, e2, e3 = -f0 + 0.5 * f1 * ct, 0.5 * f1 * st, mu
    e4, e5, e6, e7 = -0.5 * f1 * st, -f0 + 0.5 * f1 * ct, -(sig - 1.5 * alpha * f0**2), 0.375 * alpha
    det = e1 * e5 - e2 * e4
    if det == 0.0:
        return []
    p0, p1 = e3 * e5 - e2 * e6, -e2 * e7
    q0, q1 = e1 * e6 - e4 * e3, e1 * e7
    cubic = [p1**2 + q1**2, 2 * (p0 * p1 + q0 * q1), p0**2 + q0**2, -det**2]
    if cubic[0] == 0.0:
        cubic = cubic[1:]
    X = np.roots(cubic)
    out = []
    T = 2 * math.pi / pp.omega
    for x in X:
        if abs(x.imag) > 1e-9 * max(1.0, abs(x)) or x.real <= 0:
            continue
        a = math.sqrt(x.real)
        s = (e3 * a * e5 - e2 * (e6 * a + e7 * a**3)) / det
        c = (e1 * (e6 * a + e7 * a**3) - e4 * e3 * a) / det
        g = math.atan2(s, c)
        r = duffing_slow_flow(pp, alpha, a, g)
        res = float(max(abs(r[0]), abs(r[1])))
        J = np.empty((2, 2))
        for j in range(2):
            h = 1e-6 * max(1.0, abs((a, g)[j]))
            e = np.zeros(2)
            e[j] = h
            fp = duffing_slow_flow(pp, alpha, a + e[0], g + e[1])
            fm = duffing_slow_flow(pp, alpha, a - e[0], g - e[1])
            J[:, j] = [(fp[0] - fm[0]) / (2 * h), (fp[1] / (a + e[0]) - fm[1] / (a - e[0])) / (2 * h)]
        lam = np.linalg.eigvals(J)

        def u(t, a=a, g=g):
            return f0 + a * np.cos(pp.omega * np.asarray(t, dtype=float) - g)
        out.append(AnalyticSteadyState(method="duffing", omega=pp.omega, type=None, valid=True,
                               stable=bool(np.all(lam.real < 0)), u_max=f0 + a, u_min=f0 - a, amplitude=a,
                               a=a, gamma=g, eigenvalues=lam, residual=res,
                               state0=np.array([f0 + a * math.cos(g), a * pp.omega * math.sin(g)]),
                               message="; ".join(notes), details={"cubic_roots_a2": X, "period_T": T},
                               u_of_t=u))
    return sorted(out, key=lambda s: s.a)
