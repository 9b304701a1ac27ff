"""Adaptive DOP853 integration of the general piecewise-linear model, switching exactly on every clearance.

    M q'' + C q' + K q + Σ_j d_j k_j(t) g_j(d_j·q − e_j(t)) = F(t)

as the first-order system y = (q, q') of length 2n, in one contact pattern at a time (each
clearance below its gap, inside it or above it: :mod:`.general_contract`). In a pattern the
right-hand side is smooth, so a step never sees a switch. The driver is that of the eq. 2
kernel (:mod:`.integrator`), generalised:

1. the steps of a period are clipped to end exactly at every segment end of
   ``seg_e`` (the stiffness laws' jumps and kinks, and the period end): a rectangular wave's
   jump is met, never stepped across, and the Poincaré points at t0 + kT are step ends;
2. each accepted step is examined for every clearance j: the extrema of
   z_j = d_j·q − e_j(t) inside it (zeros of z_j', scanned on the continuous extension where
   :func:`_may_turn` says there may be some), so that z_j is monotone between them and a
   contact shorter than a step cannot hide; the first piece that ends outside the clearance's
   current side holds its first exit, located on the order-7 continuous extension;
3. the earliest exit over all clearances wins: the step is redone (the full 8th-order step)
   to end there, one Newton correction in time and a projection along d_j put z_j on the
   bound to rounding, and the side entered is chosen from the sign of z_j' (of z_j'' when
   grazing).

For one degree of freedom with a Fourier stiffness (eq. 2 written as a system) every
floating-point operation of the step, the step-size control, the scans and the switching is
that of :mod:`.integrator` (except, with the variational equations, the stage angles of a step
longer than 1/Ω), so the two agree to the bit (tests/test_general_model.py).

Variational equations (state of length 2n + 4n²): dΦ/dt = J Φ with the Jacobian J of the
current pattern. No saltation matrix is needed at a switching: the vector field is
continuous across each switching surface z_j = bound (g_j(z) = z − bound vanishes there from
either side), and for a field continuous in the state the saltation matrix
I + (f⁺ − f⁻) ∇zᵀ / (∇z · f⁻ + ∂z/∂t) is the identity (a transmission error makes the
surface move in time, ∂z/∂t = −e', which changes the denominator only). A stiffness JUMP at a breakpoint while the
clearance is in contact makes the field discontinuous in time, not in state: the breakpoint
is a fixed time, not a state-dependent surface, so the flow map's derivative still composes
by plain products (Φ is continuous there); the integrator only restarts at it.
"""

import math

import numpy as np

from ._jit import jit, jit_inline, jit_leaf, refresh_stale_cache
from .contract import (CHATTERING, CROSSINGS, DENSE, MAX_STEPS, N_COUNTERS, NOT_FINITE, REJECTED, RHS_EVALS,
                       STEP_TOO_SMALL, STEPS, SUCCESS)
from .dop853 import _error_norm, dense_component
from .general_contract import GAP_HI, GAP_LO, K_CONST, K_SLOPE, MEAN
from .integrator import _grow
from .rhs import cos_sin_small, taylor_terms
from .tableau import (A, C, D, ERROR_EXPONENT, MAX_FACTOR, MIN_FACTOR, N_STAGES, N_STAGES_DENSE,
                      ORDER_DENSE, SAFETY)

_ZERO_SEGMENT = 1e-13
_MAX_ZERO_SEGMENTS = 8
_SCAN = 8
_DENSE_EVALS = N_STAGES_DENSE - N_STAGES - 1
_ROOT_XTOL = 1e-14
_MAX_ROOT_ITER = 60


@jit_inline
def _fill_four(c1, s1, four, fv):
    """Every Fourier row of ``four`` at the instant where cos Ωt = c1, sin Ωt = s1, into fv (the
    driver leaves out the transmission errors' rows when all are zero: fv keeps zeros there)."""
    n_h = (four.shape[1] - 1) // 2
    for r in range(four.shape[0]):
        acc = four[r, MEAN]
        cn = c1
        sn = s1
        for k in range(n_h):
            acc += four[r, 1 + k] * cn + four[r, 1 + n_h + k] * sn
            cn, sn = cn * c1 - sn * s1, sn * c1 + cn * s1
        fv[r] = acc


@jit
def _row_derivs(four, r, t, omega):
    """Value, first and second time derivative of Fourier row r at time t."""
    n_h = (four.shape[1] - 1) // 2
    val = four[r, MEAN]
    d1 = 0.0
    d2 = 0.0
    for k in range(n_h):
        w = (k + 1) * omega
        c = math.cos(w * t)
        s = math.sin(w * t)
        a = four[r, 1 + k]
        b = four[r, 1 + n_h + k]
        val += a * c + b * s
        d1 += w * (b * c - a * s)
        d2 -= w * w * (a * c + b * s)
    return val, d1, d2


@jit_inline
def _rhs(e, fv, y, side, sg, minv_c, minv_k, dirs, minv_d, gaps, seg_k, kt, out):
    """dy/dt in contact pattern ``side`` at elapsed time e (segment sg), the Fourier rows in fv."""
    m = dirs.shape[0]
    n = dirs.shape[1]
    for i in range(n):
        out[i] = y[n + i]
        acc = fv[i]
        for c in range(n):
            acc -= minv_c[i, c] * y[n + c]
        for c in range(n):
            acc -= minv_k[i, c] * y[c]
        out[n + i] = acc
    for j in range(m):
        if side[j] == 0:
            continue
        k = fv[n + j] + seg_k[sg, j, K_CONST] + seg_k[sg, j, K_SLOPE] * e
        z = 0.0
        for c in range(n):
            z += dirs[j, c] * y[c]
        z -= fv[n + m + j]
        g = z - (gaps[j, GAP_HI] if side[j] > 0 else gaps[j, GAP_LO])
        kg = k * g
        for i in range(n):
            out[n + i] -= minv_d[j, i] * kg
    nn = 2 * n
    if y.shape[0] > nn:
        # Φ' = J Φ, J = [[0, I], [-(M⁻¹K + Σ_contact k_j M⁻¹d_j d_jᵀ), -M⁻¹C]]; Φ row-major after (q, q').
        for a in range(n):
            for b in range(n):
                kt[a, b] = minv_k[a, b]
        for j in range(m):
            if side[j] == 0:
                continue
            k = fv[n + j] + seg_k[sg, j, K_CONST] + seg_k[sg, j, K_SLOPE] * e
            for a in range(n):
                for b in range(n):
                    kt[a, b] += k * minv_d[j, a] * dirs[j, b]
        for a in range(n):
            for col in range(nn):
                out[nn + a * nn + col] = y[nn + (n + a) * nn + col]
        for a in range(n):
            for col in range(nn):
                acc = 0.0
                for c in range(n):
                    acc -= kt[a, c] * y[nn + c * nn + col]
                for c in range(n):
                    acc -= minv_c[a, c] * y[nn + (n + c) * nn + col]
                out[nn + (n + a) * nn + col] = acc


@jit_inline
def _rhs_at(t, e, y, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt, out):
    _fill_four(math.cos(omega * t), math.sin(omega * t), four, fv)
    _rhs(e, fv, y, side, sg, minv_c, minv_k, dirs, minv_d, gaps, seg_k, kt, out)


@jit_leaf
def _step(t, e, y, f_old, h, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt, K, ytmp,
          y_new, f_new, rtol, atol):
    """One DOP853 step from (t, y) in pattern ``side``; fills K[0..12], y_new, f_new; returns the error norm."""
    ny = y.shape[0]
    for i in range(ny):  # loops, not slices: this function runs without numba's reference counting
        K[0, i] = f_old[i]
    c0 = math.cos(omega * t)
    s0 = math.sin(omega * t)
    omega_h = omega * h
    small = abs(omega_h) <= 1.0
    terms = taylor_terms(abs(omega_h)) if ny == 2 else 10
    for s in range(1, N_STAGES + 1):
        for i in range(ny):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        if C[s] != C[s - 1] or s == 1:  # stages 11 and 12 share t + h
            if small:
                x = C[s] * omega_h if ny == 2 else C[s] * omega * h
                cx, sx = cos_sin_small(x, terms)
                _fill_four(c0 * cx - s0 * sx, s0 * cx + c0 * sx, four, fv)
            else:
                tt = t + C[s] * h
                _fill_four(math.cos(omega * tt), math.sin(omega * tt), four, fv)
        _rhs(e + C[s] * h, fv, ytmp, side, sg, minv_c, minv_k, dirs, minv_d, gaps, seg_k, kt, K[s])
    for i in range(ny):
        y_new[i] = ytmp[i]
        f_new[i] = K[N_STAGES, i]
    return _error_norm(y, y_new, K, h, rtol, atol)


@jit_leaf
def _dense(t, e, y, y_new, f_old, f_new, h, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt,
           K, ytmp, F):
    """Coefficients F of the order-7 continuous extension of the last step (3 extra evaluations)."""
    ny = y.shape[0]
    for s in range(N_STAGES + 1, N_STAGES_DENSE):
        for i in range(ny):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        _rhs_at(t + C[s] * h, e + C[s] * h, ytmp, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k,
                fv, kt, K[s])
    for i in range(ny):
        dy = y_new[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * f_old[i] - dy
        F[2, i] = 2.0 * dy - h * (f_new[i] + f_old[i])
        for mm in range(ORDER_DENSE - 3):
            acc = 0.0
            for j in range(N_STAGES_DENSE):
                acc += D[mm, j] * K[j, i]
            F[3 + mm, i] = h * acc


@jit_leaf
def _z_dense(F, y, theta, j, deriv, t, h, omega, dirs, four, has_err):
    """z_j (deriv 0) or z_j' (deriv 1) at fraction theta of the step, on the continuous extension."""
    n = dirs.shape[1]
    m = dirs.shape[0]
    acc = 0.0
    off = n if deriv == 1 else 0
    for c in range(n):
        acc += dirs[j, c] * dense_component(F, y, theta, off + c)
    if has_err[j]:
        val, d1, _ = _row_derivs(four, n + m + j, t + theta * h, omega)
        acc -= d1 if deriv == 1 else val
    return acc


@jit_leaf
def _z_root(F, y, j, deriv, target, lo, hi, f_lo, f_hi, t, h, omega, dirs, four, has_err):
    """Root of z_j (or z_j') minus target in [lo, hi] (bracketing; Illinois regula falsi), as in .dop853."""
    side = 0
    for _ in range(_MAX_ROOT_ITER):
        if hi - lo <= _ROOT_XTOL:
            break
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < mid < hi):
            mid = 0.5 * (lo + hi)
        f_mid = _z_dense(F, y, mid, j, deriv, t, h, omega, dirs, four, has_err) - target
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
    return lo


@jit_inline
def _z_state(y, j, t, omega, dirs, four, has_err, acc_row):
    """z_j, z_j', z_j'' of state y at time t (accelerations from ``acc_row``: dy/dt)."""
    n = dirs.shape[1]
    m = dirs.shape[0]
    z = 0.0
    zd = 0.0
    zdd = 0.0
    for c in range(n):
        z += dirs[j, c] * y[c]
        zd += dirs[j, c] * y[n + c]
        zdd += dirs[j, c] * acc_row[n + c]
    if has_err[j]:
        val, d1, d2 = _row_derivs(four, n + m + j, t, omega)
        z -= val
        zd -= d1
        zdd -= d2
    return z, zd, zdd


@jit_inline
def _boundary_gap(side, za, zb, lo, hi):
    """Distance from the z-interval [za, zb] to the bound(s) of ``side``."""
    a = min(za, zb)
    b = max(za, zb)
    if side == 1:
        return a - hi
    if side == -1:
        return lo - b
    return min(hi - b, a - lo)


@jit_inline
def _exits(side, z, lo, hi):
    """(whether z lies outside ``side``, the bound it crossed)."""
    if side == 1:
        return z < hi, hi
    if side == -1:
        return z > lo, lo
    if z > hi:
        return True, hi
    if z < lo:
        return True, lo
    return False, 0.0


@jit_inline
def _may_turn(side, za, zda, zb, zdb, zdda, zddb, h, lo, hi):
    if (zda > 0.0) != (zdb > 0.0):
        return True
    if (zdda > 0.0) == (zddb > 0.0):
        return False
    reach = h * (abs(zda) + abs(zdb)) + h * h * (abs(zdda) + abs(zddb))
    return _boundary_gap(side, za, zb, lo, hi) < reach


@jit_inline
def _side_of(z, zd, zdd, lo, hi):
    """Side entered from z (by position; on a bound by z', if grazing by z'')."""
    if z > hi:
        return 1
    if z < lo:
        return -1
    if lo < z < hi:
        return 0
    direction = zd
    if abs(zd) <= 1e-10 * max(1.0, abs(zdd)):
        direction = zdd
    if z == hi:
        return 1 if direction > 0.0 else 0
    return -1 if direction < 0.0 else 0


@jit_inline
def _pattern(side):
    code = 0
    p = 1
    for j in range(side.shape[0]):
        code += (side[j] + 1) * p
        p *= 3
    return code


@jit
def _enter(t, e, y, side, sg, jx, target, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt, has_err,
           dy):
    """Set ``side`` (all clearances at the start, jx = -1; else clearance jx just reached ``target``)
    and write the pattern's dy/dt into ``dy``. At a bound the acceleration is the same on either
    side (g vanishes there), so one evaluation with the provisional pattern gives z''."""
    m = dirs.shape[0]
    n = dirs.shape[1]
    _fill_four(math.cos(omega * t), math.sin(omega * t), four, fv)
    tied = False
    for j in range(m):
        if jx >= 0 and j != jx:
            continue
        z = 0.0
        for c in range(n):
            z += dirs[j, c] * y[c]
        if has_err[j]:
            z -= fv[n + m + j]
        if j == jx:
            z = target
        lo = gaps[j, GAP_LO]
        hi = gaps[j, GAP_HI]
        if z > hi:
            side[j] = 1
        elif z < lo:
            side[j] = -1
        else:
            side[j] = 0
            if not (lo < z < hi):
                tied = True
    _rhs(e, fv, y, side, sg, minv_c, minv_k, dirs, minv_d, gaps, seg_k, kt, dy)
    if tied:
        for j in range(m):
            if jx >= 0 and j != jx:
                continue
            z, zd, zdd = _z_state(y, j, t, omega, dirs, four, has_err, dy)
            if j == jx:
                z = target
            lo = gaps[j, GAP_LO]
            hi = gaps[j, GAP_HI]
            if z == lo or z == hi:
                side[j] = _side_of(z, zd, zdd, lo, hi)
        _rhs(e, fv, y, side, sg, minv_c, minv_k, dirs, minv_d, gaps, seg_k, kt, dy)


@jit
def integrate_general(y0, t0, n_periods, tail, omega, minv_c, minv_k, dirs, minv_d, gaps, four_all, seg_e, seg_k, out_j,
                      rtol, atol, max_steps, h0, t_eval):
    """Integrate the general model from state ``y0`` at forcing time ``t0`` (arrays: .general_contract).

    Parameters
    ----------
    y0 : (2n,) or (2n + 4n²,) array
        (q, q'), optionally followed by the row-major state transition matrix.
    t0 : float
        Forcing time of the start; the segments ``seg_e`` are those of periods starting there.
    n_periods, tail : int, float
        Whole periods T = 2π/Ω, then a partial period tail in [0, T).
    out_j : int
        The clearance whose z = d·q − e gives the per-period extremes.
    t_eval : (M,) sorted array
        Elapsed times at which to sample the state by dense output.

    Returns
    -------
    status, y_end, strobe (n_periods + 1, ny), z_min, z_max (per period of the output clearance),
    samples (M, ny), crossing_t (elapsed), crossing_j (clearance), crossing_side (side entered),
    crossing_v (z' there), dwell (m, 3), stats, h_last, elapsed
    """
    ny = y0.shape[0]
    m = dirs.shape[0]
    n = dirs.shape[1]
    T = 2.0 * math.pi / omega
    n_seg = seg_e.shape[0] - 1
    strobe = np.empty((n_periods + 1, ny))
    z_min = np.full(n_periods + 1, np.inf)
    z_max = np.full(n_periods + 1, -np.inf)
    samples = np.full((t_eval.shape[0], ny), np.nan)
    cross_t = np.empty(64)
    cross_j = np.empty(64, dtype=np.int64)
    cross_s = np.empty(64, dtype=np.int64)
    cross_v = np.empty(64)
    n_cross = 0
    dwell = np.zeros((m, 3))
    stats = np.zeros(N_COUNTERS, dtype=np.int64)
    K = np.empty((N_STAGES_DENSE, ny))
    F = np.empty((ORDER_DENSE, ny))
    ytmp = np.empty(ny)
    y = y0.copy()
    f_old = np.empty(ny)
    y_new = np.empty(ny)
    f_new = np.empty(ny)
    y_try = np.empty(ny)
    f_try = np.empty(ny)
    fv = np.zeros(four_all.shape[0])
    kt = np.empty((n, n))
    side = np.zeros(m, dtype=np.int64)
    has_err = np.zeros(m, dtype=np.bool_)
    d_norm2 = np.zeros(m)
    any_err = False
    for j in range(m):
        for c in range(four_all.shape[1]):
            if four_all[n + m + j, c] != 0.0:
                has_err[j] = True
                any_err = True
        for c in range(n):
            d_norm2[j] += dirs[j, c] * dirs[j, c]
    # Without transmission errors their rows are not evaluated (fv keeps its zeros there) nor read.
    four = four_all if any_err else four_all[: n + m].copy()
    theta_ext = np.empty((m, _SCAN))
    z_ext = np.empty((m, _SCAN))
    n_ext = np.zeros(m, dtype=np.int64)
    n_patterns = 1
    for j in range(m):
        n_patterns *= 3
    h_pattern = np.full(n_patterns, np.inf)

    sg = 0
    _enter(t0, 0.0, y, side, sg, -1, 0.0, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt, has_err,
           f_old)
    stats[RHS_EVALS] += 1
    h = h0 if h0 > 0.0 else 0.01 * T
    strobe[0, :] = y
    i_eval = 0
    elapsed = 0.0
    status = SUCCESS
    zero_segments = 0
    attempted = 0
    accepted = 0
    period = 0

    for period in range(n_periods + 1):
        e_end = T if period < n_periods else tail
        if period == n_periods and tail <= 0.0:
            z_min = z_min[:n_periods]
            z_max = z_max[:n_periods]
            break
        base = period * T
        e = 0.0
        if sg != 0:
            # A new period: the first segment's laws, which may differ from the last one's (a jump at t0).
            sg = 0
            _rhs_at(t0, 0.0, y, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt, f_old)
            stats[RHS_EVALS] += 1
        z0, _, _ = _z_state(y, out_j, t0, omega, dirs, four, has_err, f_old)
        p_min = z0
        p_max = z0
        while e < e_end:
            if attempted >= max_steps:
                status = MAX_STEPS
                break
            seg_end = T if sg == n_seg - 1 else seg_e[sg + 1]
            stop = min(seg_end, e_end)
            last = False
            h_try = h
            if e + h_try >= stop:
                h_try = stop - e
                last = True
            if h_try < 1e-14 * T and not last:
                status = STEP_TOO_SMALL
                break
            t = t0 + e
            err = _step(t, e, y, f_old, h_try, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv,
                        kt, K, ytmp, y_new, f_new, rtol, atol)
            attempted += 1
            if not math.isfinite(err):
                err = np.inf
            if err > 1.0:
                h = h_try * max(MIN_FACTOR, SAFETY * err**ERROR_EXPONENT)
                continue
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERROR_EXPONENT)
            if not last or factor < 1.0:
                h = h_try * factor
            accepted += 1

            # 1. Extrema of each z_j inside the step, where they may be.
            have_dense = False
            theta_x = 2.0
            jx = -1
            target = 0.0
            n_passed_out = 0
            for j in range(m):
                n_ext[j] = 0
                lo = gaps[j, GAP_LO]
                hi = gaps[j, GAP_HI]
                bounded = lo > -np.inf or hi < np.inf
                if not bounded and j != out_j:
                    continue
                za, zda, zdda = _z_state(y, j, t, omega, dirs, four, has_err, f_old)
                zb, zdb, zddb = _z_state(y_new, j, t + h_try, omega, dirs, four, has_err, f_new)
                if _may_turn(side[j], za, zda, zb, zdb, zdda, zddb, h_try, lo, hi):
                    if not have_dense:
                        _dense(t, e, y, y_new, f_old, f_new, h_try, side, sg, omega, minv_c, minv_k, dirs, minv_d,
                               gaps, four, seg_k, fv, kt, K, ytmp, F)
                        stats[RHS_EVALS] += _DENSE_EVALS
                        stats[DENSE] += 1
                        have_dense = True
                    th_prev = 0.0
                    v_prev = zda
                    for q in range(1, _SCAN + 1):
                        th = q / _SCAN
                        v_q = zdb if q == _SCAN else _z_dense(F, y, th, j, 1, t, h_try, omega, dirs, four, has_err)
                        if v_prev != 0.0 and v_q != 0.0 and (v_prev > 0.0) != (v_q > 0.0):
                            k_e = n_ext[j]
                            theta_ext[j, k_e] = _z_root(F, y, j, 1, 0.0, th_prev, th, v_prev, v_q, t, h_try, omega,
                                                        dirs, four, has_err)
                            z_ext[j, k_e] = _z_dense(F, y, theta_ext[j, k_e], j, 0, t, h_try, omega, dirs, four,
                                                     has_err)
                            n_ext[j] = k_e + 1
                        th_prev = th
                        v_prev = v_q
                # 2. The first exit of clearance j: in the first piece between extrema that ends outside.
                if not bounded:
                    if j == out_j:
                        n_passed_out = n_ext[j]
                    continue
                crossed, _ = _exits(side[j], zb, lo, hi)
                n_passed = n_ext[j]
                if n_ext[j] > 0 or crossed:
                    th_lo = 0.0
                    z_lo = za
                    for piece in range(n_ext[j] + 1):
                        th_hi = theta_ext[j, piece] if piece < n_ext[j] else 1.0
                        z_hi = z_ext[j, piece] if piece < n_ext[j] else zb
                        crossed, bound = _exits(side[j], z_hi, lo, hi)
                        if crossed:
                            if th_lo < theta_x:
                                if not have_dense:
                                    _dense(t, e, y, y_new, f_old, f_new, h_try, side, sg, omega, minv_c, minv_k,
                                           dirs, minv_d, gaps, four, seg_k, fv, kt, K, ytmp, F)
                                    stats[RHS_EVALS] += _DENSE_EVALS
                                    stats[DENSE] += 1
                                    have_dense = True
                                th_j = _z_root(F, y, j, 0, bound, th_lo, th_hi, z_lo - bound, z_hi - bound, t, h_try,
                                               omega, dirs, four, has_err)
                                if th_j < theta_x:
                                    theta_x = th_j
                                    jx = j
                                    target = bound
                            n_passed = piece
                            break
                        th_lo = th_hi
                        z_lo = z_hi
                if j == out_j:
                    n_passed_out = n_passed

            # 3. A step that leaves its pattern is redone to end on the first bound reached.
            h_done = h_try
            if jx >= 0:
                h_done = theta_x * h_try
                zero = h_done <= _ZERO_SEGMENT * T
                if zero:
                    h_done = 0.0
                    y_try[:] = y
                    f_try[:] = f_old
                else:
                    _step(t, e, y, f_old, h_done, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k,
                          fv, kt, K, ytmp, y_try, f_try, rtol, atol)
                    stats[RHS_EVALS] += N_STAGES
                z_end, zd_end, _ = _z_state(y_try, jx, t + h_done, omega, dirs, four, has_err, f_try)
                if zd_end != 0.0:
                    dt = (z_end - target) / zd_end
                    if abs(dt) < 0.5 * max(h_done, _ZERO_SEGMENT * T):
                        h_done -= dt
                        for i in range(ny):
                            y_try[i] -= dt * f_try[i]
                        z_end, _, _ = _z_state(y_try, jx, t + h_done, omega, dirs, four, has_err, f_try)
                # Onto the bound to rounding: along d_jx, which changes z_jx only.
                shift = (target - z_end) / d_norm2[jx]
                for c in range(n):
                    y_try[c] += shift * dirs[jx, c]
                if zero:
                    zero_segments += 1
                    if zero_segments > _MAX_ZERO_SEGMENTS:
                        status = CHATTERING
                        break
                else:
                    zero_segments = 0
                last = False
            else:
                h_pattern[_pattern(side)] = h_try

            for q in range(n_passed_out):
                if jx < 0 or theta_ext[out_j, q] <= theta_x:
                    p_min = min(p_min, z_ext[out_j, q])
                    p_max = max(p_max, z_ext[out_j, q])
            for j in range(m):
                dwell[j, side[j] + 1] += h_done

            # 4. Dense samples in the part of the step taken.
            while i_eval < t_eval.shape[0] and t_eval[i_eval] <= base + e + h_done:
                if not have_dense:
                    _dense(t, e, y, y_new, f_old, f_new, h_try, side, sg, omega, minv_c, minv_k, dirs, minv_d,
                           gaps, four, seg_k, fv, kt, K, ytmp, F)
                    stats[RHS_EVALS] += _DENSE_EVALS
                    stats[DENSE] += 1
                    have_dense = True
                theta = min(max((t_eval[i_eval] - base - e) / h_try, 0.0), 1.0)
                for i in range(ny):
                    samples[i_eval, i] = dense_component(F, y, theta, i)
                i_eval += 1

            if jx >= 0:
                e += h_done
                y[:] = y_try
                _enter(t0 + e, e, y, side, sg, jx, target, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k,
                       fv, kt, has_err, f_old)
                h = min(h, h_pattern[_pattern(side)])
                stats[RHS_EVALS] += 1
                stats[CROSSINGS] += 1
                cross_t = _grow(cross_t, n_cross)
                cross_j = _grow(cross_j, n_cross)
                cross_s = _grow(cross_s, n_cross)
                cross_v = _grow(cross_v, n_cross)
                _, zd_x, _ = _z_state(y, jx, t0 + e, omega, dirs, four, has_err, f_old)
                cross_t[n_cross] = base + e
                cross_j[n_cross] = jx
                cross_s[n_cross] = side[jx]
                cross_v[n_cross] = zd_x
                n_cross += 1
            else:
                e = stop if last else e + h_try
                y[:] = y_new
                f_old[:] = f_new
                if last and stop == seg_end and sg < n_seg - 1:
                    # A breakpoint: a stiffness law may jump here, so the last stage is not the next first.
                    sg += 1
                    _rhs_at(t0 + e, e, y, side, sg, omega, minv_c, minv_k, dirs, minv_d, gaps, four, seg_k, fv, kt,
                            f_old)
                    stats[RHS_EVALS] += 1
            zc, _, _ = _z_state(y, out_j, t0 + e, omega, dirs, four, has_err, f_old)
            p_min = min(p_min, zc)
            p_max = max(p_max, zc)
            elapsed = base + e
            finite = True
            for i in range(2 * n):
                if not math.isfinite(y[i]):
                    finite = False
            if not finite:
                status = NOT_FINITE
                break
        z_min[period] = p_min
        z_max[period] = p_max
        if status != SUCCESS:
            break
        if period < n_periods:
            strobe[period + 1, :] = y
    stats[STEPS] += accepted
    stats[REJECTED] += attempted - accepted
    stats[RHS_EVALS] += N_STAGES * attempted
    if status != SUCCESS:
        strobe = strobe[: period + 1]
        z_min = z_min[: period + 1]
        z_max = z_max[: period + 1]
    else:
        while i_eval < t_eval.shape[0] and t_eval[i_eval] <= elapsed * (1.0 + 1e-12) + 1e-12:
            samples[i_eval, :] = y
            i_eval += 1
    return (status, y, strobe, z_min, z_max, samples, cross_t[:n_cross].copy(), cross_j[:n_cross].copy(),
            cross_s[:n_cross].copy(), cross_v[:n_cross].copy(), dwell, stats, h, elapsed)


refresh_stale_cache(integrate_general)
