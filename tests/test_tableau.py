"""The DOP853 coefficients are the project's own data: check them against the theory they encode.

The order conditions of Runge–Kutta methods (Butcher): a method has order p when
b · Φ(t) = 1/γ(t) for every rooted tree t with at most p nodes, Φ(t) the elementary weights
(Hairer, Nørsett & Wanner, Solving ODEs I, sect. II.2). There are 1, 1, 2, 4, 9, 20, 48, 115
trees of orders 1..8 (OEIS A000081), so a mistyped digit in any of the 200 conditions fails.
"""

import math
from functools import lru_cache

import numpy as np
import pytest

from gearpair._kernels import tableau
from gearpair._kernels.dop853 import dense, dense_component, step
from gearpair._kernels.tableau import A, B, C, E3, E5, N_STAGES


@lru_cache(maxsize=None)
def trees(order):
    """Rooted trees with ``order`` nodes, each the sorted tuple of the subtrees at its root."""
    if order == 1:
        return ((),)

    def partitions(n, largest):
        if n == 0:
            yield ()
            return
        for k in range(min(n, largest), 0, -1):
            for rest in partitions(n - k, k):
                yield (k,) + rest

    found = set()
    for sizes in partitions(order - 1, order - 1):
        forests = [()]
        for k in sizes:
            forests = [f + (t,) for f in forests for t in trees(k)]
        found.update(tuple(sorted(f)) for f in forests)
    return tuple(sorted(found))


def size(t):
    return 1 + sum(size(c) for c in t)


def gamma(t):
    return size(t) * math.prod(gamma(c) for c in t)


def weights(t, a):
    """Elementary weights Φ(t) of all stages: Φ_i = Π over subtrees c of (a Φ(c))_i."""
    phi = np.ones(a.shape[0])
    for c in t:
        phi = phi * (a @ weights(c, a))
    return phi


def test_the_trees_are_counted_right():
    assert [len(trees(k)) for k in range(1, 9)] == [1, 1, 2, 4, 9, 20, 48, 115]


def test_the_step_has_order_8_and_not_9():
    a = A[:N_STAGES, :N_STAGES]
    assert np.allclose(A.sum(axis=1), C, atol=1e-15, rtol=0)  # c_i = Σ_j a_ij
    # 1e-14: the conditions hold exactly in rational arithmetic; double rounding of ~20 terms
    # of size up to 44 leaves a few 1e-16.
    worst = max(abs(B @ weights(t, a) - 1.0 / gamma(t)) for k in range(1, 9) for t in trees(k))
    assert worst < 1e-14
    assert max(abs(B @ weights(t, a) - 1.0 / gamma(t)) for t in trees(9)) > 1e-6


@pytest.mark.parametrize("E, order", [(E5, 5), (E3, 3)])
def test_the_error_estimators_vanish_to_their_order(E, order):
    # E = b - b̂ with b̂ of order 5 (resp. 3): E · Φ(t) = 0 up to that order, not beyond.
    a = A[:N_STAGES + 1, :N_STAGES + 1]
    assert max(abs(E @ weights(t, a)) for k in range(1, order + 1) for t in trees(k)) < 1e-14
    assert max(abs(E @ weights(t, a)) for t in trees(order + 1)) > 1e-6


def test_the_tableau_equals_the_published_one_as_scipy_ships_it():
    # A second, independent copy of the published numbers (scipy's; read here only, never by
    # the package): equal to the last bit.
    published = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")
    for name in ("A", "B", "C", "E3", "E5", "D"):
        np.testing.assert_array_equal(getattr(tableau, name), getattr(published, name), err_msg=name)


def _free_flight(zeta, omega, f0, a, u0, v0):
    """Exact u(t) of u'' + 2ζu' = f0 + a cos Ωt (the free-flight region of eq. 2)."""
    A_ = -a / (omega**2 + 4 * zeta**2)
    B_ = 2 * zeta * a / (omega * (omega**2 + 4 * zeta**2))
    drift = f0 / (2 * zeta)
    # u = C1 + C2 exp(-2ζt) + drift t + A cos Ωt + B sin Ωt, fitted to (u0, v0) at t = 0.
    C2 = -(v0 - drift - B_ * omega) / (2 * zeta)
    C1 = u0 - C2 - A_
    return lambda t: C1 + C2 * np.exp(-2 * zeta * t) + drift * t + A_ * np.cos(omega * t) + B_ * np.sin(omega * t)


def test_the_step_and_its_continuous_extension_converge_at_orders_8_and_7():
    zeta, omega, f0, a = 0.3, 1.3, 0.2, 0.7
    par = np.array([zeta, omega, f0])
    harm = np.zeros((4, 1))
    harm[2, 0] = a
    y = np.array([0.1, 0.4])
    exact = _free_flight(zeta, omega, f0, a, *y)
    f_old = np.array([y[1], f0 + a - 2 * zeta * y[1]])
    errors_end, errors_mid = [], []
    for h in (0.8, 0.4, 0.2):
        K = np.empty((16, 2))
        ytmp, y_new, f_new, F = np.empty(2), np.empty(2), np.empty(2), np.empty((7, 2))
        step(0.0, y, f_old, h, 0, par, harm, K, ytmp, y_new, f_new, 1e-9, 1e-9)
        dense(0.0, y, y_new, f_old, f_new, h, 0, par, harm, K, ytmp, F)
        errors_end.append(abs(y_new[0] - exact(h)))
        errors_mid.append(max(abs(dense_component(F, y, th, 0) - exact(th * h)) for th in (0.3, 0.7)))
    # Local errors O(h^9) for the step and O(h^8) for the interpolant: halving h divides them
    # by 512 and 256; the observed rates must be within half an order of that.
    rates_end = np.log2(np.array(errors_end[:-1]) / errors_end[1:])
    rates_mid = np.log2(np.array(errors_mid[:-1]) / errors_mid[1:])
    assert np.all(rates_end > 8.5), rates_end
    assert np.all(rates_mid > 7.5), rates_mid
