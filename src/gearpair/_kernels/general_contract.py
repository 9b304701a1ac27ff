"""The contract between the general piecewise-linear model and its kernel (:mod:`.general`).

Plain constants, no numba, like :mod:`.contract` (whose status codes and counters the general
kernel shares). :func:`gearpair.systems.kernel_arrays` packs a system; the kernel receives, for
n degrees of freedom and m clearances:

1. ``minv_c``, ``minv_k`` — (n, n) float64: M⁻¹C and M⁻¹K.
2. ``dirs`` — (m, n): the directions d_j; ``minv_d`` — (m, n): the rows (M⁻¹ d_j)ᵀ.
3. ``gaps`` — (m, 2): column ``GAP_LO`` lo_j, ``GAP_HI`` hi_j (±inf allowed).
4. ``four`` — (n + 2m, 1 + 2H) Fourier coefficients, column ``MEAN`` the mean, columns 1..H the
   cosines of harmonics 1..H, H+1..2H the sines. Rows 0..n-1: M⁻¹F (the forcing premultiplied);
   rows n..n+m-1: the Fourier part of k_j; rows n+m..n+2m-1: the transmission errors e_j.
5. ``seg_e`` — (S + 1,) elapsed times 0 = e_0 < ... < e_S = T of the segments of a period
   that starts at the run's start time t0 (the breakpoints of the stiffness laws);
   ``seg_k`` — (S, m, 2): on segment s the piecewise-linear part of k_j is
   ``seg_k[s, j, K_CONST] + seg_k[s, j, K_SLOPE] * e`` (e elapsed in the period). So
   k_j(t0 + e) = four-row part at t0 + e plus that line.
6. The state ``y`` — 2n entries (q, q'), or 2n + (2n)² with the state transition matrix Φ
   after them, row-major.
7. Sides of a clearance (its contact pattern entry): ``SIDE_LO`` (z <= lo, contact on the lower
   bound), ``SIDE_FREE`` (lo < z < hi), ``SIDE_HI`` (z >= hi). A pattern's index is
   Σ_j (side_j + 1) 3^j.
8. ``dwell`` — (m, 3) time spent on each side, column side + 1.
"""

# 3. gaps columns
GAP_LO = 0
GAP_HI = 1

# 4. four columns
MEAN = 0

# 5. seg_k last axis
K_CONST = 0
K_SLOPE = 1

# 7. sides
SIDE_LO = -1
SIDE_FREE = 0
SIDE_HI = 1
