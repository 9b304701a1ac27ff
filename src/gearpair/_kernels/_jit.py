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


# Whether the one-time compile notice may be printed (the command line's --quiet turns it off).
NOTICE = [True]
_NOTICE_AFTER = 1.0  # s: loading a kernel from the on-disk cache takes well under this


class _CompileNotice:
    """numba's compile events (nested: a kernel compiles its callees inside its own compile):
    when the outermost compilation of a process has run for a second, say once on stderr that
    the one-off compilation is running, so a first run's silence is explained. Only where a
    person watches (a terminal or a notebook), as progress bars are; never when piped."""

    def __init__(self):
        self.depth = 0
        self.timer = None
        self.said = False

    def on_start(self, event):
        self.depth += 1
        if self.depth == 1 and not self.said and NOTICE[0]:
            import threading

            self.timer = threading.Timer(_NOTICE_AFTER, self.say)
            self.timer.daemon = True
            self.timer.start()

    def on_end(self, event):
        self.depth = max(0, self.depth - 1)
        if self.depth == 0 and self.timer is not None:
            self.timer.cancel()
            self.timer = None

    def say(self):
        import sys

        ipython = sys.modules.get("IPython")
        shell = ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None
        watched = getattr(shell, "kernel", None) is not None or (hasattr(sys.stderr, "isatty") and sys.stderr.isatty())
        if self.depth and NOTICE[0] and not self.said and watched:
            self.said = True
            print("gearpair: compiling the numba kernels, once per machine (up to a few minutes; cached after)...",
                  file=sys.stderr, flush=True)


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
