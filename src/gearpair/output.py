"""The one output layer: every file or store a command writes goes through here.

The rule, the same for every command and format:

1. **Checked before any work**: the suffix is one the command writes, the folder exists and is
   writable, and nothing is at the path — unless ``overwrite`` says an existing file (or a
   gearpair store) may be replaced, or ``resume`` says an existing store is to be continued.
2. **Written beside the target under a temporary name** and renamed into place only when it is
   complete, so a failed or interrupted run leaves what was there untouched. A resumable store
   is renamed into place as soon as its empty layout is written, so that the chunks it receives
   survive a crash; it says whether it is complete in its own attributes.
3. **Nothing is deleted that gearpair did not create**: only its own temporaries, and with
   ``overwrite`` the file or gearpair store being replaced, after the new one is in place. A
   store is replaced only when everything in it is gearpair's (its metadata, its arrays' chunks):
   a file of anyone else's inside it refuses the overwrite, naming the file.
4. **One writer per target**: a lock file beside the target (``.NAME.lock``, created exclusively,
   holding the writer's host, process id and start time) is taken before the target is checked
   and held until the output is in place (a store: until the run ends). A second writer, or a
   ``resume`` of a store being written, is refused naming the holder; a lock whose holder is no
   longer running on this host is stale: it is taken over, with a warning that says so.

:class:`Outputs` groups the outputs of one command, so that either all of them appear or none.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import os
import re
import shutil
import socket
import time
import uuid
import warnings
from pathlib import Path

__all__ = ["Output", "Outputs", "STORE_MARKER", "RESULT_ATTR", "is_gearpair_store", "foreign_files", "TargetInUse",
           "StaleLockWarning", "LeftoverWarning", "lock_holder", "release_locks"]

# A Zarr store gearpair wrote has this attribute (so --overwrite never replaces a user's folder).
STORE_MARKER = "gearpair_store"
# Every Dataset gearpair writes names its result type in this attribute (defined here, the lower
# layer; io.datasets imports it).
RESULT_ATTR = "gearpair_result"


class TargetInUse(ValueError):
    """Another gearpair run holds the target's lock (a conflict, refused before any work: exit 2,
    as for a target that exists)."""


class StaleLockWarning(UserWarning):
    """A lock left by a run that is no longer running was taken over."""


class LeftoverWarning(UserWarning):
    """A temporary left by a killed run was removed."""


# --------------------------------------------------------------------------- the lock


def _lock_path(target: Path) -> Path:
    """The lock file of ``target``, keyed on its real path: a symbolic link to a store being
    written (or a path through a linked folder) meets the same lock as the store's own name.
    A link that cannot be resolved (a loop) is refused: its lock could not be the writer's."""
    target = Path(target)
    try:
        real = target.resolve()
    except (OSError, RuntimeError) as exc:  # RuntimeError: a symlink loop (Python < 3.13)
        raise ValueError(f"{target} is a symbolic link that cannot be resolved ({exc}): gearpair cannot tell "
                         "which store it names, so it is not written through") from None
    return real.with_name(f".{real.name}.lock")


def _read_lock(path: Path) -> dict | None:
    """The lock's document; None when there is none or it is not (yet) complete JSON."""
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else {}


def _invalid(doc: dict) -> str:
    """Why a complete lock document is not a lock gearpair wrote ("" when it is one)."""
    if not isinstance(doc.get("host"), str):
        return f"its host is {doc.get('host')!r}"
    pid = doc.get("pid")
    # A pid <= 0 is not a process: os.kill(0 or -1, 0) asks about a process group and succeeds.
    if isinstance(pid, bool) or not isinstance(pid, int) or pid <= 0:
        return f"its pid {pid!r} is not a process id"
    return ""


def _running(pid: int) -> bool:
    if os.name == "nt":  # os.kill(pid, 0) sends CTRL_C_EVENT there: no safe check, assume it runs
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True  # someone else's process (or a number we cannot ask about): assume alive
    return True


_HELD: dict[Path, "_Lock"] = {}  # this process's locks, by lock file


def _stale(path: Path, doc: dict) -> bool:
    """The one staleness rule of a valid lock document at ``path``: its holder is on this host
    and no longer running (or is this process, which no longer holds it)."""
    if doc["host"] != socket.gethostname():
        return False  # another machine's process cannot be asked: only its user knows
    if doc["pid"] == os.getpid():
        return path not in _HELD  # left by an earlier run in this process
    return not _running(doc["pid"])


def _holder_text(doc: dict) -> str:
    return f"pid {doc['pid']} on host {doc['host']}" + (f" (since {doc['started']})" if doc.get("started") else "")


def lock_holder(target) -> dict | None:
    """The live writer of ``target`` (host, pid, started), or None when no run holds its lock
    (none, a stale one, or one gearpair cannot read)."""
    path = _lock_path(Path(target))
    doc = _read_lock(path)
    if not doc or _invalid(doc) or _stale(path, doc):
        return None
    return doc


class _Lock:
    """The exclusive lock file of one target, held by this process."""

    def __init__(self, target: Path, option: str):
        self.target = target
        self.option = option
        self.path = _lock_path(target)
        self.pid = os.getpid()  # a forked child inherits _HELD: only the creator releases
        self.text = json.dumps({"host": socket.gethostname(), "pid": os.getpid(),
                                "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                                "target": self.target.name})

    def acquire(self) -> None:
        for _ in range(100):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except PermissionError:  # the real folder of a linked target may not be ours to write
                raise ValueError(f"{self.option} {self.target}: cannot create its lock {self.path} (permission "
                                 "denied)") from None
            except FileExistsError:
                doc = _read_lock(self.path)
                if doc is None:  # being written this instant by its creator, or not a lock of ours
                    time.sleep(0.02)
                    continue
                why = _invalid(doc) if doc else "it is not a lock document"
                if why:
                    raise TargetInUse(f"{self.option} {self.target} is locked by {self.path}, which is not a lock "
                                      f"gearpair can read ({why}): remove it if no gearpair run is writing the "
                                      "target")
                if not _stale(self.path, doc):
                    # Also on this host: the pid may have been reused by another program.
                    raise TargetInUse(f"{self.option} {self.target} is in use by {_holder_text(doc)}: "
                                      f"another gearpair run is writing it; if that run is gone, remove {self.path}")
                self._take_over(doc)
                continue
            with os.fdopen(fd, "w") as fh:
                fh.write(self.text)
            _HELD[self.path] = self
            return
        raise TargetInUse(f"{self.option} {self.target} is locked by {self.path}, which is not a lock gearpair can "
                          "read: remove it if no gearpair run is writing the target")

    def _take_over(self, doc: dict) -> None:
        # Moved aside under a name of our own, so that of two runs taking over at once only one
        # removes it; a lock that changed meanwhile (a live writer's) is put back.
        aside = self.path.with_name(f"{self.path.name}.{uuid.uuid4().hex[:8]}.stale")
        try:
            os.rename(self.path, aside)
        except FileNotFoundError:
            return
        if _read_lock(aside) != doc:
            with contextlib.suppress(OSError):
                os.link(aside, self.path)
            aside.unlink(missing_ok=True)
            return
        aside.unlink(missing_ok=True)
        warnings.warn(f"{self.option} {self.target}: took over the stale lock of {_holder_text(doc)}, "
                      "which is no longer running", StaleLockWarning, stacklevel=4)

    def release(self) -> None:
        if _HELD.get(self.path) is not self or os.getpid() != self.pid:
            return
        del _HELD[self.path]
        with contextlib.suppress(OSError):
            if self.path.read_text() == self.text:
                self.path.unlink()


def release_locks() -> None:
    """Release every lock this process holds (the end of a command; at exit)."""
    for lock in list(_HELD.values()):
        lock.release()


atexit.register(release_locks)


# --------------------------------------------------------------------------- what is gearpair's

_CHUNK_KEY = re.compile(r"^\d+(\.\d+)*$")
_GROUP_FILES = {".zgroup", ".zattrs", ".zmetadata"}
_ARRAY_FILES = {".zarray", ".zattrs"}


def _root_attrs(path: Path) -> dict:
    for meta in ("zarr.json", ".zattrs"):
        try:
            doc = json.loads((path / meta).read_text())
        except (OSError, ValueError):
            continue
        attrs = doc.get("attributes", doc) if meta == "zarr.json" else doc
        if isinstance(attrs, dict):
            return attrs
    return {}


def _own_arrays(path: Path) -> set[str]:
    """The arrays gearpair wrote in a store: those of its consolidated metadata (written by
    gearpair at creation and at the end), else the folders holding array metadata."""
    try:
        meta = json.loads((path / ".zmetadata").read_text())["metadata"]
        return {key.split("/")[0] for key in meta if key.endswith("/.zarray")}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {p.name for p in path.iterdir() if (p / ".zarray").is_file()}


def foreign_files(path) -> list[Path]:
    """The files and folders inside store ``path`` that gearpair did not write: anything but the
    group's metadata and, in each of its arrays' folders, the array's metadata and chunks."""
    path = Path(path)
    own = _own_arrays(path)
    out = []

    def chunks(folder: Path):
        for p in sorted(folder.iterdir()):
            if p.is_dir() and not p.is_symlink() and p.name.isdigit():
                chunks(p)  # "/"-separated chunk keys
            elif not (p.is_file() and not p.is_symlink() and (_CHUNK_KEY.match(p.name) or p.name in _ARRAY_FILES)):
                out.append(p)

    for p in sorted(path.iterdir()):
        if p.name in _GROUP_FILES and p.is_file() and not p.is_symlink():
            continue
        if p.name in own and p.is_dir() and not p.is_symlink():
            chunks(p)
        else:
            out.append(p)
    return out


def is_gearpair_store(path: Path) -> bool:
    """Whether ``path`` is a resumable Zarr store gearpair wrote (its root attributes carry the marker)."""
    return Path(path).is_dir() and STORE_MARKER in _root_attrs(Path(path))


def _is_gearpair_zarr(path: Path) -> bool:
    """A store, or a Zarr Dataset gearpair wrote (its attributes name the result type)."""
    attrs = _root_attrs(path) if path.is_dir() else {}
    return STORE_MARKER in attrs or RESULT_ATTR in attrs


class Output:
    """One destination: checked now, written by :meth:`writing`, put in place by :meth:`commit`.

    Parameters
    ----------
    path : path
        The target.
    suffixes : tuple of str
        The formats the command writes (".csv", ".nc", ".zarr", ".png", ...).
    option : str
        How the user named it (``--out``, ``--plot``): the errors say so.
    overwrite : bool
        An existing file, or store written by gearpair, may be replaced (once the new one is
        complete).
    resume : bool
        The target is an existing store to continue (a ``.zarr`` folder written by gearpair).
    """

    def __init__(self, path, suffixes, option: str = "--out", *, overwrite: bool = False, resume: bool = False,
                 _defer: bool = False):
        self.path = Path(path)
        self.option = option
        self.overwrite = overwrite
        self.resume = resume
        self._temp: Path | None = None
        suffix = self.path.suffix.lower()
        if suffix not in suffixes:
            raise ValueError(f"{option} must end in {', '.join(suffixes)}, got {str(self.path)!r}")
        self.store = suffix == ".zarr"
        folder = self.path.parent
        if not folder.is_dir():
            raise ValueError(f"{option} must be in an existing folder, got {str(self.path)!r}")
        if not os.access(folder, os.W_OK):
            raise ValueError(f"{option} must be in a writable folder, got {str(self.path)!r}")
        self._lock = None
        if not _defer:
            self._acquire()

    def _acquire(self) -> None:
        # The lock first, then the target's state: what is checked cannot change under us.
        self._lock = _Lock(self.path, self.option)
        self._lock.acquire()
        try:
            self._remove_leftovers()
            self._check_target()
        except BaseException:
            self.release()
            raise

    def _remove_leftovers(self) -> None:
        """Remove the temporaries of this target that a killed run left (SIGKILL allows no clean-up).
        Every writer of the target holds its lock while its temporary exists: holding it now, any
        temporary of the target (named as :meth:`temporary` and :meth:`commit` name them) is such
        a leftover."""
        name, stem, suffix = re.escape(self.path.name), re.escape(self.path.stem), re.escape(self.path.suffix)
        pattern = re.compile(rf"^(\.{stem}\.[0-9a-f]{{8}}\.partial{suffix}|\.{name}\.[0-9a-f]{{8}}\.old)$")
        for p in self.path.parent.iterdir():
            if pattern.match(p.name) and not p.is_symlink():
                if p.is_dir():
                    shutil.rmtree(p, ignore_errors=True)
                else:
                    p.unlink(missing_ok=True)
                warnings.warn(f"{self.option} {self.path}: removed {p.name}, the temporary of a run that was "
                              "killed", LeftoverWarning, stacklevel=4)

    def _flag(self, f: str) -> str:
        # The command line says --resume; the Python API resume=True.
        return f"--{f}" if self.option.startswith("--") else f"{f}=True"

    def _check_target(self) -> None:
        option, flag = self.option, self._flag
        exists = self.path.exists() or self.path.is_symlink()
        if self.resume:
            if not self.store:
                raise ValueError(f"{flag('resume')} needs a .zarr store, got {option} {self.path}")
            if not exists:
                raise ValueError(f"{option} {self.path} does not exist: there is nothing to resume "
                                 f"(drop {flag('resume')})")
            if not is_gearpair_store(self.path):
                raise ValueError(f"{option} {self.path} is not a store written by gearpair: cannot resume it")
        elif exists:
            if not self.overwrite:
                raise ValueError(f"{option} {self.path} exists: pass {flag('overwrite')} to replace it"
                                 + (f", or {flag('resume')} to continue it" if self.store else ""))
            self._check_replaceable()

    def _check_replaceable(self) -> None:
        """An existing target may be replaced: a file (not a folder), or a folder that is a Zarr
        output of gearpair's holding nothing but what gearpair wrote."""
        option = self.option
        if self.path.is_symlink():
            raise ValueError(f"{option} {self.path} is a symbolic link: it is never replaced")
        if self.path.is_dir():
            if not (self.store and _is_gearpair_zarr(self.path)):
                raise ValueError(f"{option} {self.path} is a folder gearpair did not write: it is never replaced")
            foreign = foreign_files(self.path)
            if foreign:
                more = f" (and {len(foreign) - 1} more)" if len(foreign) > 1 else ""
                raise ValueError(f"{option} {self.path} holds {foreign[0].relative_to(self.path)}{more}, which "
                                 "gearpair did not write: the store is not replaced and nothing in it is deleted")
        elif self.store:
            raise ValueError(f"{option} {self.path} is a file, not a store gearpair wrote: it is never replaced")

    def release(self) -> None:
        """Let other runs write the target (idempotent)."""
        lock = getattr(self, "_lock", None)
        if lock is not None:
            lock.release()

    @property
    def exists(self) -> bool:
        return self.path.exists()

    def temporary(self) -> Path:
        """A fresh name beside the target (same folder, so the final rename is atomic), with the
        target's suffix (writers choose the format by it)."""
        if self._temp is None:
            self._temp = self.path.with_name(f".{self.path.stem}.{uuid.uuid4().hex[:8]}.partial{self.path.suffix}")
        return self._temp

    @contextlib.contextmanager
    def writing(self):
        """Yield the temporary path to write; on failure it is removed, the target untouched and
        its lock released."""
        temp = self.temporary()
        try:
            yield temp
        except BaseException:
            self.discard()
            self.release()
            raise

    def commit(self) -> Path:
        """Put the finished temporary in place of the target (replacing it when allowed).

        The target is checked again (a run lasts; the user may have put something there or
        into the store being replaced); on any failure the temporary is removed and the
        target left as it was. A file's lock is released; a store's is held until the run
        ends (:meth:`release`)."""
        temp = self._temp
        if temp is None or not temp.exists():
            raise RuntimeError(f"internal error: {self.option} {self.path} was not written")
        try:
            if self.path.exists() or self.path.is_symlink():
                if not self.overwrite:
                    raise ValueError(f"{self.option} {self.path} appeared while this run was writing it: "
                                     "it is left as it is (nothing was written)")
                self._check_replaceable()
            if self.path.is_dir():
                # os.replace cannot put a folder over a folder: move the old one aside first.
                old = self.path.with_name(f".{self.path.name}.{uuid.uuid4().hex[:8]}.old")
                os.replace(self.path, old)
                try:
                    os.replace(temp, self.path)
                except BaseException:
                    os.replace(old, self.path)
                    raise
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(temp, self.path)
        except BaseException:
            self.discard()
            self.release()
            raise
        self._temp = None
        if not self.store:
            self.release()
        return self.path

    def discard(self) -> None:
        """Remove the temporary, if any (it is ours)."""
        temp, self._temp = self._temp, None
        if temp is not None and temp.exists():
            if temp.is_dir():
                shutil.rmtree(temp, ignore_errors=True)
            else:
                temp.unlink(missing_ok=True)


class Outputs:
    """The outputs of one command: all checked up front, all committed together at the end."""

    def __init__(self):
        self.items: list[Output] = []

    def add(self, path, suffixes, option: str = "--out", *, overwrite: bool = False, resume: bool = False):
        """Check one more output now; None when ``path`` is None (not asked for)."""
        if path is None:
            return None
        out = Output(path, suffixes, option, overwrite=overwrite, resume=resume, _defer=True)
        if any(o.path.resolve() == out.path.resolve() for o in self.items):
            raise ValueError(f"{option} {out.path} is also another output of this command")
        out._acquire()
        self.items.append(out)
        return out

    def commit(self) -> list[Path]:
        """Rename every written temporary into place (each rename is atomic)."""
        try:
            return [o.commit() for o in self.items if o._temp is not None]
        finally:
            self.discard()

    def discard(self) -> None:
        """Remove the temporaries; release the files' locks (a store's is released at the end of the run)."""
        for o in self.items:
            o.discard()
            if not o.store:
                o.release()
