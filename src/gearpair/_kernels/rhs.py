"""Right-hand side of paper eq. 2 in one region of the backlash, with variational equations.

In region ``r`` (+1: u >= 1, 0: |u| < 1, -1: u <= -1) the equation is linear,
``u'' + 2 zeta u' + k_r w(t) (u - r) = f(t)`` with k_r = 1 in contact and 0 in free flight,
so each region's right-hand side is smooth: the integrator never evaluates one across u = ±1.

``par``, ``harm`` and the state are those of the kernel contract (:mod:`.contract`):
w(t) = 1 + Σ p_n cos nΩt + q_n sin nΩt, f(t) = f0 + Σ a_n cos nΩt + b_n sin nΩt, and a
state of length 6 carries the state transition matrix Φ (row-major) after (u, v).
"""

import math

from ._jit import jit
from .contract import F0, FORCING_COS, FORCING_SIN, OMEGA, STIFFNESS_COS, STIFFNESS_SIN, VARIATIONAL_DIM, ZETA


@jit
def stiffness_and_force(t, par, harm):
    """w(t) and f(t); the harmonics n >= 2 by the angle-addition recurrence (one cos, one sin)."""
    return harmonic_sums(math.cos(par[OMEGA] * t), math.sin(par[OMEGA] * t), par, harm)


@jit
def harmonic_sums(c1, s1, par, harm):
    """w and f at the instant where cos Ωt = c1 and sin Ωt = s1."""
    w = 1.0
    f = par[F0]
    cn = c1
    sn = s1
    for n in range(harm.shape[1]):
        w += harm[STIFFNESS_COS, n] * cn + harm[STIFFNESS_SIN, n] * sn
        f += harm[FORCING_COS, n] * cn + harm[FORCING_SIN, n] * sn
        cn, sn = cn * c1 - sn * s1, sn * c1 + cn * s1
    return w, f


@jit
def rhs(t, y, region, par, harm, out):
    """Write dy/dt of region ``region`` at time ``t`` into ``out``."""
    w, f = stiffness_and_force(t, par, harm)
    rhs_given(w, f, y, region, par, out)


@jit
def rhs_given(w, f, y, region, par, out):
    """dy/dt once w(t) and f(t) are known (the integrator computes them by angle addition)."""
    k = w if region != 0 else 0.0
    two_zeta = 2.0 * par[ZETA]
    out[0] = y[1]
    out[1] = f - two_zeta * y[1] - k * (y[0] - region)
    if y.shape[0] == VARIATIONAL_DIM:
        # dΦ/dt = J Φ with J = [[0, 1], [-k w, -2ζ]]: the Jacobian of this region only,
        # because the saltation matrix at u = ±1 is the identity (g is continuous).
        out[2] = y[4]
        out[3] = y[5]
        out[4] = -k * y[2] - two_zeta * y[4]
        out[5] = -k * y[3] - two_zeta * y[5]


# Taylor coefficients (-1)^k / (2k)! and (-1)^k / (2k+1)!, k = 0..9: on |x| <= 1 the first
# omitted terms are below 1/20! = 4e-19, far under double rounding.
_COS_TAYLOR = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(10))
_SIN_TAYLOR = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(10))


@jit
def taylor_terms(x_max):
    """Taylor terms that make cos_sin_small exact to rounding for |x| <= x_max (<= 1)."""
    if x_max <= 0.3:
        return 7  # first omitted term 0.3^14/14! = 5e-19
    if x_max <= 0.6:
        return 8  # 0.6^16/16! = 1.3e-17 relative to cos ~ 0.8: below half an ulp
    return 10  # 1/20! = 4e-19


@jit
def cos_sin_small(x, terms=10):
    """cos x and sin x for |x| <= 1 by their Taylor series: ~5x cheaper than libm's pair.

    ``terms`` (from :func:`taylor_terms`) sets how many terms of each series are summed.
    """
    x2 = x * x
    c = _COS_TAYLOR[terms - 1]
    s = _SIN_TAYLOR[terms - 1]
    for k in range(terms - 2, -1, -1):
        c = c * x2 + _COS_TAYLOR[k]
        s = s * x2 + _SIN_TAYLOR[k]
    return c, s * x
