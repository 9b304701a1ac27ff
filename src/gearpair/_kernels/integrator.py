"""Adaptive DOP853 integration of paper eq. 2 that restarts exactly at every u = ±1 crossing.

One call integrates ``n_periods`` whole forcing periods starting at forcing time ``t0``,
then an optional partial period of length ``tail``. Steps are clipped so that each one
ends exactly at a period boundary: the stroboscopic (Poincaré) points at ``t0 + kT`` are
step ends, not interpolated. An accepted step (:mod:`.dop853`) is then examined in turn:

1. the extrema of u inside it (zeros of u', found where :func:`_may_turn` says there may be
   some), so that u is monotone between them and a contact shorter than the step cannot hide;
2. the first piece that ends outside the region holds the first exit, located on the order-7
   continuous extension;
3. :func:`_to_boundary` — the step is redone to end there, and the next region is chosen from
   the sign of u' (of u'' when grazing) by :func:`region_of`;
4. :func:`_sample` — dense samples that fall in the part of the step taken.

Stages 1 and 2 stay in the loop of :func:`integrate_periods`: as functions of their own they
made the integration 10-17 % slower (measured with ``python -m benchmarks.bench_simulate
--against REV``), the others cost nothing measurable.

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
def _enter(t, y, par, harm, dy):
    """The region the state y at time t is in or about to enter (u'' from the free-flight
    equation), with that region's dy/dt written into ``dy``."""
    w, f = stiffness_and_force(t, par, harm)
    region = region_of(y[0], y[1], f - 2.0 * par[ZETA] * y[1])
    rhs_given(w, f, y, region, par, dy)
    return region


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
def _record_crossing(cross_t, cross_b, cross_v, n_cross, t, boundary, v):
    """Append crossing number ``n_cross`` (time, boundary ±1, velocity), growing the arrays as needed."""
    cross_t = _grow(cross_t, n_cross)
    cross_b = _grow(cross_b, n_cross)
    cross_v = _grow(cross_v, n_cross)
    cross_t[n_cross] = t
    cross_b[n_cross] = boundary
    cross_v[n_cross] = v
    return cross_t, cross_b, cross_v


# The helpers below take the integration's scratch arrays one by one: stages K, dense
# coefficients F, ytmp, the step's end (y_new, f_new) and the trial state (y_try, f_try); in a
# tuple they made the integration 40 % slower. The loop calls them only on the steps that need
# them, after the scalar tests (_may_turn, _exit_target) that say so.


@jit
def _may_turn(region, u, v, u_new, v_new, a, a_new, h):
    """Whether u may have an extremum inside the step: v changes sign, or u'' does while the
    region's boundary is within a generous bound on u's excursion (then v may vanish twice)."""
    if (v > 0.0) != (v_new > 0.0):
        return True
    if (a > 0.0) == (a_new > 0.0):
        return False
    reach = h * (abs(v) + abs(v_new)) + h * h * (abs(a) + abs(a_new))
    return _boundary_gap(region, u, u_new) < reach


@jit
def _with_dense(have, t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F, stats):
    """Build the continuous extension of the step just taken unless ``have`` says it exists."""
    if not have:
        dense(t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F)
        stats[RHS_EVALS] += _DENSE_EVALS
        stats[DENSE] += 1
    return True


@jit
def _to_boundary(t, y, f_old, h_done, target, region, par, harm, K, ytmp, y_try, f_try, rtol, atol, T, stats):
    """Redo the step over ``h_done`` to end on the boundary ``target``, into y_try, f_try.

    The full 8th-order step, not the interpolant, carries the state across; one Newton
    correction in time then puts u on the boundary to rounding. Returns the length taken and
    whether the segment was too short to step (a zero-length segment).
    """
    zero = h_done <= _ZERO_SEGMENT * T
    if zero:
        h_done = 0.0
        y_try[:] = y
        f_try[:] = f_old
    else:
        step(t, y, f_old, h_done, region, par, harm, K, ytmp, y_try, f_try, rtol, atol)
        stats[RHS_EVALS] += N_STAGES
    if y_try[1] != 0.0:
        dt = (y_try[0] - target) / y_try[1]
        if abs(dt) < 0.5 * max(h_done, _ZERO_SEGMENT * T):
            h_done -= dt
            for i in range(y.shape[0]):
                y_try[i] -= dt * f_try[i]
    y_try[0] = target
    return h_done, zero


@jit
def _sample(t_eval, i_eval, base, e, h_done, t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F, stats,
            samples, have_dense):
    """Dense samples at the requested elapsed times in the part ``h_done`` taken of the step of
    length h that began at elapsed time ``base + e`` (forcing time t); returns the next index."""
    while i_eval < t_eval.shape[0] and t_eval[i_eval] <= base + e + h_done:
        have_dense = _with_dense(have_dense, t, y, y_new, f_old, f_new, h, region, par, harm, K, ytmp, F, stats)
        theta = min(max((t_eval[i_eval] - base - e) / h, 0.0), 1.0)
        for i in range(y.shape[0]):
            samples[i_eval, i] = dense_component(F, y, theta, i)
        i_eval += 1
    return i_eval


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

    region = _enter(t0, y, par, harm, f_old)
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
    attempted = 0  # steps tried, and accepted: counted in registers, stored in stats at the end
    accepted = 0

    for period in range(n_periods + 1):
        e_end = T if period < n_periods else tail
        if period == n_periods and tail <= 0.0:
            u_min = u_min[:n_periods]
            u_max = u_max[:n_periods]
            break
        base = period * T  # elapsed time at the start of this period
        e = 0.0
        # Extremes of u over this period, kept in registers and stored when the period ends.
        p_min = y[0]
        p_max = y[0]
        while e < e_end:
            if attempted >= max_steps:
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
            t = t0 + e
            err = step(t, y, f_old, h_try, region, par, harm, K, ytmp, y_new, f_new, rtol, atol)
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

            # 1. Extrema of u inside the step (most steps have none): v may vanish where it changes
            # sign, or twice where u'' does; it is scanned on the continuous extension.
            n_ext = 0
            have_dense = False
            if _may_turn(region, y[0], y[1], y_new[0], y_new[1], f_old[1], f_new[1], h_try):
                dense(t, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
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
            theta_x = -1.0
            target = 0.0
            n_passed = n_ext
            # 2. The first exit from the region: in the first piece between extrema that ends outside.
            if n_ext > 0 or _exit_target(region, y_new[0]) != 0.0:
                lo = 0.0
                u_lo = y[0]
                for piece in range(n_ext + 1):
                    hi = theta_ext[piece] if piece < n_ext else 1.0
                    u_hi = u_ext[piece] if piece < n_ext else y_new[0]
                    target = _exit_target(region, u_hi)
                    if target != 0.0:
                        if not have_dense:
                            dense(t, y, y_new, f_old, f_new, h_try, region, par, harm, K, ytmp, F)
                            stats[RHS_EVALS] += _DENSE_EVALS
                            stats[DENSE] += 1
                            have_dense = True
                        theta_x = dense_root(F, y, 0, target, lo, hi, u_lo - target, u_hi - target)
                        n_passed = piece
                        break
                    lo = hi
                    u_lo = u_hi
            for q in range(n_passed):
                p_min = min(p_min, u_ext[q])
                p_max = max(p_max, u_ext[q])

            # 3. A step that leaves the region is redone to end on the boundary.
            h_done = h_try
            if target != 0.0:
                h_done, zero = _to_boundary(t, y, f_old, theta_x * h_try, target, region, par, harm, K, ytmp, y_try,
                                            f_try, rtol, atol, T, stats)
                if zero:
                    zero_segments += 1
                    if zero_segments > _MAX_ZERO_SEGMENTS:
                        status = CHATTERING
                        break
                else:
                    zero_segments = 0
                last = False
            else:
                h_region[region + 1] = h_try

            # 4. Dense samples in the part of the step taken.
            if i_eval < t_eval.shape[0] and t_eval[i_eval] <= base + e + h_done:
                i_eval = _sample(t_eval, i_eval, base, e, h_done, t, y, y_new, f_old, f_new, h_try, region, par, harm,
                                 K, ytmp, F, stats, samples, have_dense)

            if target != 0.0:
                e += h_done
                y[:] = y_try
                region = _enter(t0 + e, y, par, harm, f_old)
                h = min(h, h_region[region + 1])
                stats[RHS_EVALS] += 1
                stats[CROSSINGS] += 1
                cross_t, cross_b, cross_v = _record_crossing(cross_t, cross_b, cross_v, n_cross, base + e, target, y[1])
                n_cross += 1
            else:
                e = e_end if last else e + h_try
                y[:] = y_new
                f_old[:] = f_new
            p_min = min(p_min, y[0])
            p_max = max(p_max, y[0])
            elapsed = base + e
            if not math.isfinite(y[0]) or not math.isfinite(y[1]):
                status = NOT_FINITE
                break
        u_min[period] = p_min
        u_max[period] = p_max
        if status != SUCCESS:
            break
        if period < n_periods:
            strobe[period + 1, :] = y
    stats[STEPS] += accepted
    stats[REJECTED] += attempted - accepted
    stats[RHS_EVALS] += N_STAGES * attempted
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
