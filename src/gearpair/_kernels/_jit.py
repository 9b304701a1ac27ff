"""numba options, set in one place for every kernel."""

from numba import njit

# cache=True: compile once per machine, not once per process (a cold compile of the
# integrator takes several seconds). error_model="numpy": divisions never raise.
JIT_OPTIONS = dict(cache=True, nogil=True, error_model="numpy")


def jit(func):
    """Compile ``func`` with the project's numba options."""
    return njit(**JIT_OPTIONS)(func)
