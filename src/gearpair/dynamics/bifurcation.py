"""Bifurcation (orbit) diagrams: sweep one parameter up or down, following the attractor.

Each value starts from the final state of the previous one, on the same section
Ωt ≡ φ: a state on the section of one Ω is a state on the section of the next, whose
time origin is φ/Ω. This is how the paper's Fig. 10 cascade is found "by gradually
decreasing the value of the forcing frequency Ω". The sweep is sequential by nature;
several sweeps run side by side with :func:`bifurcation_diagrams`.
"""

from __future__ import annotations

import hashlib

import numpy as np

from .. import _validate
from ..encoding import Status, describe, type_code, type_from_code
from ..options import WindowOptions, window_options
from ..results import BifurcationDiagram
from ..steady import classify_poincare
from ..stopping import Interrupted, check, stoppable
from ..stores import VARIABLE_ATTRS, SweepStore, as_output
from ..system import check_parameter, with_parameter
from .lyapunov import check_blocks, exponents_from_logs
from .stroboscopic import StroboscopicMap, check_memory

__all__ = ["bifurcation_diagram", "bifurcation_diagrams", "sweep_values"]

_DEFAULTS = dict(periods=128)  # the transient is the one default of WindowOptions


def sweep_values(start, stop, points, name: str = "points", window: WindowOptions | None = None) -> np.ndarray:
    """``points`` equally spaced values from ``start`` to ``stop`` (both included; start > stop sweeps down).

    With ``window``, the memory the windows of so many values need is checked before the
    values themselves are made (``--points 1000000000`` is refused at once, not after 8 GB).

    Raises
    ------
    ValueError
        If a bound is not a finite number or ``points`` is not an integer >= 1 (or is 1 with
        start != stop, or more than 1 with start = stop: the same value repeated), or the
        windows would not fit in memory.
    """
    start = _validate.real("range START", start)
    stop = _validate.real("range STOP", stop)
    points = _validate.count(name, points, 1)
    if points == 1 and start != stop:
        raise ValueError(f"{name} must be >= 2 when START != STOP, got 1 for the range {start:g} to {stop:g}")
    if points > 1 and start == stop:
        raise ValueError(f"{name} must be 1 when START = STOP (every value would be {start:g}), got {points}")
    if window is not None:
        check_values_memory(points, window)
    return np.linspace(start, stop, points)


# What a value of a sweep keeps besides its windows: its model (a GearPair and its dicts) and its
# row of the result; measured about 1.1 kB with tracemalloc on fig10's models, rounded up.
_BYTES_PER_VALUE = 2048


def check_values_memory(points: int, window: WindowOptions) -> None:
    """Refuse, before anything is built, a sweep of ``points`` values that would not fit in memory."""
    check_memory(points, window)
    _validate.memory(f"{points} values of a sweep", points * _BYTES_PER_VALUE)


def bifurcation_diagram(model, parameter: str = "omega", values=None, *, start=None, stop=None, points=None,
                        u0: float = 0.0, v0: float = 0.0, window: WindowOptions | None = None,
                        first_transient: int | None = None, lyapunov: bool = False, blocks: int | None = None,
                        progress: bool | None = None, store=None, resume: bool = False, on_value=None,
                        **settings) -> BifurcationDiagram:
    """Orbit diagram of ``parameter`` following the attractor.

    Parameters
    ----------
    model : GearPair
        The other parameters; ``parameter`` is set to each value in turn.
    parameter : str
        One of :data:`gearpair.system.PARAMETERS`: ``omega``, ``zeta``, ``f0`` and, for a model
        built from eq. 4, ``eps``, ``mu``, ``f1``, ``theta``.
    values : sequence of float, optional
        The values in sweep order; or give ``start``, ``stop``, ``points``.
    u0, v0 : float
        Initial state on the section for the first value.
    window : WindowOptions, optional
        Periods discarded (default 400, as everywhere) and sampled (default 128, >= 2) at each value, section
        phase, tolerances, and the rule's ``tol`` and ``max_period``; or any of them as keywords.
    first_transient : int, optional
        Transient of the first value only (default ``window.transient``): the start from
        (u0, v0) may be far from any attractor.
    lyapunov : bool
        Also compute both Lyapunov exponents along each sampled window (the window is then
        integrated with the variational equations, which take part in step-size control).
    blocks : int, optional
        Blocks for the Lyapunov convergence estimate (default min(8, periods)); only with ``lyapunov``.
    progress : bool or None
        A progress bar (tqdm): True always, False never, None (default) in a notebook or on a terminal.
    store : path or Output, optional
        A ``.zarr`` store written value by value (:class:`gearpair.stores.SweepStore`); a path
        is checked by :class:`gearpair.output.Output` (nothing may be there unless resuming).
    resume : bool
        Continue the sweep in ``store`` (made with the same arguments): the values flagged done
        are read back, and the sweep goes on from the last one's final state, so the result is
        that of an uninterrupted sweep. Without it an existing store is refused.
    on_value : callable, optional
        Called with the number of values done: those read back from a store at once, then 1
        after each value computed (tests use it to stop a sweep part-way).

    Returns
    -------
    BifurcationDiagram
        A failed integration ends the sweep there (the attractor is lost); ``message`` says
        where and why, and the arrays hold the values done.
    """
    window = window_options(window, _DEFAULTS, **settings).classifying()
    check_parameter(model, parameter)
    if values is None:
        if start is None or stop is None or points is None:
            raise ValueError("give values, or start, stop and points")
        values = sweep_values(start, stop, points, window=window)
    else:
        spans = {k: v for k, v in (("start", start), ("stop", stop), ("points", points)) if v is not None}
        if spans:
            raise TypeError(f"give values or start, stop and points, not both: got values and "
                            f"{', '.join(f'{k}={v!r}' for k, v in spans.items())}")
        values = np.asarray(values, dtype=float).ravel()
        if values.size == 0:
            raise ValueError("values must hold at least one value, got an empty sequence")
        if not np.all(np.isfinite(values)):
            raise ValueError(f"values must be finite, got {values[~np.isfinite(values)][0]!r}")
    first_transient = window.transient if first_transient is None else _validate.count(
        "first_transient", first_transient, 0)
    lyapunov = _validate.flag("lyapunov", lyapunov)
    if not lyapunov and blocks is not None:
        raise ValueError(f"blocks is the Lyapunov convergence estimate's: it needs lyapunov=True, got blocks={blocks!r}")
    blocks = check_blocks(blocks, window.periods) if lyapunov else 8  # (8: the store's key, as before)
    y0 = np.array([_validate.state("u0", u0), _validate.state("v0", v0)])
    check_values_memory(values.size, window)
    models = [with_parameter(model, parameter, v) for v in values]  # every value checked before any work
    if resume and store is None:
        raise ValueError("resume needs a store")
    from ..execution import announce_work

    announce_work("the orbit diagram", first_transient + window.periods + (values.size - 1) *
                  (window.transient + window.periods), window.integrator)

    output = as_output(store, (".zarr",), resume=resume) if store is not None else None
    try:
        return _diagram(models, parameter, values, y0, window, first_transient, lyapunov, blocks, progress, output,
                        on_value)
    finally:
        if output is not None and output is not store:  # the lock of an Output made here (a path given)
            output.release()


def _diagram(models, parameter, values, y0, window, first_transient, lyapunov, blocks, progress, output, on_value):
    y = y0
    N = values.size
    rows = _Rows(N, window.periods, lyapunov)
    sweep_store = None
    if output is not None:
        sweep_store = SweepStore(output, _template(rows, parameter, values, models[0], window, first_transient, y0,
                                                   lyapunov, blocks))
    done = N
    begin = 0
    if sweep_store is not None:
        begin = sweep_store.done
        for i in range(begin):
            rows.set(i, sweep_store.read(i))
            if not rows.status[i].ok:  # the stored sweep ended there: nothing more to compute
                rows.message = f"stopped at {parameter} = {values[i]:.10g}: {rows.status[i].value}"
                done = begin = i + 1
                break
        if 0 < begin < done:
            y = rows.final[begin - 1].copy()
    if begin < done:
        from ..execution import Progress

        with stoppable(), Progress(N, "bifurcation", enabled=progress, unit="values") as bar:
            bar.skip(begin)  # values read back from the store count as done
            if begin and on_value is not None:
                on_value(begin)

            def tick(n):
                bar.update(n)
                if on_value is not None:
                    on_value(n)

            done = _sweep(models, values, parameter, begin, y, window, first_transient, lyapunov, blocks, rows,
                          sweep_store, tick)
    message = rows.message or f"swept {N} values of {parameter}"

    def cut(a):
        return None if a is None else a[:done]

    return BifurcationDiagram(
        model=models[0], parameter=parameter, values=values[:done], poincare=cut(rows.poincare),
        period=cut(rows.period), types=tuple(rows.types[:done]), u_max=cut(rows.u_max), u_min=cut(rows.u_min),
        deviation=cut(rows.deviation), final_states=cut(rows.final), status=tuple(rows.status[:done]),
        lyapunov=cut(rows.lyapunov), lyapunov_error=cut(rows.lyapunov_error), u0=float(y0[0]), v0=float(y0[1]),
        first_transient=first_transient, window=window, message=message)


def _sweep(models, values, parameter, begin, y, window, first_transient, lyapunov, blocks, rows, sweep_store,
           progress) -> int:
    """Values begin.. of the sweep into ``rows`` (and the store); returns how many values are done."""
    N = len(models)

    def stored(i):
        if sweep_store is None:
            return f"{i} of {N} values were swept; nothing was stored (give a .zarr store to keep them)"
        return (f"{i} of {N} values are stored in {sweep_store.path}: run the same command with --resume "
                "to continue")

    for i in range(begin, N):
        m = models[i]
        try:
            w = StroboscopicMap(m, window).window(y[0], y[1], transient=first_transient if i == 0 else None,
                                                  variational=lyapunov)
        except Interrupted as exc:  # a stop taken inside the window (the kernels' first compilation)
            raise Interrupted(exc.signum, stored(i)) from None
        row = {"status": w.status, "final": w.y_end}
        if w.status.ok:
            period, mtype, deviation, _, _ = classify_poincare(w.points, w.u_min, w.u_max, tol=window.tol,
                                                               max_period=window.max_period)
            row |= {"poincare": w.points, "period": period or 0, "type": mtype, "u_max": w.u_max,
                    "u_min": w.u_min, "deviation": deviation}
            if lyapunov:
                row["lyapunov"], row["lyapunov_error"], _ = exponents_from_logs(w.logs, m.period, blocks)
        rows.update(i, row)
        if sweep_store is not None:
            sweep_store.write(i, rows.stored(i))
        if not w.status.ok:
            rows.message = f"stopped at {parameter} = {values[i]:.10g}: {w.status.value}"
            return i + 1
        y = w.y_end
        if progress is not None:
            progress(1)
        check(lambda: stored(i + 1))
    if sweep_store is not None:
        sweep_store.finish()
    return N


class _Rows:
    """The sweep's columns, filled value by value (computed, or read back from a store)."""

    def __init__(self, N: int, periods: int, lyapunov: bool):
        self.poincare = np.full((N, periods, 2), np.nan)
        self.period = np.zeros(N, dtype=np.int32)
        self.u_max = np.full(N, np.nan)
        self.u_min = np.full(N, np.nan)
        self.deviation = np.full(N, np.nan)
        self.final = np.full((N, 2), np.nan)
        self.lyapunov = np.full((N, 2), np.nan) if lyapunov else None
        self.lyapunov_error = np.full((N, 2), np.nan) if lyapunov else None
        self.types = [None] * N
        self.status = [Status.SUCCESS] * N
        self.message = ""  # why the sweep stopped early, if it did

    def update(self, i: int, row: dict) -> None:
        self.status[i] = row["status"]
        self.final[i] = row["final"]
        if "poincare" in row:
            self.poincare[i] = row["poincare"]
            self.period[i] = row["period"]
            self.types[i] = row["type"]
            self.u_max[i], self.u_min[i], self.deviation[i] = row["u_max"], row["u_min"], row["deviation"]
        if self.lyapunov is not None and "lyapunov" in row:
            self.lyapunov[i], self.lyapunov_error[i] = row["lyapunov"], row["lyapunov_error"]

    def stored(self, i: int) -> dict:
        """Value i as the store's variables (:mod:`gearpair.encoding`)."""
        row = {"poincare_u": self.poincare[i, :, 0], "poincare_v": self.poincare[i, :, 1], "period": self.period[i],
               "type": np.int8(type_code(self.types[i])), "u_max": self.u_max[i], "u_min": self.u_min[i],
               "deviation": self.deviation[i], "final_u": self.final[i, 0], "final_v": self.final[i, 1],
               "status": np.int8(self.status[i].code)}
        if self.lyapunov is not None:
            row |= {"lyapunov": self.lyapunov[i], "lyapunov_error": self.lyapunov_error[i]}
        return row

    def set(self, i: int, stored: dict) -> None:
        """Value i from the store's variables."""
        row = {"status": Status.from_code(stored["status"]), "final": (stored["final_u"], stored["final_v"])}
        if row["status"].ok:
            row |= {"poincare": np.stack([stored["poincare_u"], stored["poincare_v"]], axis=-1),
                    "period": int(stored["period"]), "type": type_from_code(stored["type"]),
                    "u_max": stored["u_max"], "u_min": stored["u_min"], "deviation": stored["deviation"]}
            if self.lyapunov is not None:
                row |= {"lyapunov": stored["lyapunov"], "lyapunov_error": stored["lyapunov_error"]}
        self.update(i, row)


def _template(rows: _Rows, parameter, values, model, window, first_transient, y0, lyapunov, blocks):
    """The empty store of a sweep, with the fingerprint of everything that decides its values."""
    import xarray as xr

    h = hashlib.sha256()
    h.update(repr((parameter, model, window, first_transient, y0.tolist(), lyapunov, blocks)).encode())
    h.update(np.ascontiguousarray(values, dtype=float).tobytes())
    N = values.size
    data = {}
    for name, value in rows.stored(0).items():
        shape = (N,) + np.shape(value)
        dims = (parameter,) + (("section",) if name.startswith("poincare") else ("exponent",) if np.ndim(value) else ())
        dtype = np.asarray(value).dtype
        fill = 0 if np.issubdtype(dtype, np.integer) else np.nan
        data[name] = (dims, np.full(shape, fill, dtype=dtype), VARIABLE_ATTRS.get(name, {}))
    names = list(data)
    data["done"] = (parameter, np.zeros(N, dtype=np.int8), {"long_name": "1 when the value is stored and verified"})
    data["digest"] = ((parameter, "variable"), np.zeros((N, len(names)), dtype=np.uint64),
                      {"long_name": "blake2b-64 of each variable at the value", "variables": " ".join(names)})
    ds = xr.Dataset(data, coords={parameter: (parameter, values)})
    return describe(ds, model, window, gearpair_result="BifurcationDiagram", parameter=parameter,
                    u0=float(y0[0]), v0=float(y0[1]), first_transient=first_transient, sweep_fingerprint=h.hexdigest())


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
