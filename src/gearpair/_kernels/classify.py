"""The one rule that says what a window of Poincaré points is: its period, motion type, settled or not.

Every caller uses it: :func:`gearpair.steady.steady_state` (one window), the orbit diagram,
basins and parameter maps (many windows, in compiled loops). The rule:

- **n-periodic** when max_k |P_{k+n} - P_k| <= tol · max(1, max |P|) over the whole window,
  which must hold at least 2n points; the period is the smallest such n.
- **Still converging** (unsettled, period 0) when for a proper divisor d of that n the
  sequence is converging onto period d: near a period doubling a d-periodic orbit is
  approached along its flip direction, the window then passes as 2d-periodic while the
  lag-d gaps g_k = |P_{k+d} - P_k| shrink towards 0. The gaps of a settled n-periodic window
  are themselves n-periodic, so they are compared phase by phase: the first n gaps against
  the last gap of each phase class (k ≡ r mod n). Converging means the largest of the last
  ones is below ``SHRINK`` times the largest of the first ones *and* the drop exceeds what a
  window n-periodic to ``dev`` can show from one block to the next (2 · dev): the phase
  alignment makes the test exact for orbits of any period at any window length, where
  comparing mean gaps over quarters of the window misread a period-4 orbit whose gaps
  alternate.
- The **motion type** (paper sect. 3) from the extremes of u over the window.
"""

import math

import numpy as np

from ._jit import jit, refresh_stale_cache
from .contract import NOT_PERIODIC, TYPE_I, TYPE_II, TYPE_III, TYPE_IV, TYPE_NONE

# A window converging onto a lower period shrinks its lag-d gaps by at least this factor from
# its first block to its last; a settled one keeps them constant to rounding.
SHRINK = 0.95


@jit
def motion_type_code(u_min, u_max):
    """Type I (stays in contact: u >= 1, or u <= -1 under a negative mean load), II (impacts on
    one side), III (on both sides) or IV (never in contact), from the extremes of u."""
    if u_min >= 1.0 or u_max <= -1.0:
        return TYPE_I
    upper = u_max > 1.0
    lower = u_min < -1.0
    if upper and lower:
        return TYPE_III
    if upper or lower:
        return TYPE_II
    return TYPE_IV


@jit
def _gap(P, k, lag):
    du = P[k + lag, 0] - P[k, 0]
    dv = P[k + lag, 1] - P[k, 1]
    return math.sqrt(du * du + dv * dv)


@jit
def _converging(P, d, n, dev):
    """Whether the lag-d gaps shrink from the window's first block of n to its last (see module
    docstring); also the largest gap of the last block, the distance still to go."""
    G = P.shape[0] - d
    first = 0.0
    last = 0.0
    for r in range(n):
        first = max(first, _gap(P, r, d))
        last = max(last, _gap(P, r + n * ((G - 1 - r) // n), d))
    return last < SHRINK * first and first - last > 2.0 * dev, last


@jit
def classify_window(P, u_min, u_max, tol, max_period):
    """Period, motion type and settling of the Poincaré points ``P`` (shape (K, 2)).

    Returns
    -------
    period : int
        n, or ``NOT_PERIODIC`` (0) when no n up to ``max_period`` (and K // 2) passes, or the
        window is still converging onto a lower period.
    type_code : int
        ``TYPE_I`` .. ``TYPE_IV`` for a periodic window, else ``TYPE_NONE``.
    deviation : float
        max_k |P_{k+n} - P_k| for the period; when not periodic, for the best candidate (the
        lower period converged onto: its last gap).
    best_period : int
        The period, or the candidate n with the smallest deviation.
    abs_tol : float
        tol · max(1, max |P|), the absolute tolerance applied.
    """
    K = P.shape[0]
    scale = 1.0
    for k in range(K):
        for j in range(2):
            if not math.isfinite(P[k, j]):
                return NOT_PERIODIC, TYPE_NONE, np.inf, 1, tol
            scale = max(scale, abs(P[k, j]))
    abs_tol = tol * scale
    best_n = 1
    best_dev = np.inf
    for n in range(1, min(max_period, K // 2) + 1):
        dev = 0.0
        for k in range(K - n):
            dev = max(dev, _gap(P, k, n))
        if dev < best_dev:
            best_n = n
            best_dev = dev
        if dev <= abs_tol:
            for d in range(1, n):
                if n % d == 0:
                    converging, last = _converging(P, d, n, dev)
                    if converging:
                        return NOT_PERIODIC, TYPE_NONE, last, d, abs_tol
            return n, motion_type_code(u_min, u_max), dev, n, abs_tol
    return NOT_PERIODIC, TYPE_NONE, best_dev, best_n, abs_tol


@jit
def classify_batch(lo, hi, POINTS, U_MIN, U_MAX, tol, max_period, PERIOD, TYPE, DEV):
    """:func:`classify_window` of windows ``lo <= i < hi``, each writing only its own row."""
    for i in range(lo, hi):
        n, code, dev, _, _ = classify_window(POINTS[i], U_MIN[i], U_MAX[i], tol, max_period)
        PERIOD[i] = n
        TYPE[i] = code
        DEV[i] = dev


refresh_stale_cache(classify_window, classify_batch, motion_type_code)
