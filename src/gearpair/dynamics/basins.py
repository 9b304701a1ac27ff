"""Basins of attraction on a grid of initial states (u0, u0') at a fixed section phase.

Every initial state is one window of the stroboscopic map (:mod:`.grid`); the attractors
reached are told apart by period n, motion type and Poincaré points: two n-periodic windows
reach the same attractor when their last n points, each started at its point of least u,
agree to ``match_tol``. Windows that are not periodic to the tolerance (chaotic, or not
settled within the transient) form one group, "not periodic"; failed integrations are
labelled -1.
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from ..encoding import model_attributes, type_from_code, types_from_codes
from ..options import WindowOptions, window_options
from ..results import Attractor, BasinsOfAttraction
from .bifurcation import sweep_values
from .grid import ChunkSettings, GridJob, run_grid
from .stroboscopic import StroboscopicMap, check_memory

__all__ = ["basins_of_attraction", "identify_attractors"]


def _canonical(points: np.ndarray) -> np.ndarray:
    """The cycle ``points`` (n, 2) rotated to start at its point of least u."""
    k = int(np.argmin(points[:, 0]))
    return np.roll(points, -k, axis=0)


def identify_attractors(period, type_code, status, poincare, u_min, u_max, *, match_tol: float = 1e-3):
    """Label each window by the attractor it reached.

    Parameters
    ----------
    period, type_code, status : ndarray of int, shape (N,)
    poincare : ndarray, shape (N, K, 2)
        Last K Poincaré points of each window.
    u_min, u_max : ndarray, shape (N,)
    match_tol : float
        Two cycles are the same attractor when their canonical points differ by at most
        ``match_tol * max(1, |P|)``: far above the 1e-6 to which a window is called
        periodic, far below the distance between distinct attractors of eq. 2.

    Returns
    -------
    labels : ndarray of int, shape (N,)
    attractors : tuple of Attractor
        Ordered by decreasing share; labels number them in that order.
    """
    N = period.shape[0]
    raw = np.full(N, -1, dtype=np.int64)
    groups = []  # (period, type code, representative index, canonical points)
    ok = status == 0
    for i in np.flatnonzero(ok & (period > 0)):
        if raw[i] >= 0:
            continue
        n = int(period[i])
        rep = _canonical(poincare[i, -n:])
        same = np.flatnonzero(ok & (period == n) & (type_code == type_code[i]) & (raw < 0))
        cand = np.stack([_canonical(poincare[j, -n:]) for j in same])
        scale = max(1.0, float(np.max(np.abs(rep))))
        close = np.max(np.linalg.norm(cand - rep, axis=2), axis=1) <= match_tol * scale
        raw[same[close]] = len(groups)
        groups.append((n, int(type_code[i]), i, rep))
    chaotic = np.flatnonzero(ok & (period == 0))
    if chaotic.size:
        raw[chaotic] = len(groups)
        groups.append((0, 0, int(chaotic[0]), poincare[chaotic[0]]))
    counts = np.bincount(raw[raw >= 0], minlength=len(groups))
    order = np.argsort(-counts, kind="stable")
    new = np.empty(len(groups), dtype=np.int64)
    new[order] = np.arange(len(groups))
    labels = np.where(raw >= 0, new[np.maximum(raw, 0)], -1)
    attractors = []
    for label, g in enumerate(order):
        n, code, i, pts = groups[g]
        members = raw == g
        attractors.append(Attractor(
            label=label, period=n or None, type=type_from_code(code),
            points=np.array(pts), fraction=float(counts[g] / N),
            u_max=float(np.median(u_max[members])), u_min=float(np.median(u_min[members]))))
    return labels, tuple(attractors)


def basins_of_attraction(model, u_range=(-3.0, 3.0), v_range=(-1.5, 1.5), points=(100, 100), *,
                         window: WindowOptions | None = None, match_tol: float = 1e-3, executor=None, store=None,
                         resume: bool = False, chunk_size: int | None = None, progress: bool | None = None, on_chunk=None,
                         **settings) -> BasinsOfAttraction:
    """Which attractor each initial state of a (u0, u0') grid on the section reaches.

    Parameters
    ----------
    model : GearPair
    u_range, v_range : (float, float)
        First and last initial u and u' (both included).
    points : (int, int)
        Grid points along u and u' (each >= 1).
    window : WindowOptions, optional
        The window of each initial state (default transient 400, periods 32, max_period 32),
        given at Ωt ≡ ``phase``; or any of its settings as keywords.
    match_tol : float
        See :func:`identify_attractors`.
    executor : optional
        From :func:`gearpair.execution.executor`; default: threads on all cores.
    store, resume, chunk_size, progress, on_chunk
        See :func:`gearpair.dynamics.grid.run_grid`.
    """
    window = window_options(window, dict(transient=400, periods=32), **settings).classifying()
    if isinstance(points, (str, bytes)) or not hasattr(points, "__len__") or len(points) != 2:
        raise ValueError(f"points must be two counts (along u and u'), got {points!r}")
    us = sweep_values(u_range[0], u_range[1], points[0], name="points along u")
    vs = sweep_values(v_range[0], v_range[1], points[1], name="points along u'")
    match_tol = _validate.positive("match_tol", match_tol)
    check_memory(us.size * vs.size, window)
    smap = StroboscopicMap(model, window)
    U, V = np.meshgrid(us, vs, indexing="ij")
    N = U.size
    job = GridJob(
        dims=(("u0", us), ("v0", vs)), Y0=np.column_stack([U.ravel(), V.ravel()]),
        PAR=np.tile(smap.par, (N, 1)), HARM=np.tile(smap.harm, (N, 1, 1)),
        settings=ChunkSettings(window, smap.max_steps(window.transient + window.periods), variational=False,
                               keep=window.periods, blocks=0),
        attrs=model_attributes(model) | {"job": "basins", "gearpair_result": "BasinsOfAttraction"})
    ds = run_grid(job, executor, store=store, resume=resume, chunk_size=chunk_size, progress=progress,
                  label="basins", on_chunk=on_chunk)
    return basins_from_grid(ds, model, window, match_tol)


def basins_from_grid(ds, model, window, match_tol: float = 1e-3, computed=None) -> BasinsOfAttraction:
    """The basins of a grid dataset over (u0, v0) (a store of :func:`basins_of_attraction`).

    ``computed`` (bool over the grid, for a store read before it was finished): the attractors
    are those of the computed points, their shares of the computed points; ``labels`` and
    ``period`` are masked elsewhere and ``types`` None.
    """
    us, vs = ds["u0"].values, ds["v0"].values
    N = us.size * vs.size
    P = np.stack([ds["poincare_u"].values, ds["poincare_v"].values], axis=-1).reshape(N, window.periods, 2)
    keep = np.ones(N, dtype=bool) if computed is None else np.asarray(computed, dtype=bool).ravel()
    lab, attractors = identify_attractors(
        ds["period"].values.ravel().astype(np.int64)[keep], ds["type"].values.ravel().astype(np.int64)[keep],
        ds["status"].values.ravel().astype(np.int64)[keep], P[keep], ds["u_min"].values.ravel()[keep],
        ds["u_max"].values.ravel()[keep], match_tol=match_tol)
    labels = np.full(N, -1, dtype=np.int64)
    labels[keep] = lab
    labels = labels.reshape(us.size, vs.size)
    period = ds["period"].values.astype(np.int64)
    types = types_from_codes(ds["type"].values)
    if keep.all():
        computed = None
    else:
        computed = keep.reshape(us.size, vs.size)
        labels = np.ma.masked_array(labels, mask=~computed)
        period = np.ma.masked_array(period, mask=~computed)
        types[~computed] = None
    return BasinsOfAttraction(model=model, u0=us, v0=vs, labels=labels, attractors=attractors, period=period,
                              types=types, window=window, computed=computed)
