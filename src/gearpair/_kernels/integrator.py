"""Adaptive DOP853 integration of paper eq. 2 that restarts exactly at every u = ±1 crossing.

One call integrates ``n_periods`` whole forcing periods starting at forcing time ``t0``,
then an optional partial period of length ``tail``. Steps are clipped so that each one
ends exactly at a period boundary: the stroboscopic (Poincaré) points at ``t0 + kT`` are
step ends, not interpolated. An accepted step (:mod:`.dop853`) is then examined in turn:

1. the extrema of u inside it (zeros of u', scanned on the continuous extension where v or
   u'' changes sign near the region's boundary), so that u is monotone between them and a
   contact shorter than the step cannot hide;
2. the first piece that ends outside the region holds the first exit, located on the order-7
   continuous extension;
3. the step is redone to end there, and the next region is chosen from the sign of u' (of u''
   when grazing) by :func:`region_of`;
4. dense samples that fall in the part of the step taken.

The four stages are written out in the loop of :func:`integrate_periods`, as in 786c526
(before the kernel contract): as functions of their own, the stages 1 and 2 made the
integration 10-17 % slower when first measured, and the four of them 4 % and 13 % (Figs. 10
and 5) in one run against 786c526 on a loaded machine (``python -m benchmarks.bench_simulate
--against 786c526 --integrator dop853``); written out, four runs gave 0.95-1.04x 786c526's
speed, bitwise its results.

Time inside the kernel is ``t0 + e`` with ``e`` in [0, T] measured from the start of the
current period: the forcing is T-periodic, so the argument of the cosines stays small
however long the run, and no accuracy is lost to large t.
"""

import math

import numpy as np

from ._jit import jit, refresh_stale_cache
from .contract import (CHATTERING, CROSSINGS, DENSE, MAX_STEPS, N_COUNTERS, NOT_FINITE, OMEGA, REJECTED,
                       RHS_EVALS, STEP_TOO_SMALL, STEPS, SUCCESS, ZETA)
from .dop853 import dense, dense_component, dense_root, step
from .rhs import rhs_given, stiffness_and_force
from .tableau import ERROR_EXPONENT, MAX_FACTOR, MIN_FACTOR, N_STAGES, N_STAGES_DENSE, ORDER_DENSE, SAFETY

# Crossings closer together than this (in time) count as zero-length segments.
_ZERO_SEGMENT = 1e-13
_MAX_ZERO_SEGMENTS = 8
# Points at which v is scanned for sign changes inside a step where u'' changes sign.
_SCAN = 8
# Right-hand-side evaluations a continuous extension adds to a step.
_DENSE_EVALS = N_STAGES_DENSE - N_STAGES - 1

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
    T = 2.0 * math.pi / par[OMEGA]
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
    ytmp = np.empty(n)
    y = y0.copy()
    f_old = np.empty(n)
    y_new = np.empty(n)
    f_new = np.empty(n)
    y_try = np.empty(n)
    f_try = np.empty(n)
    theta_ext = np.empty(_SCAN)
    u_ext = np.empty(_SCAN)

    # Copies between the state arrays go element by element: a slice assignment compiles
    # numba's shape-mismatch error message (string formatting, seconds of a cold compile).
    # The loop below is written out in one function, as it was before the kernel contract
    # (786c526): no arrays handed to helpers, reference-counted at every call (see the top).
    w, f = stiffness_and_force(t0, par, harm)
    region = region_of(y[0], y[1], f - 2.0 * par[ZETA] * y[1])
    rhs_given(w, f, y, region, par, f_old)
    stats[RHS_EVALS] += 1
    h = h0 if h0 > 0.0 else 0.01 * T
    # Last accepted step in each region (index region + 1): contact needs shorter steps than
    # free flight, so a step carried across a crossing would mostly be rejected.
    h_region = np.full(3, np.inf)
    for i in range(n):
        strobe[0, i] = y[i]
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
            err = step(t0 + e, y, f_old, h_try, region, par, harm, K, ytmp, y_new, f_new, rtol, atol)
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

            # 1. Extrema of u inside the step (zeros of v) cut it into pieces on which u is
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
                dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                stats[RHS_EVALS] += _DENSE_EVALS
                stats[DENSE] += 1
                have_dense = True
                th_prev = 0.0
                v_prev = y[1]
                for q in range(1, _SCAN + 1):
                    th = q / _SCAN
                    v_q = y_new[1] if q == _SCAN else dense_component(F, y, th, 1)
                    if v_prev != 0.0 and v_q != 0.0 and (v_prev > 0.0) != (v_q > 0.0):
                        theta_ext[n_ext] = dense_root(F, y, 1, 0.0, th_prev, th, v_prev, v_q)
                        u_ext[n_ext] = dense_component(F, y, theta_ext[n_ext], 0)
                        n_ext += 1
                    th_prev = th
                    v_prev = v_q
            # 2. The first exit from the region: in the first piece between extrema that ends outside.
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
                        dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                        stats[RHS_EVALS] += _DENSE_EVALS
                        stats[DENSE] += 1
                        have_dense = True
                    theta_x = dense_root(F, y, 0, target, lo, hi, u_lo - target, u_hi - target)
                    n_passed = piece
                    break
                lo = hi
                u_lo = u_hi
            for q in range(n_passed):
                u_min[period] = min(u_min[period], u_ext[q])
                u_max[period] = max(u_max[period], u_ext[q])

            # 3. A step that leaves the region is redone to end on the boundary: the full
            # 8th-order step, not the interpolant, carries the state across. One Newton
            # correction in time then puts u on the boundary to rounding.
            h_done = h_try
            if target != 0.0:
                h_done = theta_x * h_try
                if h_done > _ZERO_SEGMENT * T:
                    step(t0 + e, y, f_old, h_done, region, par, harm, K, ytmp, y_try, f_try, rtol, atol)
                    stats[RHS_EVALS] += N_STAGES
                    zero_segments = 0
                else:
                    h_done = 0.0
                    for i in range(n):
                        y_try[i] = y[i]
                        f_try[i] = f_old[i]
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

            # 4. Dense samples in the part of the step taken.
            while i_eval < t_eval.shape[0] and t_eval[i_eval] <= base + e + h_done:
                if not have_dense:
                    dense(t0 + e, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                    stats[RHS_EVALS] += _DENSE_EVALS
                    stats[DENSE] += 1
                    have_dense = True
                theta = min(max((t_eval[i_eval] - base - e) / h_try, 0.0), 1.0)
                for i in range(n):
                    samples[i_eval, i] = dense_component(F, y, theta, i)
                i_eval += 1

            if target != 0.0:
                e += h_done
                for i in range(n):
                    y[i] = y_try[i]
                w, f = stiffness_and_force(t0 + e, par, harm)
                region = region_of(y[0], y[1], f - 2.0 * par[ZETA] * y[1])
                h = min(h, h_region[region + 1])
                rhs_given(w, f, y, region, par, f_old)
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
                for i in range(n):
                    y[i] = y_new[i]
                    f_old[i] = f_new[i]
            u_min[period] = min(u_min[period], y[0])
            u_max[period] = max(u_max[period], y[0])
            elapsed = base + e
            if not math.isfinite(y[0]) or not math.isfinite(y[1]):
                status = NOT_FINITE
                break
        if status != SUCCESS:
            break
        if period < n_periods:
            for i in range(n):
                strobe[period + 1, i] = y[i]
    if status != SUCCESS:
        strobe = strobe[: period + 1]
        u_min = u_min[: period + 1]
        u_max = u_max[: period + 1]
    else:
        # Samples at the final time itself, which rounding can leave past the last step.
        while i_eval < t_eval.shape[0] and t_eval[i_eval] <= elapsed * (1.0 + 1e-12) + 1e-12:
            for i in range(n):
                samples[i_eval, i] = y[i]
            i_eval += 1
    return (status, y, strobe, u_min, u_max, samples, cross_t[:n_cross].copy(),
            cross_b[:n_cross].copy(), cross_v[:n_cross].copy(), stats, h, elapsed)


refresh_stale_cache(integrate_periods)
