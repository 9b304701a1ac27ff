"""Where work made of independent trajectories runs: serially, on threads, or on a Dask cluster.

One layer serves every such job (basins of attraction, parameter maps, several sweeps at
once). A job is a grid of independent points cut into chunks of whole rows; each chunk
is computed by :func:`gearpair.dynamics.grid.compute_chunk` and written, as soon as it is
done, into a labelled store (xarray on Zarr), followed by its entry in the store's
``chunk_done`` flags. An interrupted job resumes from its store: chunks flagged done
are read back, not recomputed. A chunk's result depends only on its points, never on
how the work was split, so serial, threaded and Dask runs give identical stores.

- :class:`SerialExecutor`: one thread, in this process.
- :class:`ThreadExecutor`: ``workers`` threads in this process. The compiled kernels
  release the GIL (``nogil=True``), so the threads run truly in parallel; each one
  integrates a disjoint block of a chunk's points and writes only its rows.
- :class:`DaskExecutor`: the chunks become tasks on a Dask ``distributed`` scheduler
  (``--scheduler ADDRESS``); results come back to this process, which writes the store.
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor

__all__ = ["LongRunWarning", "announce_work", "Progress", "progress_enabled", "in_notebook", "SerialExecutor", "ThreadExecutor", "DaskExecutor", "ClusterLost", "executor",
           "default_workers", "CONNECT_TIMEOUT"]

# An unreachable scheduler is reported after this many seconds.
CONNECT_TIMEOUT = 3.0
# How often a run waiting on a cluster looks at it, and how long it may stay without workers.
_POLL = 1.0
_WAIT = 0.01
LOST_AFTER = 30.0


# --------------------------------------------------------------------------- work estimates


class LongRunWarning(UserWarning):
    """A computation estimated at more than :data:`LONG_RUN` seconds, said before it starts."""


# Forcing periods one core integrates per second (transient included), the lower end of what was
# measured with `gearpair simulate --preset P --transient 1000000 --periods 2 --samples-per-period 0`
# on the development machine (2 cores, shared; start-up subtracted): the propagator 7.7e5/s on fig5,
# 2.3e5/s on fig10, 2.5e5/s on fig7a; DOP853 5.0e4/s on fig5. An estimate from these tells an hour
# from a week, it is not a timing.
PERIODS_PER_SECOND = {"propagator": 2e5, "dop853": 4e4}
# Work estimated past this is said on stderr (a LongRunWarning) before it starts.
LONG_RUN = 3600.0


def _duration(seconds: float) -> str:
    for unit, size in (("years", 365.25 * 86400), ("days", 86400), ("hours", 3600)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds / 60:.3g} minutes"


def announce_work(what: str, periods: float, integrator: str, workers: int = 1) -> float:
    """Estimate ``periods`` forcing periods of work on ``workers`` cores; past :data:`LONG_RUN`,
    say the estimate and when it would end (a :class:`LongRunWarning`) before anything starts.

    Returns the estimate in seconds.
    """
    import datetime
    import warnings

    seconds = float(periods) / (PERIODS_PER_SECOND.get(integrator, PERIODS_PER_SECOND["dop853"]) * max(1, workers))
    if seconds > LONG_RUN:
        end = datetime.datetime.now() + datetime.timedelta(seconds=min(seconds, 1e4 * 365.25 * 86400))
        warnings.warn(f"{what}: {float(periods):.3g} forcing periods ({integrator}) are estimated at about "
                      f"{_duration(seconds)}, ending around {end:%Y-%m-%d %H:%M} (Ctrl-C stops it cleanly; ask for "
                      f"fewer periods or points to shorten it)", LongRunWarning, stacklevel=3)
    return seconds


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


# --------------------------------------------------------------------------- progress


def in_notebook() -> bool:
    """Whether this process is a Jupyter (IPython) kernel."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None
    return shell is not None and getattr(shell, "kernel", None) is not None


def progress_enabled(progress: bool | None, stream=None) -> bool:
    """The one meaning of ``progress=`` everywhere: True shows a bar, False never, None (the
    default) shows one in a notebook or when ``stream`` (stderr) is a terminal, not when piped."""
    if progress is not None:
        if not isinstance(progress, bool):
            raise TypeError(f"progress must be True, False or None (auto), got {progress!r}")
        return progress
    stream = sys.stderr if stream is None else stream
    isatty = getattr(stream, "isatty", None)
    return in_notebook() or bool(isatty and isatty())


class Progress:
    """A progress bar drawn by tqdm: a notebook widget in Jupyter (when ipywidgets is there), a
    terminal line otherwise; nothing unless :func:`progress_enabled`.

    Parameters
    ----------
    total : int or None
        Units of work (points, values); None when unknown.
    label : str
    enabled : bool or None
        ``progress=`` as the API takes it (None: auto).
    stream : file, optional
        Default ``sys.stderr``.
    unit : str
    """

    def __init__(self, total, label: str = "", *, enabled: bool | None = None, stream=None, unit: str = "points"):
        self.stream = sys.stderr if stream is None else stream
        self.enabled = progress_enabled(enabled, self.stream)
        self.total = None if total is None else max(0, int(total))
        self.done = 0
        self._bar = None
        if self.enabled:
            self._bar = _tqdm()(total=self.total, desc=label, unit=f" {unit}", file=self.stream, leave=True,
                                dynamic_ncols=True, mininterval=0.1)

    def skip(self, n: int) -> None:
        """Count ``n`` units already done before this run (a resumed store)."""
        self.done += n
        if self._bar is not None:
            self._bar.update(n)
            self._bar.start_t = self._bar._time()  # no rate for units done before

    def update(self, n: int = 1) -> None:
        self.done += n
        if self._bar is not None:
            self._bar.update(n)

    def note(self, text: str) -> None:
        """A line of what is being done (shown beside the bar)."""
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _tqdm():
    """tqdm's notebook bar inside Jupyter when ipywidgets can draw it, else its terminal bar."""
    if in_notebook():
        try:
            import ipywidgets  # noqa: F401 - tqdm.notebook needs it

            from tqdm.notebook import tqdm

            return tqdm
        except ImportError:
            pass
    from tqdm import tqdm

    return tqdm


# --------------------------------------------------------------------------- executors


class SerialExecutor:
    """Everything in the calling thread."""

    workers = 1
    name = "serial"

    def map_chunks(self, fn, chunks):
        """Yield ``(index, fn(chunk, 1))`` for each ``(index, chunk)``, in order."""
        for index, chunk in chunks:
            yield index, fn(chunk, 1)

    def map(self, fn, items):
        """``[fn(item) for item in items]``."""
        return [fn(item) for item in items]

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class ThreadExecutor(SerialExecutor):
    """``workers`` threads in this process; each chunk is split among them.

    Parameters
    ----------
    workers : int
        Number of threads (>= 1).
    """

    name = "threads"

    def __init__(self, workers: int):
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        self.workers = workers
        self._pool = ThreadPoolExecutor(max_workers=workers) if workers > 1 else None

    def map_chunks(self, fn, chunks):
        """Yield ``(index, fn(chunk, workers, pool))`` in order, two chunks in flight.

        The blocks of both chunks share the one pool of threads, so no thread waits at a
        chunk's end while its last blocks finish, nor while this thread writes the store.
        """
        if self._pool is None:
            for index, chunk in chunks:
                yield index, fn(chunk, 1, None)
            return
        from collections import deque

        with ThreadPoolExecutor(max_workers=2) as driver:
            pending = deque()
            for index, chunk in chunks:
                pending.append((index, driver.submit(fn, chunk, self.workers, self._pool)))
                if len(pending) >= 2:
                    i, fut = pending.popleft()
                    yield i, fut.result()
            while pending:
                i, fut = pending.popleft()
                yield i, fut.result()

    def map(self, fn, items):
        if self._pool is None:
            return [fn(item) for item in items]
        return list(self._pool.map(fn, items))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor(SerialExecutor):
    """Chunks as tasks on a Dask ``distributed`` cluster.

    Parameters
    ----------
    address : str or distributed.Client or distributed.LocalCluster
        Scheduler address (``tcp://host:8786``), or a client or cluster made by the caller
        (which then stays the caller's to close).
    timeout : float
        Seconds to wait for the scheduler before giving up.
    in_flight : int, optional
        Tasks submitted ahead of the results written (default: twice the cluster's threads).
    lost_after : float
        Seconds without a single worker after which the cluster counts as lost.

    Raises
    ------
    ValueError
        If ``distributed`` is missing, the address is malformed, or no scheduler answers there
        within ``timeout``.

    Notes
    -----
    A worker that dies mid-run is replaced by the scheduler, which runs its tasks again
    elsewhere (the results are those of the same chunks, so nothing changes). When no worker is
    left for ``lost_after`` seconds, or the scheduler goes away, :meth:`map_chunks` raises
    :class:`ClusterLost`; the chunks already written stay in the store for ``--resume``.
    """

    name = "dask"

    def __init__(self, address, *, timeout: float = CONNECT_TIMEOUT, in_flight: int | None = None,
                 lost_after: float = LOST_AFTER):
        try:
            from distributed import Client
        except ImportError as exc:  # pragma: no cover - depends on the installation
            raise ValueError("--scheduler needs the 'distributed' package: pip install 'gearpair[dask]'") from exc
        self._own = False
        self.lost_after = lost_after
        if isinstance(address, Client):
            self.client = address
        elif isinstance(address, str):
            host, port = _reachable(address, timeout)
            try:
                self.client = Client(address, timeout=f"{timeout}s", set_as_default=False)
            except (OSError, TimeoutError) as exc:
                raise ValueError(f"--scheduler: no Dask scheduler answered at {address!r} within "
                                 f"{timeout:g} s ({type(exc).__name__})") from None
            self._own = True
        else:  # a cluster object (LocalCluster, ...)
            self.client = Client(address, set_as_default=False)
            self._own = True
        threads = sum(self.client.nthreads().values()) or 1
        self.workers = threads
        self.in_flight = in_flight or 2 * threads
        self._quiet = _quiet_distributed()

    def map_chunks(self, fn, chunks):
        """Yield ``(index, result)`` as tasks finish; at most ``in_flight`` outstanding."""
        pending = iter(chunks)
        futures = {}

        def submit():
            try:
                index, chunk = next(pending)
            except StopIteration:
                return False
            futures[self.client.submit(fn, chunk, 1, pure=False)] = index
            return True

        while len(futures) < self.in_flight and submit():
            pass
        last_seen = time.monotonic()  # when a worker was last known alive
        last_look = last_seen
        while futures:
            ready = [f for f in futures if f.done()]
            got = False
            for fut in ready:
                try:
                    # A finished task whose data lived on a worker that died is computed again:
                    # its result may then wait for a worker, so it is waited for a little only.
                    result = fut.result(timeout=_POLL)
                except TimeoutError:
                    continue
                except Exception as exc:  # noqa: BLE001 - a lost scheduler cancels every future
                    if type(exc).__name__ in ("CancelledError", "FutureCancelledError", "CommClosedError"):
                        raise ClusterLost(f"lost the Dask scheduler ({type(exc).__name__}); the chunks already "
                                          "stored are kept: run again with --resume") from None
                    raise
                got = True
                index = futures.pop(fut)
                submit()
                yield index, result
            if got:
                continue
            if not ready:
                time.sleep(_WAIT)
            now = time.monotonic()
            if now - last_look >= _POLL:
                last_look = now
                if self._workers_alive():
                    last_seen = now
                elif now - last_seen >= self.lost_after:
                    raise ClusterLost(f"no Dask worker has been alive for {self.lost_after:g} s; the chunks "
                                      "already stored are kept: run again with --resume once workers are back")

    def _workers_alive(self) -> bool:
        try:
            return bool(self.client.scheduler_info(n_workers=-1).get("workers"))
        except TypeError:  # older distributed: no n_workers argument
            return bool(self.client.scheduler_info().get("workers"))
        except Exception:  # noqa: BLE001 - no answer counts as no workers
            return False

    def map(self, fn, items):
        return self.client.gather(self.client.map(fn, list(items), pure=False))

    def close(self) -> None:
        try:
            if self._own:
                self.client.close()
        finally:
            for logger, level in getattr(self, "_quiet", {}).items():
                logger.setLevel(level)


def _quiet_distributed() -> dict:
    """Silence distributed's own logging while gearpair drives it, returning the levels to restore.

    A lost scheduler makes distributed's client log its reconnection attempts with their
    tracebacks (36 lines) before the run can say, in one line, that the scheduler is lost
    (:class:`ClusterLost`); what those lines tell is in that one.
    """
    import logging

    names = ["distributed"] + [n for n in logging.root.manager.loggerDict if n.startswith("distributed.")]
    levels = {}
    for name in names:
        logger = logging.getLogger(name)
        levels[logger] = logger.level
        logger.setLevel(logging.CRITICAL + 1)
    return levels


class ClusterLost(RuntimeError):
    """The Dask scheduler or every worker went away during a run."""


def _reachable(address: str, timeout: float) -> tuple[str, int]:
    """(host, port) of a ``tcp://host:port`` address that accepts a connection, or ValueError.

    Checked with a plain socket before distributed's Client is made: a Client whose connection
    fails leaves an object whose finaliser prints a traceback ("Exception ignored in ...").
    """
    import socket
    from urllib.parse import urlsplit

    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme == "inproc":  # a scheduler in this very process (tests, notebooks)
        # Only a listener of this process answers there; a Client made for any other inproc
        # address fails inside distributed with a traceback from its finaliser.
        from distributed.comm.inproc import global_manager

        try:
            listener = global_manager.get_listener_for(address.split("://", 1)[1])
        except Exception:  # noqa: BLE001 - a malformed address is refused below, whatever distributed raised
            listener = None
        if listener is None:
            raise ValueError(f"--scheduler {address!r}: an inproc:// address names a Dask scheduler running in this "
                             f"very process (its scheduler.address, e.g. inproc://10.0.0.1/1234/1), and none is "
                             f"listening there; from the command line give tcp://host:8786")
        return parts.hostname or "", 0
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None:
        raise ValueError(f"--scheduler must be an address like tcp://host:8786, got {address!r}")
    try:
        with socket.create_connection((parts.hostname, port), timeout=timeout):
            pass
    except OSError as exc:
        raise ValueError(f"--scheduler: no Dask scheduler answered at {address!r} within {timeout:g} s "
                         f"({exc.strerror or type(exc).__name__})") from None
    return parts.hostname, port


def executor(workers: int | None = None, scheduler=None):
    """The executor for ``--workers N`` / ``--scheduler ADDRESS``.

    No scheduler: threads on this machine (all cores by default; ``workers=1`` is serial).
    With a scheduler: a :class:`DaskExecutor` (``workers``, if given, bounds tasks in flight).
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"--workers must be an integer >= 1, got {workers!r}")
    if scheduler is not None:
        return DaskExecutor(scheduler, in_flight=workers)
    n = default_workers() if workers is None else workers
    return SerialExecutor() if n == 1 else ThreadExecutor(n)
