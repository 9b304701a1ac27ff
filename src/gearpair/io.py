"""Saving result objects: JSON documents (a stable interface), CSV and NetCDF files."""

from __future__ import annotations

import csv
import math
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


def check_data_path(path: str | Path) -> Path:
    """Refuse a data file name whose format is unknown, before any work is done."""
    path = Path(path)
    if path.suffix.lower() not in DATA_SUFFIXES:
        raise ValueError(f"--out must end in {' or '.join(DATA_SUFFIXES)}, got {str(path)!r}")
    return path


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
