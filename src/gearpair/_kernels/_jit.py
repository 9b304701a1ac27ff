"""numba options, set in one place for every kernel."""

from numba import njit

# cache=True: compile once per machine, not once per process (a cold compile of the
# integrator takes several seconds). error_model="numpy": divisions never raise.
JIT_OPTIONS = dict(cache=True, nogil=True, error_model="numpy")


def jit(func):
    """Compile ``func`` with the project's numba options."""
    return njit(**JIT_OPTIONS)(func)


def jit_inline(func):
    """``jit``, and inlined into its callers by numba itself (before LLVM sees them).

    For the small helpers of hot loops: a call passes each array as seven or nine separate
    values, and numba reference-counts arrays that a function hands on to further calls; a
    helper inlined does neither (measured on the propagator's scans: 30 to 60 ns a call on
    work of 10 to 100 ns).
    """
    return njit(inline="always", **JIT_OPTIONS)(func)


def jit_leaf(func):
    """``jit`` without numba's reference counting, for a hot function that allocates nothing.

    numba counts references to the arrays a function hands to the functions it calls (inlined
    ones included) with atomic operations at its entry and exit: the propagator's search and
    crossing functions carried 41 and 23 of them, most of their cost. A function compiled so
    must not create arrays (numba then refuses to compile it); its callers keep theirs.
    """
    return njit(_nrt=False, **JIT_OPTIONS)(func)


def refresh_stale_cache(*dispatchers) -> None:
    """Drop the on-disk numba cache of ``dispatchers`` when any kernel source changed.

    numba keys a cached function on its own file only: a kernel that calls functions of
    another file (the integrator calls rhs.py and reads tableau.py; the global-dynamics
    kernels call the integrator) would otherwise keep running the code it was first
    compiled with after that file is edited or upgraded. A stamp (hash of the kernel
    sources) kept beside each cache says which sources it was built from.
    """
    import hashlib
    from pathlib import Path

    sources = sorted(Path(__file__).parent.glob("*.py"))
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in sources)).hexdigest()
    for d in dispatchers:
        cache = getattr(d, "_cache", None)
        if cache is None or not hasattr(cache, "flush"):
            continue
        try:
            stamp = Path(cache.cache_path) / f"{d.py_func.__name__}.kernels-sha256"
            if not stamp.exists() or stamp.read_text() != digest:
                cache.flush()
                stamp.write_text(digest)
        except OSError:  # read-only installation: numba then does not cache either
            pass


# Whether the compile notice may be printed (the command line's --quiet turns it off, and so
# does GEARPAIR_COMPILE_NOTICE=0 in the environment, e.g. for a test suite comparing stderr).
NOTICE = [__import__("os").environ.get("GEARPAIR_COMPILE_NOTICE", "1") != "0"]
_NOTICE_AFTER = 1.0  # s: loading a kernel from the on-disk cache takes well under this
_HEARTBEAT = 10.0  # s between progress lines on a pipe or in a notebook


class _CompileNotice:
    """numba's compile events (nested: a kernel compiles its callees inside its own compile),
    told on stderr so that a first run is never silent for more than a few seconds.

    When compilation has run for ``_NOTICE_AFTER``: one line naming the kernel compiled; then,
    on a terminal, that line updated every second with the elapsed time and the function being
    compiled; on a pipe or in a notebook (where a carriage return does not update a line), a
    line every ``_HEARTBEAT`` seconds; and when the kernel is compiled, one line with what was
    compiled and the time it took (a command that compiles several kernels in turn says so
    for each that takes longer than ``_NOTICE_AFTER``).
    """

    def __init__(self):
        import threading

        self.lock = threading.Lock()
        self.depth = 0
        self.started = None  # perf_counter of the start of the current outermost compilation
        self.kernels = []  # its outermost function
        self.functions = 0  # functions (specializations) compiled in it
        self.current = ""
        self.said = False
        self.thread = None

    def on_start(self, event):
        import time

        with self.lock:
            self.depth += 1
            self.functions += 1
            name = _name(event)
            if _is_ours(event):  # numba's own helpers (impl, ...) would say nothing
                self.current = name
            if self.depth == 1:
                self.started = time.perf_counter()
                self.kernels = [name]
            if self.thread is None and NOTICE[0]:
                import threading

                self.thread = threading.Thread(target=self._watch, daemon=True, name="gearpair-compile-notice")
                self.thread.start()

    def on_end(self, event):
        import time

        with self.lock:
            self.depth = max(0, self.depth - 1)
            if self.depth == 0:
                if self.said and NOTICE[0]:
                    self._print(f"gearpair: compiled {_listed(self.kernels)} ({self.functions} functions) in "
                                f"{time.perf_counter() - self.started:.1f} s; cached for later runs",
                                _on_terminal(), True)
                self.started, self.kernels, self.functions, self.said = None, [], 0, False

    def _watch(self):
        """The notice's own thread: wakes every 0.25 s while a compilation lasts."""
        import time

        terminal = _on_terminal()
        next_line = None
        while True:
            time.sleep(0.25)
            with self.lock:
                if self.started is None:  # done (and said so, if it had said anything)
                    self.thread = None
                    return
                now = time.perf_counter()
                elapsed = now - self.started
                if not NOTICE[0] or elapsed < _NOTICE_AFTER:
                    continue
                if not self.said:
                    self.said = True
                    self._print(f"gearpair: compiling {_listed(self.kernels)} with numba, once per machine "
                                "(up to a few minutes; cached after)", terminal, not terminal)
                    next_line = now + (1.0 if terminal else _HEARTBEAT)
                elif now >= next_line:
                    self._print(f"gearpair: compiling {_listed(self.kernels)} with numba: {elapsed:.0f} s, "
                                f"{self.functions} functions so far (now {self.current})", terminal, not terminal)
                    next_line = now + (1.0 if terminal else _HEARTBEAT)

    @staticmethod
    def _print(text, terminal, end_line):
        import sys

        if terminal:  # one line, rewritten in place
            sys.stderr.write("\r\x1b[K" + text + ("\n" if end_line else ""))
        else:
            sys.stderr.write(text + "\n")
        sys.stderr.flush()


def _name(event):
    func = getattr(event.data.get("dispatcher"), "py_func", None)
    return getattr(func, "__name__", "?")


def _is_ours(event):
    func = getattr(event.data.get("dispatcher"), "py_func", None)
    return getattr(func, "__module__", "").startswith("gearpair")


def _listed(names):
    return ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")


def _on_terminal():
    """Whether stderr is a terminal (a notebook's is not: it gets whole lines)."""
    import sys

    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def _run_hooks():
    from .hooks import COMPILE_HOOKS

    for hook in COMPILE_HOOKS:
        hook()


def _install_notice():
    from numba.core import event

    notice = _CompileNotice()

    class Listener(event.Listener):
        def on_start(self, ev):
            notice.on_start(ev)
            _run_hooks()

        def on_end(self, ev):
            notice.on_end(ev)
            _run_hooks()

    class Passes(event.Listener):
        # Each compiler pass of each function: a stop asked for during a compilation of minutes
        # is taken within about a second (the longest pass, LLVM's optimization, is C).
        def on_start(self, ev):
            _run_hooks()

        def on_end(self, ev):
            _run_hooks()

    event.register("numba:compile", Listener())
    event.register("numba:run_pass", Passes())


_install_notice()
