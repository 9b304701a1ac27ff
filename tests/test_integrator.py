"""The exact-switching integrators against closed forms, identities and their own dense output.

Every test runs with both integrators (the ``integrator`` fixture): the propagator (the
default) and the DOP853 kernel. The tolerances are DOP853's at the tolerances each test
asks for; the propagator, accurate to rounding whatever the tolerances, meets them with
orders to spare (tests/test_propagator.py holds it to its own, tighter ones).
"""

import math

import numpy as np
import pytest

from gearpair import GearPair, MotionType, Status, preset, simulate, steady_state
from gearpair.integrate import IntegrationError, integrate

INTEGRATORS = ("propagator", "dop853")


@pytest.fixture(params=INTEGRATORS)
def integrator(request):
    return request.param


def contact_closed_form(zeta, omega, f0, a, b, u0, v0, t):
    """u(t) in contact (u > 1) with w ≡ 1: x = u - 1 is a damped oscillator under f(t)."""
    d = (1.0 - omega**2) ** 2 + (2.0 * zeta * omega) ** 2
    R = ((1.0 - omega**2) * a - 2.0 * zeta * omega * b) / d
    S = ((1.0 - omega**2) * b + 2.0 * zeta * omega * a) / d
    wd = math.sqrt(1.0 - zeta**2)
    x0 = u0 - 1.0 - f0 - R
    dx0 = v0 - omega * S
    c1, c2 = x0, (dx0 + zeta * x0) / wd
    x = f0 + R * np.cos(omega * t) + S * np.sin(omega * t)
    x += np.exp(-zeta * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    return 1.0 + x


def free_flight_closed_form(zeta, omega, f0, a, b, u0, v0, t):
    """u(t) inside the backlash (|u| < 1): paper sect. 3.2 eq. 13 with a general transient."""
    d = omega**4 + (2.0 * zeta * omega) ** 2
    R = (-(omega**2) * a - 2.0 * zeta * omega * b) / d
    S = (2.0 * zeta * omega * a - omega**2 * b) / d
    C = f0 / (2.0 * zeta)
    A = -(v0 - C - omega * S) / (2.0 * zeta)
    B = u0 - A - R
    return A * np.exp(-2.0 * zeta * t) + B + C * t + R * np.cos(omega * t) + S * np.sin(omega * t)


# DOP853 at rtol = 1e-12 has a global error of a few 1e-12 per unit amplitude over tens of
# periods of this well-damped, non-stiff problem; 1e-10 leaves a factor ~30 of headroom.
CLOSED_FORM_TOL = 1e-10


def test_contact_region_matches_damped_oscillator(integrator):
    model = GearPair(zeta=0.05, omega=0.8, f0=5.0, forcing_cos=(0.4,), forcing_sin=(-0.3,))
    tr = simulate(model, 6.0, 0.5, transient=0, periods=30, rtol=1e-12, atol=1e-14, samples_per_period=16,
                  integrator=integrator)
    assert tr.status is Status.SUCCESS and len(tr.crossings) == 0
    exact = contact_closed_form(0.05, 0.8, 5.0, 0.4, -0.3, 6.0, 0.5, tr.t)
    assert np.max(np.abs(tr.u - exact)) < CLOSED_FORM_TOL
    exact_end = contact_closed_form(0.05, 0.8, 5.0, 0.4, -0.3, 6.0, 0.5, np.array([tr.t_end]))
    assert abs(tr.y_end[0] - exact_end[0]) < CLOSED_FORM_TOL


def test_free_flight_matches_closed_form(integrator):
    model = GearPair(zeta=0.05, omega=2.0, f0=0.0, forcing_cos=(1.0,), forcing_sin=(0.5,))
    # v0 close to the periodic orbit's keeps the drift A e^{-2ζt} small, so |u| < 1 throughout.
    tr = simulate(model, 0.0, -0.2, transient=0, periods=30, rtol=1e-12, atol=1e-14, samples_per_period=16,
                  integrator=integrator)
    assert len(tr.crossings) == 0 and np.max(np.abs(tr.u)) < 1.0
    exact = free_flight_closed_form(0.05, 2.0, 0.0, 1.0, 0.5, 0.0, -0.2, tr.t)
    assert np.max(np.abs(tr.u - exact)) < CLOSED_FORM_TOL


def _tangent_orbit(gap):
    """A free-flight periodic orbit whose maximum is 1 - gap (paper sect. 3.4, type IV).

    u = B + D cos(Ωt + θ - ψ) under f = F cos Ωt with f0 = 0; B is free, so it is chosen to
    put max u at 1 - gap exactly.
    """
    zeta, omega, F = 0.01, 1.3, 0.9
    D = F / (omega * math.hypot(omega, 2.0 * zeta))
    psi = math.atan2(2.0 * zeta, -omega)
    B = 1.0 - gap - D
    u0 = B + D * math.cos(-psi)
    v0 = -D * omega * math.sin(-psi)
    return GearPair(zeta=zeta, omega=omega, forcing_cos=(F,)), u0, v0


@pytest.mark.parametrize("gap", [1e-7, 1e-9])
def test_near_grazing_orbit_never_touches(gap, integrator):
    # The orbit passes within `gap` of u = 1 once per period; steps are much longer than
    # the time it spends within 1e-4 of the boundary, so only the extremum check decides.
    model, u0, v0 = _tangent_orbit(gap)
    tr = simulate(model, u0, v0, transient=0, periods=40, rtol=1e-12, atol=1e-14, integrator=integrator)
    assert len(tr.crossings) == 0
    assert np.max(tr.period_u_max) == pytest.approx(1.0 - gap, abs=1e-11)


@pytest.mark.parametrize("depth", [1e-6, 1e-8])
def test_shallow_contact_is_not_skipped(depth, integrator):
    # Penetrating u = 1 by `depth` lasts ~2 sqrt(2 depth / D)/Ω ≈ 1e-3 time units, far less
    # than one step: a scheme that checks only step ends misses it.
    model, u0, v0 = _tangent_orbit(-depth)
    tr = simulate(model, u0, v0, transient=0, periods=1, rtol=1e-12, atol=1e-14, integrator=integrator)
    assert tr.status.ok
    assert len(tr.crossings) == 2
    assert list(tr.crossings.boundary) == [1, 1]
    assert tr.crossings.velocity[0] > 0 > tr.crossings.velocity[1]
    assert tr.stats["steps"] < 200


def test_exact_grazing_neither_stalls_nor_chatters(integrator):
    model, u0, v0 = _tangent_orbit(0.0)
    tr = simulate(model, u0, v0, transient=0, periods=50, rtol=1e-12, atol=1e-14, integrator=integrator)
    assert tr.status is Status.SUCCESS
    # Tangency is touched once a period at most, entering and leaving: never more.
    assert len(tr.crossings) <= 2 * 50
    assert np.max(tr.period_u_max) == pytest.approx(1.0, abs=1e-10)


def test_poincare_phase_points_lie_on_the_dense_trajectory(integrator):
    # Two routes to the same states: steps clipped to end on the section at phase φ, and the
    # continuous extension of a phase-0 run sampled at t = (φ + 2πk)/Ω (order-7 interpolant,
    # error ~ rtol).
    model = preset("fig5")
    phase = 1.234
    on_section = simulate(model, 0.2, 0.1, transient=3, periods=5, phase=phase, rtol=1e-12, atol=1e-14,
                          integrator=integrator)
    T = model.period
    times = on_section.poincare_t
    assert np.allclose(times, phase / model.omega + T * np.arange(4, 9), rtol=0, atol=1e-12)
    out = integrate(model, np.array([0.2, 0.1]), 0.0, 10, rtol=1e-12, atol=1e-14, max_steps=10**6, t_eval=times,
                    integrator=integrator)
    samples = out.samples
    assert np.allclose(samples, on_section.poincare, rtol=0, atol=1e-9)


def test_liouville_identity_of_the_state_transition_matrix(integrator):
    # det Φ(nT) = exp(-2ζ nT) exactly (Liouville): trace of the Jacobian is -2ζ in every
    # region, and the saltation matrix at u = ±1 is the identity.
    model = preset("fig5")
    for u0, v0, n in [(0.0, 0.0, 3), (1.5, 0.0, 2), (-2.0, 0.0, 4)]:
        y0 = np.array([u0, v0, 1.0, 0.0, 0.0, 1.0])
        out = integrate(model, y0, 0.0, n, rtol=1e-12, atol=1e-14, max_steps=10**6, integrator=integrator)
        assert out.status.ok and out.integrator == integrator
        phi = out.y_end[2:].reshape(2, 2)
        assert np.linalg.det(phi) == pytest.approx(math.exp(-2.0 * model.zeta * n * model.period), rel=1e-9)


def test_fig5_three_coexisting_period_one_motions(integrator):
    # Paper Fig. 5: at Ω = 0.61 motions of types I, II and III coexist and are stable.
    model = preset("fig5")
    found = {}
    for u0 in (0.0, 1.5, -2.0):
        s = steady_state(simulate(model, u0, 0.0, transient=300, periods=32, integrator=integrator))
        assert s.period == 1
        found[s.type] = s
    assert set(found) == {MotionType.I, MotionType.II, MotionType.III}
    assert found[MotionType.I].u_min >= 1.0
    assert -1.0 < found[MotionType.II].u_min < 1.0 < found[MotionType.II].u_max
    assert found[MotionType.III].u_min < -1.0


def test_unsettled_window_is_not_called_periodic(integrator):
    # Ten periods after rest the Fig. 5 transient (decay exp(-ζT) ≈ 0.78 per period) is far
    # from settled: no period may be claimed, and the deviation says how far.
    s = steady_state(simulate(preset("fig5"), 0.0, 0.0, transient=0, periods=10, integrator=integrator))
    assert s.period is None and s.type is None
    assert s.deviation > 1e-3


def test_max_steps_gives_a_status_not_a_number(integrator):
    tr = simulate(preset("fig5"), transient=10, periods=10, max_steps=50, integrator=integrator)
    assert tr.status is Status.MAX_STEPS
    assert "maximum number of steps" in tr.message
    assert tr.poincare.shape == (0, 2)
    with pytest.raises(IntegrationError, match="maximum number of steps"):
        simulate(preset("fig5"), transient=10, periods=10, max_steps=50, check=True, integrator=integrator)
    with pytest.raises(ValueError, match="steady_state|did not finish"):
        steady_state(tr)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(periods=-1), "periods must be an integer in 1..1000000000000, got -1"),
        (dict(transient=2.5), "transient must be an integer in 0..1000000000000, got 2.5"),
        (dict(rtol=0.0), r"rtol must be finite and in \[1e-14, 0.01\], got 0.0"),
        (dict(rtol=10.0), r"rtol must be finite and in \[1e-14, 0.01\], got 10.0"),
        (dict(phase=7.0), r"phase must be in \[0, 2π\), got 7.0"),
        (dict(u0=float("nan")), "u0 must be finite, got nan"),
    ],
)
def test_bad_arguments_are_refused_by_name(kwargs, match, integrator):
    with pytest.raises(ValueError, match=match):
        simulate(preset("fig5"), **kwargs, integrator=integrator)


def test_stage_phase_series_matches_libm():
    # The step evaluates the forcing phase by a Taylor series on |x| <= 1 (see
    # rhs.cos_sin_small); its truncation error is below 1/20! ≈ 4e-19, so only rounding
    # (a few ulp) may separate it from libm.
    from gearpair._kernels.rhs import cos_sin_small

    for x in np.linspace(-1.0, 1.0, 2001):
        c, s = cos_sin_small(x)
        assert abs(c - math.cos(x)) <= 4e-16 and abs(s - math.sin(x)) <= 4e-16


def test_samples_at_requested_times_match_closed_form_and_are_checked(integrator):
    model = GearPair(zeta=0.05, omega=0.8, f0=5.0, forcing_cos=(0.4,), forcing_sin=(-0.3,))
    times = np.sort(np.random.default_rng(1).uniform(0.0, 10 * model.period, 50))
    tr = simulate(model, 6.0, 0.5, transient=5, periods=5, t_eval=times, rtol=1e-12, atol=1e-14, integrator=integrator)
    assert np.array_equal(tr.t, times)
    exact = contact_closed_form(0.05, 0.8, 5.0, 0.4, -0.3, 6.0, 0.5, times)
    assert np.max(np.abs(tr.u - exact)) < CLOSED_FORM_TOL
    with pytest.raises(ValueError, match="t_eval must lie in"):
        simulate(model, t_eval=[0.0, 11 * model.period], transient=5, periods=5, integrator=integrator)
    with pytest.raises(ValueError, match="sorted"):
        simulate(model, t_eval=[2.0, 1.0], integrator=integrator)


def test_contact_inside_a_step_with_two_extrema_is_not_skipped(integrator):
    # u = c - A cos Ωt in free flight (ζ = 0, f = AΩ² cos Ωt) peaks at 1.0024 once a period.
    # At rtol = 1e-3 one step spans both the peak and the velocity's return, so v has the
    # same sign at both ends: only a scan of v inside the step finds the contact. The count
    # and the peak must match a tight run (the peak to the loose run's own accuracy).
    omega, A, c = 1.5, 0.5, 0.5024
    model = GearPair(zeta=0.0, omega=omega, forcing_cos=(A * omega**2,))
    loose = simulate(model, c - A, 0.0, transient=0, periods=2, rtol=1e-3, atol=1e-3, samples_per_period=0,
                     integrator=integrator)
    tight = simulate(model, c - A, 0.0, transient=0, periods=2, rtol=1e-12, atol=1e-12, samples_per_period=0,
                     integrator=integrator)
    assert len(tight.crossings) == 4
    assert len(loose.crossings) == len(tight.crossings)
    assert np.allclose(loose.period_u_max, tight.period_u_max, atol=1e-4)


def test_sample_at_the_final_time_and_the_time_reached_by_a_failed_run(integrator):
    model = preset("fig5")
    tr = simulate(model, transient=2, periods=3, t_eval=[3 * model.period, 5 * model.period], integrator=integrator)
    assert not np.isnan(tr.u).any()
    assert tr.u[-1] == pytest.approx(tr.y_end[0], abs=1e-12) and tr.v[-1] == pytest.approx(tr.y_end[1], abs=1e-12)
    failed = simulate(model, transient=10, periods=10, max_steps=150, integrator=integrator)
    assert failed.status is Status.MAX_STEPS
    # The reported time is where the state was reached: crossings all lie before it, and a
    # fresh integration to that time from the start reproduces the state.
    assert np.all(failed.crossings.t <= failed.t_end + 1e-12)
    T = model.period
    k, rest = divmod(failed.t_end, T)
    again = simulate(model, transient=int(k), periods=1, t_eval=[failed.t_end], rtol=1e-10, atol=1e-12,
                     integrator=integrator)
    assert np.allclose([again.u[0], again.v[0]], failed.y_end, atol=1e-6)


def test_window_converging_onto_period_one_is_not_called_period_two(integrator):
    # Fig. 10 case just above the period doubling of the paper's period-1 motion (Ω = 0.225569
    # by continuation): its flip multiplier is near -1, so a start slightly off the orbit
    # alternates across it and decays only slowly. |P_{k+2} - P_k| is then below tol while
    # |P_{k+1} - P_k| is still shrinking: that is an unsettled period-1 window, not period 2.
    from gearpair.periodic.shooting import find_orbit

    model = preset("fig10", omega=0.2258)
    orbit = find_orbit(model, 0.7334, 0.3224, integrator=integrator)
    assert orbit.converged and orbit.stable and -1.0 < orbit.multipliers[0].real < -0.9
    vals, vecs = np.linalg.eig(orbit.monodromy)
    flip = np.real(vecs[:, np.argmin(vals.real)])
    start = np.array([orbit.u0, orbit.v0]) + 1e-6 * flip
    s = steady_state(simulate(model, *start, transient=0, periods=64, samples_per_period=0,
                              rtol=1e-12, atol=1e-12, integrator=integrator))
    assert s.period is None and s.best_period == 1
    # The same orbit, settled, is period 1.
    s1 = steady_state(simulate(model, orbit.u0, orbit.v0, transient=0, periods=64, samples_per_period=0,
                               rtol=1e-12, atol=1e-12, integrator=integrator))
    assert s1.period == 1
