"""Saving result objects: JSON documents (a stable interface), CSV and NetCDF files."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from .model import GearPair
from .results import SteadyState, Trajectory

__all__ = ["DATA_SUFFIXES", "check_data_path", "model_document", "simulation_document", "save_trajectory"]

DATA_SUFFIXES = (".csv", ".nc")


def _number(x: float) -> float | None:
    """JSON has no NaN or infinity; they become null."""
    x = float(x)
    return x if math.isfinite(x) else None


def check_writable(option: str, path: Path) -> Path:
    """Refuse, before any work, an output whose folder does not exist or cannot be written."""
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ValueError(f"{option} must be in an existing folder, got {str(path)!r}")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option} must be in a writable folder, got {str(path)!r}")
    return path


def check_data_path(path: str | Path) -> Path:
    """Refuse a data file name whose format is unknown, before any work is done."""
    path = Path(path)
    if path.suffix.lower() not in DATA_SUFFIXES:
        raise ValueError(f"--out must end in {' or '.join(DATA_SUFFIXES)}, got {str(path)!r}")
    return check_writable("--out", path)


def model_document(model: GearPair) -> dict:
    """The model's parameters as plain JSON values."""
    doc = {
        "zeta": model.zeta,
        "omega": model.omega,
        "f0": model.f0,
        "stiffness_cos": list(model.stiffness_cos),
        "stiffness_sin": list(model.stiffness_sin),
        "forcing_cos": list(model.forcing_cos),
        "forcing_sin": list(model.forcing_sin),
    }
    if model.paper:
        doc["paper"] = dict(model.paper)
    return doc


def simulation_document(trajectory: Trajectory, steady: SteadyState | None) -> dict:
    """The JSON document of ``gearpair simulate --json`` (fields documented in README)."""
    doc = {
        "status": trajectory.status.name.lower(),
        "message": trajectory.message,
        "period": None,
        "type": None,
        "u_max": None,
        "u_min": None,
        "amplitude": None,
        "deviation": None,
        "best_period": None,
    }
    if steady is not None:
        doc.update(
            period=steady.period,
            type=steady.type.value if steady.type is not None else None,
            u_max=steady.u_max,
            u_min=steady.u_min,
            amplitude=steady.amplitude,
            deviation=_number(steady.deviation),
            best_period=steady.best_period,
        )
    doc.update(
        poincare=[[_number(u), _number(v)] for u, v in trajectory.poincare],
        phase=trajectory.phase,
        t_end=trajectory.t_end,
        final_state=[_number(x) for x in trajectory.y_end[:2]],
        crossings_in_window=len(trajectory.crossings.between(trajectory.window_start, math.inf)),
        stats=dict(trajectory.stats),
        transient=trajectory.transient,
        periods=trajectory.periods,
        rtol=trajectory.rtol,
        atol=trajectory.atol,
        model=model_document(trajectory.model),
    )
    scales = trajectory.model.scales
    if scales is not None and steady is not None:
        doc["physical"] = {
            "x_max_m": float(scales.to_metres(steady.u_max)),
            "x_min_m": float(scales.to_metres(steady.u_min)),
            "amplitude_m": float(scales.to_metres(steady.amplitude)),
            "time_scale_s": scales.time,
        }
    return doc


def _columns(trajectory: Trajectory) -> dict[str, np.ndarray]:
    cols = {"t": trajectory.t, "u": trajectory.u, "v": trajectory.v}
    scales = trajectory.model.scales
    if scales is not None:
        model = trajectory.model
        cols["t_s"] = np.asarray(scales.to_seconds(trajectory.t))
        cols["x_m"] = np.asarray(scales.to_metres(trajectory.u))
        cols["mesh_force_N"] = np.asarray(
            scales.mesh_force(trajectory.u, trajectory.v, model.w(trajectory.t), model.zeta))
    return cols


def save_trajectory(trajectory: Trajectory, path: str | Path) -> Path:
    """Write the window's samples (and, in NetCDF, the Poincaré points and crossings).

    CSV: one row per dense sample, columns t, u, v (and t_s, x_m, mesh_force_N for a
    physical model). NetCDF (classic format, via scipy): the same plus variables
    ``poincare_t``, ``poincare_u``, ``poincare_v``, ``crossing_t``, ``crossing_boundary``,
    ``crossing_v`` and the model's parameters as global attributes.
    """
    path = check_data_path(path)
    cols = _columns(trajectory)
    if path.suffix.lower() == ".csv":
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(cols)
            writer.writerows(zip(*(c.tolist() for c in cols.values())))
        return path
    from scipy.io import netcdf_file

    window = trajectory.crossings.between(trajectory.window_start, math.inf)
    with netcdf_file(path, "w") as nc:
        # Attributes as float64 arrays: scipy would store a bare Python float as float32.
        attributes = {k: v for k, v in model_document(trajectory.model).items() if k != "paper"}
        attributes |= {f"paper_{k}": v for k, v in (trajectory.model.paper or {}).items() if v is not None}
        attributes |= {"transient": trajectory.transient, "periods": trajectory.periods, "phase": trajectory.phase}
        for key, value in attributes.items():
            setattr(nc, key, np.atleast_1d(np.asarray(value, dtype=np.float64)))
        nc.createDimension("time", len(trajectory.t))
        nc.createDimension("section", trajectory.poincare.shape[0])
        nc.createDimension("crossing", len(window))
        for name, values in cols.items():
            nc.createVariable(name, "d", ("time",))[:] = values
        nc.createVariable("poincare_t", "d", ("section",))[:] = trajectory.poincare_t
        nc.createVariable("poincare_u", "d", ("section",))[:] = trajectory.poincare[:, 0]
        nc.createVariable("poincare_v", "d", ("section",))[:] = trajectory.poincare[:, 1]
        nc.createVariable("crossing_t", "d", ("crossing",))[:] = window.t
        nc.createVariable("crossing_boundary", "i", ("crossing",))[:] = window.boundary.astype(np.int32)
        nc.createVariable("crossing_v", "d", ("crossing",))[:] = window.velocity
    return path


def _pairs(z) -> list:
    return [[_number(c.real), _number(c.imag)] for c in np.asarray(z, dtype=complex)]


def orbit_document(orbit) -> dict:
    """The JSON document of ``gearpair orbit --json`` (fields documented in README)."""
    return {
        "converged": orbit.converged,
        "message": orbit.message,
        "u0": orbit.u0,
        "v0": orbit.v0,
        "omega": orbit.omega,
        "period": orbit.period,
        "phase": orbit.phase,
        "type": str(orbit.type) if orbit.type is not None else None,
        "u_max": _number(orbit.u_max),
        "u_min": _number(orbit.u_min),
        "amplitude": _number(orbit.amplitude),
        "multipliers": _pairs(orbit.multipliers),
        "stable": orbit.stable if orbit.converged else None,
        "crossing_times": [float(t) for t in orbit.crossing_times],
        "crossing_boundaries": [int(b) for b in orbit.crossing_boundaries],
        "iterations": orbit.iterations,
        "residual": _number(orbit.residual),
        "model": model_document(orbit.model),
    }


def response_document(diagram) -> dict:
    """The JSON document of ``gearpair response --json`` (fields documented in README)."""
    name = diagram.parameter
    branches = []
    for branch in diagram.branches:
        points = []
        for k in range(len(branch)):
            point = {
                name: float(branch.values[k]),
                "u_max": _number(branch.u_max[k]),
                "u_min": _number(branch.u_min[k]),
                "amplitude": _number(branch.amplitude[k]),
                "type": str(branch.types[k]) if branch.types[k] is not None else None,
                "stable": bool(branch.stable[k]),
            }
            if branch.multipliers.shape[1]:
                point["multipliers"] = _pairs(branch.multipliers[k])
            if np.all(np.isfinite(branch.states[k])):
                point["u0"], point["v0"] = float(branch.states[k, 0]), float(branch.states[k, 1])
            points.append(point)
        branches.append({
            "period": branch.period,
            "method": branch.method,
            "points": points,
            "special_points": [{"kind": s.kind, name: s.value, "index": s.index, "detail": s.detail}
                               for s in branch.special_points],
            "message": branch.message,
        })
    doc = {"parameter": name, "start": diagram.start, "stop": diagram.stop, "method": diagram.method,
           "message": diagram.message, "branches": branches, "model": model_document(diagram.model)}
    if diagram.overlay is not None:
        doc["direct_integration"] = [
            {name: float(x), "u_max": _number(a), "u_min": _number(b), "amplitude": _number(c),
             "period": None if not np.isfinite(n) else int(n)}
            for x, a, b, c, n in zip(*(diagram.overlay[k] for k in ("values", "u_max", "u_min", "amplitude", "period")))
        ]
    return doc


def save_response(diagram, path: str | Path) -> Path:
    """Write a response diagram's branches, one row per point (CSV) or as NetCDF variables.

    Columns: branch, period, method, the parameter, u_max, u_min, amplitude, type, stable,
    |multiplier 1|, |multiplier 2|, u0, v0.
    """
    path = check_data_path(path)
    rows = []
    for i, b in enumerate(diagram.branches):
        mods = np.abs(b.multipliers) if b.multipliers.shape[1] else np.full((len(b), 2), np.nan)
        for k in range(len(b)):
            rows.append([i, b.period, b.method, float(b.values[k]), float(b.u_max[k]), float(b.u_min[k]),
                         float(b.amplitude[k]), str(b.types[k]), int(b.stable[k]), float(mods[k, 0]),
                         float(mods[k, 1]), float(b.states[k, 0]), float(b.states[k, 1])])
    header = ["branch", "period", "method", diagram.parameter, "u_max", "u_min", "amplitude", "type",
              "stable", "abs_multiplier_1", "abs_multiplier_2", "u0", "v0"]
    if path.suffix.lower() == ".csv":
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows(rows)
        return path
    from scipy.io import netcdf_file

    with netcdf_file(path, "w") as nc:
        nc.parameter = diagram.parameter
        nc.method = diagram.method
        nc.createDimension("point", len(rows))
        for j, name in enumerate(header):
            if name in ("method", "type"):
                continue
            kind = "i" if name in ("branch", "period", "stable") else "d"
            nc.createVariable(name, kind, ("point",))[:] = np.array([r[j] for r in rows], dtype=float)
        type_codes = {"I": 1, "II": 2, "III": 3, "IV": 4}
        nc.createVariable("type", "i", ("point",))[:] = np.array([type_codes.get(r[7], 0) for r in rows])
        nc.type_codes = "0 none, 1 I, 2 II, 3 III, 4 IV"
    return path
