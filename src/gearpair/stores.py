"""Resumable Zarr stores that prove their contents.

Results are written as they are computed, unit by unit (a chunk of grid rows, or one value of a
sweep), and read back after an interruption. A unit counts as done only when its data, a digest
of that data (blake2b, 8 bytes, one per unit and variable) and its done flag are all present and
agree: the flag is written last, and ``--resume`` recomputes the digest of every done unit from
what the store holds. A unit whose data was lost or altered (a deleted or truncated chunk) is
computed again and reported; a store whose layout is broken (a variable gone) is refused, naming
it. The store's attributes carry a fingerprint of the job (points, model, settings), the
gearpair version, and whether it is complete.

What defines the result besides the units' data (every global attribute but ``complete`` and
``history``: the model, the settings, the fingerprint; each array's dtype, layout and attributes;
the values of the coordinates) is digested item by item when the store is created
(:data:`DEFINITION_ATTR`) and checked by ``--resume`` and by ``gearpair.open``
(:func:`verify_store`): an edited model, a scaled coordinate or a changed dtype is refused,
naming it. The same function checks the units for both; ``--resume`` computes a unit that fails
again, ``gearpair.open`` refuses the store naming the array and unit.

- :class:`GridStore` — basins and parameter maps (:mod:`gearpair.dynamics.grid`).
- :class:`SweepStore` — orbit diagrams, value by value (:mod:`gearpair.dynamics.bifurcation`).

Variables follow :mod:`gearpair.encoding`: period int32 (0 not periodic), motion type and
status int8 codes with their flag attributes. Where the store goes is decided by
:class:`gearpair.output.Output` (checked before any work; a new store is laid out under a
temporary name and renamed into place before the first unit is computed).
"""

from __future__ import annotations

import hashlib
import json
import warnings
from pathlib import Path

import numpy as np

from .encoding import PERIOD_ATTRS, STATUS_ATTRS, TYPE_ATTRS
from .output import STORE_MARKER, Output

__all__ = ["GridStore", "SweepStore", "StoreError", "StoreWarning", "VARIABLE_ATTRS", "as_output", "verify_store",
           "StoreCheck", "DEFINITION_ATTR"]

# Zarr format 2: consolidated metadata (.zmetadata) is part of it, so xr.open_zarr reads a store
# in one request and without a warning; format 3 has no consolidation in its specification yet.
ZARR_FORMAT = 2

VARIABLE_ATTRS = {"period": PERIOD_ATTRS, "type": TYPE_ATTRS, "status": STATUS_ATTRS,
                  "lyapunov": {"long_name": "Lyapunov exponents, largest first, per unit time"}}


class StoreError(RuntimeError):
    """A store cannot be used: its layout is broken (another job's store is a ValueError)."""


class StoreWarning(UserWarning):
    """A unit of a store did not verify and is computed again."""


def as_output(store, suffixes, *, resume: bool = False, overwrite: bool = False) -> Output:
    """``store`` as an :class:`Output` (a path is checked here; an Output was checked by its maker)."""
    if isinstance(store, Output):
        return store
    return Output(store, suffixes, "store", resume=resume, overwrite=overwrite)


# The attribute holding the digests of what defines a store's result (item -> 16 hex digits).
DEFINITION_ATTR = "gearpair_definition"
# Not part of the definition: whether it is complete (it changes), and the command line that made
# it (provenance: two stores of one job made by two command lines hold the same result).
_MUTABLE_ATTRS = {"complete", "history", DEFINITION_ATTR}


def _hex(data) -> str:
    if isinstance(data, str):
        data = data.encode()
    return hashlib.blake2b(data, digest_size=8).hexdigest()


def _json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        return {}


def _definition(path: Path, group, values_of) -> dict:
    """The digests of what defines a store's result, read from its files as they are: each
    global attribute (but ``complete`` and ``history``), each array's dtype, layout (shape, chunks, compressor,
    fill value) and attributes, and the values of the arrays named in ``values_of`` (the
    coordinates: the data are digested unit by unit)."""
    out = {}
    for key, value in sorted(_json(path / ".zattrs").items()):
        if key not in _MUTABLE_ATTRS:
            out[f"attribute {key}"] = _hex(json.dumps(value, sort_keys=True))
    for name in sorted(group.array_keys()):
        meta = _json(path / name / ".zarray")
        out[f"dtype of {name}"] = _hex(json.dumps(meta.get("dtype")))
        out[f"layout of {name}"] = _hex(json.dumps({k: v for k, v in meta.items() if k != "dtype"}, sort_keys=True))
        out[f"attributes of {name}"] = _hex(json.dumps(_json(path / name / ".zattrs"), sort_keys=True))
        if name in values_of:
            out[f"values of {name}"] = _hex(np.ascontiguousarray(group[name][...]).tobytes())
    return out


def _check_definition(path: Path, group, action: str) -> bool:
    """Refuse a store whose defining metadata changed since it was created, naming what changed.
    False (and a warning) for a store made before gearpair kept these digests."""
    stored = group.attrs.get(DEFINITION_ATTR)
    if not isinstance(stored, dict):
        warnings.warn(f"store {path} was made by an older gearpair: its metadata (model, settings, coordinates, "
                      "dtypes) cannot be verified", StoreWarning, stacklevel=3)
        return False
    values_of = {k[len("values of "):] for k in stored if k.startswith("values of ")}
    try:
        with warnings.catch_warnings():  # zarr warns of a folder that is no array: said below
            warnings.simplefilter("ignore")
            now = _definition(path, group, values_of)
    except Exception as exc:  # noqa: BLE001 - a coordinate chunk that fails to decode
        raise StoreError(f"store {path} is damaged: its metadata cannot be read ({type(exc).__name__}); "
                         f"{action}") from None
    gone = [k[len("dtype of "):] for k in stored if k.startswith("dtype of ") and k not in now]
    if gone:
        raise StoreError(f"store {path} is damaged: its array {gone[0]!r} is missing; {action}")
    # The files first (what gearpair reads); when they are as created, the copy xarray reads.
    changed = [k for k, v in stored.items() if now.get(k) != v] or _consolidated_differs(path, stored)
    if changed:
        more = f" and {len(changed) - 3} more" if len(changed) > 3 else ""
        raise StoreError(f"store {path} is not what it was created with: the {', the '.join(changed[:3])}{more} "
                         f"changed; {action}")
    return True


class _Reader:
    """An array read whole when its chunks decode (one request), else unit by unit: a damaged
    chunk then fails only the units it holds."""

    def __init__(self, arr):
        self.arr = arr
        try:
            self.whole = arr[...]
        except Exception:  # noqa: BLE001 - a damaged chunk fails to decode
            self.whole = None

    def __getitem__(self, index):
        return self.arr[index] if self.whole is None else self.whole[index]


def _consolidated_differs(path: Path, stored: dict) -> list[str]:
    """What the consolidated copy of the metadata (``.zmetadata``: what xarray reads) says
    otherwise than the store's own files (what gearpair reads and checks)."""
    meta = _json(path / ".zmetadata").get("metadata")
    if not isinstance(meta, dict):
        return []

    def same(a, b):
        return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)

    files, copy = _json(path / ".zattrs"), meta.get(".zattrs", {})
    out = [f"attribute {k} in .zmetadata" for k in sorted(set(files) | set(copy))
           if k not in _MUTABLE_ATTRS and not same(files.get(k), copy.get(k))]
    for name in sorted(k[len("dtype of "):] for k in stored if k.startswith("dtype of ")):
        for part in (".zarray", ".zattrs"):
            key = f"{name}/{part}"
            if key in meta and not same(meta[key], _json(path / name / part)):
                out.append(f"{'layout' if part == '.zarray' else 'attributes'} of {name} in .zmetadata")
    return out


def _flags(group, name) -> np.ndarray:
    """The done flags (1 done, 0 not, -1 unreadable: its chunk fails to decode)."""
    arr = _Reader(group[name])
    out = np.zeros(arr.arr.shape[0], dtype=np.int64)
    for k in range(out.size):
        try:
            out[k] = 1 if int(arr[k]) == 1 else 0
        except Exception:  # noqa: BLE001 - a damaged chunk
            out[k] = -1
    return out


def _check_units(group, done_name, digest_name, names, unit) -> tuple[np.ndarray, dict]:
    """Which units are done and verify: their flag is readable and 1, and each variable's data
    (``unit(k)`` indexes unit k along the first axis) has the stored digest. Returns the
    verified mask and {unit: [what failed]}."""
    flags = _flags(group, done_name)
    done = flags == 1
    problems = {int(k): [f"its flag in {done_name!r} is unreadable"] for k in np.flatnonzero(flags < 0)}
    if not done.any():
        return done, problems
    digests = _Reader(group[digest_name])
    data = {name: _Reader(group[name]) for name in names}
    for k in np.flatnonzero(done):
        try:
            stored = digests[k]
        except Exception:  # noqa: BLE001
            problems[int(k)] = [f"its digests in {digest_name!r} are unreadable"]
            done[k] = False
            continue
        bad = []
        for j, name in enumerate(names):
            try:
                values = data[name][unit(k)]
            except Exception as exc:  # noqa: BLE001 - a truncated chunk fails to decode
                bad.append(f"{name!r} unreadable: {type(exc).__name__}")
                continue
            if digest(values) != stored[j]:
                bad.append(repr(name))
        if bad:
            problems[int(k)] = bad
            done[k] = False
    return done, problems


class StoreCheck:
    """What :func:`verify_store` found: ``kind`` ("grid" or "sweep"), ``done`` (bool per unit),
    ``rows`` (grid rows per unit), ``complete``, and ``verified`` (whether the metadata was)."""

    def __init__(self, kind, done, rows, complete, verified):
        self.kind, self.done, self.rows, self.complete, self.verified = kind, done, rows, complete, verified


def verify_store(path) -> StoreCheck:
    """Check a store as ``--resume`` does: its metadata against the digests taken at creation,
    and each unit flagged done against its data's digests.

    Raises
    ------
    StoreError
        Naming what changed (an attribute, a dtype, a coordinate's values) or the array and
        unit whose data does not match its digest.
    """
    import zarr

    path = Path(path)
    try:
        group = zarr.open_group(str(path), mode="r", use_consolidated=False)
        with warnings.catch_warnings():  # zarr warns of a folder that is no array: a missing array, said below
            warnings.simplefilter("ignore")
            arrays = set(group.array_keys())
    except Exception as exc:  # noqa: BLE001
        raise StoreError(f"store {path} cannot be opened ({type(exc).__name__}): it is damaged") from None
    action = "it is not read (gearpair.open(path, verify=False) reads it unchecked)"
    verified = _check_definition(path, group, action)
    if "chunk_done" in arrays:
        kind, done_name, digest_name, unit = "grid", "chunk_done", "chunk_digest", "chunk"
    elif "done" in arrays:
        kind, done_name, digest_name, unit = "sweep", "done", "digest", "value"
    else:
        raise StoreError(f"store {path} is damaged: it has no done flags ('chunk_done' or 'done'); {action}")
    if digest_name not in arrays:
        raise StoreError(f"store {path} is damaged: its array {digest_name!r} is missing; {action}")
    names = str(group[digest_name].attrs.get("variables", "")).split()
    for name in names:
        if name not in arrays:
            raise StoreError(f"store {path} is damaged: its array {name!r} is missing; {action}")
    rows = int(group.attrs.get("rows_per_chunk", 1))
    unit_index = (lambda k: slice(k * rows, (k + 1) * rows)) if kind == "grid" else (lambda k: k)
    done, problems = _check_units(group, done_name, digest_name, names, unit_index)
    if problems:
        k, what = next(iter(problems.items()))
        more = f" (and {len(problems) - 1} more {unit}s)" if len(problems) > 1 else ""
        raise StoreError(f"store {path} is damaged: {unit} {k} does not match its digest ({', '.join(what)}){more}; "
                         f"--resume computes it again; {action}")
    return StoreCheck(kind, done, rows, int(group.attrs.get("complete", 0)) == 1 and bool(done.all()), verified)


def digest(values) -> int:
    """8-byte blake2b of an array's bytes (C order, its own dtype), as a uint64."""
    a = np.ascontiguousarray(values)
    return int.from_bytes(hashlib.blake2b(a.tobytes(), digest_size=8).digest(), "little")


class _Store:
    """What both kinds share: creating or opening the store, digests, verification."""

    done_name = "done"
    digest_name = "digest"
    unit = "value"

    def __init__(self, output: Output, template, encoding, fingerprint_key: str, what: str):
        import zarr

        from . import __version__

        self.path = output.path
        self.names = [n for n in template.data_vars if n not in (self.done_name, self.digest_name)]
        if output.resume:
            self.group = self._open(zarr, template, fingerprint_key, what)
        else:
            template.attrs.update({STORE_MARKER: "1", "gearpair_version": __version__, "complete": 0})
            with output.writing() as temp:
                # Consolidated metadata (one .zmetadata), refreshed by finish(): xr.open_zarr reads it.
                template.to_zarr(temp, mode="w-", encoding=encoding, consolidated=True, zarr_format=ZARR_FORMAT)
                group = zarr.open_group(str(temp), mode="r+", use_consolidated=False)
                coords = set(group.array_keys()) - set(template.data_vars)
                group.attrs[DEFINITION_ATTR] = _definition(Path(temp), group, coords)
                zarr.consolidate_metadata(str(temp))
            output.commit()
            self.group = zarr.open_group(str(self.path), mode="r+", use_consolidated=False)

    def _open(self, zarr, template, key, what):
        try:
            group = zarr.open_group(str(self.path), mode="r+", use_consolidated=False)
        except Exception as exc:  # noqa: BLE001 - zarr raises many kinds for a broken store
            raise StoreError(f"store {self.path} cannot be opened ({type(exc).__name__}): it is damaged") from None
        if group.attrs.get(key) != template.attrs[key]:  # a usage error, not damage
            raise ValueError(f"store {self.path} holds a different {what} (other points, model or settings): "
                             "cannot resume it")
        _check_definition(self.path, group, "cannot resume it (run it again with --overwrite)")
        for name in self.names + [self.done_name, self.digest_name]:
            try:
                group[name]
            except Exception:  # noqa: BLE001
                raise StoreError(f"store {self.path} is damaged: its array {name!r} is missing") from None
        return group

    def _digests(self, unit: dict) -> np.ndarray:
        return np.array([digest(unit[name]) for name in self.names], dtype=np.uint64)

    def _verify(self, unit) -> np.ndarray:
        """The done flags that verify (the rule of :func:`verify_store`); a unit that does not is
        said, flagged not done (a damaged flag chunk is written anew) and computed again."""
        done, problems = _check_units(self.group, self.done_name, self.digest_name, self.names, unit)
        for k, what in problems.items():
            warnings.warn(f"store {self.path}: {self.unit} {k} did not verify ({', '.join(what)}); "
                          "it is computed again", StoreWarning, stacklevel=3)
            self.group[self.done_name][k] = 0
        return done

    def finish(self) -> None:
        import zarr

        self.group.attrs["complete"] = 1
        zarr.consolidate_metadata(str(self.path))


class GridStore(_Store):
    """A grid job's store: variables over the two axes, chunks of ``rows`` rows of the first.

    Parameters
    ----------
    output : Output
        Where it goes (``resume`` on it: continue an existing store of the same job).
    template : xarray.Dataset
        The variables (fill values), ``chunk_done`` and ``chunk_digest``, coordinates and the
        ``job_fingerprint`` attribute; from :func:`gearpair.dynamics.grid.template`.
    encoding : dict
        Zarr chunking per variable.
    rows : int
        Rows per chunk, for a new store (an existing one keeps its own).
    """

    done_name = "chunk_done"
    digest_name = "chunk_digest"
    unit = "chunk"

    def __init__(self, output: Output, template, encoding, rows: int):
        if not output.resume:
            template.attrs["rows_per_chunk"] = rows
        super().__init__(output, template, encoding, "job_fingerprint", "job")
        self.rows = int(self.group.attrs["rows_per_chunk"])
        self.n1 = template.sizes[template[self.names[0]].dims[0]]
        self.done = self._verify(lambda k: slice(*self._bounds(k)))

    def _bounds(self, k):
        return k * self.rows, min(self.n1, (k + 1) * self.rows)

    def write(self, k: int, r0: int, r1: int, result: dict, n2: int) -> None:
        """Store chunk k (rows r0..r1), then its digests, then its done flag."""
        unit = {}
        for name in self.names:
            arr = self.group[name]
            values = np.asarray(result[name]).reshape((r1 - r0, n2) + result[name].shape[1:]).astype(arr.dtype)
            arr[r0:r1] = values
            unit[name] = values
        self.group[self.digest_name][k] = self._digests(unit)
        self.group[self.done_name][k] = 1
        self.done[k] = True

    def load(self):
        import xarray as xr

        with xr.open_zarr(self.path, consolidated=True, chunks=None) as ds:  # numpy: one read per array
            return ds.load()


class SweepStore(_Store):
    """An orbit diagram's store, written value by value, with a ``done`` flag per value.

    Parameters
    ----------
    output : Output
        Where it goes (``resume`` on it: continue an existing store of the same sweep).
    template : xarray.Dataset
        Variables over ``point`` (and ``section``, ``exponent``), ``done`` and ``digest``, with
        the ``sweep_fingerprint`` attribute.
    """

    def __init__(self, output: Output, template):
        if output.path.suffix.lower() != ".zarr":
            raise ValueError(f"a resumable sweep store must end in .zarr, got {str(output.path)!r}")
        encoding = {name: {"chunks": (1,) + template[name].shape[1:]} for name in template.data_vars}
        super().__init__(output, template, encoding, "sweep_fingerprint", "sweep")
        flags = self._verify(lambda i: i)
        # The sweep follows the attractor: only the leading run of verified values can be kept.
        self.done = int(np.argmin(flags)) if not flags.all() else int(flags.size)

    def read(self, i: int) -> dict:
        """Every variable at value i."""
        return {name: self.group[name][i] for name in self.names}

    def write(self, i: int, row: dict) -> None:
        """Store value i, its digests, then its done flag: a value cut short is recomputed."""
        unit = {}
        for name in self.names:
            arr = self.group[name]
            unit[name] = np.asarray(row[name]).astype(arr.dtype)
            arr[i] = unit[name]
        self.group["digest"][i] = self._digests(unit)
        self.group["done"][i] = 1


def store_path(store) -> Path | None:
    """The path of a store argument (a path or an Output), or None."""
    if store is None:
        return None
    return store.path if isinstance(store, Output) else Path(store)
