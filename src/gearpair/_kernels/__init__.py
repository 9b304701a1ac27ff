"""Compiled (numba) kernels: plain arrays in, plain arrays out.

Nothing here validates input; the public wrappers in :mod:`gearpair.integrate` do.
"""
