"""JSON documents of every result: the stable interface of ``gearpair ... --json`` (README tables).

Each function takes a result object and returns plain JSON values; motion types, periods and
statuses are written as :mod:`gearpair.encoding` says (names, ``null`` for none), NaN and
infinity as ``null``.
"""

from __future__ import annotations

import math

import numpy as np

from ..encoding import model_record, number, physical_record, type_name
from ..results import (BasinsOfAttraction, BifurcationDiagram, LyapunovExponents, ParameterMap, SteadyState,
                       Trajectory)

__all__ = ["simulation_document", "orbit_document", "response_document", "bifurcation_document",
           "lyapunov_document", "basins_document", "map_document"]


def _points(P) -> list:
    return [[number(u), number(v)] for u, v in P]


def _pairs(z) -> list:
    return [[number(c.real), number(c.imag)] for c in np.asarray(z, dtype=complex)]


def _window(result) -> dict:
    """The window settings a result was computed with."""
    return result.window.as_dict()


def simulation_document(trajectory: Trajectory, steady: SteadyState | None) -> dict:
    """The JSON document of ``gearpair simulate --json``."""
    doc = {"status": trajectory.status.name.lower(), "message": trajectory.message, "period": None, "type": None,
           "u_max": None, "u_min": None, "amplitude": None, "deviation": None, "best_period": None}
    if steady is not None:
        doc.update(period=steady.period, type=type_name(steady.type), u_max=steady.u_max, u_min=steady.u_min,
                   amplitude=steady.amplitude, deviation=number(steady.deviation), best_period=steady.best_period)
    doc.update(
        poincare=_points(trajectory.poincare),
        t_end=trajectory.t_end,
        final_state=[number(x) for x in trajectory.y_end[:2]],
        crossings_in_window=len(trajectory.crossings.between(trajectory.window_start, math.inf)),
        stats=dict(trajectory.stats),
        **_window(trajectory),
        integrator_used=trajectory.integrator,
        model=model_record(trajectory.model),
    )
    scales = trajectory.model.scales
    if scales is not None and steady is not None:
        doc["physical"] = {
            "x_max_m": float(scales.to_metres(steady.u_max)),
            "x_min_m": float(scales.to_metres(steady.u_min)),
            "amplitude_m": float(scales.to_metres(steady.amplitude)),
            "time_scale_s": scales.time,
            **(physical_record(trajectory.physical) or {}),
        }
    return doc


def orbit_document(orbit) -> dict:
    """The JSON document of ``gearpair orbit --json``."""
    return {
        "converged": orbit.converged,
        "message": orbit.message,
        "u0": orbit.u0,
        "v0": orbit.v0,
        "omega": orbit.omega,
        "period": orbit.period,
        "phase": orbit.phase,
        "type": type_name(orbit.type),
        "u_max": number(orbit.u_max),
        "u_min": number(orbit.u_min),
        "amplitude": number(orbit.amplitude),
        "multipliers": _pairs(orbit.multipliers),
        "stable": orbit.stable if orbit.converged else None,
        "crossing_times": [float(t) for t in orbit.crossing_times],
        "crossing_boundaries": [int(b) for b in orbit.crossing_boundaries],
        "iterations": orbit.iterations,
        "residual": number(orbit.residual),
        "integrator": orbit.integrator,
        "model": model_record(orbit.model),
        **({"physical": physical_record(orbit.physical)} if orbit.physical is not None else {}),
    }


def response_document(diagram) -> dict:
    """The JSON document of ``gearpair response --json``."""
    name = diagram.parameter
    branches = []
    for branch in diagram.branches:
        points = []
        for k in range(len(branch)):
            point = {
                name: float(branch.values[k]),
                "u_max": number(branch.u_max[k]),
                "u_min": number(branch.u_min[k]),
                "amplitude": number(branch.amplitude[k]),
                "type": type_name(branch.types[k]),
                "stable": bool(branch.stable[k]),
            }
            if branch.multipliers.shape[1]:
                point["multipliers"] = _pairs(branch.multipliers[k])
            if np.all(np.isfinite(branch.states[k])):
                point["u0"], point["v0"] = float(branch.states[k, 0]), float(branch.states[k, 1])
            if branch.crossings is not None:
                point["crossings"] = int(branch.crossings[k])
            if branch.physical is not None:
                point["physical"] = physical_record(branch.physical, k)
            points.append(point)
        branches.append({
            "period": branch.period,
            "method": branch.method,
            "integrator": branch.integrator,
            "points": points,
            "special_points": [{"kind": s.kind, name: s.value, "index": s.index, "detail": s.detail}
                               for s in branch.special_points],
            "message": branch.message,
        })
    doc = {"parameter": name, "start": diagram.start, "stop": diagram.stop, "method": diagram.method,
           "message": diagram.message, "complete": diagram.complete, "budget": list(diagram.budget),
           "seeds": None if diagram.seeds is None else {k: int(v) for k, v in diagram.seeds.items()},
           "branches": branches, "model": model_record(diagram.model)}
    if diagram.overlay is not None:
        doc["direct_integration"] = [
            {name: float(x), "u_max": number(a), "u_min": number(b), "amplitude": number(c),
             "period": None if not np.isfinite(n) else int(n)}
            for x, a, b, c, n in zip(*(diagram.overlay[k] for k in ("values", "u_max", "u_min", "amplitude", "period")))
        ]
    return doc


def bifurcation_document(diagram: BifurcationDiagram) -> dict:
    """The JSON document of ``gearpair bifurcation --json``."""
    points = []
    for i in range(len(diagram)):
        point = {
            diagram.parameter: float(diagram.values[i]),
            "period": None if np.ma.is_masked(diagram.period[i]) else int(diagram.period[i]) or None,
            "type": type_name(diagram.types[i]),
            "u_max": number(diagram.u_max[i]),
            "u_min": number(diagram.u_min[i]),
            "deviation": number(diagram.deviation[i]),
            "status": None if diagram.status[i] is None else diagram.status[i].name.lower(),  # None: never computed
            "poincare": _points(diagram.poincare[i]),
        }
        if diagram.lyapunov is not None:
            point["lyapunov"] = [number(x) for x in diagram.lyapunov[i]]
            point["lyapunov_error"] = [number(x) for x in diagram.lyapunov_error[i]]
        if diagram.physical is not None:
            point["physical"] = physical_record(diagram.physical, i)
        points.append(point)
    return {
        "parameter": diagram.parameter,
        "message": diagram.message,
        "complete": diagram.complete and all(s.ok for s in diagram.status),
        "changes": [{"between": list(c["between"]), "from": c["from"], "to": c["to"]} for c in diagram.changes()],
        "points": points,
        "u0": diagram.u0, "v0": diagram.v0, "first_transient": diagram.first_transient,
        **_window(diagram),
        "model": model_record(diagram.model),
    }


def lyapunov_document(result: LyapunovExponents) -> dict:
    """The JSON document of ``gearpair lyapunov --json``."""
    return {
        "status": result.status.name.lower(),
        "message": result.message,
        "exponents": [number(x) for x in result.exponents],
        "error": [number(x) for x in result.error],
        "sum": number(result.sum),
        "minus_two_zeta": -2.0 * result.model.zeta,
        "blocks": result.blocks,
        "u0": result.u0, "v0": result.v0,
        **_window(result),
        "final_state": [number(x) for x in result.final_state],
        "model": model_record(result.model),
    }


def basins_document(basins: BasinsOfAttraction) -> dict:
    """The JSON summary of ``gearpair basins --json``: the attractors and their shares."""
    return {
        "complete": basins.complete,  # False: the shares are of the computed points
        "attractors": [{
            "label": a.label, "period": a.period, "type": type_name(a.type),
            "fraction": a.fraction, "u_max": number(a.u_max), "u_min": number(a.u_min),
            "poincare": _points(a.points),
        } for a in basins.attractors],
        "grid": {"u0": [float(basins.u0[0]), float(basins.u0[-1]), len(basins.u0)],
                 "v0": [float(basins.v0[0]), float(basins.v0[-1]), len(basins.v0)]},
        **_window(basins),
        "model": model_record(basins.model),
    }


def map_document(pmap: ParameterMap) -> dict:
    """The JSON summary of ``gearpair map --json``: shares per period and type, λ1 range."""
    # Shares of the computed points (all of them, unless read from an unfinished store).
    done = np.ones(pmap.period.shape, bool) if pmap.computed is None else np.asarray(pmap.computed, bool)
    n = int(done.sum())
    periods, counts = np.unique(np.ma.getdata(pmap.period)[done], return_counts=True)
    names = np.array([type_name(t) or "none" for t in pmap.types[done]])
    types, tcounts = np.unique(names, return_counts=True)
    doc = {
        "parameters": list(pmap.parameters),
        "grid": {name: [float(v[0]), float(v[-1]), len(v)] for name, v in zip(pmap.parameters, pmap.values)},
        "period_fractions": {str(int(p)) if p else "not_periodic": c / n for p, c in zip(periods, counts)},
        "type_fractions": {str(t): c / n for t, c in zip(types, tcounts)},
        "complete": pmap.complete,
        "failed": sum(not s.ok for s in pmap.status[done]),
        "u0": pmap.u0, "v0": pmap.v0,
        **_window(pmap),
        "model": model_record(pmap.model),
    }
    if pmap.lyapunov is not None:
        lam = pmap.lyapunov[np.isfinite(pmap.lyapunov)]
        doc["lyapunov_max"] = {"min": number(lam.min()) if lam.size else None,
                               "max": number(lam.max()) if lam.size else None,
                               "positive_fraction": float(np.count_nonzero(lam > 0) / n)}
    return doc
