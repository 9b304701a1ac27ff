"""The Dormand–Prince 8(5,3) method on one region of the backlash: a step, its error, its dense output.

Pure numerics of the method (Hairer, Nørsett & Wanner, *Solving ODEs I*, sect. II.10), with
the coefficients of :mod:`.tableau`; :mod:`.integrator` drives it across the regions. The
right-hand side is that of one region (:mod:`.rhs`), so a step never sees the switch.
"""

import math

from ._jit import jit
from .contract import OMEGA, ZETA
from .rhs import cos_sin_small, harmonic_sums, rhs, rhs_given, stiffness_and_force, taylor_terms
from .tableau import A, B, C, D, E3, E5, N_STAGES, N_STAGES_DENSE, ORDER_DENSE

# A crossing is located to this fraction of a step (about 1e-14 of T for typical steps).
_ROOT_XTOL = 1e-14
_MAX_ROOT_ITER = 60


@jit
def _stage_forcing(t, h, s, c0, s0, par, harm):
    """w and f at stage time t + C[s] h, from cos and sin of Ωt (c0, s0) by angle addition.

    Twelve libm cos/sin pairs were 70 % of a step; the Taylor series of the small angle
    ΩC[s]h (|x| <= 1) costs a fifth of one pair and is exact to rounding.
    """
    x = C[s] * par[OMEGA] * h
    if abs(x) <= 1.0:
        cx, sx = cos_sin_small(x)
        return harmonic_sums(c0 * cx - s0 * sx, s0 * cx + c0 * sx, par, harm)
    return stiffness_and_force(t + C[s] * h, par, harm)


@jit
def _step_uv(t, y, f_old, h, region, par, harm, K, y_new, f_new, rtol, atol):
    """step for the plain state (u, v): stage sums and the error estimate kept in
    registers, 1.5x faster than the generic loops."""
    K[0, 0] = f_old[0]
    K[0, 1] = f_old[1]
    two_zeta = 2.0 * par[ZETA]
    k = 1.0 if region != 0 else 0.0
    u0 = y[0]
    v0 = y[1]
    c0 = math.cos(par[OMEGA] * t)
    s0 = math.sin(par[OMEGA] * t)
    omega_h = par[OMEGA] * h
    small = abs(omega_h) <= 1.0  # then every stage angle ΩC[s]h is within the series' range
    terms = taylor_terms(abs(omega_h))
    w = 1.0
    f = 0.0
    for s in range(1, N_STAGES + 1):
        du = 0.0
        dv = 0.0
        for j in range(s):
            du += A[s, j] * K[j, 0]
            dv += A[s, j] * K[j, 1]
        u = u0 + h * du
        v = v0 + h * dv
        if C[s] != C[s - 1] or s == 1:  # stages 11 and 12 share t + h
            if small:
                cx, sx = cos_sin_small(C[s] * omega_h, terms)
                w, f = harmonic_sums(c0 * cx - s0 * sx, s0 * cx + c0 * sx, par, harm)
            else:
                w, f = stiffness_and_force(t + C[s] * h, par, harm)
        K[s, 0] = v
        K[s, 1] = f - two_zeta * v - k * w * (u - region)
    # Row N_STAGES of A is B and C[N_STAGES] = 1: the last stage is f(t + h, y_new).
    du = 0.0
    dv = 0.0
    for j in range(N_STAGES):
        du += B[j] * K[j, 0]
        dv += B[j] * K[j, 1]
    y_new[0] = u0 + h * du
    y_new[1] = v0 + h * dv
    f_new[0] = K[N_STAGES, 0]
    f_new[1] = K[N_STAGES, 1]
    e5u = 0.0
    e5v = 0.0
    e3u = 0.0
    e3v = 0.0
    for j in range(N_STAGES + 1):
        e5u += E5[j] * K[j, 0]
        e5v += E5[j] * K[j, 1]
        e3u += E3[j] * K[j, 0]
        e3v += E3[j] * K[j, 1]
    su = atol + rtol * max(abs(u0), abs(y_new[0]))
    sv = atol + rtol * max(abs(v0), abs(y_new[1]))
    err5 = (e5u / su) ** 2 + (e5v / sv) ** 2
    err3 = (e3u / su) ** 2 + (e3v / sv) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / math.sqrt((err5 + 0.01 * err3) * 2.0)


@jit
def _error_norm(y, y_new, K, h, rtol, atol):
    """Hairer's blended 5th/3rd-order error estimate of DOP853, in the weighted RMS norm."""
    n = y.shape[0]
    err5 = 0.0
    err3 = 0.0
    for i in range(n):
        sc = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        e5 = 0.0
        e3 = 0.0
        for j in range(N_STAGES + 1):
            e5 += E5[j] * K[j, i]
            e3 += E3[j] * K[j, i]
        err5 += (e5 / sc) ** 2
        err3 += (e3 / sc) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / math.sqrt((err5 + 0.01 * err3) * n)


@jit
def step(t, y, f_old, h, region, par, harm, K, ytmp, y_new, f_new, rtol, atol):
    """One DOP853 step from (t, y); fills K[0..12], y_new, f_new and returns the error norm."""
    n = y.shape[0]
    if n == 2:
        return _step_uv(t, y, f_old, h, region, par, harm, K, y_new, f_new, rtol, atol)
    for i in range(n):  # element by element: no shape check (see integrator.py)
        K[0, i] = f_old[i]
    c0 = math.cos(par[OMEGA] * t)
    s0 = math.sin(par[OMEGA] * t)
    for s in range(1, N_STAGES + 1):
        # Row N_STAGES of A is B and C[N_STAGES] = 1: the last stage is f(t + h, y_new).
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        w, f = _stage_forcing(t, h, s, c0, s0, par, harm)
        rhs_given(w, f, ytmp, region, par, K[s])
    for i in range(n):
        y_new[i] = ytmp[i]
        f_new[i] = K[N_STAGES, i]
    return _error_norm(y, y_new, K, h, rtol, atol)


@jit
def dense(t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F):
    """Coefficients F of the order-7 continuous extension of the last step (3 extra evaluations)."""
    n = y.shape[0]
    for s in range(N_STAGES + 1, N_STAGES_DENSE):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        rhs(t + C[s] * h, ytmp, region, par, harm, K[s])
    for i in range(n):
        dy = y_new[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * f_old[i] - dy
        F[2, i] = 2.0 * dy - h * (f_new[i] + f_old[i])
        for m in range(ORDER_DENSE - 3):
            acc = 0.0
            for j in range(N_STAGES_DENSE):
                acc += D[m, j] * K[j, i]
            F[3 + m, i] = h * acc


@jit
def dense_component(F, y, theta, i):
    """Component i of the continuous extension at fraction theta of the step."""
    acc = 0.0
    for m in range(ORDER_DENSE - 1, -1, -1):
        acc += F[m, i]
        acc *= theta if m % 2 == 0 else 1.0 - theta
    return y[i] + acc


@jit
def dense_root(F, y, i, target, lo, hi, f_lo, f_hi):
    """Root of dense component i minus target in [lo, hi] (bracketing; Illinois regula falsi)."""
    side = 0
    for _ in range(_MAX_ROOT_ITER):
        if hi - lo <= _ROOT_XTOL:
            break
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < mid < hi):
            mid = 0.5 * (lo + hi)
        f_mid = dense_component(F, y, mid, i) - target
        if f_mid == 0.0:
            return mid
        if (f_mid > 0.0) == (f_hi > 0.0):
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
        else:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
    # Return the end that is still inside the region, so the redone step never overshoots.
    return lo
