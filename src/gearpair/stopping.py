"""Clean stops: Ctrl-C (SIGINT) and SIGTERM end long work between units, never inside a kernel.

Python raises KeyboardInterrupt wherever the interpreter happens to be; inside a compiled kernel
that surfaces as "SystemError: CPUDispatcher(...) returned a result with an exception set", and a
half-written chunk could follow. Within :func:`stoppable`, a signal only *asks* for a stop; the
long loops (chunks of a grid, values of a sweep, blocks of a long simulation, seeds of a response
diagram) call :func:`check` between units, which raises :class:`Interrupted` there, after the
unit in flight is finished or abandoned and what is done is stored. A second signal while a stop
is pending interrupts at once (the default behaviour).
"""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["Interrupted", "stoppable", "check", "requested"]

_pending: int | None = None  # the signal that asked for a stop
_depth = 0


class Interrupted(KeyboardInterrupt):
    """A stop asked for by SIGINT or SIGTERM, raised between units of work.

    ``signum`` is the signal; ``progress`` says what was done and how to go on (e.g. "12 of 40
    chunks are stored in basins.zarr: run the same command with --resume to continue"), when the
    loop that stopped knows.
    """

    def __init__(self, signum: int, progress: str = ""):
        super().__init__(progress)
        self.signum = signum
        self.progress = progress


def _ask(signum, frame):
    global _pending
    if _pending is not None:  # the second signal: stop now
        signal.signal(signum, signal.default_int_handler if signum == signal.SIGINT else signal.SIG_DFL)
        raise KeyboardInterrupt
    _pending = signum


@contextlib.contextmanager
def stoppable():
    """Within this block SIGINT and SIGTERM ask for a stop that :func:`check` raises.

    Only the main thread can take signals; elsewhere (and when nested) this does nothing.
    """
    global _depth, _pending
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if _depth:
        _depth += 1
        try:
            yield
        finally:
            _depth -= 1
        return
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    _pending = None
    _depth = 1
    from ._kernels.hooks import COMPILE_HOOKS  # plain Python: numba is not imported by this

    if _during_compile not in COMPILE_HOOKS:
        COMPILE_HOOKS.append(_during_compile)
    for s in old:
        signal.signal(s, _ask)
    try:
        yield
    finally:
        _depth = 0
        for s, handler in old.items():
            signal.signal(s, handler)
        _pending = None


def _during_compile() -> None:
    """At a compile event: a stop asked for is taken there (the compilation is not cached
    half-done; the next run compiles again)."""
    if _pending is not None and _depth:
        raise Interrupted(_pending, "stopped during the first compilation of the kernels (the next run compiles "
                                    "again); nothing was written")


def requested() -> int | None:
    """The signal that asked for a stop, or None."""
    return _pending


def check(progress=None) -> None:
    """Raise :class:`Interrupted` if a stop was asked for; ``progress`` (a string, or a callable
    giving one) says what is done."""
    if _pending is not None:
        raise Interrupted(_pending, progress() if callable(progress) else (progress or ""))
