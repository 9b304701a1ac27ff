"""JSON documents (a stable interface) and data files of the global-dynamics results.

Data files are labelled datasets (xarray): ``.nc`` is NetCDF classic through scipy,
``.zarr`` a Zarr store; ``.csv`` a flat table. Motion types are stored as small integers
(0: none, 1..4: I..IV, the ``flag_meanings`` attribute says so), which every format holds.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..io import model_document
from ..results import BasinsOfAttraction, BifurcationDiagram, LyapunovExponents, MotionType, ParameterMap

__all__ = ["STORE_SUFFIXES", "check_store_path", "bifurcation_document", "lyapunov_document",
           "basins_document", "map_document", "diagram_dataset", "save_diagram", "save_lyapunov",
           "type_codes", "TYPE_NAMES", "model_attributes"]

STORE_SUFFIXES = (".csv", ".nc", ".zarr")
TYPE_NAMES = ("", "I", "II", "III", "IV")
_CODE = {None: 0, MotionType.I: 1, MotionType.II: 2, MotionType.III: 3, MotionType.IV: 4}


def check_store_path(path, suffixes=STORE_SUFFIXES) -> Path:
    """Refuse a data file name whose format is unknown, before any work is done."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise ValueError(f"--out must end in {', '.join(suffixes)}, got {str(path)!r}")
    return path


def _number(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def type_codes(types) -> np.ndarray:
    """Motion types (MotionType or None) as int8 codes 0..4."""
    return np.array([_CODE[t] for t in types], dtype=np.int8)


def model_attributes(model) -> dict:
    """The model's parameters as flat numeric attributes (NetCDF classic holds no nesting)."""
    attrs = {}
    for key, value in model_document(model).items():
        if key == "paper":
            attrs |= {f"paper_{k}": np.asarray(v, dtype=float) for k, v in value.items() if v is not None}
        else:
            attrs[key] = np.asarray(value, dtype=float)
    return attrs


# --------------------------------------------------------------------------- bifurcation


def bifurcation_document(diagram: BifurcationDiagram) -> dict:
    """The JSON document of ``gearpair bifurcation --json`` (fields documented in README)."""
    points = []
    for i in range(len(diagram)):
        t = diagram.types[i]
        point = {
            diagram.parameter: float(diagram.values[i]),
            "period": int(diagram.period[i]) or None,
            "type": t.value if t is not None else None,
            "u_max": _number(diagram.u_max[i]),
            "u_min": _number(diagram.u_min[i]),
            "deviation": _number(diagram.deviation[i]),
            "status": diagram.status[i].name.lower(),
            "poincare": [[_number(u), _number(v)] for u, v in diagram.poincare[i]],
        }
        if diagram.lyapunov is not None:
            point["lyapunov"] = [_number(x) for x in diagram.lyapunov[i]]
            point["lyapunov_error"] = [_number(x) for x in diagram.lyapunov_error[i]]
        points.append(point)
    from .bifurcation import cascade

    return {
        "parameter": diagram.parameter,
        "message": diagram.message,
        "complete": all(s.ok for s in diagram.status),
        "changes": [{"between": list(c["between"]), "from": c["from"], "to": c["to"]} for c in cascade(diagram)],
        "points": points,
        "u0": diagram.u0, "v0": diagram.v0, "phase": diagram.phase,
        "transient": diagram.transient, "periods": diagram.periods,
        "rtol": diagram.rtol, "atol": diagram.atol, "tol": diagram.tol,
        "model": model_document(diagram.model),
    }


def diagram_dataset(diagram: BifurcationDiagram):
    """The diagram as an xarray Dataset with dimensions (point, section[, exponent])."""
    import xarray as xr

    name = diagram.parameter
    data = {
        "poincare_u": (("point", "section"), diagram.poincare[:, :, 0]),
        "poincare_v": (("point", "section"), diagram.poincare[:, :, 1]),
        "period": ("point", diagram.period.astype(np.int32), {"long_name": "period n of the Poincaré sequence, 0 if not periodic"}),
        "type": ("point", type_codes(diagram.types), {"flag_values": np.arange(5, dtype=np.int8),
                                                       "flag_meanings": "none I II III IV"}),
        "u_max": ("point", diagram.u_max),
        "u_min": ("point", diagram.u_min),
        "deviation": ("point", diagram.deviation),
        "final_u": ("point", diagram.final_states[:, 0]),
        "final_v": ("point", diagram.final_states[:, 1]),
        "status": ("point", np.array([s.name.lower() != "success" for s in diagram.status], dtype=np.int8),
                   {"long_name": "0: integration reached the end, 1: stopped"}),
    }
    if diagram.lyapunov is not None:
        data["lyapunov"] = (("point", "exponent"), diagram.lyapunov)
        data["lyapunov_error"] = (("point", "exponent"), diagram.lyapunov_error)
    attrs = model_attributes(diagram.model) | {
        "parameter": name, "u0": diagram.u0, "v0": diagram.v0, "phase": diagram.phase,
        "transient": diagram.transient, "periods": diagram.periods, "rtol": diagram.rtol,
        "atol": diagram.atol, "tol": diagram.tol, "message": diagram.message,
    }
    return xr.Dataset(data, coords={name: ("point", diagram.values)}, attrs=attrs)


def _write_dataset(ds, path: Path) -> None:
    if path.suffix.lower() == ".zarr":
        ds.to_zarr(path, mode="w", consolidated=False)
    else:
        ds.to_netcdf(path, engine="scipy")


def save_diagram(diagram: BifurcationDiagram, path) -> Path:
    """Write the diagram: ``.csv`` one row per Poincaré point, ``.nc`` / ``.zarr`` the dataset."""
    path = check_store_path(path)
    if path.suffix.lower() == ".csv":
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow([diagram.parameter, "section", "u", "v", "period", "type", "u_max", "u_min"])
            for i in range(len(diagram)):
                t = diagram.types[i]
                for k, (u, v) in enumerate(diagram.poincare[i]):
                    writer.writerow([repr(float(diagram.values[i])), k, repr(float(u)), repr(float(v)),
                                     int(diagram.period[i]), t.value if t else "",
                                     repr(float(diagram.u_max[i])), repr(float(diagram.u_min[i]))])
        return path
    _write_dataset(diagram_dataset(diagram), path)
    return path


# --------------------------------------------------------------------------- Lyapunov


def lyapunov_document(result: LyapunovExponents) -> dict:
    """The JSON document of ``gearpair lyapunov --json`` (fields documented in README)."""
    return {
        "status": result.status.name.lower(),
        "message": result.message,
        "exponents": [_number(x) for x in result.exponents],
        "error": [_number(x) for x in result.error],
        "sum": _number(result.sum),
        "minus_two_zeta": -2.0 * result.model.zeta,
        "blocks": result.blocks,
        "u0": result.u0, "v0": result.v0, "phase": result.phase,
        "transient": result.transient, "periods": result.periods,
        "rtol": result.rtol, "atol": result.atol,
        "final_state": [_number(x) for x in result.final_state],
        "model": model_document(result.model),
    }


def save_lyapunov(result: LyapunovExponents, path) -> Path:
    """Write the running estimates: one row (or entry) per sampled period."""
    path = check_store_path(path)
    k = np.arange(1, result.periods + 1)
    if path.suffix.lower() == ".csv":
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(["period", "lambda1", "lambda2", "poincare_u", "poincare_v"])
            for row in zip(k, result.history[:, 0], result.history[:, 1], result.poincare[:, 0], result.poincare[:, 1]):
                writer.writerow([int(row[0])] + [repr(float(x)) for x in row[1:]])
        return path
    import xarray as xr

    ds = xr.Dataset(
        {"lambda1": ("period", result.history[:, 0]), "lambda2": ("period", result.history[:, 1]),
         "poincare_u": ("period", result.poincare[:, 0]), "poincare_v": ("period", result.poincare[:, 1])},
        coords={"period": k},
        attrs=model_attributes(result.model) | {"exponents": result.exponents, "error": result.error,
                                                "transient": result.transient, "phase": result.phase})
    _write_dataset(ds, path)
    return path


# --------------------------------------------------------------------------- basins and maps


def basins_document(basins: BasinsOfAttraction) -> dict:
    """The JSON summary of ``gearpair basins --json``: the attractors and their shares."""
    return {
        "attractors": [{
            "label": a.label, "period": a.period, "type": a.type.value if a.type else None,
            "fraction": a.fraction, "u_max": _number(a.u_max), "u_min": _number(a.u_min),
            "poincare": [[_number(u), _number(v)] for u, v in a.points],
        } for a in basins.attractors],
        "grid": {"u0": [float(basins.u0[0]), float(basins.u0[-1]), len(basins.u0)],
                 "v0": [float(basins.v0[0]), float(basins.v0[-1]), len(basins.v0)]},
        "phase": basins.phase, "transient": basins.transient, "periods": basins.periods,
        "rtol": basins.rtol, "atol": basins.atol, "tol": basins.tol,
        "model": model_document(basins.model),
    }


def map_document(pmap: ParameterMap) -> dict:
    """The JSON summary of ``gearpair map --json``: counts per period and type, λ1 range."""
    periods, counts = np.unique(pmap.period, return_counts=True)
    types, tcounts = np.unique(pmap.types, return_counts=True)
    n = pmap.period.size
    doc = {
        "parameters": list(pmap.parameters),
        "grid": {name: [float(v[0]), float(v[-1]), len(v)] for name, v in zip(pmap.parameters, pmap.values)},
        "period_fractions": {str(int(p)) if p else "not_periodic": c / n for p, c in zip(periods, counts)},
        "type_fractions": {str(t) if t else "none": c / n for t, c in zip(types, tcounts)},
        "failed": int(np.count_nonzero(pmap.status)),
        "u0": pmap.u0, "v0": pmap.v0, "phase": pmap.phase,
        "transient": pmap.transient, "periods": pmap.periods,
        "rtol": pmap.rtol, "atol": pmap.atol, "tol": pmap.tol,
        "model": model_document(pmap.model),
    }
    if pmap.lyapunov is not None:
        lam = pmap.lyapunov[np.isfinite(pmap.lyapunov)]
        doc["lyapunov_max"] = {"min": _number(lam.min()) if lam.size else None,
                               "max": _number(lam.max()) if lam.size else None,
                               "positive_fraction": float(np.count_nonzero(lam > 0) / n)}
    return doc
