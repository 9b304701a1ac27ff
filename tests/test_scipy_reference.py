"""Checks of the independent scipy reference integrator against closed forms.

The reference (``tests/scipy_reference.py``) is used as a *peer* for the
package's own integrators, so it must itself be trusted.  Here it is compared
with exact solutions where they exist (free flight inside the backlash, linear
contact with constant mesh stiffness, grazing starts), and with consistency
properties where they do not (impacting motion: restart invariance, state
continuity across crossings, energy balance).

Tolerance budget (used throughout): DOP853 with rtol = atol = 1e-12 has a local
error per step of roughly 1e-12 relative to |y| ~ 1; over tens of forcing
periods (a few thousand steps) the errors partly cancel and the measured global
error is ~1e-12 .. 1e-11 (see the numbers quoted at each test).  Dense output
(the DOP853 7th-order interpolant used for ``t_eval`` samples and event
location) adds an error of the same order.  Therefore 1e-10 leaves a 10x margin
for closed-form comparisons; 1e-9 is used where two *different* step sequences
are compared on a motion with impacts (each crossing is located to ~1e-12 in
time and the restart re-seeds the step-size controller; the two runs' errors
add and are mildly amplified by the impacts).
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from scipy_reference import (  # noqa: E402
    make_coefficient_functions,
    solve_reference,
    solve_reference_model,
    solve_reference_naive,
)

TOL_CLOSED = 1e-10  # closed-form comparisons (measured ~1e-12 .. 2e-11)
TOL_SPLIT = 1e-9  # same impacting motion, two different step sequences


# ---------------------------------------------------------------------------
# closed forms
# ---------------------------------------------------------------------------


def free_flight_exact(zeta, omega, f0, a, b, A, B):
    """Exact solution of u'' + 2 zeta u' = f(t) (valid while |u| < 1).

    u(t) = A e^{-2 zeta t} + B + C t + sum_n Re(U_n e^{i n Omega t}),
    C = f0 / (2 zeta),  U_n = (a_n - i b_n) / (-(n Omega)^2 + 2 i zeta n Omega),
    since Re[(a - i b) e^{i theta}] = a cos theta + b sin theta.
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    n = np.arange(1, a.size + 1)
    nw = n * omega
    U = (a - 1j * b) / (-(nw**2) + 2j * zeta * nw)
    C = f0 / (2 * zeta)

    def u(t):
        t = np.asarray(t, float)
        e = np.exp(1j * np.multiply.outer(t, nw))
        return A * np.exp(-2 * zeta * t) + B + C * t + np.real(e @ U)

    def v(t):
        t = np.asarray(t, float)
        e = np.exp(1j * np.multiply.outer(t, nw))
        return -2 * zeta * A * np.exp(-2 * zeta * t) + C + np.real(e @ (1j * nw * U))

    return u, v


def contact_exact(zeta, omega, f0, a, b, c1, c2, side=1):
    """Exact solution in a contact region with constant w = 1 (valid while side*u > 1).

    x = u - side solves x'' + 2 zeta x' + x = f(t):
    x = e^{-zeta t} (c1 cos wd t + c2 sin wd t) + f0 + sum_n Re(X_n e^{i n Omega t}),
    wd = sqrt(1 - zeta^2),  X_n = (a_n - i b_n) / (1 - (n Omega)^2 + 2 i zeta n Omega).
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    nw = np.arange(1, a.size + 1) * omega
    X = (a - 1j * b) / (1 - nw**2 + 2j * zeta * nw)
    wd = math.sqrt(1 - zeta**2)

    def u(t):
        t = np.asarray(t, float)
        e = np.exp(1j * np.multiply.outer(t, nw))
        hom = np.exp(-zeta * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
        return side + hom + f0 + np.real(e @ X)

    def v(t):
        t = np.asarray(t, float)
        e = np.exp(1j * np.multiply.outer(t, nw))
        hom = np.exp(-zeta * t) * ((-zeta * c1 + wd * c2) * np.cos(wd * t)
                                   + (-zeta * c2 - wd * c1) * np.sin(wd * t))
        return hom + np.real(e @ (1j * nw * X))

    return u, v


def type_iv_exact(zeta, omega, F, B):
    """Paper sect. 3.4 (eqs. 13-14 with A2 = C2 = 0, theta = 0):

    u = B + D cos(Omega t - psi),  D = F / (Omega sqrt(Omega^2 + 4 zeta^2)),
    cos psi = -Omega / sqrt(Omega^2 + 4 zeta^2), sin psi = 2 zeta / sqrt(...),
    solves u'' + 2 zeta u' = F cos(Omega t).
    """
    R = math.hypot(omega, 2 * zeta)
    D = F / (omega * R)
    psi = math.atan2(2 * zeta / R, -omega / R)

    def u(t):
        return B + D * np.cos(omega * np.asarray(t, float) - psi)

    def v(t):
        return -omega * D * np.sin(omega * np.asarray(t, float) - psi)

    return u, v, D, psi


# ---------------------------------------------------------------------------
# 1. free flight inside the backlash
# ---------------------------------------------------------------------------


def test_type_iv_sign_convention_by_substitution():
    """Double-check the paper's sign convention of psi by substituting.

    With u = D cos(Omega t - psi):  u'' + 2 zeta u' =
    -Omega^2 D cos(.) - 2 zeta Omega D sin(.), which must equal F cos(Omega t)
    identically.  Checked on a grid in exact arithmetic up to rounding.
    """
    zeta, omega, F = 0.07, 1.3, 0.5
    _, _, D, psi = type_iv_exact(zeta, omega, F, 0.0)
    t = np.linspace(0, 20, 1001)
    th = omega * t - psi
    lhs = -(omega**2) * D * np.cos(th) - 2 * zeta * omega * D * np.sin(th)
    assert np.max(np.abs(lhs - F * np.cos(omega * t))) < 1e-14
    # the opposite sign of psi would be wrong (guards against a silent flip)
    th_bad = omega * t + psi
    lhs_bad = -(omega**2) * D * np.cos(th_bad) - 2 * zeta * omega * D * np.sin(th_bad)
    assert np.max(np.abs(lhs_bad - F * np.cos(omega * t))) > 1e-2


@pytest.mark.parametrize("B", [0.3, -0.25, 0.0])
def test_free_flight_periodic_type_iv(B):
    """Exact periodic motion inside the backlash (|B| + D < 1), 20 periods.

    The mesh-stiffness harmonics are nonzero on purpose: they must have no
    effect while |u| < 1.  Measured max error ~4e-12 (u), ~4e-13 (v).
    """
    zeta, omega, F = 0.05, 1.3, 0.5
    u_ex, v_ex, D, _ = type_iv_exact(zeta, omega, F, B)
    assert abs(B) + D < 0.7  # premise: stays well inside the backlash
    T = 2 * np.pi / omega
    t_end = 20 * T
    te = np.linspace(0.0, t_end, 1201)
    r = solve_reference(zeta, omega, 0.0, [0.3, 0.1], [0.1, 0.0], [F, 0.0], [0.0, 0.0],
                        float(u_ex(0.0)), float(v_ex(0.0)), t_end, t_eval=te)
    assert r.crossings == []
    assert r.regions == [0]
    assert np.max(np.abs(r.y[0] - u_ex(te))) < TOL_CLOSED
    assert np.max(np.abs(r.y[1] - v_ex(te))) < TOL_CLOSED
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED
    assert abs(r.v - v_ex(t_end)) < TOL_CLOSED
    # dict-like access
    assert r["u"] == r.u and r.as_dict()["crossings"] == []


def test_free_flight_general_transient():
    """u = A e^{-2 zeta t} + B + C t + particular (two harmonics, cos and sin,
    nonzero f0 -> drift C t), started at t0 != 0.  Measured error ~1e-12."""
    zeta, omega, f0 = 0.1, 1.5, 0.002
    a, b = [0.2, 0.1], [0.05, -0.1]
    A, B = 0.2, -0.3
    u_ex, v_ex = free_flight_exact(zeta, omega, f0, a, b, A, B)
    t0, t_end = 1.7, 30.0
    te = np.linspace(t0, t_end, 1001)
    assert np.max(np.abs(u_ex(np.linspace(t0, t_end, 20001)))) < 0.95  # premise
    r = solve_reference(zeta, omega, f0, [0.4], [0.2], a, b,
                        float(u_ex(t0)), float(v_ex(t0)), t_end, t0=t0, t_eval=te)
    assert r.crossings == []
    err_u = np.max(np.abs(r.y[0] - u_ex(te)))
    err_v = np.max(np.abs(r.y[1] - v_ex(te)))
    assert err_u < TOL_CLOSED and err_v < TOL_CLOSED
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED


# ---------------------------------------------------------------------------
# 2. linear contact, constant mesh stiffness
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("side", [1, -1])
def test_linear_contact_closed_form(side):
    """u - side = damped linear oscillator with harmonic forcing (w = 1).

    f0 = 5 * side with small forcing keeps side*u > 1 throughout (checked).
    30 time units ~ 4 periods of the contact oscillator; |u| ~ 6, so
    rtol = 1e-12 gives ~1e-11 absolute: measured ~1e-11.
    """
    zeta, omega = 0.05, 0.8
    f0 = 5.0 * side
    a, b = [0.3, 0.1], [0.2, 0.0]
    c1, c2 = 0.5, -0.3
    u_ex, v_ex = contact_exact(zeta, omega, f0, a, b, c1, c2, side=side)
    t_end = 30.0
    te = np.linspace(0, t_end, 1001)
    assert np.min(side * u_ex(np.linspace(0, t_end, 20001))) > 1.5  # premise
    r = solve_reference(zeta, omega, f0, [], [], a, b,
                        float(u_ex(0.0)), float(v_ex(0.0)), t_end, t_eval=te)
    assert r.crossings == [] and r.regions == [side]
    assert np.max(np.abs(r.y[0] - u_ex(te))) < TOL_CLOSED
    assert np.max(np.abs(r.y[1] - v_ex(te))) < TOL_CLOSED
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED


def test_mesh_stiffness_convention_in_contact():
    """Time-varying w in permanent contact vs. an independently coded RHS
    ``1 + p1 cos(Ωt) + q1 sin(Ωt) + p2 cos(2Ωt)`` (checks the p/q convention
    and harmonic numbering).  Identical smooth ODE: agreement ~1e-12."""
    from scipy.integrate import solve_ivp

    zeta, omega, f0 = 0.04, 0.6, 4.0  # away from (parametric) resonances
    p, q, a, b = [0.2, 0.05], [0.1, 0.0], [0.2, 0.0], [0.0, 0.1]

    def rhs(t, y):
        w = 1 + 0.2 * np.cos(omega * t) + 0.1 * np.sin(omega * t) + 0.05 * np.cos(2 * omega * t)
        f = f0 + 0.2 * np.cos(omega * t) + 0.1 * np.sin(2 * omega * t)
        return [y[1], f - 2 * zeta * y[1] - w * (y[0] - 1)]

    t_end = 40.0
    sol = solve_ivp(rhs, (0, t_end), [5.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-13)
    assert np.min(sol.y[0]) > 2.0
    r = solve_reference(zeta, omega, f0, p, q, a, b, 5.0, 0.0, t_end)
    assert r.crossings == []
    assert abs(r.u - sol.y[0, -1]) < TOL_CLOSED and abs(r.v - sol.y[1, -1]) < TOL_CLOSED
    # the coefficient functions themselves
    w, f, fdot = make_coefficient_functions(omega, f0, p, q, a, b)
    t = 0.37
    assert abs(w(t) - (1 + 0.2 * np.cos(omega * t) + 0.1 * np.sin(omega * t)
                       + 0.05 * np.cos(2 * omega * t))) < 1e-15
    h = 1e-6
    assert abs(fdot(t) - (f(t + h) - f(t - h)) / (2 * h)) < 1e-8


# ---------------------------------------------------------------------------
# 3. starts on a boundary (grazing / degenerate) and the step-over guard
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("v0", [0.0, 1e-13, -1e-13])
def test_start_on_boundary_goes_by_acceleration(v0):
    """u0 = 1 with negligible v0 and f(0) < 0: the acceleration points into the
    backlash, so the motion is free flight from (1, v0) -- compared with the
    closed form (A, B fitted to the initial state).  No stall, no crossing."""
    zeta, omega, f0, a, b = 0.05, 1.2, 0.0, [-0.3], [0.0]
    C = f0 / (2 * zeta)
    # fit A, B of the free-flight closed form to u(0) = 1, v(0) = v0
    u_p, v_p = free_flight_exact(zeta, omega, f0, a, b, 0.0, 0.0)
    A = -(v0 - C - float(v_p(0.0))) / (2 * zeta)
    B = 1.0 - A - float(u_p(0.0))
    u_ex, v_ex = free_flight_exact(zeta, omega, f0, a, b, A, B)
    t_end = 2.0  # u stays in (-1, 1) over (0, 2]: checked below
    tt = np.linspace(1e-3, t_end, 2001)
    assert np.all(np.abs(u_ex(tt)) < 1)
    r = solve_reference(zeta, omega, f0, [0.2], [0.0], a, b, 1.0, v0, t_end,
                        t_eval=tt)
    assert r.regions[0] == 0 and r.crossings == []
    assert np.max(np.abs(r.y[0] - u_ex(tt))) < TOL_CLOSED
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED


def test_start_on_boundary_zero_velocity_zero_acceleration():
    """u0 = 1, v0 = 0, f(0) = 0 but f'(0) > 0: the jerk decides -> contact.

    f = 3 (1 - cos Ωt) + sin Ωt; with w = 1 the contact closed form with
    x(0) = x'(0) = 0 applies while x > 0 (x ~ Ω t^3 / 6 near 0; checked)."""
    zeta, omega, f0, a, b = 0.05, 0.4, 3.0, [-3.0], [1.0]  # slow: no undershoot
    # homogeneous constants for x(0) = 0, x'(0) = 0
    u_p, v_p = contact_exact(zeta, omega, f0, a, b, 0.0, 0.0)
    wd = math.sqrt(1 - zeta**2)
    c1 = -(float(u_p(0.0)) - 1.0)
    c2 = (-float(v_p(0.0)) + zeta * c1) / wd
    u_ex, v_ex = contact_exact(zeta, omega, f0, a, b, c1, c2)
    assert abs(u_ex(0.0) - 1) < 1e-15 and abs(v_ex(0.0)) < 1e-15
    t_end = 12.0
    tt = np.linspace(1e-2, t_end, 1001)
    assert np.all(u_ex(tt) > 1)  # premise
    r = solve_reference(zeta, omega, f0, [], [], a, b, 1.0, 0.0, t_end, t_eval=tt)
    assert r.regions == [1] and r.crossings == []
    assert np.max(np.abs(r.y[0] - u_ex(tt))) < TOL_CLOSED
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED


def test_zero_length_restart_is_stepped_over():
    """Start one ulp inside the contact region moving out fast: the exit event
    is found at t ~ 1e-16 (a zero-length segment).  The guard steps over it
    and the rest is the free-flight closed form from (1, -0.5)."""
    zeta, omega, f0, a, b = 0.05, 1.2, 0.0, [0.3], [0.0]
    v0 = -0.5
    C = f0 / (2 * zeta)
    u_p, v_p = free_flight_exact(zeta, omega, f0, a, b, 0.0, 0.0)
    A = -(v0 - C - float(v_p(0.0))) / (2 * zeta)
    B = 1.0 - A - float(u_p(0.0))
    u_ex, v_ex = free_flight_exact(zeta, omega, f0, a, b, A, B)
    t_end = 2.0
    assert np.all(np.abs(u_ex(np.linspace(1e-3, t_end, 1001))) < 1)
    r = solve_reference(zeta, omega, f0, [0.2], [0.0], a, b, np.nextafter(1.0, 2.0), v0, t_end)
    assert r.n_step_overs >= 1
    assert len(r.crossings) == 1 and r.crossings[0].boundary == 1 and r.crossings[0].t < 1e-12
    assert r.regions[-1] == 0
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED


# ---------------------------------------------------------------------------
# 4. impacting motion: consistency
# ---------------------------------------------------------------------------

# Double-sided impacts (crossings of both u = 1 and u = -1) with time-varying
# mesh stiffness: 39 + 36 crossings over 20 periods, transient from (0.5, 0)
# settling onto a *stable* impacting motion.  NOTE: the parameters must be
# well conditioned for such tight comparisons.  E.g. omega = 1.0 (other
# values equal) is sensitive (chaotic-looking, error growth ~e^{0.11 t}):
# there rtol 1e-12 vs 1e-13 differ by 1e-7 after 20 periods, which says
# nothing about the integrator.
IMP = dict(zeta=0.05, omega=0.8, f0=0.1, p=[0.2], q=[0.0], a=[0.5], b=[0.0])
IMP_U0, IMP_V0 = 0.5, 0.0
IMP_T = 2 * np.pi / IMP["omega"]


def _imp(u0, v0, t_end, **kw):
    P = IMP
    return solve_reference(P["zeta"], P["omega"], P["f0"], P["p"], P["q"], P["a"], P["b"],
                           u0, v0, t_end, **kw)


@pytest.fixture(scope="module")
def impacting_run():
    return _imp(IMP_U0, IMP_V0, 20 * IMP_T)


def test_impacting_case_is_impacting(impacting_run):
    bnd = impacting_run.crossing_boundaries
    assert (bnd == 1).sum() >= 30 and (bnd == -1).sum() >= 30
    assert impacting_run.n_step_overs == 0


def test_impacting_split_equals_whole(impacting_run):
    """[0, T1] then [T1, T2] equals [0, T2]: measured ~2e-13 (state) and
    ~1e-12 (crossing times); tolerance 1e-9 (different step sequences, and
    mid-run errors of the transient are amplified to ~1e-10, see below)."""
    T1, T2 = 7.3 * IMP_T, 20 * IMP_T
    r1 = _imp(IMP_U0, IMP_V0, T1)
    r2 = _imp(r1.u, r1.v, T2, t0=T1)
    whole = impacting_run
    assert abs(r2.u - whole.u) < TOL_SPLIT and abs(r2.v - whole.v) < TOL_SPLIT
    split_c = r1.crossings + r2.crossings
    assert len(split_c) == len(whole.crossings)
    for cs, cw in zip(split_c, whole.crossings):
        assert cs.boundary == cw.boundary
        assert abs(cs.t - cw.t) < TOL_SPLIT and abs(cs.v - cw.v) < TOL_SPLIT
    # split exactly at a crossing time as well (restart on a boundary)
    tc = whole.crossings[10].t
    r3 = _imp(IMP_U0, IMP_V0, tc)
    r4 = _imp(r3.u, r3.v, T2, t0=tc)
    assert abs(r4.u - whole.u) < TOL_SPLIT and abs(r4.v - whole.v) < TOL_SPLIT


def test_crossing_sequence_is_consistent(impacting_run):
    """Region logic: from contact (+1) one leaves only through u = 1 moving
    down, from back contact only through u = -1 moving up, and free flight
    ends at u = 1 moving up or u = -1 moving down."""
    region = 0 if abs(IMP_U0) < 1 else int(np.sign(IMP_U0))
    for c in impacting_run.crossings:
        if region == 1:
            assert c.boundary == 1 and c.v < 0
            region = 0
        elif region == -1:
            assert c.boundary == -1 and c.v > 0
            region = 0
        else:
            assert (c.boundary == 1 and c.v > 0) or (c.boundary == -1 and c.v < 0)
            region = c.boundary
    times = impacting_run.crossing_times
    assert np.all(np.diff(times) > 0)


def test_state_continuous_across_crossings(impacting_run):
    """Sample at t_c - h, t_c, t_c + h around every crossing (the two sides
    come from different solve_ivp segments) and compare with the one-sided
    Taylor expansions about the crossing state (b, v_c):

        u(t_c + s) = b + v_c s + acc s^2/2 + jerk_side s^3/6 + O(s^4)
        v(t_c + s) = v_c + acc s + jerk_side s^2/2 + O(s^3)

    On the boundary g = 0, so acc = f(t_c) - 2 zeta v_c on both sides (the
    state *and* the acceleration are continuous).  The jerk is not: in a
    contact region it is f' - 2 zeta acc - w(t_c) v_c, in free flight
    f' - 2 zeta acc.  With h = 3e-5 the remainders are ~1e-14 and the
    dense-output error ~1e-12, so 2e-11 is a sharp test: a state jump at a
    restart, or switching region at the wrong instant (jerk jump term
    w v h^2/2 ~ 3e-10 .. 2e-9 here), would fail it.  Measured worst ~3e-12."""
    zeta = IMP["zeta"]
    w, f, fdot = make_coefficient_functions(IMP["omega"], IMP["f0"], IMP["p"], IMP["q"],
                                            IMP["a"], IMP["b"])
    h = 3e-5
    tc = impacting_run.crossing_times
    te = np.sort(np.concatenate([tc - h, tc, tc + h]))
    r = _imp(IMP_U0, IMP_V0, 20 * IMP_T, t_eval=te)
    assert len(r.crossings) == len(impacting_run.crossings)
    worst = 0.0
    for c in impacting_run.crossings:
        i = int(np.searchsorted(te, c.t))
        assert te[i] == c.t
        b = c.boundary
        acc = f(c.t) - 2 * zeta * c.v
        jerk_free = fdot(c.t) - 2 * zeta * acc
        jerk_contact = jerk_free - w(c.t) * c.v
        entering_contact = np.sign(c.v) == b  # moving outward through u = b
        jerk_after = jerk_contact if entering_contact else jerk_free
        jerk_before = jerk_free if entering_contact else jerk_contact
        assert abs(r.y[0, i] - b) < 1e-12 and abs(r.y[1, i] - c.v) < 1e-12
        for s, k, jerk in ((-h, i - 1, jerk_before), (h, i + 1, jerk_after)):
            u_t = b + c.v * s + acc * s**2 / 2 + jerk * s**3 / 6
            v_t = c.v + acc * s + jerk * s**2 / 2
            err = max(abs(r.y[0, k] - u_t), abs(r.y[1, k] - v_t))
            worst = max(worst, err)
            assert err < 2e-11, (c, s, err)
    assert worst > 0.0


def test_energy_balance_impacting(impacting_run):
    """v(T)^2/2 - v(0)^2/2 = ∫ (f v - 2 zeta v^2 - w g(u) v) dt.

    The integrand is smooth between crossings, so it is integrated with
    16-point Gauss-Legendre on sub-intervals (length <= 1) of every segment
    between consecutive crossing times: quadrature error < 1e-13.  The
    samples come from dense output (~1e-12).  Tolerance 1e-9 (integrand
    O(1), interval ~126)."""
    zeta = IMP["zeta"]
    w, f, _ = make_coefficient_functions(IMP["omega"], IMP["f0"], IMP["p"], IMP["q"],
                                         IMP["a"], IMP["b"])
    t_end = 20 * IMP_T
    brk = np.concatenate([[0.0], impacting_run.crossing_times, [t_end]])
    xg, wg = np.polynomial.legendre.leggauss(16)
    nodes, weights = [], []
    for ta, tb in zip(brk[:-1], brk[1:]):
        m = max(1, int(np.ceil(tb - ta)))
        edges = np.linspace(ta, tb, m + 1)
        for ea, eb in zip(edges[:-1], edges[1:]):
            nodes.append(0.5 * (eb - ea) * xg + 0.5 * (ea + eb))
            weights.append(0.5 * (eb - ea) * wg)
    nodes = np.concatenate(nodes)
    weights = np.concatenate(weights)
    order = np.argsort(nodes)
    nodes, weights = nodes[order], weights[order]
    r = _imp(IMP_U0, IMP_V0, t_end, t_eval=nodes)
    u, v = r.y
    g = np.where(u >= 1, u - 1, np.where(u <= -1, u + 1, 0.0))
    wt = np.array([w(t) for t in nodes])
    ft = np.array([f(t) for t in nodes])
    work = np.sum(weights * (ft * v - 2 * zeta * v**2 - wt * g * v))
    dE = 0.5 * r.v**2 - 0.5 * IMP_V0**2
    assert abs(dE - work) < TOL_SPLIT


def test_impacting_tolerance_convergence(impacting_run):
    """Self-convergence: rtol = atol = 1e-12 vs 3e-14 on 20 periods with 75
    impacts.  Measured: final state ~1e-11; crossing times up to ~2e-10 in
    the middle of the transient (errors are amplified there, then decay on
    the stable motion), crossing velocities ~1e-10.  Hence 1e-10 for the
    final state and 1e-9 for crossings: the global error of the reference
    on an impacting motion is ~1e-10, not the ~1e-11 of smooth motion."""
    tight = _imp(IMP_U0, IMP_V0, 20 * IMP_T, rtol=3e-14, atol=3e-14)
    assert abs(tight.u - impacting_run.u) < TOL_CLOSED
    assert abs(tight.v - impacting_run.v) < TOL_CLOSED
    assert len(tight.crossings) == len(impacting_run.crossings)
    assert np.array_equal(tight.crossing_boundaries, impacting_run.crossing_boundaries)
    assert np.max(np.abs(tight.crossing_times - impacting_run.crossing_times)) < TOL_SPLIT
    assert np.max(np.abs(tight.crossing_velocities - impacting_run.crossing_velocities)) < TOL_SPLIT


# ---------------------------------------------------------------------------
# 5. naive solver and model adaptor
# ---------------------------------------------------------------------------


def test_naive_matches_when_no_kink_is_crossed():
    """Without crossings the naive RHS is the same smooth ODE: ~1e-12."""
    zeta, omega, F, B = 0.05, 1.3, 0.5, 0.3
    u_ex, v_ex, _, _ = type_iv_exact(zeta, omega, F, B)
    t_end = 10 * 2 * np.pi / omega
    r = solve_reference_naive(zeta, omega, 0.0, [0.3], [0.0], [F], [0.0],
                              float(u_ex(0)), float(v_ex(0)), t_end,
                              t_eval=np.linspace(0, t_end, 11))
    assert abs(r.u - u_ex(t_end)) < TOL_CLOSED and abs(r.v - v_ex(t_end)) < TOL_CLOSED
    assert np.max(np.abs(r.y[0] - u_ex(r.t))) < TOL_CLOSED


def test_naive_with_kinks_is_close_but_not_reference_grade(impacting_run):
    """With impacts the naive solver still tracks the motion (loose 1e-5
    sanity bound) and finds the same crossings; its deviation from the
    reference is reported, not asserted small: the kinks inside steps make
    its local error estimate unreliable."""
    P = IMP
    naive = solve_reference_naive(P["zeta"], P["omega"], P["f0"], P["p"], P["q"],
                                  P["a"], P["b"], IMP_U0, IMP_V0, 20 * IMP_T,
                                  record_crossings=True)
    assert abs(naive.u - impacting_run.u) < 1e-5
    assert abs(naive.v - impacting_run.v) < 1e-5
    assert len(naive.crossings) == len(impacting_run.crossings)
    # Measured against a rtol = 3e-14 reference (scipy 1.17): naive error
    # 8.5e-11 with 33.7k RHS evaluations (step rejections at every kink) vs
    # reference 1.3e-11 with 14.5k (incl. dense output).  Only the cost
    # ratio, which is large, is asserted.
    assert naive.nfev > 1.5 * impacting_run.nfev


class _Model:
    zeta, omega, f0 = 0.05, 0.8, 0.1

    def harmonics(self):
        return (np.array([0.2]), np.array([0.0]), np.array([0.5]), np.array([0.0]))


def test_model_adaptor(impacting_run):
    r = solve_reference_model(_Model(), IMP_U0, IMP_V0, 20 * IMP_T)
    assert r.u == impacting_run.u and r.v == impacting_run.v
    assert len(r.crossings) == len(impacting_run.crossings)


def test_zero_length_interval_and_bad_input():
    r = solve_reference(0.05, 1.0, 0.1, [0.2], [0.0], [0.5], [0.0], 0.5, 0.1, 3.0, t0=3.0,
                        t_eval=[3.0])
    assert (r.u, r.v) == (0.5, 0.1) and r.nfev == 0 and np.allclose(r.y[:, 0], [0.5, 0.1])
    with pytest.raises(ValueError):
        solve_reference(0.05, 1.0, 0.1, [], [], [], [], 0.5, 0.0, -1.0)
