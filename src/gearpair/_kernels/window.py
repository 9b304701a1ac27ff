"""Windows of the stroboscopic map: many periods of the integrator in one compiled call.

A window is ``transient`` discarded forcing periods from a state on the section Ωt ≡ phase,
then ``periods`` sampled ones (:class:`gearpair.options.WindowOptions`); optionally the
variational equations ride along the sampled part, re-orthonormalized at every section, for
the Lyapunov exponents. :func:`batch_kernel` runs the independent windows of a grid, each
writing its own rows, so threads given disjoint ranges never share a write.

Either integrator of the contract runs a window: ``PROPAGATOR`` builds its tables once per
window (:func:`.propagator.prepare`; a batch reuses them while the parameters repeat, as in
basins of attraction) and falls back to ``DOP853`` for a model out of its reach.
"""

import math

import numpy as np

from ._jit import jit, refresh_stale_cache
from .contract import DOP853, OMEGA, PROPAGATOR, REJECTED, STEPS, SUCCESS, VARIATIONAL_DIM
from .integrator import integrate_periods
from .propagator import N_ROWS, ROW, prepare, propagate_tables

# A constant passed to another kernel is wrapped in np.int64(...): numba types a bare literal
# argument as its own type (Literal[int](1)) and compiles the whole callee once more for it
# (the numba cache held two copies of the propagator, the DOP853 kernel and window_kernel).


@jit
def tables_window(y0, transient, periods, par, harm, t0, tab, degree, max_steps, variational, points_out, logs_out):
    """:func:`window_kernel` by the propagator, with its tables for the start time t0 given.

    The transient looks for no extremes; with ``variational`` Φ starts as the identity after
    it and the propagator re-orthonormalizes it at every section itself.
    """
    no_samples = np.empty(0)
    y = np.empty(2)
    y[0] = y0[0]
    y[1] = y0[1]
    u_min = np.inf
    u_max = -np.inf
    no_logs = np.empty((0, 2))
    if not variational:
        status, y_end, strobe, pmin, pmax, _, _, _, _, st, _, _ = propagate_tables(
            y, t0, transient + periods, 0.0, par, harm, tab, degree, max_steps, no_samples, transient, no_logs)
        steps = st[STEPS]
        if status != SUCCESS:
            return status, y_end, u_min, u_max, steps
        for k in range(periods):
            points_out[k, 0] = strobe[transient + 1 + k, 0]
            points_out[k, 1] = strobe[transient + 1 + k, 1]
            u_min = min(u_min, pmin[transient + k])
            u_max = max(u_max, pmax[transient + k])
        return status, y_end, u_min, u_max, steps
    steps = 0
    if transient > 0:
        status, y, _, _, _, _, _, _, _, st, _, _ = propagate_tables(
            y, t0, transient, 0.0, par, harm, tab, degree, max_steps, no_samples, transient, no_logs)
        steps += st[STEPS]
        if status != SUCCESS:
            return status, y, u_min, u_max, steps
    z = np.zeros(VARIATIONAL_DIM)
    z[0] = y[0]
    z[1] = y[1]
    z[2] = 1.0
    z[5] = 1.0
    status, z_end, strobe, pmin, pmax, _, _, _, _, st, _, _ = propagate_tables(
        z, t0, periods, 0.0, par, harm, tab, degree, max_steps - steps, no_samples, np.int64(0), logs_out)
    steps += st[STEPS]
    y[0] = z_end[0]
    y[1] = z_end[1]
    if status != SUCCESS:
        return status, y, u_min, u_max, steps
    for k in range(periods):
        points_out[k, 0] = strobe[k + 1, 0]
        points_out[k, 1] = strobe[k + 1, 1]
        u_min = min(u_min, pmin[k])
        u_max = max(u_max, pmax[k])
    return SUCCESS, y, u_min, u_max, steps


@jit
def window_kernel(y0, transient, periods, par, harm, phase, rtol, atol, max_steps, variational, integrator,
                  points_out, logs_out):
    """Iterate the stroboscopic map from ``y0`` (on the section Ωt = ``phase``).

    ``transient`` iterates are discarded, then ``periods`` are sampled into ``points_out``
    (shape (periods, 2)). With ``variational`` the sampled iterates carry the state
    transition matrix, re-orthonormalized (Gram–Schmidt) at every section, and
    ``logs_out[k]`` receives log R11, log R22 of period k (shape (periods, 2)).
    Without it the whole window is one kernel call, exactly as
    :func:`gearpair.simulate` makes it.

    ``integrator`` is a code of the contract; the propagator ignores rtol and atol (it is
    accurate to rounding) unless the model is out of its reach.

    Returns
    -------
    status, y_end (2,), u_min, u_max over the sampled window, steps attempted (the
    propagator's: panels)
    """
    t0 = phase / par[OMEGA]
    if integrator == PROPAGATOR:
        tab, degree, ok = prepare(par, harm, t0)
        if ok:
            return tables_window(y0, transient, periods, par, harm, t0, tab, degree, max_steps, variational,
                                 points_out, logs_out)
    no_samples = np.empty(0)
    y = np.empty(2)
    y[0] = y0[0]
    y[1] = y0[1]
    u_min = np.inf
    u_max = -np.inf
    if not variational:
        status, y_end, strobe, pmin, pmax, _, _, _, _, st, _, _ = integrate_periods(
            y, t0, transient + periods, 0.0, par, harm, rtol, atol, max_steps, 0.0, no_samples)
        steps = st[STEPS] + st[REJECTED]
        if status != SUCCESS:
            return status, y_end, u_min, u_max, steps
        for k in range(periods):
            points_out[k, 0] = strobe[transient + 1 + k, 0]
            points_out[k, 1] = strobe[transient + 1 + k, 1]
            u_min = min(u_min, pmin[transient + k])
            u_max = max(u_max, pmax[transient + k])
        return status, y_end, u_min, u_max, steps
    steps = 0
    h = 0.0
    if transient > 0:
        status, y, _, _, _, _, _, _, _, st, h, _ = integrate_periods(
            y, t0, transient, 0.0, par, harm, rtol, atol, max_steps, 0.0, no_samples)
        steps += st[STEPS] + st[REJECTED]
        if status != SUCCESS:
            return status, y, u_min, u_max, steps
    z = np.zeros(VARIATIONAL_DIM)
    z[0] = y[0]
    z[1] = y[1]
    z[2] = 1.0
    z[5] = 1.0
    for k in range(periods):
        status, z_end, _, pmin, pmax, _, _, _, _, st, h, _ = integrate_periods(
            z, t0, np.int64(1), 0.0, par, harm, rtol, atol, max_steps - steps, h, no_samples)
        steps += st[STEPS] + st[REJECTED]
        if status != SUCCESS:
            y[0] = z_end[0]
            y[1] = z_end[1]
            return status, y, u_min, u_max, steps
        u_min = min(u_min, pmin[0])
        u_max = max(u_max, pmax[0])
        points_out[k, 0] = z_end[0]
        points_out[k, 1] = z_end[1]
        # Columns of Φ (row-major in z[2:6]): c0 = (Φ00, Φ10), c1 = (Φ01, Φ11).
        a0 = z_end[2]
        b0 = z_end[4]
        a1 = z_end[3]
        b1 = z_end[5]
        r11 = math.sqrt(a0 * a0 + b0 * b0)
        q0a = a0 / r11
        q0b = b0 / r11
        r12 = q0a * a1 + q0b * b1
        a1 -= r12 * q0a
        b1 -= r12 * q0b
        r22 = math.sqrt(a1 * a1 + b1 * b1)
        logs_out[k, 0] = math.log(r11)
        logs_out[k, 1] = math.log(r22)
        z[0] = z_end[0]
        z[1] = z_end[1]
        z[2] = q0a
        z[3] = a1 / r22
        z[4] = q0b
        z[5] = b1 / r22
    y[0] = z[0]
    y[1] = z[1]
    return SUCCESS, y, u_min, u_max, steps


@jit
def _same_parameters(PAR, HARM, i, k):
    """Whether points i and k of a batch have the same parameters."""
    if k < 0:
        return False
    for m in range(PAR.shape[1]):
        if PAR[i, m] != PAR[k, m]:
            return False
    for a in range(HARM.shape[1]):
        for b in range(HARM.shape[2]):
            if HARM[i, a, b] != HARM[k, a, b]:
                return False
    return True


@jit
def batch_kernel(lo, hi, Y0, PAR, HARM, transient, periods, phase, rtol, atol, max_steps, variational, integrator,
                 STATUS, Y_END, U_MIN, U_MAX, POINTS, LOGS, STEPS):
    """:func:`window_kernel` for the independent points ``lo <= i < hi`` of a batch.

    Point i starts from ``Y0[i]`` with parameters ``PAR[i]``, ``HARM[i]`` and writes row i
    of the output arrays only, so threads given disjoint ranges never share a write. The
    propagator's tables are built again only when the parameters differ from the previous
    point's (a basin's points all share them; a map's do not).
    """
    tab = np.zeros((2, 1, N_ROWS, ROW))
    degree = np.ones((2, 1), dtype=np.int64)
    ok = False
    built = np.int64(-1)  # not a literal: see the note at the top
    for i in range(lo, hi):
        if integrator == PROPAGATOR:
            if not _same_parameters(PAR, HARM, i, built):
                tab, degree, ok = prepare(PAR[i], HARM[i], phase / PAR[i, OMEGA])
                built = i
            if ok:
                status, y_end, u_min, u_max, steps = tables_window(
                    Y0[i], transient, periods, PAR[i], HARM[i], phase / PAR[i, OMEGA], tab, degree, max_steps,
                    variational, POINTS[i], LOGS[i])
            else:
                status, y_end, u_min, u_max, steps = window_kernel(
                    Y0[i], transient, periods, PAR[i], HARM[i], phase, rtol, atol, max_steps, variational,
                    np.int64(DOP853),
                    POINTS[i], LOGS[i])
        else:
            status, y_end, u_min, u_max, steps = window_kernel(
                Y0[i], transient, periods, PAR[i], HARM[i], phase, rtol, atol, max_steps, variational, integrator,
                POINTS[i], LOGS[i])
        STATUS[i] = status
        Y_END[i, 0] = y_end[0]
        Y_END[i, 1] = y_end[1]
        U_MIN[i] = u_min
        U_MAX[i] = u_max
        STEPS[i] = steps


refresh_stale_cache(tables_window, window_kernel, batch_kernel)
