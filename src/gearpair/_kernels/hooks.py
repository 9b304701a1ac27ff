"""Callbacks run at numba's compile events, in plain Python (no numba imported here).

The compile listener of :mod:`gearpair._kernels._jit` calls every function of
``COMPILE_HOOKS`` at the start and end of each compilation and compiler pass. A layer above
the kernels registers here without importing numba: :mod:`gearpair.stopping` turns a Ctrl-C
asked for during the first compilation into its clean stop there, since the compilation is
Python code between passes (a KeyboardInterrupt raised inside LLVM's callbacks would be
swallowed with a traceback and the run would go on).
"""

COMPILE_HOOKS: list = []
