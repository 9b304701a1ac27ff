"""Exact propagators for the linear regions of eq. 2: tables per parameter value, then no steps.

Between two crossings of u = ±1 the equation is linear with T-periodic coefficients:
x'' + 2ζx' + k w(t) x = f(t), with x = u - r in region r (k = 1 in contact, r = ±1, the same
equation on both sides; k = 0 and x = u in free flight). Cut one forcing period, starting at
the forcing time t0 of the run, into ``n_panels`` equal panels. On panel j, with ξ in [-1, 1]
the local variable, every solution of region k is

    y(ξ) = Ψ_kj(ξ) y_j + p_kj(ξ),       Ψ_kj(-1) = I,  p_kj(-1) = 0,

where y = (x, x'), y_j is the state at the panel's start, Ψ the fundamental matrix of the
panel and p the particular solution that starts from rest there. Ψ and p do not depend on the
trajectory: :func:`build_tables` computes them once per parameter value (and start phase), by
Taylor series at the panel's centre (a recurrence from the Taylor coefficients of w and f)
converted to Chebyshev series of degree :data:`.chebyshev.DEGREE`, to near machine precision.

A trajectory is then a sequence of panels (:func:`propagate_tables`): the state at a panel's
end is Ψ(1) y_j + p(1), six multiply-adds; the crossings are the first roots of the
combination x(ξ) = Σ_k (x_j Ψxx_k + v_j Ψxv_k + p_k) T_k(ξ) minus the boundary, which a
rigorous exclusion test (:func:`.chebyshev.excluded`, subdivision) rules out on almost every
panel; where it cannot, u is split at the zeros of x'(ξ) into monotone pieces and the first
piece that ends outside the region holds the crossing, located by bracketed Newton. A
contact however shallow is therefore found (its extremum is a zero of x'), and grazing is
handled as the DOP853 kernel does (:func:`.integrator.region_of`).

Only a particular solution that starts from rest on each panel is used, never a periodic
one, so no condition on the Floquet multipliers of the contact equation arises (a periodic
particular solution does not exist when one of them is 1). What limits the method is the
tables' accuracy, checked as they are built: the tail of each series and of the Taylor series
it comes from must be below :data:`TABLE_TOL`; :func:`panels_for` picks the panel count from
the fastest rate in the equation, and a model that would need more than
:data:`MAX_PANELS` panels a period is left to the DOP853 kernel (:func:`propagate`).

The state transition matrix rides along as Ψ products (the saltation matrix at u = ±1 is the
identity), so a state of six entries gets Φ exactly as the DOP853 kernel gives it.
"""

import math

import numpy as np

from ._jit import jit, jit_inline, jit_leaf, refresh_stale_cache
from .chebyshev import (N_COEF, TAYLOR_DEGREE, at_minus_one, derivative, dot, excluded, half, half_maps,
                        monomial_matrix, t_values, value)
from .contract import (CHATTERING, CROSSINGS, F0, FORCING_COS, FORCING_SIN, MAX_STEPS, N_COUNTERS, NOT_FINITE,
                       OMEGA, SCANNED, STEPS, STIFFNESS_COS, STIFFNESS_SIN, SUCCESS, VARIATIONAL_DIM, ZETA)
from .integrator import integrate_periods, region_of
from .rhs import stiffness_and_force

# Rows of a panel's table: x and v of Ψ's two columns and of p.
XX = 0  # x from x_j
XV = 1  # x from v_j
XP = 2  # x of the particular solution
VX = 3
VV = 4
VP = 5
N_ROWS = 6
# Slots after the coefficients: Σ_{k>=1} |c_k| (the exclusion bound), the value at ξ = 1.
NORM = N_COEF
END = N_COEF + 1
ROW = N_COEF + 2

# Largest relative tail of a stored series (Chebyshev coefficients dropped, Taylor terms
# dropped) that the tables accept: a few ulp.
TABLE_TOL = 2e-16
# Panels a period are chosen so that (fastest rate) x (half a panel) <= _RHO; the tables'
# check then confirms or refines. Smaller panels need lower degrees and make cheaper searches:
# measured best at _RHO 0.3 to 0.5 (Fig. 10: 24 to 36 panels, Fig. 5: 12 to 16).
_RHO = 0.5
MAX_PANELS = 4096
MIN_PANELS = 4

# Subdivision depth of the search for zeros of x' on a panel (2^-10 of a panel), and the
# most zeros of x' (extrema of u) kept on one panel.
_MAX_DEPTH = 10
_MAX_TURNS = 16
# A crossing this close (in time) to the previous one makes a zero-length segment; more than
# _MAX_ZERO_SEGMENTS of them in a row is chattering (as in the DOP853 kernel).
_ZERO_SEGMENT = 1e-13
_MAX_ZERO_SEGMENTS = 8
# More crossings than this many per panel on average in one period is chattering too (a
# period's crossings are buffered; see propagate_tables).
_MAX_CROSSINGS_PER_PANEL = 8
# Right after a crossing, the first monotone piece must leave the new region by more than
# this to count as an exit: the region was chosen (region_of) so that the motion enters it,
# and a rounding-level excursion back is not a crossing.
_GRAZE_SLACK = 1e-14
# Halley's iteration on a monotone piece stops when the error predicted for its next iterate
# is below _CROSS_ACCEPT (in ξ, whose ulp near ±1 is 1.1e-16) for a crossing, _TURN_ACCEPT
# for an extremum of u: u is stationary there, so an error δ in ξ moves u by ~x''δ²/2, far
# below rounding. A bracket narrower than _ROOT_XTOL ends it too.
_CROSS_ACCEPT = 1e-17
_TURN_ACCEPT = 1e-9
_ROOT_XTOL = 4e-16
_MAX_ROOT_ITER = 60
# Relative slack of the cheap (triangle-inequality) exclusion bounds.
_BOUND_SLACK = 1e-13


@jit
def fastest_rate(par, harm):
    """The fastest exponential or oscillation rate in eq. 2's linear regions (per time unit)."""
    zeta = par[ZETA]
    w_max = 1.0
    for n in range(harm.shape[1]):
        w_max += abs(harm[STIFFNESS_COS, n]) + abs(harm[STIFFNESS_SIN, n])
    rate = math.sqrt(w_max) + zeta
    rate = max(rate, 2.0 * zeta)
    top = 0
    for n in range(harm.shape[1]):
        if (harm[STIFFNESS_COS, n] != 0.0 or harm[STIFFNESS_SIN, n] != 0.0 or harm[FORCING_COS, n] != 0.0
                or harm[FORCING_SIN, n] != 0.0):
            top = n + 1
    return max(rate, top * par[OMEGA])


@jit
def panels_for(par, harm):
    """Panels a period: half a panel times the fastest rate at most _RHO."""
    T = 2.0 * math.pi / par[OMEGA]
    n = math.ceil(T * fastest_rate(par, harm) / (2.0 * _RHO))
    return max(MIN_PANELS, n)


@jit_inline
def _taylor_of_forcing(tc, s, par, harm, W, F):
    """Taylor coefficients of w and f at time tc, scaled: W[i] = w^(i)(tc) s^i / i!."""
    n_t = W.shape[0]
    for i in range(n_t):
        W[i] = 0.0
        F[i] = 0.0
    W[0] = 1.0
    F[0] = par[F0]
    for n in range(harm.shape[1]):
        k = (n + 1) * par[OMEGA]
        c = math.cos(k * tc)
        sn = math.sin(k * tc)
        p = harm[STIFFNESS_COS, n]
        q = harm[STIFFNESS_SIN, n]
        a = harm[FORCING_COS, n]
        b = harm[FORCING_SIN, n]
        fac = 1.0
        for i in range(n_t):
            # d/dt (p cos kt + q sin kt) = k (q cos kt - p sin kt)
            W[i] += fac * (p * c + q * sn)
            F[i] += fac * (a * c + b * sn)
            p, q = q, -p
            a, b = b, -a
            fac *= k * s / (i + 1)


@jit_inline
def _taylor_solution(X, q, x0, v0, kr, s, zeta, W, F, forced):
    """Scaled Taylor coefficients X[q, k] (in ξ, t = tc + s ξ) of the solution of
    x'' + 2ζx' + kr w x = (f if forced else 0) with x = x0, x' = v0 at the panel's centre."""
    n_t = X.shape[1]
    X[q, 0] = x0
    X[q, 1] = s * v0
    s2 = s * s
    for k in range(n_t - 2):
        acc = -2.0 * zeta * s * (k + 1) * X[q, k + 1]
        if kr != 0:
            conv = 0.0
            for i in range(k + 1):
                conv += W[i] * X[q, k - i]
            acc -= s2 * conv
        if forced:
            acc += s2 * F[k]
        X[q, k + 2] = acc / ((k + 1) * (k + 2))


@jit_inline
def _contact_solutions(X, s, zeta, W, F):
    """:func:`_taylor_solution` for the three contact solutions at once (X[0] from (1, 0), X[1]
    from (0, 1), X[2] from rest under f): three independent chains in one loop, where each
    alone is a chain of dependent multiply-adds (measured 3x faster)."""
    n_t = X.shape[1]
    X[0, 0] = 1.0
    X[0, 1] = 0.0
    X[1, 0] = 0.0
    X[1, 1] = s
    X[2, 0] = 0.0
    X[2, 1] = 0.0
    s2 = s * s
    for k in range(n_t - 2):
        c0 = 0.0
        c1 = 0.0
        c2 = 0.0
        for i in range(k + 1):
            w = W[i]
            c0 += w * X[0, k - i]
            c1 += w * X[1, k - i]
            c2 += w * X[2, k - i]
        damp = 2.0 * zeta * s * (k + 1)
        den = 1.0 / ((k + 1) * (k + 2))
        X[0, k + 2] = (-damp * X[0, k + 1] - s2 * c0) * den
        X[1, k + 2] = (-damp * X[1, k + 1] - s2 * c1) * den
        X[2, k + 2] = (-damp * X[2, k + 1] - s2 * c2 + s2 * F[k]) * den


@jit_inline
def _chebyshev_of_taylor(X, C, M):
    """C[q] = the Chebyshev series (all n_t coefficients) of the Taylor series X[q] on [-1, 1],
    for the four rows q < 4 at once (M: :func:`.chebyshev.monomial_matrix`): four independent
    sums per coefficient interleaved, where one row at a time is a chain of dependent additions
    through memory (measured 730 against 420 ns for three rows). Returns the largest size of a
    row's last two Taylor terms (how much the series drops) relative to the row's size, at
    least 1 (as in _store)."""
    n_t = X.shape[1]
    size0 = 0.0
    size1 = 0.0
    size2 = 0.0
    size3 = 0.0
    for j in range(n_t):
        C[0, j] = 0.0
        C[1, j] = 0.0
        C[2, j] = 0.0
        C[3, j] = 0.0
    for k in range(n_t):
        t0 = X[0, k]
        t1 = X[1, k]
        t2 = X[2, k]
        t3 = X[3, k]
        size0 += abs(t0)
        size1 += abs(t1)
        size2 += abs(t2)
        size3 += abs(t3)
        for j in range(k % 2, k + 1, 2):
            m = M[k, j]
            C[0, j] += t0 * m
            C[1, j] += t1 * m
            C[2, j] += t2 * m
            C[3, j] += t3 * m
    tail = (abs(X[0, n_t - 1]) + abs(X[0, n_t - 2])) / max(size0, 1.0)
    tail = max(tail, (abs(X[1, n_t - 1]) + abs(X[1, n_t - 2])) / max(size1, 1.0))
    tail = max(tail, (abs(X[2, n_t - 1]) + abs(X[2, n_t - 2])) / max(size2, 1.0))
    return max(tail, (abs(X[3, n_t - 1]) + abs(X[3, n_t - 2])) / max(size3, 1.0))


@jit_inline
def _velocities(C, s, V):
    """V[q] = the Chebyshev series of dx/dt = (dx/dξ) / s for x = C[q] (n_t - 1 coefficients, then
    0), for the four rows q < 4 at once: the derivative's backward recurrences interleaved (each
    alone is a chain of dependent additions)."""
    n_t = C.shape[1]
    m = n_t - 1
    a1 = 0.0  # d_{k+1} of row 0, 1, 2, 3
    b1 = 0.0
    c1 = 0.0
    e1 = 0.0
    a2 = 0.0  # d_{k+2}
    b2 = 0.0
    c2 = 0.0
    e2 = 0.0
    for k in range(m - 1, -1, -1):
        w = 2.0 * (k + 1)
        a = a2 + w * C[0, k + 1]
        b = b2 + w * C[1, k + 1]
        c = c2 + w * C[2, k + 1]
        e = e2 + w * C[3, k + 1]
        V[0, k] = a / s
        V[1, k] = b / s
        V[2, k] = c / s
        V[3, k] = e / s
        a2, b2, c2, e2 = a1, b1, c1, e1
        a1, b1, c1, e1 = a, b, c, e
    for q in range(4):
        V[q, 0] *= 0.5
        V[q, m] = 0.0


@jit_inline
def _finish_rows(tab, kr, j, size_floor):
    """The exclusion bounds and the values at ξ = 1 of panel j's six stored rows; returns their
    degree (the coefficients above 1e-18 of a row's size, the largest over the rows). The six
    rows' sums run interleaved, each in the order of its coefficients (one row at a time is a
    chain of dependent additions)."""
    n0 = 0.0
    n1 = 0.0
    n2 = 0.0
    n3 = 0.0
    n4 = 0.0
    n5 = 0.0
    e0 = tab[kr, j, 0, 0]
    e1 = tab[kr, j, 1, 0]
    e2 = tab[kr, j, 2, 0]
    e3 = tab[kr, j, 3, 0]
    e4 = tab[kr, j, 4, 0]
    e5 = tab[kr, j, 5, 0]
    for k in range(1, N_COEF):
        c0 = tab[kr, j, 0, k]
        c1 = tab[kr, j, 1, k]
        c2 = tab[kr, j, 2, k]
        c3 = tab[kr, j, 3, k]
        c4 = tab[kr, j, 4, k]
        c5 = tab[kr, j, 5, k]
        n0 += abs(c0)
        n1 += abs(c1)
        n2 += abs(c2)
        n3 += abs(c3)
        n4 += abs(c4)
        n5 += abs(c5)
        e0 += c0
        e1 += c1
        e2 += c2
        e3 += c3
        e4 += c4
        e5 += c5
    tab[kr, j, 0, NORM] = n0
    tab[kr, j, 1, NORM] = n1
    tab[kr, j, 2, NORM] = n2
    tab[kr, j, 3, NORM] = n3
    tab[kr, j, 4, NORM] = n4
    tab[kr, j, 5, NORM] = n5
    tab[kr, j, 0, END] = e0
    tab[kr, j, 1, END] = e1
    tab[kr, j, 2, END] = e2
    tab[kr, j, 3, END] = e3
    tab[kr, j, 4, END] = e4
    tab[kr, j, 5, END] = e5
    top = 1
    for r in range(N_ROWS):
        size = tab[kr, j, r, NORM] + abs(tab[kr, j, r, 0])
        for k in range(N_COEF - 1, top - 1, -1):
            if abs(tab[kr, j, r, k]) > 1e-18 * max(size, size_floor):
                top = k + 1
                break
    return top


@jit_inline
def _store(tab, kr, j, C, V, degree):
    """Panel j's rows of region kind kr from the series at the centre (C: x, V: v of the
    solutions from (1, 0), (0, 1) and rest): Ψ = Z Z(-1)^-1, p = z_p - Ψ z_p(-1), so that
    Ψ(-1) = I and p(-1) = 0 for the truncated series; then the norms, the values at ξ = 1 and
    the degree. Returns the largest relative tail of the coefficients dropped (relative to
    each series' size, at least 1: Ψ is O(1), and a particular solution near 0 must still be
    good to 1e-16 absolute)."""
    n_t = C.shape[1]
    x0 = at_minus_one(C, 0, N_COEF)
    x1 = at_minus_one(C, 1, N_COEF)
    xp = at_minus_one(C, 2, N_COEF)
    v0 = at_minus_one(V, 0, N_COEF)
    v1 = at_minus_one(V, 1, N_COEF)
    vp = at_minus_one(V, 2, N_COEF)
    det = x0 * v1 - x1 * v0
    i00 = v1 / det
    i01 = -x1 / det
    i10 = -v0 / det
    i11 = x0 / det
    for k in range(N_COEF):
        pxx = C[0, k] * i00 + C[1, k] * i10
        pxv = C[0, k] * i01 + C[1, k] * i11
        pvx = V[0, k] * i00 + V[1, k] * i10
        pvv = V[0, k] * i01 + V[1, k] * i11
        tab[kr, j, XX, k] = pxx
        tab[kr, j, XV, k] = pxv
        tab[kr, j, VX, k] = pvx
        tab[kr, j, VV, k] = pvv
        tab[kr, j, XP, k] = C[2, k] - pxx * xp - pxv * vp
        tab[kr, j, VP, k] = V[2, k] - pvx * xp - pvv * vp
    dx = 0.0
    dv = 0.0
    dpx = 0.0
    dpv = 0.0
    for k in range(N_COEF, n_t):
        pxx = C[0, k] * i00 + C[1, k] * i10
        pxv = C[0, k] * i01 + C[1, k] * i11
        pvx = V[0, k] * i00 + V[1, k] * i10
        pvv = V[0, k] * i01 + V[1, k] * i11
        dx += abs(pxx) + abs(pxv)
        dv += abs(pvx) + abs(pvv)
        dpx += abs(C[2, k] - pxx * xp - pxv * vp)
        dpv += abs(V[2, k] - pvx * xp - pvv * vp)
    degree[kr, j] = _finish_rows(tab, kr, j, 1e-300)
    s_x = max(max(abs(tab[kr, j, XX, 0]) + tab[kr, j, XX, NORM], abs(tab[kr, j, XV, 0]) + tab[kr, j, XV, NORM]), 1.0)
    s_v = max(max(abs(tab[kr, j, VX, 0]) + tab[kr, j, VX, NORM], abs(tab[kr, j, VV, 0]) + tab[kr, j, VV, NORM]), 1.0)
    s_px = max(abs(tab[kr, j, XP, 0]) + tab[kr, j, XP, NORM], 1.0)
    s_pv = max(abs(tab[kr, j, VP, 0]) + tab[kr, j, VP, NORM], 1.0)
    return max(max(dx / s_x, dv / s_v), max(dpx / s_px, dpv / s_pv))


@jit
def build_tables(par, harm, t0, n_panels):
    """The panels' Ψ and p of both kinds of region for the run that starts at forcing time t0.

    On each panel: the Taylor series of w and f at its centre, those of the three solutions
    there (from (1, 0), (0, 1) and from rest under f) by the recurrence of eq. 2's linear
    regions, their Chebyshev series (v by the Chebyshev derivative of x), normalized at the
    panel's start (:func:`_store`). Free flight's homogeneous solutions are the same on every
    panel (x0 = 1; x1 = (1 - exp(-2ζ(t - tc))) / 2ζ + ...) and are computed once.

    Returns
    -------
    tab : (2, n_panels, N_ROWS, ROW) array
        ``tab[k, j, row, :N_COEF]`` the Chebyshev coefficients of row ``row`` (XX ... VP) on
        panel j of region kind k (0 free flight, 1 contact), then the exclusion bound and the
        value at ξ = 1.
    degree : (2, n_panels) int array
        Coefficients that matter (the rest are below 1e-18 of the series) on each panel.
    tail : float
        The largest relative tail dropped (Taylor terms and Chebyshev coefficients); infinite
        if a table is not finite. The tails are nearly the same on every panel: when panel 0's
        is above :data:`TABLE_TOL`, the others are not built and the tail is returned at once.
    """
    zeta = par[ZETA]
    T = 2.0 * math.pi / par[OMEGA]
    h = T / n_panels
    s = 0.5 * h
    tau0 = t0 - math.floor(t0 / T) * T  # w and f are T-periodic
    n_t = TAYLOR_DEGREE + 1
    tab = np.empty((2, n_panels, N_ROWS, ROW))  # every slot is written (_store)
    degree = np.zeros((2, n_panels), dtype=np.int64)
    W = np.empty(n_t)
    F = np.empty(n_t)
    # Rows 0-2: contact's solutions from (1, 0), (0, 1) and from rest under f; row 3: free
    # flight's particular solution from rest (its homogeneous pair is the same on every panel).
    X = np.zeros((4, n_t))
    C = np.empty((4, n_t))
    V = np.empty((4, n_t))
    Cf = np.empty((3, n_t))  # free flight's x and v series: the homogeneous pair, then p
    Vf = np.empty((3, n_t))
    M = np.empty((n_t, n_t))
    monomial_matrix(M)
    # Free flight's homogeneous pair, once (x0 = 1; x1 = (1 - exp(-2ζ(t - tc))) / 2ζ + ...).
    _taylor_solution(X, 0, 1.0, 0.0, 0, s, zeta, W, F, False)
    _taylor_solution(X, 1, 0.0, 1.0, 0, s, zeta, W, F, False)
    tail = _chebyshev_of_taylor(X, C, M)
    _velocities(C, s, V)
    for q in range(2):
        for k in range(n_t):
            Cf[q, k] = C[q, k]
            Vf[q, k] = V[q, k]
    for j in range(n_panels):
        _taylor_of_forcing(tau0 + (j + 0.5) * h, s, par, harm, W, F)
        _contact_solutions(X, s, zeta, W, F)
        _taylor_solution(X, 3, 0.0, 0.0, 0, s, zeta, W, F, True)
        tail = max(tail, _chebyshev_of_taylor(X, C, M))
        _velocities(C, s, V)
        tail = max(tail, _store(tab, 1, j, C, V, degree))
        for k in range(n_t):
            Cf[2, k] = C[3, k]
            Vf[2, k] = V[3, k]
        tail = max(tail, _store(tab, 0, j, Cf, Vf, degree))
        if j == 0 and tail > TABLE_TOL:
            break
    if tail <= TABLE_TOL:
        for kr in range(2):
            for j in range(n_panels):
                for r in range(N_ROWS):
                    # NORM and END sum every coefficient: finite only if all are.
                    if not math.isfinite(tab[kr, j, r, NORM] + tab[kr, j, r, END]):
                        tail = np.inf
    return tab, degree, tail


# Rows of the scratch array S (N_SCRATCH, N_COEF) of a run: the series of x on the panel
# being searched and its first three derivatives, T_k at the last point evaluated, the zeros of
# x' found, a work row, the state and Φ handed between functions, and the subdivision stack.
_X = 0
_D = 1
_E = 2
_F = 3
_TK = 4
_ZEROS = 5
_WORK = 6
_STATE = 7  # u, v, Φ00, Φ01, Φ10, Φ11 (at a crossing or a sample)
# _root is called on rows _X and _D as literals, so compiled twice, on purpose: with the row a
# run-time integer the Fig. 10 chaotic case ran 0.67x as fast in one run on a loaded machine
# (bench_simulate --against; not repeated), so the literal rows were kept.
_PHI = 8  # C: Φ of the panel-start representation, row-major
_BOUND_A = 9
_BOUND_B = 10
_BOUND_DEPTH = 11
_STACK = 12
_MAPS = _STACK + _MAX_DEPTH + 2  # the maps of chebyshev.half: left, then right, N_COEF rows each
_MAPS_WORK = _MAPS + 2 * N_COEF
N_SCRATCH = _MAPS_WORK + 3


@jit_inline
def _exit_target(r, x):
    """The boundary (u = ±1) that x = u - r has crossed, leaving region r, or 0.0 if still inside."""
    if r == 1:
        return 1.0 if x < 0.0 else 0.0
    if r == -1:
        return -1.0 if x > 0.0 else 0.0
    if x > 1.0:
        return 1.0
    if x < -1.0:
        return -1.0
    return 0.0


@jit_inline
def _inside(r, a0, rad):
    """Whether x = u - r in [a0 - rad, a0 + rad] keeps u inside region r."""
    if r == 1:
        return a0 - rad > 0.0
    if r == -1:
        return a0 + rad < 0.0
    return a0 + rad < 1.0 and a0 - rad > -1.0


@jit_inline
def _rows_at(tab, kr, j, S, n):
    """All six rows of panel j's table (region kind kr) at the ξ whose T_k are in S[_TK], in one
    pass over the coefficients: six independent sums that share each T_k (measured 30 %
    faster than six separate dot products, which load T_k six times).

    Returns (Ψxx, Ψxv, px, Ψvx, Ψvv, pv)."""
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    a3 = 0.0
    a4 = 0.0
    a5 = 0.0
    for k in range(n):
        t = S[_TK, k]
        a0 += tab[kr, j, XX, k] * t
        a1 += tab[kr, j, XV, k] * t
        a2 += tab[kr, j, XP, k] * t
        a3 += tab[kr, j, VX, k] * t
        a4 += tab[kr, j, VV, k] * t
        a5 += tab[kr, j, VP, k] * t
    return a0, a1, a2, a3, a4, a5


@jit_inline
def _with_derivatives(S, c, n):
    """The series S[c, :n] and its first two derivatives (rows c + 1, c + 2, with n - 1 and n - 2
    coefficients) at the ξ whose T_k are in S[_TK], in one pass, each sum split over even and
    odd k (six short chains of additions instead of three long ones: Halley's method spends
    most of its time here)."""
    f0 = 0.0
    f1 = 0.0
    d0 = 0.0
    d1 = 0.0
    e0 = 0.0
    e1 = 0.0
    k = 0
    while k + 2 <= n - 2:
        t0 = S[_TK, k]
        t1 = S[_TK, k + 1]
        f0 += S[c, k] * t0
        f1 += S[c, k + 1] * t1
        d0 += S[c + 1, k] * t0
        d1 += S[c + 1, k + 1] * t1
        e0 += S[c + 2, k] * t0
        e1 += S[c + 2, k + 1] * t1
        k += 2
    while k < n:
        t = S[_TK, k]
        f0 += S[c, k] * t
        if k < n - 1:
            d0 += S[c + 1, k] * t
        if k < n - 2:
            e0 += S[c + 2, k] * t
        k += 1
    return f0 + f1, d0 + d1, e0 + e1


@jit_leaf
def _root(S, c, n, lo, hi, f_lo, f_hi, shift, accept):
    """The root of the series S[c] - shift in [lo, hi], where it is monotone and changes sign
    (f_lo, f_hi: its values at the ends), by Halley's method with the derivative series in
    rows c + 1 and c + 2, kept inside the shrinking bracket by bisection.

    The iteration stops when the error predicted for the next iterate, (1 + κ)² |step|³ with
    κ = |f''/f'|, is below ``accept`` (in ξ). A zero at an end is that end (hi first: a zero
    of x' may fall on a subdivision point); if f_lo and f_hi do not have opposite signs (the
    piece starts outside by rounding), returns lo.
    """
    if f_hi == 0.0:
        return hi
    if f_lo == 0.0 or (f_lo > 0.0) == (f_hi > 0.0):
        return lo
    x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
    if not (lo < x < hi):
        x = 0.5 * (lo + hi)
    for _ in range(_MAX_ROOT_ITER):
        t_values(S, _TK, x, n)
        f, df, ddf = _with_derivatives(S, c, n)
        f -= shift
        if f == 0.0:
            return x
        if (f > 0.0) == (f_lo > 0.0):
            lo = x
        else:
            hi = x
        if hi - lo <= _ROOT_XTOL:
            return x
        if df == 0.0:
            x = 0.5 * (lo + hi)
            continue
        inv = 1.0 / df
        step = f * inv
        ratio = ddf * inv
        denom = 1.0 - 0.5 * step * ratio
        if denom > 0.5:
            step /= denom
        x_new = x - step
        if not (lo < x_new < hi):
            x = 0.5 * (lo + hi)
            continue
        k1 = 1.0 + abs(ratio)
        if k1 * k1 * abs(step) ** 3 <= accept:
            return x_new
        x = x_new
    return x


@jit_inline
def _monotone_zero(S, nd, lo, hi, count):
    """Append to S[_ZEROS] the zero of x' = S[_D] (monotone on [lo, hi]) if it changes sign there."""
    d_lo = value(S, _D, nd, lo, _TK)
    d_hi = value(S, _D, nd, hi, _TK)
    if d_lo != 0.0 and (d_hi == 0.0 or (d_lo > 0.0) != (d_hi > 0.0)) and count < _MAX_TURNS:
        S[_ZEROS, count] = _root(S, _D, nd, lo, hi, d_lo, d_hi, 0.0, _TURN_ACCEPT)
        count += 1
    return count


@jit_leaf
def _turning_points(S, nd, lo, hi):
    """The zeros of x'(ξ) = S[_D, :nd] in (lo, hi), in increasing order, into S[_ZEROS];
    returns how many. S[_E] must hold x''; S[_F] receives the third derivative.

    Rigorous: an interval is dropped when x' is excluded on it, resolved by a sign test when
    x'' is (x' monotone: one zero at most), otherwise halved, down to 2^-_MAX_DEPTH of the
    panel (where x' and x'' vanish together: a zero of x' of even order, not an extremum).
    """
    if excluded(S, _D, nd):
        return 0
    derivative(S, _E, nd - 1, _F)
    if excluded(S, _E, nd - 1):
        return _monotone_zero(S, nd, lo, hi, 0)
    count = 0
    for k in range(nd):
        S[_STACK, k] = S[_D, k]
    S[_BOUND_A, 0] = -1.0
    S[_BOUND_B, 0] = 1.0
    S[_BOUND_DEPTH, 0] = 0.0
    top = 1
    while top > 0:
        top -= 1
        a = S[_BOUND_A, top]
        b = S[_BOUND_B, top]
        depth = int(S[_BOUND_DEPTH, top])
        if b <= lo or a >= hi:
            continue
        if depth > 0:
            if excluded(S, _STACK + top, nd):
                continue
            n_sub = derivative(S, _STACK + top, nd, _WORK)
            if excluded(S, _WORK, n_sub) or depth >= _MAX_DEPTH:
                count = _monotone_zero(S, nd, max(a, lo), min(b, hi), count)
                continue
        mid = 0.5 * (a + b)
        # The left half on top of the stack (searched first), the right half below it.
        half(S, _STACK + top, nd, True, _WORK, _MAPS)
        half(S, _STACK + top, nd, False, _STACK + top + 1, _MAPS)
        for k in range(nd):
            S[_STACK + top, k] = S[_WORK, k]
        S[_BOUND_A, top] = mid
        S[_BOUND_B, top] = b
        S[_BOUND_DEPTH, top] = depth + 1
        S[_BOUND_A, top + 1] = a
        S[_BOUND_B, top + 1] = mid
        S[_BOUND_DEPTH, top + 1] = depth + 1
        top += 2
    return count


@jit_leaf
def _scan(tab, kr, j, nd, r, cx, cv, xi_lo, x_lo, xi_end, crossed, p_min, p_max, S):
    """Search the part [xi_lo, xi_end] of panel j in region r for its first exit.

    The series of x on the panel (S[_X]) is split at the zeros of x' (:func:`_turning_points`)
    into monotone pieces; the extremes of u at those zeros update (p_min, p_max); the first
    piece that ends outside the region holds the crossing, located by :func:`_root`.

    Returns
    -------
    xi_c (> 1 when there is no exit), the boundary crossed (±1, or 0), x at xi_end (without
    an exit), p_min, p_max
    """
    for k in range(nd):
        S[_X, k] = cx * tab[kr, j, XX, k] + cv * tab[kr, j, XV, k] + tab[kr, j, XP, k]
    m = derivative(S, _X, nd, _D)
    derivative(S, _D, m, _E)
    n_turn = _turning_points(S, m, xi_lo, xi_end)
    lo = xi_lo
    f_lo = x_lo
    f_hi = x_lo
    for q in range(n_turn + 1):
        hi = S[_ZEROS, q] if q < n_turn else xi_end
        if hi == 1.0:
            # The panel's end as the fast path computes it, so that a run is the same to the
            # bit whether or not a panel is searched (e.g. for extremes).
            f_hi = cx * tab[kr, j, XX, END] + cv * tab[kr, j, XV, END] + tab[kr, j, XP, END]
        else:
            f_hi = value(S, _X, nd, hi, _TK)
        target = _exit_target(r, f_hi)
        if target != 0.0 and crossed and q == 0 and abs(f_hi - (target - r)) <= _GRAZE_SLACK:
            target = 0.0
        if target != 0.0:
            shift = target - r
            xi_c = _root(S, _X, nd, lo, hi, f_lo - shift, f_hi - shift, shift, _CROSS_ACCEPT)
            return xi_c, target, f_hi, p_min, p_max
        if q < n_turn:
            p_min = min(p_min, f_hi + r)
            p_max = max(p_max, f_hi + r)
        lo = hi
        f_lo = f_hi
    return 2.0, 0.0, f_hi, p_min, p_max


@jit_inline
def _state_at(tab, kr, j, n, cx, cv, var, r, S):
    """The state (u, v[, Φ]) into S[_STATE] at the ξ whose T_k are in S[_TK], on panel j of
    region kind kr, from the panel-start representation (cx, cv) and C = S[_PHI]."""
    pxx, pxv, ppx, pvx, pvv, ppv = _rows_at(tab, kr, j, S, n)
    S[_STATE, 0] = pxx * cx + pxv * cv + ppx + r
    S[_STATE, 1] = pvx * cx + pvv * cv + ppv
    if var:
        S[_STATE, 2] = pxx * S[_PHI, 0] + pxv * S[_PHI, 2]
        S[_STATE, 3] = pxx * S[_PHI, 1] + pxv * S[_PHI, 3]
        S[_STATE, 4] = pvx * S[_PHI, 0] + pvv * S[_PHI, 2]
        S[_STATE, 5] = pvx * S[_PHI, 1] + pvv * S[_PHI, 3]


@jit_leaf
def _samples(tab, kr, j, nd, r, cx, cv, var, xi_lo, xi_hi, e_panel, half_h, t_eval, i_eval, samples, S):
    """Dense samples at the requested elapsed times in [xi_lo, xi_hi] of panel j (which began
    at elapsed time e_panel); returns the next index."""
    t_stop = e_panel + (xi_hi + 1.0) * half_h
    n = samples.shape[1]
    while i_eval < t_eval.shape[0] and t_eval[i_eval] <= t_stop:
        xi = min(max((t_eval[i_eval] - e_panel) / half_h - 1.0, xi_lo), xi_hi)
        t_values(S, _TK, xi, nd)
        _state_at(tab, kr, j, nd, cx, cv, var, r, S)
        for i in range(n):
            samples[i_eval, i] = S[_STATE, i]
        i_eval += 1
    return i_eval


@jit_leaf
def _enter(tab, degree, kr, j, nd, xi_c, r, target, cx, cv, var, t_c, half_h, par, harm, f_bound, S):
    """The crossing at xi_c of panel j (forcing time t_c), leaving region r on the boundary
    ``target``: the velocity there, the region entered (:func:`.integrator.region_of`, which
    needs the free-flight acceleration f - 2ζv only when v is within 1e-10 of 0; ``f_bound``
    bounds |f| to tell), and that region's panel-start representation (cx, cv) and C, such
    that Ψ(ξ) (cx, cv) + p(ξ) is the state on the rest of the panel.

    Returns (region, cx, cv, v at the crossing); Φ at the crossing is left in S[_STATE, 2:].
    """
    t_values(S, _TK, xi_c, N_COEF)
    if var:
        _state_at(tab, kr, j, nd, cx, cv, var, r, S)
    # dx/dt from the panel's series of dx/dξ, which the search that found the crossing left
    # in S[_D] (one sum instead of three; the same with or without Φ).
    v_c = dot(S, _D, S, _TK, nd - 1) / half_h
    acc = 0.0
    if abs(v_c) <= 1e-10 * max(1.0, f_bound + 2.0 * par[ZETA] * abs(v_c)):
        _, f_c = stiffness_and_force(t_c, par, harm)
        acc = f_c - 2.0 * par[ZETA] * v_c
    r_new = region_of(target, v_c, acc)
    kn = 1 if r_new != 0 else 0
    n2 = degree[kn, j]
    pxx, pxv, ppx, pvx, pvv, ppv = _rows_at(tab, kn, j, S, n2)
    det = pxx * pvv - pxv * pvx
    bx = target - r_new - ppx
    bv = v_c - ppv
    cx = (pvv * bx - pxv * bv) / det
    cv = (pxx * bv - pvx * bx) / det
    if var:
        S[_PHI, 0] = (pvv * S[_STATE, 2] - pxv * S[_STATE, 4]) / det
        S[_PHI, 1] = (pvv * S[_STATE, 3] - pxv * S[_STATE, 5]) / det
        S[_PHI, 2] = (pxx * S[_STATE, 4] - pvx * S[_STATE, 2]) / det
        S[_PHI, 3] = (pxx * S[_STATE, 5] - pvx * S[_STATE, 3]) / det
    return r_new, cx, cv, v_c


@jit_leaf
def _reorthonormalize(S, logs, k):
    """Φ = S[_PHI] (row-major) replaced by Q of Φ = Q R (Gram–Schmidt on its columns);
    logs[k] = log R11, log R22."""
    a0 = S[_PHI, 0]
    b0 = S[_PHI, 2]
    a1 = S[_PHI, 1]
    b1 = S[_PHI, 3]
    r11 = math.sqrt(a0 * a0 + b0 * b0)
    q0a = a0 / r11
    q0b = b0 / r11
    r12 = q0a * a1 + q0b * b1
    a1 -= r12 * q0a
    b1 -= r12 * q0b
    r22 = math.sqrt(a1 * a1 + b1 * b1)
    logs[k, 0] = math.log(r11)
    logs[k, 1] = math.log(r22)
    S[_PHI, 0] = q0a
    S[_PHI, 1] = a1 / r22
    S[_PHI, 2] = q0b
    S[_PHI, 3] = b1 / r22


@jit
def _grown(cross, n_used, n_needed):
    """``cross`` (its first n_used rows kept) in an array of at least n_needed rows."""
    bigger = np.empty((max(2 * cross.shape[0], n_needed), 3))
    # Element by element: a slice assignment compiles numba's shape-mismatch error message
    # (its string formatting: several seconds of a cold compile) for a copy that cannot fail.
    for i in range(n_used):
        for k in range(3):
            bigger[i, k] = cross[i, k]
    return bigger


@jit
def propagate_tables(y0, t0, n_periods, tail, par, harm, tab, degree, max_steps, t_eval, extremes_from, logs):
    """Eq. 2 from state ``y0`` at forcing time ``t0`` by the tables of :func:`build_tables`
    (built for this t0): the arguments and the 12 outputs of
    :func:`gearpair._kernels.integrator.integrate_periods`, without tolerances.

    Periods before ``extremes_from`` do not look for the extremes of u (their u_min, u_max
    are NaN). With ``logs`` of shape (n_periods, 2) and a state of six entries, Φ is
    re-orthonormalized (Gram–Schmidt, Φ = Q R) at the end of every period, after its strobe
    point is recorded, and logs[k] receives log R11, log R22 of period k (for the Lyapunov
    exponents: :func:`gearpair._kernels.window.window_kernel`). Counters: ``STEPS`` panels gone
    through, ``SCANNED`` those whose series had to be formed and searched, ``CROSSINGS``.
    ``h_last`` is the panel length.

    The loop holds scalars and the fast path only (a panel far from the boundaries, on which
    u cannot pass its extremes so far); the searches are functions of their own, with their
    helpers inlined and a single scratch array, never a view: with the searches inlined here
    the fast path took 91 ns a panel instead of 11, with views of the tables 134.
    """
    n = y0.shape[0]
    var = n == VARIATIONAL_DIM
    zeta = par[ZETA]
    T = 2.0 * math.pi / par[OMEGA]
    n_panels = tab.shape[1]
    h = T / n_panels
    half_h = 0.5 * h
    strobe = np.empty((n_periods + 1, n))
    u_min = np.full(n_periods + 1, np.inf)
    u_max = np.full(n_periods + 1, -np.inf)
    samples = np.full((t_eval.shape[0], n), np.nan)
    # Crossings of the current period go to a buffer that never changes inside the panel loop
    # (an array reassigned there is reference-counted on every panel: measured 55 against 33
    # ns a panel), and are moved to ``cross`` at the period's end.
    buf = np.empty((_MAX_CROSSINGS_PER_PANEL * n_panels + 64, 3))
    cross = np.empty((64, 3))
    # np.int64: a literal 0 here would compile a second, literal-typed copy of each function
    # it is handed to (_grown, _samples) while numba types the loop.
    n_cross = np.int64(0)
    n_buf = 0
    stats = np.zeros(N_COUNTERS, dtype=np.int64)
    S = np.zeros((N_SCRATCH, N_COEF))
    half_maps(S, _MAPS, _MAPS + N_COEF, _MAPS_WORK)
    if var:
        for i in range(4):
            S[_PHI, i] = y0[2 + i]
    f_bound = abs(par[F0])
    for k in range(harm.shape[1]):
        f_bound += abs(harm[FORCING_COS, k]) + abs(harm[FORCING_SIN, k])

    # Where the run starts: the region, by position, on a boundary by velocity, then by the
    # free-flight acceleration (as the DOP853 kernel's _enter).
    _, f_start = stiffness_and_force(t0, par, harm)
    r = region_of(y0[0], y0[1], f_start - 2.0 * zeta * y0[1])
    cx = y0[0] - r
    cv = y0[1]
    for i in range(n):
        strobe[0, i] = y0[i]
    status = SUCCESS
    i_eval = np.int64(0)
    n_eval = t_eval.shape[0]
    elapsed = 0.0
    zero_segments = 0
    last_cross = -np.inf
    panels = 0
    scanned = 0
    period = 0
    ended = False

    for period in range(n_periods + 1):
        j_last = n_panels - 1
        xi_last = 1.0
        if period == n_periods:
            if tail <= 0.0:
                ended = True
                break
            j_last = min(int(tail / h), n_panels - 1)
            xi_last = min(2.0 * (tail - j_last * h) / h - 1.0, 1.0)
            if xi_last <= -1.0 and j_last > 0:
                j_last -= 1
                xi_last = 1.0
        base = period * T
        p_min = cx + r
        p_max = p_min
        if period < extremes_from:
            # Extremes not wanted in this period: bounds that never ask for them.
            p_min = -np.inf
            p_max = np.inf
        j = 0
        while j <= j_last:
            # 0. The panels ahead on which the cheap bound shows that nothing happens, in a loop
            # of their own (measured on a motion that never leaves contact: 14 ns a panel here,
            # 46 ns through the general body below),
            # up to the next panel with a sample, the run's last panel if it is partial, or the
            # budget of panels.
            j_stop = j_last + 1 if xi_last == 1.0 else j_last
            j_stop = min(j_stop, j + max_steps - panels)
            if i_eval < n_eval:
                j_stop = min(j_stop, int((t_eval[i_eval] - base) / h) - 1)
            if j < j_stop:
                # The state and Φ go to each panel's end by the values there, exactly as the
                # general body takes them. Written out here, not as a function: numba inlines a
                # function's array arguments as new references, counted atomically at every
                # entry (measured: 8 % of the Fig. 10 run).
                j_run = j
                kr = 1 if r != 0 else 0
                c0 = S[_PHI, 0]
                c1 = S[_PHI, 1]
                c2 = S[_PHI, 2]
                c3 = S[_PHI, 3]
                while j_run < j_stop:
                    a0 = cx * tab[kr, j_run, XX, 0] + cv * tab[kr, j_run, XV, 0] + tab[kr, j_run, XP, 0]
                    rad = (abs(cx) * tab[kr, j_run, XX, NORM] + abs(cv) * tab[kr, j_run, XV, NORM]
                           + tab[kr, j_run, XP, NORM])
                    rad += _BOUND_SLACK * (abs(a0) + rad)
                    if not _inside(r, a0, rad) or a0 + rad + r > p_max or a0 - rad + r < p_min:
                        break
                    ex0 = tab[kr, j_run, XX, END]
                    ex1 = tab[kr, j_run, XV, END]
                    ev0 = tab[kr, j_run, VX, END]
                    ev1 = tab[kr, j_run, VV, END]
                    x_end = cx * ex0 + cv * ex1 + tab[kr, j_run, XP, END]
                    cv = cx * ev0 + cv * ev1 + tab[kr, j_run, VP, END]
                    cx = x_end
                    if var:
                        c0, c1, c2, c3 = (ex0 * c0 + ex1 * c2, ex0 * c1 + ex1 * c3, ev0 * c0 + ev1 * c2,
                                          ev0 * c1 + ev1 * c3)
                    u_now = cx + r
                    p_min = min(p_min, u_now)
                    p_max = max(p_max, u_now)
                    j_run += 1
                if j_run > j:
                    if var:
                        S[_PHI, 0] = c0
                        S[_PHI, 1] = c1
                        S[_PHI, 2] = c2
                        S[_PHI, 3] = c3
                    panels += j_run - j
                    elapsed = (base + (j_run - 1) * h) + (1.0 + 1.0) * half_h
                    j = j_run
                    # A non-finite state fails the bound: the run ends on the panel it appeared.
                    if not (math.isfinite(cx) and math.isfinite(cv)):
                        status = NOT_FINITE
                        break
                    if j > j_last:
                        break
            if panels >= max_steps:
                status = MAX_STEPS
                break
            panels += 1
            xi_end = xi_last if j == j_last else 1.0
            e_panel = base + j * h  # elapsed time at the panel's start
            xi_lo = -1.0
            x_lo = cx
            crossed = False
            while True:
                kr = 1 if r != 0 else 0
                nd = degree[kr, j]
                fast = False
                if crossed:
                    # 1'. Just after a crossing the bounds above include the panel's part before
                    # it, where the new region's series goes outside. But if v keeps its sign on
                    # the whole panel, u is monotone there and moves into the region (region_of
                    # chose it so): only the panel's end can be outside (the far side of the
                    # backlash, in free flight).
                    b0 = cx * tab[kr, j, VX, 0] + cv * tab[kr, j, VV, 0] + tab[kr, j, VP, 0]
                    rad_v = abs(cx) * tab[kr, j, VX, NORM] + abs(cv) * tab[kr, j, VV, NORM] + tab[kr, j, VP, NORM]
                    if xi_end == 1.0 and abs(b0) > rad_v + _BOUND_SLACK * (abs(b0) + rad_v):
                        x_try = cx * tab[kr, j, XX, END] + cv * tab[kr, j, XV, END] + tab[kr, j, XP, END]
                        fast = _exit_target(r, x_try) == 0.0
                else:
                    # 1. Cheap bounds from the rows' norms (triangle inequality).
                    a0 = cx * tab[kr, j, XX, 0] + cv * tab[kr, j, XV, 0] + tab[kr, j, XP, 0]
                    rad = abs(cx) * tab[kr, j, XX, NORM] + abs(cv) * tab[kr, j, XV, NORM] + tab[kr, j, XP, NORM]
                    rad += _BOUND_SLACK * (abs(a0) + rad)
                    fast = _inside(r, a0, rad)
                    if fast and (a0 + rad + r > p_max or a0 - rad + r < p_min):
                        # u may pass its extremes so far: only if it turns on the panel.
                        b0 = cx * tab[kr, j, VX, 0] + cv * tab[kr, j, VV, 0] + tab[kr, j, VP, 0]
                        rad_v = abs(cx) * tab[kr, j, VX, NORM] + abs(cv) * tab[kr, j, VV, NORM] + tab[kr, j, VP, NORM]
                        fast = abs(b0) > rad_v + _BOUND_SLACK * (abs(b0) + rad_v)
                xi_c = 2.0  # no crossing
                target = 0.0
                if fast:
                    x_end = cx * tab[kr, j, XX, END] + cv * tab[kr, j, XV, END] + tab[kr, j, XP, END]
                else:
                    # 2. The series of x on the panel, searched for extrema and the first exit.
                    scanned += 1
                    xi_c, target, x_end, p_min, p_max = _scan(tab, kr, j, nd, r, cx, cv, xi_lo, x_lo, xi_end, crossed,
                                                              p_min, p_max, S)
                if i_eval < n_eval and t_eval[i_eval] <= e_panel + h:
                    i_eval = _samples(tab, kr, j, nd, r, cx, cv, var, xi_lo, min(xi_c, xi_end), e_panel, half_h,
                                      t_eval, i_eval, samples, S)
                if xi_c > 1.0:
                    if xi_end == 1.0:
                        # The panel's end, six multiply-adds (and the matrix's twelve); x as the
                        # search saw it (_scan computes it alike).
                        ex0 = tab[kr, j, XX, END]
                        ex1 = tab[kr, j, XV, END]
                        ev0 = tab[kr, j, VX, END]
                        ev1 = tab[kr, j, VV, END]
                        cv = cx * ev0 + cv * ev1 + tab[kr, j, VP, END]
                        cx = x_end
                        if var:
                            c0 = S[_PHI, 0]
                            c1 = S[_PHI, 1]
                            c2 = S[_PHI, 2]
                            c3 = S[_PHI, 3]
                            S[_PHI, 0] = ex0 * c0 + ex1 * c2
                            S[_PHI, 1] = ex0 * c1 + ex1 * c3
                            S[_PHI, 2] = ev0 * c0 + ev1 * c2
                            S[_PHI, 3] = ev0 * c1 + ev1 * c3
                    else:
                        # The run ends inside this panel (a tail): the state itself from here on.
                        t_values(S, _TK, xi_end, nd)
                        _state_at(tab, kr, j, nd, cx, cv, var, r, S)
                        cx = S[_STATE, 0] - r
                        cv = S[_STATE, 1]
                        if var:
                            for i in range(4):
                                S[_PHI, i] = S[_STATE, 2 + i]
                    break
                # 3. A crossing at xi_c.
                t_c = e_panel + (xi_c + 1.0) * half_h
                if t_c - last_cross <= _ZERO_SEGMENT * T:
                    zero_segments += 1
                    if zero_segments > _MAX_ZERO_SEGMENTS:
                        status = CHATTERING
                        break
                else:
                    zero_segments = 0
                last_cross = t_c
                r, cx, cv, v_c = _enter(tab, degree, kr, j, nd, xi_c, r, target, cx, cv, var, t0 + t_c - base,
                                        half_h, par, harm, f_bound, S)
                if n_buf >= buf.shape[0]:
                    status = CHATTERING
                    break
                buf[n_buf, 0] = t_c
                buf[n_buf, 1] = target
                buf[n_buf, 2] = v_c
                n_buf += 1
                p_min = min(p_min, target)
                p_max = max(p_max, target)
                xi_lo = xi_c
                x_lo = target - r
                crossed = True
            if status != SUCCESS:
                break
            u_now = cx + r
            p_min = min(p_min, u_now)
            p_max = max(p_max, u_now)
            elapsed = e_panel + (xi_end + 1.0) * half_h
            if not (math.isfinite(cx) and math.isfinite(cv)):
                status = NOT_FINITE
                break
            j += 1
        if n_buf > 0:
            if n_cross + n_buf > cross.shape[0]:
                cross = _grown(cross, n_cross, n_cross + n_buf)
            for i in range(n_buf):
                cross[n_cross + i, 0] = buf[i, 0]
                cross[n_cross + i, 1] = buf[i, 1]
                cross[n_cross + i, 2] = buf[i, 2]
            n_cross += n_buf
            n_buf = 0
        if period < extremes_from:
            p_min = np.nan
            p_max = np.nan
        u_min[period] = p_min
        u_max[period] = p_max
        if status != SUCCESS:
            break
        if period < n_periods:
            strobe[period + 1, 0] = cx + r
            strobe[period + 1, 1] = cv
            if var:
                for i in range(4):
                    strobe[period + 1, 2 + i] = S[_PHI, i]
                if logs.shape[0] > period:
                    _reorthonormalize(S, logs, period)
    stats[STEPS] = panels
    stats[SCANNED] = scanned
    stats[CROSSINGS] = n_cross
    y = np.empty(n)
    y[0] = cx + r
    y[1] = cv
    if var:
        for i in range(4):
            y[2 + i] = S[_PHI, i]
    if status != SUCCESS:
        strobe = strobe[: period + 1]
        u_min = u_min[: period + 1]
        u_max = u_max[: period + 1]
    else:
        if ended:
            u_min = u_min[:n_periods]
            u_max = u_max[:n_periods]
        while i_eval < n_eval and t_eval[i_eval] <= elapsed * (1.0 + 1e-12) + 1e-12:
            for i in range(n):
                samples[i_eval, i] = y[i]
            i_eval += 1
    return (status, y, strobe, u_min, u_max, samples, cross[:n_cross, 0].copy(), cross[:n_cross, 1].copy(),
            cross[:n_cross, 2].copy(), stats, h, elapsed)


@jit
def prepare(par, harm, t0):
    """The tables for a run from forcing time t0, and whether the propagator can be used.

    The panel count starts from :func:`panels_for` and grows by an eighth until the tables' tail
    is below :data:`TABLE_TOL` (the tail falls as the panel length to the Taylor degree, so an
    eighth more panels divides it by about 8); a model that needs more than :data:`MAX_PANELS` panels a period
    (a very low Ω against the contact frequency, or many harmonics) is out of reach: ``ok``
    is False and the caller integrates with the DOP853 kernel instead.

    Returns
    -------
    tab, degree, ok
    """
    n = panels_for(par, harm)
    while n <= MAX_PANELS:
        tab, degree, tail = build_tables(par, harm, t0, n)
        if tail <= TABLE_TOL:
            return tab, degree, True
        n = n + max(1, n // 8)
    return np.zeros((2, 1, N_ROWS, ROW)), np.ones((2, 1), dtype=np.int64), False


@jit
def propagate(y0, t0, n_periods, tail, par, harm, rtol, atol, max_steps, h0, t_eval, extremes_from=0):
    """:func:`gearpair._kernels.integrator.integrate_periods`'s call and result, by the
    propagator where the model is in its reach (:func:`prepare`), by the DOP853 kernel
    otherwise (``rtol``, ``atol`` and ``h0`` are for that kernel only: the propagator is
    accurate to rounding whatever they are)."""
    tab, degree, ok = prepare(par, harm, t0)
    if ok:
        return propagate_tables(y0, t0, n_periods, tail, par, harm, tab, degree, max_steps, t_eval, extremes_from,
                                np.empty((0, 2)))
    return integrate_periods(y0, t0, n_periods, tail, par, harm, rtol, atol, max_steps, h0, t_eval)


refresh_stale_cache(build_tables, propagate_tables, prepare, propagate)
