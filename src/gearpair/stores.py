"""Resumable Zarr stores: results written as they are computed, read back after an interruption.

Two kinds, one layout rule: every variable is laid out over the job's points, with a done flag
per unit of work (a chunk of grid rows, or one value of a sweep) written *after* its data, so a
unit cut short is computed again. The store's attributes carry a fingerprint of the job
(points, model, settings): a store made for another job is never resumed, and an existing
store is never overwritten.

- :class:`GridStore` — basins and parameter maps (:mod:`gearpair.dynamics.grid`).
- :class:`SweepStore` — orbit diagrams, value by value (:mod:`gearpair.dynamics.bifurcation`).

Variables follow :mod:`gearpair.encoding`: period int32 (0 not periodic), motion type and
status int8 codes with their flag attributes.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .encoding import PERIOD_ATTRS, STATUS_ATTRS, TYPE_ATTRS

__all__ = ["GridStore", "SweepStore", "VARIABLE_ATTRS"]

VARIABLE_ATTRS = {"period": PERIOD_ATTRS, "type": TYPE_ATTRS, "status": STATUS_ATTRS,
                  "lyapunov": {"long_name": "Lyapunov exponents, largest first, per unit time"}}


def _refuse_existing(path: Path, resume: bool) -> bool:
    """Whether ``path`` holds a store to resume; an existing one without ``resume`` is refused."""
    if path.exists() and not resume:
        raise ValueError(f"store {str(path)!r} exists: pass --resume to continue it, or remove it")
    return path.exists()


def _check_fingerprint(path: Path, key: str, fingerprint: str, what: str) -> dict:
    import xarray as xr

    with xr.open_zarr(path, consolidated=False) as old:
        if old.attrs.get(key) != fingerprint:
            raise ValueError(f"store {str(path)!r} holds a different {what} (other points, model or settings): "
                             "cannot resume it")
        return dict(old.attrs)


class GridStore:
    """A grid job's store: variables over the two axes, chunks of ``rows`` rows of the first.

    Parameters
    ----------
    path : path
        A ``.zarr`` folder.
    template : xarray.Dataset
        The variables (filled with their fill values), coordinates and attributes, including
        ``job_fingerprint``; from :func:`gearpair.dynamics.grid.template`.
    encoding : dict
        Zarr chunking per variable.
    rows : int
        Rows per chunk, for a new store (an existing one keeps its own).
    resume : bool
        Continue an existing store made for the same job.
    """

    def __init__(self, path, template, encoding, rows: int, resume: bool):
        import zarr

        self.path = Path(path)
        if _refuse_existing(self.path, resume):
            attrs = _check_fingerprint(self.path, "job_fingerprint", template.attrs["job_fingerprint"], "job")
            self.rows = int(attrs["rows_per_chunk"])
        else:
            self.rows = rows
            template.attrs["rows_per_chunk"] = rows
            template.to_zarr(self.path, mode="w-", encoding=encoding, consolidated=False)
        self.group = zarr.open_group(str(self.path), mode="r+")
        self.done = self.group["chunk_done"][:].astype(bool)

    def write(self, k: int, r0: int, r1: int, result: dict, n2: int) -> None:
        """Store chunk k (rows r0..r1) and then its done flag."""
        for name, values in result.items():
            self.group[name][r0:r1] = values.reshape((r1 - r0, n2) + values.shape[1:])
        self.group["chunk_done"][k] = 1
        self.done[k] = True

    def load(self):
        import xarray as xr

        with xr.open_zarr(self.path, consolidated=False) as ds:
            return ds.load()


def chunk_flags(n_rows: int, rows: int, axis: str) -> tuple:
    """The ``chunk_done`` variable of a grid of ``n_rows`` rows in chunks of ``rows``."""
    return ("chunk", np.zeros(math.ceil(n_rows / rows), dtype=np.int8),
            {"long_name": f"1 when rows [k*{rows}, (k+1)*{rows}) of {axis} are stored"})


class SweepStore:
    """An orbit diagram's store, written value by value, with a ``done`` flag per value.

    Parameters
    ----------
    path : path
        A ``.zarr`` folder.
    template : xarray.Dataset
        Variables over ``point`` (and ``section``, ``exponent``) with the ``sweep_fingerprint``
        attribute; a new store is made from it.
    resume : bool
        Continue an existing store made for the same sweep.
    """

    def __init__(self, path, template, resume: bool):
        import zarr

        self.path = Path(path)
        if self.path.suffix.lower() != ".zarr":
            raise ValueError(f"a resumable sweep store must end in .zarr, got {str(self.path)!r}")
        if _refuse_existing(self.path, resume):
            _check_fingerprint(self.path, "sweep_fingerprint", template.attrs["sweep_fingerprint"], "sweep")
        else:
            encoding = {name: {"chunks": (1,) + template[name].shape[1:]} for name in template.data_vars}
            template.to_zarr(self.path, mode="w-", encoding=encoding, consolidated=False)
        self.group = zarr.open_group(str(self.path), mode="r+")
        self.names = [name for name in template.data_vars if name != "done"]
        flags = self.group["done"][:]
        self.done = int(np.argmin(flags)) if not flags.all() else int(flags.size)

    def read(self, i: int) -> dict:
        """Every variable at value i."""
        return {name: self.group[name][i] for name in self.names}

    def write(self, i: int, row: dict) -> None:
        """Store value i, then its done flag: a value cut short is recomputed."""
        for name, value in row.items():
            self.group[name][i] = value
        self.group["done"][i] = 1
