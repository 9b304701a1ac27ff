"""Adaptive DOP853 integration of paper eq. 2 that restarts exactly at every u = ±1 crossing.

One call integrates ``n_periods`` whole forcing periods starting at forcing time ``t0``,
then an optional partial period of length ``tail``. Steps are clipped so that each one
ends exactly at a period boundary: the stroboscopic (Poincaré) points at ``t0 + kT`` are
step ends, not interpolated. Inside a step the solution may leave its region; the
continuous extension (order 7) locates the first exit, the step is redone to end there,
and the next region is chosen from the sign of u' (or of u'' when grazing).

Time inside the kernel is ``t0 + e`` with ``e`` in [0, T] measured from the start of the
current period: the forcing is T-periodic, so the argument of the cosines stays small
however long the run, and no accuracy is lost to large t.
"""

import math

import numpy as np

from ._jit import jit, refresh_stale_cache
from .rhs import cos_sin_small, harmonic_sums, rhs, rhs_given, stiffness_and_force, taylor_terms
from .tableau import (
    A,
    B,
    C,
    D,
    E3,
    E5,
    ERROR_EXPONENT,
    MAX_FACTOR,
    MIN_FACTOR,
    N_STAGES,
    N_STAGES_DENSE,
    ORDER_DENSE,
    SAFETY,
)

# Status codes; their messages live in gearpair.results.Status.
SUCCESS = 0
MAX_STEPS = 1
STEP_TOO_SMALL = 2
NOT_FINITE = 3
CHATTERING = 4

# Counters returned in ``stats``.
N_COUNTERS = 5
STEPS, REJECTED, RHS_EVALS, CROSSINGS, DENSE = range(N_COUNTERS)

# A crossing is located to this fraction of a step (about 1e-14 of T for typical steps).
_ROOT_XTOL = 1e-14
_MAX_ROOT_ITER = 60
# Crossings closer together than this (in time) count as zero-length segments.
_ZERO_SEGMENT = 1e-13
_MAX_ZERO_SEGMENTS = 8
# Points at which v is scanned for sign changes inside a step where u'' changes sign.
_SCAN = 8


@jit
def region_of(u, v, acc):
    """Region entered from state (u, v): by position, on a boundary by velocity, if grazing by acceleration."""
    if u > 1.0:
        return 1
    if u < -1.0:
        return -1
    if -1.0 < u < 1.0:
        return 0
    direction = v
    if abs(v) <= 1e-10 * max(1.0, abs(acc)):
        direction = acc
    if u == 1.0:
        return 1 if direction > 0.0 else 0
    return -1 if direction < 0.0 else 0


@jit
def _stage_forcing(t, h, s, c0, s0, par, harm):
    """w and f at stage time t + C[s] h, from cos and sin of Ωt (c0, s0) by angle addition.

    Twelve libm cos/sin pairs were 70 % of a step; the Taylor series of the small angle
    ΩC[s]h (|x| <= 1) costs a fifth of one pair and is exact to rounding.
    """
    x = C[s] * par[1] * h
    if abs(x) <= 1.0:
        cx, sx = cos_sin_small(x)
        return harmonic_sums(c0 * cx - s0 * sx, s0 * cx + c0 * sx, par, harm)
    return stiffness_and_force(t + C[s] * h, par, harm)


@jit
def _step_uv(t, y, f_old, h, region, par, harm, K, y_new, f_new, rtol, atol):
    """_step for the plain state (u, v): stage sums and the error estimate kept in
    registers, 1.5x faster than the generic loops."""
    K[0, 0] = f_old[0]
    K[0, 1] = f_old[1]
    two_zeta = 2.0 * par[0]
    k = 1.0 if region != 0 else 0.0
    u0 = y[0]
    v0 = y[1]
    c0 = math.cos(par[1] * t)
    s0 = math.sin(par[1] * t)
    omega_h = par[1] * h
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
def _step(t, y, f_old, h, region, par, harm, K, ytmp, y_new, f_new, rtol, atol):
    """One DOP853 step from (t, y); fills K[0..12], y_new, f_new and returns the error norm."""
    n = y.shape[0]
    if n == 2:
        return _step_uv(t, y, f_old, h, region, par, harm, K, y_new, f_new, rtol, atol)
    K[0, :] = f_old
    c0 = math.cos(par[1] * t)
    s0 = math.sin(par[1] * t)
    for s in range(1, N_STAGES + 1):
        # Row N_STAGES of A is B and C[N_STAGES] = 1: the last stage is f(t + h, y_new).
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        w, f = _stage_forcing(t, h, s, c0, s0, par, harm)
        rhs_given(w, f, ytmp, region, par, K[s])
    y_new[:] = ytmp
    f_new[:] = K[N_STAGES]
    return _error_norm(y, y_new, K, h, rtol, atol)


@jit
def _dense(t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F):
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
def _dense_component(F, y, theta, i):
    """Component i of the continuous extension at fraction theta of the step."""
    acc = 0.0
    for m in range(ORDER_DENSE - 1, -1, -1):
        acc += F[m, i]
        acc *= theta if m % 2 == 0 else 1.0 - theta
    return y[i] + acc


@jit
def _dense_root(F, y, i, target, lo, hi, f_lo, f_hi):
    """Root of dense component i minus target in [lo, hi] (bracketing; Illinois regula falsi)."""
    side = 0
    for _ in range(_MAX_ROOT_ITER):
        if hi - lo <= _ROOT_XTOL:
            break
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < mid < hi):
            mid = 0.5 * (lo + hi)
        f_mid = _dense_component(F, y, mid, i) - target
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


@jit
def _boundary_gap(region, u_a, u_b):
    """Distance from the u-interval [u_a, u_b] to the boundary (or boundaries) of ``region``."""
    lo = min(u_a, u_b)
    hi = max(u_a, u_b)
    if region == 1:
        return lo - 1.0
    if region == -1:
        return -1.0 - hi
    return min(1.0 - hi, lo + 1.0)


@jit
def _exit_target(region, u):
    """The boundary that u has crossed, leaving ``region``, or 0.0 if u is still inside."""
    if region == 1:
        return 1.0 if u < 1.0 else 0.0
    if region == -1:
        return -1.0 if u > -1.0 else 0.0
    if u > 1.0:
        return 1.0
    if u < -1.0:
        return -1.0
    return 0.0


@jit
def _grow(arr, size):
    if size < arr.shape[0]:
        return arr
    bigger = np.empty(2 * arr.shape[0], dtype=arr.dtype)
    bigger[: arr.shape[0]] = arr
    return bigger


@jit
def integrate_periods(y0, t0, n_periods, tail, par, harm, rtol, atol, max_steps, h0, t_eval):
    """Integrate eq. 2 from state ``y0`` at forcing time ``t0``.

    Parameters
    ----------
    y0 : (2,) or (6,) array
        (u, v), optionally followed by the row-major state transition matrix.
    t0 : float
        Forcing time of the start; w and f are evaluated at ``t0 + elapsed``.
    n_periods : int
        Whole forcing periods T = 2π/Ω to integrate.
    tail : float
        A further partial period in [0, T) after them.
    t_eval : (M,) sorted array
        Elapsed times (from the start) at which to sample the state by dense output.

    Returns
    -------
    status, y_end, strobe (n_periods + 1, n), u_min, u_max (per period, n_periods + 1 with the
    tail), samples (M, n), crossing_t (elapsed), crossing_b (±1), crossing_v, stats, h_last,
    elapsed (the time reached: the whole span on success, less when stopped early)
    """
    n = y0.shape[0]
    T = 2.0 * math.pi / par[1]
    strobe = np.empty((n_periods + 1, n))
    u_min = np.full(n_periods + 1, np.inf)
    u_max = np.full(n_periods + 1, -np.inf)
    samples = np.full((t_eval.shape[0], n), np.nan)
    cross_t = np.empty(64)
    cross_b = np.empty(64)
    cross_v = np.empty(64)
    n_cross = 0
    stats = np.zeros(N_COUNTERS, dtype=np.int64)

    K = np.empty((N_STAGES_DENSE, n))
    F = np.empty((ORDER_DENSE, n))
    y = y0.copy()
    y_new = np.empty(n)
    y_try = np.empty(n)
    f_old = np.empty(n)
    f_new = np.empty(n)
    f_try = np.empty(n)
    ytmp = np.empty(n)
    theta_ext = np.empty(_SCAN)
    u_ext = np.empty(_SCAN)

    w, f = stiffness_and_force(t0, par, harm)
    region = region_of(y[0], y[1], f - 2.0 * par[0] * y[1])
    rhs(t0, y, region, par, harm, f_old)
    stats[RHS_EVALS] += 1
    h = h0 if h0 > 0.0 else 0.01 * T
    # Last accepted step in each region (index region + 1): contact needs shorter steps than
    # free flight, so a step carried across a crossing would mostly be rejected.
    h_region = np.full(3, np.inf)
    strobe[0, :] = y
    i_eval = 0
    elapsed = 0.0
    status = SUCCESS
    zero_segments = 0

    for period in range(n_periods + 1):
        e_end = T if period < n_periods else tail
        if period == n_periods and tail <= 0.0:
            u_min = u_min[:n_periods]
            u_max = u_max[:n_periods]
            break
        base = period * T  # elapsed time at the start of this period
        e = 0.0
        u_min[period] = min(u_min[period], y[0])
        u_max[period] = max(u_max[period], y[0])
        while e < e_end:
            if stats[STEPS] + stats[REJECTED] >= max_steps:
                status = MAX_STEPS
                break
            last = False
            h_try = h
            if e + h_try >= e_end:
                h_try = e_end - e
                last = True
            if h_try < 1e-14 * T and not last:
                status = STEP_TOO_SMALL
                break
            err = _step(t0 + e, y, f_old, h_try, region, par, harm, K, ytmp, y_new, f_new, rtol, atol)
            stats[RHS_EVALS] += N_STAGES
            if not math.isfinite(err):
                err = np.inf
            if err > 1.0:
                stats[REJECTED] += 1
                h = h_try * max(MIN_FACTOR, SAFETY * err**ERROR_EXPONENT)
                continue
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERROR_EXPONENT)
            if not last or factor < 1.0:
                h = h_try * factor
            stats[STEPS] += 1

            # Extrema of u inside the step (zeros of v) cut it into pieces on which u is
            # monotone; the first piece that ends outside the region holds the first exit.
            # v can vanish inside the step when it changes sign, or (twice) when u'' does:
            # then v is scanned on the continuous extension at _SCAN points.
            have_dense = False
            n_ext = 0
            v_turns = (y[1] > 0.0) != (y_new[1] > 0.0)
            # v may also vanish twice inside the step if u'' changes sign; that matters only
            # if u can reach the region's boundary within the step, so the scan is skipped
            # when the boundary is farther than a generous bound on u's excursion.
            a_turns = (f_old[1] > 0.0) != (f_new[1] > 0.0)
            if a_turns and not v_turns:
                reach = h_try * (abs(y[1]) + abs(y_new[1])) + h_try * h_try * (abs(f_old[1]) + abs(f_new[1]))
                a_turns = _boundary_gap(region, y[0], y_new[0]) < reach
            if v_turns or a_turns:
                _dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                stats[RHS_EVALS] += N_STAGES_DENSE - N_STAGES - 1
                stats[DENSE] += 1
                have_dense = True
                th_prev = 0.0
                v_prev = y[1]
                for q in range(1, _SCAN + 1):
                    th = q / _SCAN
                    v_q = y_new[1] if q == _SCAN else _dense_component(F, y, th, 1)
                    if v_prev != 0.0 and v_q != 0.0 and (v_prev > 0.0) != (v_q > 0.0):
                        theta_ext[n_ext] = _dense_root(F, y, 1, 0.0, th_prev, th, v_prev, v_q)
                        u_ext[n_ext] = _dense_component(F, y, theta_ext[n_ext], 0)
                        n_ext += 1
                    th_prev = th
                    v_prev = v_q
            theta_x = -1.0
            target = 0.0
            n_passed = n_ext  # extrema of u before the exit (all of them if there is none)
            lo = 0.0
            u_lo = y[0]
            for piece in range(n_ext + 1):
                hi = theta_ext[piece] if piece < n_ext else 1.0
                u_hi = u_ext[piece] if piece < n_ext else y_new[0]
                target = _exit_target(region, u_hi)
                if target != 0.0:
                    if not have_dense:
                        _dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                        stats[RHS_EVALS] += N_STAGES_DENSE - N_STAGES - 1
                        stats[DENSE] += 1
                        have_dense = True
                    theta_x = _dense_root(F, y, 0, target, lo, hi, u_lo - target, u_hi - target)
                    n_passed = piece
                    break
                lo = hi
                u_lo = u_hi
            for q in range(n_passed):
                u_min[period] = min(u_min[period], u_ext[q])
                u_max[period] = max(u_max[period], u_ext[q])

            h_done = h_try
            if target != 0.0:
                # Redo the step to end on the boundary: the full 8th-order step, not the
                # interpolant, carries the state across. One Newton correction in time then
                # puts u on the boundary to rounding.
                h_done = theta_x * h_try
                if h_done > _ZERO_SEGMENT * T:
                    _step(t0 + e, y, f_old, h_done, region, par, harm, K, ytmp, y_try, f_try, rtol, atol)
                    stats[RHS_EVALS] += N_STAGES
                    zero_segments = 0
                else:
                    h_done = 0.0
                    y_try[:] = y
                    f_try[:] = f_old
                    zero_segments += 1
                    if zero_segments > _MAX_ZERO_SEGMENTS:
                        status = CHATTERING
                        break
                if y_try[1] != 0.0:
                    dt = (y_try[0] - target) / y_try[1]
                    if abs(dt) < 0.5 * max(h_done, _ZERO_SEGMENT * T):
                        h_done -= dt
                        for i in range(n):
                            y_try[i] -= dt * f_try[i]
                y_try[0] = target
                last = False
            else:
                h_region[region + 1] = h_try

            # Dense samples falling inside the part of the step actually taken.
            while i_eval < t_eval.shape[0] and t_eval[i_eval] <= base + e + h_done:
                if not have_dense:
                    _dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                    stats[RHS_EVALS] += N_STAGES_DENSE - N_STAGES - 1
                    stats[DENSE] += 1
                    have_dense = True
                theta = min(max((t_eval[i_eval] - base - e) / h_try, 0.0), 1.0)
                for i in range(n):
                    samples[i_eval, i] = _dense_component(F, y, theta, i)
                i_eval += 1

            if target != 0.0:
                e += h_done
                y[:] = y_try
                w, f = stiffness_and_force(t0 + e, par, harm)
                region = region_of(y[0], y[1], f - 2.0 * par[0] * y[1])
                h = min(h, h_region[region + 1])
                rhs(t0 + e, y, region, par, harm, f_old)
                stats[RHS_EVALS] += 1
                stats[CROSSINGS] += 1
                cross_t = _grow(cross_t, n_cross)
                cross_b = _grow(cross_b, n_cross)
                cross_v = _grow(cross_v, n_cross)
                cross_t[n_cross] = base + e
                cross_b[n_cross] = target
                cross_v[n_cross] = y[1]
                n_cross += 1
            else:
                e = e_end if last else e + h_try
                y[:] = y_new
                f_old[:] = f_new
            u_min[period] = min(u_min[period], y[0])
            u_max[period] = max(u_max[period], y[0])
            elapsed = base + e
            if not math.isfinite(y[0]) or not math.isfinite(y[1]):
                status = NOT_FINITE
                break
        if status != SUCCESS:
            break
        if period < n_periods:
            strobe[period + 1, :] = y
    if status != SUCCESS:
        strobe = strobe[: period + 1]
        u_min = u_min[: period + 1]
        u_max = u_max[: period + 1]
    else:
        # Samples at the final time itself, which rounding can leave past the last step.
        while i_eval < t_eval.shape[0] and t_eval[i_eval] <= elapsed * (1.0 + 1e-12) + 1e-12:
            samples[i_eval, :] = y
            i_eval += 1
    return (status, y, strobe, u_min, u_max, samples, cross_t[:n_cross].copy(),
            cross_b[:n_cross].copy(), cross_v[:n_cross].copy(), stats, h, elapsed)


refresh_stale_cache(integrate_periods)
