"""Lifetimes of transient chaos: how long a motion stays irregular before it settles.

Below a boundary crisis the chaotic attractor is gone but its remnant still holds
trajectories for a while; the paper (sect. 6) notes that "by decreasing the value of Ω
below the crisis value, the transition from chaotic to periodic response is completed in
a progressively shorter time". :func:`transient_lifetime` measures that time.
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from .stroboscopic import StroboscopicMap

__all__ = ["transient_lifetime"]


def transient_lifetime(model, u0: float, v0: float, *, max_periods: int = 30000, block: int = 1000,
                       tol: float = 1e-6, run: int = 50, phase: float = 0.0, rtol: float = 1e-10,
                       atol: float = 1e-12) -> int | None:
    """Periods from (u0, v0) until the Poincaré points settle on a period-1 motion.

    Settled means ``run`` consecutive section steps |P_{k+1} - P_k| <= ``tol``; the lifetime
    is the index of the first point of that run.

    Parameters
    ----------
    model : GearPair
    u0, v0 : float
        Start on the section Ωt ≡ ``phase``.
    max_periods : int
        Give up after this many periods (returns None).
    block : int
        Periods integrated per call.
    tol, run
        The settling rule.

    Returns
    -------
    int or None
        None when the motion has not settled within ``max_periods``.
    """
    max_periods = _validate.count("max_periods", max_periods, 1)
    run = _validate.count("run", run, 1)
    block = _validate.count("block", block, run + 1)
    tol = _validate.positive("tol", tol)
    smap = StroboscopicMap(model, phase=phase, rtol=rtol, atol=atol)
    y = np.array([_validate.state("u0", u0), _validate.state("v0", v0)])
    previous = y.copy()
    count = 0
    total = 0
    while total < max_periods:
        w = smap.window(y[0], y[1], transient=0, periods=block)
        if not w.status.ok:
            raise RuntimeError(f"integration stopped after {total} periods: {w.status.value}")
        steps = np.linalg.norm(np.diff(np.vstack([previous, w.points]), axis=0), axis=1)
        for k, d in enumerate(steps):
            count = count + 1 if d <= tol else 0
            if count >= run:
                return total + k + 1 - run
        total += block
        previous = w.points[-1].copy()
        y = w.y_end
    return None
