"""Bifurcation (orbit) diagrams: sweep one parameter up or down, following the attractor.

Each value starts from the final state of the previous one, on the same section
Ωt ≡ φ: a state on the section of one Ω is a state on the section of the next, whose
time origin is φ/Ω. This is how the paper's Fig. 10 cascade is found "by gradually
decreasing the value of the forcing frequency Ω". The sweep is sequential by nature;
several sweeps run side by side with :func:`gearpair.execution.map_tasks`.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from ..results import STATUS_BY_CODE, BifurcationDiagram, MotionType
from .documents import TYPE_NAMES
from .lyapunov import exponents_from_logs
from .stroboscopic import SCALAR_PARAMETERS, StroboscopicMap, _count, _real, classify_window, vary

__all__ = ["bifurcation_diagram", "bifurcation_diagrams", "sweep_values", "cascade"]


def sweep_values(start, stop, points, name: str = "points") -> np.ndarray:
    """``points`` equally spaced values from ``start`` to ``stop`` (both included; start > stop sweeps down).

    Raises
    ------
    ValueError
        If a bound is not a finite number or ``points`` is not an integer >= 1 (or is 1 with
        start != stop).
    """
    start = _real("range START", start)
    stop = _real("range STOP", stop)
    points = _count(name, points, 1)
    if points == 1 and start != stop:
        raise ValueError(f"{name} must be >= 2 when START != STOP, got 1 for the range {start:g} to {stop:g}")
    return np.linspace(start, stop, points)


def bifurcation_diagram(model, parameter: str = "omega", values=None, *, start=None, stop=None, points=None,
                        u0: float = 0.0, v0: float = 0.0, transient: int = 600, periods: int = 128,
                        first_transient: int | None = None, phase: float = 0.0, rtol: float = 1e-10,
                        atol: float = 1e-12, tol: float = 1e-6, max_period: int = 32,
                        lyapunov: bool = False, blocks: int = 8, progress=None, store=None,
                        resume: bool = False) -> BifurcationDiagram:
    """Orbit diagram of ``parameter`` following the attractor.

    Parameters
    ----------
    model : GearPair
        The other parameters; ``parameter`` is set to each value in turn.
    parameter : str
        One of ``omega``, ``zeta``, ``f0`` and, for a model built from eq. 4, ``eps``,
        ``mu``, ``f1``, ``theta``.
    values : sequence of float, optional
        The values in sweep order; or give ``start``, ``stop``, ``points``.
    u0, v0 : float
        Initial state on the section for the first value.
    transient : int
        Periods discarded at each value before sampling.
    periods : int
        Poincaré points sampled at each value (>= 2).
    first_transient : int, optional
        Transient of the first value only (default ``transient``): the start from
        (u0, v0) may be far from any attractor.
    phase : float
        Section phase φ in [0, 2π).
    rtol, atol : float
        Integrator tolerances.
    tol : float
        Relative tolerance for calling the Poincaré sequence periodic.
    max_period : int
        Largest period n looked for.
    lyapunov : bool
        Also compute both Lyapunov exponents along each sampled window (the window is then
        integrated with the variational equations, which take part in step-size control).
    blocks : int
        Blocks for the Lyapunov convergence estimate.
    progress : callable, optional
        Called with the number of values done after each one (e.g. ``Progress.update``).
    store : path, optional
        A ``.zarr`` store written value by value (the dataset of
        :func:`gearpair.dynamics.documents.diagram_dataset` plus ``done`` flags).
    resume : bool
        Continue the sweep in ``store`` (made with the same arguments): the values flagged done
        are read back, and the sweep goes on from the last one's final state, so the result is
        that of an uninterrupted sweep. Without it an existing store is refused.

    Returns
    -------
    BifurcationDiagram
        A failed integration ends the sweep there (the attractor is lost); ``message`` says
        where and why, and the arrays hold the values done.
    """
    if parameter not in SCALAR_PARAMETERS:
        raise ValueError(f"parameter must be one of {', '.join(SCALAR_PARAMETERS)}, got {parameter!r}")
    if values is None:
        if start is None or stop is None or points is None:
            raise ValueError("give values, or start, stop and points")
        values = sweep_values(start, stop, points)
    else:
        values = np.asarray(values, dtype=float).ravel()
        if values.size == 0:
            raise ValueError("values must hold at least one value, got an empty sequence")
        if not np.all(np.isfinite(values)):
            raise ValueError(f"values must be finite, got {values[~np.isfinite(values)][0]!r}")
    transient = _count("transient", transient, 0)
    periods = _count("periods", periods, 2)
    first_transient = transient if first_transient is None else _count("first_transient", first_transient, 0)
    max_period = _count("max_period", max_period, 1)
    tol = _real("tol", tol, "finite and > 0", lambda x: x > 0.0)
    y = np.array([_real("u0", u0), _real("v0", v0)])
    models = [vary(model, parameter, v) for v in values]  # all parameters validated before any work

    N = values.size
    sweep_store = None
    if store is not None:
        sweep_store = _SweepStore(store, resume, parameter, values, models[0], lyapunov, periods, dict(
            u0=float(y[0]), v0=float(y[1]), transient=transient, first_transient=first_transient, phase=phase,
            rtol=rtol, atol=atol, tol=tol, max_period=max_period, blocks=blocks))
    elif resume:
        raise ValueError("resume needs a store")
    poincare = np.full((N, periods, 2), np.nan)
    period = np.zeros(N, dtype=np.int64)
    u_max = np.full(N, np.nan)
    u_min = np.full(N, np.nan)
    deviation = np.full(N, np.nan)
    final = np.full((N, 2), np.nan)
    lyap = np.full((N, 2), np.nan) if lyapunov else None
    lyap_err = np.full((N, 2), np.nan) if lyapunov else None
    types = []
    status = []
    message = f"swept {N} values of {parameter}"
    done = N
    smap = None
    start = 0
    if sweep_store is not None:
        start = sweep_store.done
        for i in range(start):
            row = sweep_store.read(i)
            poincare[i], period[i], u_max[i], u_min[i], deviation[i], final[i] = (
                row["poincare"], row["period"], row["u_max"], row["u_min"], row["deviation"], row["final"])
            types.append(MotionType(TYPE_NAMES[row["type"]]) if row["type"] else None)
            status.append(STATUS_BY_CODE[row["status"]])
            if lyapunov:
                lyap[i], lyap_err[i] = row["lyapunov"], row["lyapunov_error"]
            if not status[-1].ok:
                message = f"stopped at {parameter} = {values[i]:.10g}: {status[-1].value}"
                done = i + 1
                start = N
                break
        if 0 < start < N:
            y = final[start - 1].copy()
        if progress is not None and 0 < start < N:
            progress(start)  # values read back from the store count as done
    for i, m in enumerate(models):
        if i < start:
            continue
        smap = StroboscopicMap(m, phase=phase, rtol=rtol, atol=atol)
        w = smap.window(y[0], y[1], transient=first_transient if i == 0 else transient, periods=periods,
                        variational=lyapunov)
        status.append(w.status)
        final[i] = w.y_end
        if not w.status.ok:
            types.append(None)
            message = f"stopped at {parameter} = {values[i]:.10g}: {w.status.value}"
            done = i + 1
            if sweep_store is not None:
                sweep_store.write(i, poincare[i], 0, None, u_max[i], u_min[i], deviation[i], final[i], w.status,
                                  None, None)
            break
        poincare[i] = w.points
        u_min[i], u_max[i] = w.u_min, w.u_max
        state = classify_window(w.points, w.u_min, w.u_max, tol=tol, max_period=max_period)
        period[i] = state.period or 0
        types.append(state.type)
        deviation[i] = state.deviation
        if lyapunov:
            lyap[i], lyap_err[i], _ = exponents_from_logs(w.logs, m.period, blocks)
        y = w.y_end
        if sweep_store is not None:
            sweep_store.write(i, poincare[i], period[i], types[-1], u_max[i], u_min[i], deviation[i], final[i],
                              w.status, lyap[i] if lyapunov else None, lyap_err[i] if lyapunov else None)
        if progress is not None:
            progress(1)
    if smap is None:  # every value read back from the store
        smap = StroboscopicMap(models[0], phase=phase, rtol=rtol, atol=atol)

    def cut(a):
        return None if a is None else a[:done]

    return BifurcationDiagram(
        model=models[0], parameter=parameter, values=values[:done], poincare=poincare[:done],
        period=period[:done], types=tuple(types), u_max=u_max[:done], u_min=u_min[:done],
        deviation=deviation[:done], final_states=final[:done], status=tuple(status),
        lyapunov=cut(lyap), lyapunov_error=cut(lyap_err), u0=float(u0), v0=float(v0),
        phase=smap.phase, transient=transient, periods=periods, rtol=smap.rtol, atol=smap.atol,
        tol=tol, message=message)


def cascade(diagram: BifurcationDiagram) -> list[dict]:
    """Where the period changes along a diagram: one entry per change between neighbours.

    Each entry has ``between`` (the two parameter values), ``from`` and ``to`` (period n,
    or None for not periodic). The boundary lies between the two values, to within the
    sweep's step.
    """
    out = []
    p = diagram.period
    for i in range(1, len(diagram)):
        if p[i] != p[i - 1]:
            out.append({"between": (float(diagram.values[i - 1]), float(diagram.values[i])),
                        "from": int(p[i - 1]) or None, "to": int(p[i]) or None})
    return out



def _sweep_task(item):
    model, kwargs = item
    return bifurcation_diagram(model, **kwargs)


def bifurcation_diagrams(model, sweeps, *, executor=None, **common) -> list[BifurcationDiagram]:
    """Several independent sweeps at once, on the threads of this machine or a Dask cluster.

    Parameters
    ----------
    model : GearPair
    sweeps : sequence of dict
        Keyword arguments of :func:`bifurcation_diagram` for each sweep (e.g. ``{"values": ...,
        "u0": 1.5}`` or a different ``parameter``), over ``common``.
    executor : optional
        From :func:`gearpair.execution.executor`; default: threads on all cores.
    **common
        Keyword arguments shared by all sweeps (``progress`` is not allowed: sweeps run concurrently).

    Returns
    -------
    list of BifurcationDiagram
        In the order of ``sweeps``; each identical to the same sweep run alone.
    """
    from ..execution import executor as make_executor

    if "progress" in common:
        raise ValueError("progress cannot be given to concurrent sweeps")
    items = [(model, common | dict(s)) for s in sweeps]
    if not items:
        raise ValueError("sweeps must hold at least one sweep, got none")
    ex = executor if executor is not None else make_executor()
    try:
        return list(ex.map(_sweep_task, items))
    finally:
        if executor is None:
            ex.close()


class _SweepStore:
    """A sweep's Zarr store, written value by value, with ``done`` flags for resuming."""

    def __init__(self, path, resume, parameter, values, model, lyapunov, periods, settings):
        import xarray as xr
        import zarr

        from .documents import model_attributes

        self.path = Path(path)
        if self.path.suffix.lower() != ".zarr":
            raise ValueError(f"a resumable sweep store must end in .zarr, got {str(self.path)!r}")
        h = hashlib.sha256()
        h.update(repr((parameter, model, lyapunov, periods, sorted(settings.items()))).encode())
        h.update(np.ascontiguousarray(values, dtype=float).tobytes())
        fingerprint = h.hexdigest()
        self.lyapunov = lyapunov
        if self.path.exists():
            if not resume:
                raise ValueError(f"store {str(self.path)!r} exists: pass --resume to continue it, or remove it")
            old = xr.open_zarr(self.path, consolidated=False)
            if old.attrs.get("sweep_fingerprint") != fingerprint:
                raise ValueError(f"store {str(self.path)!r} holds a different sweep (other values, model or "
                                 "settings): cannot resume it")
            old.close()
        else:
            N = values.size
            nan = np.full(N, np.nan)
            data = {
                "poincare_u": (("point", "section"), np.full((N, periods), np.nan)),
                "poincare_v": (("point", "section"), np.full((N, periods), np.nan)),
                "period": ("point", np.zeros(N, dtype=np.int16)),
                "type": ("point", np.zeros(N, dtype=np.int8), {"flag_meanings": "none I II III IV"}),
                "u_max": ("point", nan), "u_min": ("point", nan), "deviation": ("point", nan),
                "final_u": ("point", nan), "final_v": ("point", nan),
                "status": ("point", np.zeros(N, dtype=np.int8), {"long_name": "kernel stop code, 0: success"}),
                "done": ("point", np.zeros(N, dtype=np.int8)),
            }
            if lyapunov:
                data["lyapunov"] = (("point", "exponent"), np.full((N, 2), np.nan))
                data["lyapunov_error"] = (("point", "exponent"), np.full((N, 2), np.nan))
            attrs = model_attributes(model) | {k: v for k, v in settings.items()} | {
                "parameter": parameter, "periods": periods, "sweep_fingerprint": fingerprint}
            ds = xr.Dataset(data, coords={parameter: ("point", values)}, attrs=attrs)
            encoding = {name: {"chunks": (1,) + ds[name].shape[1:]} for name in data}
            ds.to_zarr(self.path, mode="w-", encoding=encoding, consolidated=False)
        self.group = zarr.open_group(str(self.path), mode="r+")
        flags = self.group["done"][:]
        self.done = int(np.argmin(flags)) if not flags.all() else int(flags.size)

    def read(self, i):
        g = self.group
        row = {"poincare": np.stack([g["poincare_u"][i], g["poincare_v"][i]], axis=-1),
               "period": int(g["period"][i]), "type": int(g["type"][i]), "u_max": float(g["u_max"][i]),
               "u_min": float(g["u_min"][i]), "deviation": float(g["deviation"][i]),
               "final": np.array([g["final_u"][i], g["final_v"][i]]), "status": int(g["status"][i])}
        if self.lyapunov:
            row["lyapunov"] = np.asarray(g["lyapunov"][i])
            row["lyapunov_error"] = np.asarray(g["lyapunov_error"][i])
        return row

    def write(self, i, points, period, mtype, u_max, u_min, deviation, final, status, lyap, lyap_err):
        from .documents import type_codes

        g = self.group
        g["poincare_u"][i] = points[:, 0]
        g["poincare_v"][i] = points[:, 1]
        g["period"][i] = period
        g["type"][i] = type_codes([mtype])[0]
        g["u_max"][i] = u_max
        g["u_min"][i] = u_min
        g["deviation"][i] = deviation
        g["final_u"][i] = final[0]
        g["final_v"][i] = final[1]
        g["status"][i] = STATUS_BY_CODE.index(status)
        if self.lyapunov and lyap is not None:
            g["lyapunov"][i] = lyap
            g["lyapunov_error"][i] = lyap_err
        g["done"][i] = 1  # last: a value cut short is recomputed
