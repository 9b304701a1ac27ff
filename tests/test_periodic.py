"""Exact periodic orbits, their multipliers and branches, against independent references."""

import math
import os

import numpy as np
import pytest

from gearpair import GearPair, MotionType, preset, simulate
from gearpair.periodic.continuation import continuation, join
from gearpair.periodic.response import response_diagram
from gearpair.periodic.shooting import ShootingError, find_orbit, stroboscopic_map


def _liouville(orbit):
    """Relative error of det M against exp(-2ζnT): trace of every region's Jacobian is -2ζ."""
    exact = math.exp(-2.0 * orbit.model.zeta * orbit.period * orbit.model.period)
    return abs(np.prod(orbit.multipliers).real / exact - 1.0)


def _type_iv_model():
    # f0 = 0 and a weak load: the free-flight orbit u = B + D cos(Ωt - ψ) (paper sect. 3.4)
    # with D = 0.9/(1.3·sqrt(1.3² + 4ζ²)) ≈ 0.53 stays inside the backlash for |B| < 0.47.
    return GearPair(zeta=0.01, omega=1.3, forcing_cos=(0.9,))


def _type_iv_state(B=0.1):
    """The state at t = 0 on the type IV orbit with mean B."""
    zeta, omega, F = 0.01, 1.3, 0.9
    D = F / (omega * math.hypot(omega, 2.0 * zeta))
    psi = math.atan2(2.0 * zeta, -omega)
    return B + D * math.cos(-psi), -D * omega * math.sin(-psi)


@pytest.mark.parametrize(
    "model, guess, kind",
    [
        (preset("fig5"), (1.5, 0.0), MotionType.I),
        (preset("fig5"), (0.0, 0.0), MotionType.II),
        (preset("fig5"), (-2.0, 0.0), MotionType.III),
        (_type_iv_model(), _type_iv_state(), MotionType.IV),
    ],
)
@pytest.mark.parametrize("integrator", ["propagator", "dop853"])
def test_stable_orbits_of_every_type_are_attractors_and_obey_liouville(model, guess, kind, integrator):
    start = simulate(model, *guess, transient=300, periods=1, samples_per_period=0, integrator=integrator).y_end
    orbit = find_orbit(model, *start, integrator=integrator)
    assert orbit.converged and orbit.type is kind and orbit.stable and orbit.integrator == integrator
    # Liouville: det M = exp(-2ζnT); the monodromy integrated at rtol 1e-12 over one
    # period carries ~1e-11 relative error (the propagator's ~1e-15), so 1e-8 fails only on
    # a wrong Jacobian.
    assert _liouville(orbit) < 1e-8
    # Independent check: long direct integration from the orbit stays on it (for type IV
    # the orbit is neutrally placed: any B works, so only multipliers < 1 in modulus
    # count). A stable fixed point of the map is reproduced to the tolerance of both runs.
    tr = simulate(model, orbit.u0, orbit.v0, transient=199, periods=1, samples_per_period=0,
                  rtol=1e-12, atol=1e-12, integrator=integrator)
    assert np.max(np.abs(tr.y_end - [orbit.u0, orbit.v0])) < 1e-8


@pytest.mark.parametrize("integrator", ["propagator", "dop853"])
def test_unstable_orbit_obeys_liouville_and_finite_difference_monodromy(integrator):
    # From rest, Newton finds the unstable type III orbit of Fig. 5 (a saddle, multiplier
    # ~1.48): no direct integration can show it, so check it by identities instead.
    model = preset("fig5")
    orbit = find_orbit(model, 0.0, 0.0, integrator=integrator)
    assert orbit.converged and not orbit.stable and orbit.type is MotionType.III
    assert _liouville(orbit) < 1e-8
    # Central differences of the map with h = 1e-5: truncation O(h²) ~ 1e-10 times the
    # map's second derivative, plus rounding 1e-12/h ~ 1e-7: agreement to 1e-6.
    y = np.array([orbit.u0, orbit.v0])
    h = 1e-5
    fd = np.column_stack([
        (stroboscopic_map(model, y + h * e, 1, integrator=integrator)[0]
         - stroboscopic_map(model, y - h * e, 1, integrator=integrator)[0]) / (2 * h)
        for e in np.eye(2)
    ])
    assert np.max(np.abs(fd - orbit.monodromy)) < 1e-6
    fd_mu = np.sort_complex(np.linalg.eigvals(fd).astype(complex))
    assert np.allclose(fd_mu, np.sort_complex(orbit.multipliers), atol=1e-6)


def test_linear_branch_equals_closed_form_frequency_response():
    # With w ≡ 1 and a large mean load the motion never leaves contact: x = u - 1 obeys
    # x'' + 2ζx' + x = f0 + F cos Ωt, whose amplitude is F / sqrt((1 - Ω²)² + (2ζΩ)²).
    # The corrector's residual tolerance tol·|y| (|y| ≈ 11) becomes a state error of
    # tol·|y|/(1 - |μ|), with |μ| = exp(-ζT) up to 0.73 here: tol = 1e-11 bounds it by 5e-10.
    zeta, F = 0.05, 0.3
    model = GearPair(zeta=zeta, omega=0.5, f0=10.0, forcing_cos=(F,))
    orbit = find_orbit(model, 11.0, 0.0)
    branch = continuation(orbit, "omega", (0.5, 1.6), direction=1.0, ds_max=0.05, tol=1e-11)
    assert branch.message.startswith("left the range")
    exact = F / np.sqrt((1 - branch.values**2) ** 2 + (2 * zeta * branch.values) ** 2)
    assert np.max(np.abs(branch.amplitude - exact)) < 1e-9
    assert all(t is MotionType.I for t in branch.types) and branch.stable.all()
    assert not branch.special_points


def test_fig5_response_diagram_shows_the_papers_branches():
    diagram = response_diagram(preset("fig5"), 0.3, 1.6, seeds=12)
    period_one = [b for b in diagram.branches if b.period == 1]
    assert period_one
    # Three stable period-1 motions of types I, II and III coexist at Ω = 0.61.
    stable_types = set()
    for b in period_one:
        for k in range(len(b) - 1):
            if (b.values[k] - 0.61) * (b.values[k + 1] - 0.61) <= 0 and b.stable[k] and b.stable[k + 1]:
                stable_types.add(b.types[k])
    assert stable_types == {MotionType.I, MotionType.II, MotionType.III}
    main = max(period_one, key=len)
    folds = [s.value for s in main.special_points if s.kind == "fold"]
    grazings = [s for s in main.special_points if s.kind == "grazing"]
    assert len(folds) >= 2 and grazings
    # Hardening type III: its branch reaches higher Ω (a fold near 0.63) than the grazing
    # near 0.55 where it is born. Softening type II: its stable amplitude grows as Ω falls
    # (the motions with deep impacts, u_min < 0.9; the shallow ones next to the grazing I -> II
    # bend the other way first, next test).
    iii = main.values[[t is MotionType.III for t in main.types]]
    assert iii.max() > 0.62 and iii.min() < 0.56
    ii = np.array([t is MotionType.II for t in main.types]) & main.stable & (main.u_min < 0.9)
    omega_ii, amp_ii = main.values[ii], main.amplitude[ii]
    order = np.argsort(omega_ii)
    assert np.all(np.diff(amp_ii[order]) < 0)
    # Every orbit on the branch satisfies Liouville's identity.
    T = 2 * np.pi / main.values
    det = np.prod(main.multipliers, axis=1).real
    assert np.max(np.abs(det / np.exp(-2 * diagram.model.zeta * T) - 1)) < 1e-8


def test_failure_is_reported_not_hidden():
    model = preset("fig5")
    orbit = find_orbit(model, -2.0, 0.0, max_iter=5)
    assert not orbit.converged and "did not converge" in orbit.message and orbit.type is None
    with pytest.raises(ShootingError, match="did not converge"):
        find_orbit(model, -2.0, 0.0, max_iter=5, check=True)
    with pytest.raises(ValueError, match="must be converged"):
        continuation(orbit)


@pytest.mark.parametrize(
    "kwargs, match",
    [(dict(period=0), "period must be an integer in 1..64"), (dict(phase=-1.0), "phase must be in"),
     (dict(tol=0.0), r"tol must be finite and in \(0, 1e-07\]")],
)
def test_bad_shooting_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        find_orbit(preset("fig5"), 0.0, 0.0, **kwargs)


def test_empty_range_and_unknown_parameter_are_refused():
    with pytest.raises(ValueError, match="must not be empty"):
        response_diagram(preset("fig5"), 0.6, 0.6)
    with pytest.raises(ValueError, match="parameter must be one of"):
        response_diagram(preset("fig5"), 0.1, 0.2, parameter="speed")
    with pytest.raises(ValueError, match="one of the paper's eq. 4"):
        response_diagram(GearPair(zeta=0.02, omega=0.5), 0.1, 0.2, parameter="eps")


def test_special_points_read_in_joined_order_and_folds_are_located_precisely():
    model = preset("fig5")
    orbit = find_orbit(model, *simulate(model, 0.0, 0.0, transient=300, periods=1, samples_per_period=0).y_end)

    def branch(ds_max):
        halves = [continuation(orbit, "omega", (0.5, 0.7), direction=d, ds=min(0.01, ds_max), ds_max=ds_max)
                  for d in (-1.0, 1.0)]
        return halves[0], join(*halves)

    back, coarse = branch(0.0325)
    assert coarse.values[len(back) - 1] == pytest.approx(0.61)
    idx = [sp.index for sp in coarse.special_points]
    assert idx == sorted(idx)
    for sp in coarse.special_points:
        if sp.kind == "grazing":  # the label names the types on either side, in joined order
            k = sp.index
            assert sp.detail.startswith(f"type {coarse.types[k]} -> {coarse.types[k + 1]}")
    # Folds from steps of 0.0325 (refined by 16 short steps) against steps of 0.005: the
    # refined location is good to ~(0.0325/16)² ≈ 4e-6.
    _, fine = branch(0.005)
    coarse_folds = sorted(sp.value for sp in coarse.special_points if sp.kind == "fold")
    fine_folds = [sp.value for sp in fine.special_points if sp.kind == "fold"]
    assert len(coarse_folds) >= 2
    for value in coarse_folds:
        assert min(abs(value - f) for f in fine_folds) < 1e-5


def test_period_doubling_is_located_and_the_doubled_branch_followed():
    # Fig. 10 case: the period-1 type III motion the paper shows at Ω = 0.226 loses stability
    # by period doubling on the way to the n = 2 motion of Ω = 0.22195 (paper Fig. 10(a, b)).
    model = preset("fig10", omega=0.226)
    diagram = response_diagram(model, 0.2262, 0.2252, seeds=2, ds_max=0.0002, max_period=2,
                               transient=1500)
    one = [b for b in diagram.branches if b.period == 1]
    two = [b for b in diagram.branches if b.period == 2]
    assert one and two
    pd = [(b, s) for b in one for s in b.special_points if s.kind == "period_doubling"]
    assert pd
    branch, point = pd[0]
    assert 0.2252 < point.value < 0.2262
    # Between the two points that bracket it, a real negative multiplier leaves the unit
    # circle: through -1, not +1 and not as a complex pair.
    k = point.index
    mu = branch.multipliers[k:k + 2, 0]
    assert np.all(mu.real < 0) and np.all(np.abs(mu.imag) < 1e-9)
    assert (abs(mu[0]) - 1.0) * (abs(mu[1]) - 1.0) < 0
    # The doubled branch is born there: it reaches the PD value, where its own multiplier
    # (the square of the parent's -1) is +1.
    born = min(two, key=lambda b: abs(b.values.max() - point.value))
    assert abs(born.values.max() - point.value) < 2e-4
    j = int(np.argmax(born.values))
    assert abs(np.max(np.abs(born.multipliers[j])) - 1.0) < 0.05
    # Liouville on every period-2 orbit of the branch: det M = exp(-2ζ·2T).
    det = np.prod(born.multipliers, axis=1).real
    assert np.max(np.abs(det / np.exp(-2 * model.zeta * 2 * 2 * np.pi / born.values) - 1)) < 1e-8
    assert any(born.stable)


@pytest.mark.parametrize("parameter, bounds", [("f0", (0.25, 0.4)), ("eps", (0.02, 0.05)), ("theta", (0.0, 0.5)),
                                               ("zeta", (0.02, 0.03))])
def test_continuation_in_other_parameters_agrees_with_direct_shooting(parameter, bounds):
    # Type I motion of Fig. 5, continued in another parameter; every fifth point is checked
    # against an orbit shot afresh in a model built with that value (a second route to the
    # same fixed point: agreement to the corrector's tolerance, ~1e-9).
    from gearpair.system import with_parameter

    model = preset("fig5")
    orbit = find_orbit(model, 1.39, 0.0)
    branch = continuation(orbit, parameter, bounds, direction=1.0, ds=0.002, ds_max=0.02)
    assert len(branch) > 3
    for k in range(0, len(branch) - 1, 5):
        m = with_parameter(model, parameter, float(branch.values[k]))
        fresh = find_orbit(m, *branch.states[k])
        assert fresh.converged
        assert np.allclose([fresh.u0, fresh.v0], branch.states[k], atol=1e-8)


def test_type_iv_branch_follows_the_exact_free_flight_amplitude():
    # Type IV motions form a family (the mean B is free, paper sect. 3.4); the branch holds
    # the mean and moves Ω. Its amplitude must be the closed form D = F/(Ω sqrt(Ω² + 4ζ²))
    # of eq. 14, to the corrector's tolerance (orbits converged to 1e-9 relative).
    model = _type_iv_model()
    orbit = find_orbit(model, *_type_iv_state(0.1))
    assert orbit.type is MotionType.IV
    branch = continuation(orbit, "omega", (1.2, 1.6), direction=1.0, ds=0.005, ds_max=0.02)
    assert branch.message.startswith("left the range") and len(branch) > 5
    iv = np.array([t is MotionType.IV for t in branch.types])
    w = branch.values[iv]
    exact = 0.9 / (w * np.sqrt(w**2 + 4 * 0.01**2))
    assert np.max(np.abs(branch.amplitude[iv] - exact)) < 1e-8
    assert branch.stable[iv].all()
    assert not [s for s in branch.special_points if s.kind == "fold"]


def test_period_doubling_cascade_returns_the_doubled_chain():
    from gearpair.periodic.response import period_doubling_cascade

    model = preset("fig10", omega=0.2262)
    start = simulate(preset("fig10", omega=0.226), 0.0, 0.0, transient=2500, periods=1, samples_per_period=0)
    orbit = find_orbit(model, *start.y_end)
    chain = period_doubling_cascade(orbit, "omega", (0.2250, 0.2263), levels=1)
    assert [b.period for b in chain] == [1, 2]
    pd = [s.value for s in chain[0].special_points if s.kind == "period_doubling"]
    # The doubled branch starts where its parent doubles (within one continuation step).
    assert abs(chain[1].values.max() - max(pd)) < 2e-4


# ----------------------------------------------------------------------------- orbit identity


def test_same_orbit_is_the_cyclic_set_of_section_points_at_one_parameter_value():
    from gearpair.system import SAME_ORBIT_RTOL, orbit_distance, same_orbit

    a = np.array([[1.0, 0.5], [2.0, -0.3], [-1.5, 0.2], [0.1, 0.9]])
    assert same_orbit(0.5, a, 0.5, np.roll(a, 1, axis=0))  # any of its n points first
    assert same_orbit(0.5, a, 0.5, np.roll(a, 3, axis=0) + 0.5 * SAME_ORBIT_RTOL)
    assert not same_orbit(0.5, a, 0.5, a[::-1])  # the map visits them in one order only
    assert not same_orbit(0.5, a, 0.5 + 1e-9, a)  # another parameter value, another motion
    assert not same_orbit(0.5, a, 0.5, a[:2])  # a period-2 orbit is not a period-4 one
    assert not same_orbit(0.5, a, 0.5, a + 3 * SAME_ORBIT_RTOL * 2.0)  # scale max(1, |y|) = 2
    assert orbit_distance(a, np.roll(a, 2, axis=0)) == 0.0


def test_a_branch_stops_where_it_runs_onto_a_traced_one_from_either_side():
    # Fig. 5's type I branch traced over [1.2, 1.4]; two more continuations started beyond each
    # of its ends and heading into it must stop where they reach it.
    from gearpair.periodic.identity import TracedBranches

    model = preset("fig5", omega=1.2)
    orbit = find_orbit(model, 1.5, 0.0)
    traced = TracedBranches()
    first = continuation(orbit, "omega", (1.2, 1.4), direction=1.0, ds_max=0.02, traced=traced, label=0)
    assert first.message.startswith("left the range")
    later = find_orbit(model.replace(omega=1.5), 1.5, 0.0)
    second = continuation(later, "omega", (1.0, 1.6), direction=-1.0, ds_max=0.02, traced=traced, label=1)
    assert second.message.startswith("ran onto branch 0")
    # it stops within one step of the first branch's end at Ω = 1.4 (steps <= 0.02 in (u, v, Ω))
    assert 1.4 - 0.02 <= second.values[-1] <= 1.4 + 0.02
    below = find_orbit(model.replace(omega=1.1), 1.5, 0.0)
    third = continuation(below, "omega", (1.0, 1.6), direction=1.0, ds_max=0.02, traced=traced, label=2)
    assert third.message.startswith("ran onto branch 0") and 1.2 - 0.02 <= third.values[-1] <= 1.2 + 0.02


def _retraced(diagram, model):
    """Pairs of branches of one period of which a point (every third) lies on the other, by the
    identity rule itself (interpolation refined by shooting)."""
    from gearpair.periodic.continuation import _Curve, _shoot
    from gearpair.periodic.identity import TracedBranches
    from gearpair.system import with_parameter

    points = [[stroboscopic_map(with_parameter(model, b.parameter, float(w)), y, b.period)[2].strobe[:b.period, :2]
               for w, y in zip(b.values, b.states)] for b in diagram.branches]
    found = []
    for j, bj in enumerate(diagram.branches):
        index = TracedBranches()
        index.add(j, bj.period, bj.values, np.array(points[j]))
        curve = _Curve(model, bj.parameter, bj.period, 0.0)
        for i, bi in enumerate(diagram.branches):
            if i != j and bi.period == bj.period and any(
                    index.find(bi.period, float(bi.values[k]), points[i][k],
                               lambda v, g: _shoot(curve, v, g[0], 1e-10)) is not None
                    for k in range(0, len(bi), 3)):
                found.append((i, j))
    return found


def test_period_two_and_four_branches_born_at_period_doublings_are_traced_once():
    # Fig. 10's two cascades (docs/periodic.md): each period doubling seeds one 2n branch, which
    # ends at its birth (where it passes through the n orbit and would repeat its own orbits
    # shifted by n periods); the seeds of the same 2n orbits from the other doublings are dropped.
    model = preset("fig10", omega=0.2262)
    diagram = response_diagram(model, 0.2263, 0.2216, seeds=4, max_period=4, transient=1500)
    by_period = {n: [b for b in diagram.branches if b.period == n] for n in (1, 2, 4)}
    assert [len(by_period[n]) for n in (1, 2, 4)] == [2, 2, 2]
    assert _retraced(diagram, model) == []
    doublings = {n: sorted(s.value for b in by_period[n] for s in b.special_points if s.kind == "period_doubling")
                 for n in (1, 2)}
    # the 1 -> 2 doublings of the two cascades, as docs/periodic.md reports them (refined to ~1e-6)
    assert np.allclose(doublings[1], [0.225569, 0.225894], atol=5e-6)
    for n in (2, 4):
        for b in by_period[n]:
            assert "reached its birth" in b.message
            end = b.values[np.argmax(b.values)]  # each born at its upper end, the way Ω decreases
            # closed in on to 1e-3 of the largest step (0.025) in (u, u', Ω), with Ω moving slowly
            assert min(abs(end - p) for p in doublings[n // 2]) < 2e-5
        det = np.concatenate([np.prod(b.multipliers, axis=1).real / np.exp(-2 * model.zeta * n * 2 * np.pi / b.values)
                              for b in by_period[n]])
        assert np.max(np.abs(det - 1)) < 1e-8  # Liouville, as in every exact test


def test_fig5_polyline_is_within_1e3_of_orbits_shot_between_its_points():
    # Geometric step control: between consecutive points of the Fig. 5 diagram an orbit shot
    # afresh (at the middle value, from the chord's middle state) has u_max and u_min within
    # 1e-3 of the chord's. Where Ω turns back (a fold) there is no middle value on the curve
    # between the points, so the orbit is the curve's point nearest the chord's middle (Newton
    # on the curve and the plane normal to the chord) and its u_max is compared with the chord's.
    # The control keeps its estimate below 5e-4; the estimate is exact for a parabola and
    # within a factor 2 for a kink, so 1e-3 is what it promises; measured 6.6e-4.
    from gearpair.periodic.continuation import _Curve
    from gearpair.system import with_parameter

    model = preset("fig5")
    diagram = response_diagram(model, 0.3, 1.6)
    (branch,) = diagram.branches
    curve = _Curve(model, "omega", 1, 0.0)
    v, worst = branch.values, 0.0
    for k in range(len(branch) - 1):
        monotone = all(np.sign(v[j + 1] - v[j]) == np.sign(v[k + 1] - v[k]) for j in range(max(k - 1, 0),
                                                                                        min(k + 2, len(v) - 1)))
        if monotone:
            lam = 0.5 * (v[k] + v[k + 1])
            orbit = find_orbit(with_parameter(model, "omega", lam), *(0.5 * (branch.states[k] + branch.states[k + 1])))
            assert orbit.converged
            u_max, u_min = orbit.u_max, orbit.u_min
        else:
            Xa, Xb = np.r_[branch.states[k], v[k]], np.r_[branch.states[k + 1], v[k + 1]]
            Xm, c = 0.5 * (Xa + Xb), (Xb - Xa) / np.linalg.norm(Xb - Xa)
            X = Xm.copy()
            for _ in range(20):
                G, J, _, _ = curve.evaluate(X)
                X = X + np.linalg.lstsq(np.vstack([J, c]), -np.r_[G, c @ (X - Xm)], rcond=None)[0]
            _, _, _, out = curve.evaluate(X)
            u_max, u_min = float(np.max(out.u_max)), float(np.min(out.u_min))
        worst = max(worst, abs(u_max - 0.5 * (branch.u_max[k] + branch.u_max[k + 1])),
                    abs(u_min - 0.5 * (branch.u_min[k] + branch.u_min[k + 1])))
    assert worst < 1e-3
    assert len(branch) < 400  # and not by brute force: 210 points before the control, ~300 with it


def test_seeds_on_a_traced_branch_are_dropped_and_no_two_branches_retrace_each_other():
    # Fig. 7(b) between Ω = 0.45 and 0.6: a period-1 branch and the period-2 branches born at its
    # period doublings; on main two of them were one orbit shifted by a forcing period.
    model = preset("fig7b")
    diagram = response_diagram(model, 0.45, 0.6, max_period=2, seeds=12)
    assert diagram.complete and diagram.seeds["known"] > 0
    periods = sorted(b.period for b in diagram.branches)
    assert periods.count(1) == 1 and periods.count(2) >= 2
    assert _retraced(diagram, model) == []


@pytest.mark.skipif(os.environ.get("GEARPAIR_SLOW") != "1", reason="slow (1-3 min); set GEARPAIR_SLOW=1")
@pytest.mark.parametrize("max_branches", [12, 200])
def test_fig7b_over_its_range_has_no_two_branches_retracing_each_other(max_branches):
    # The case, `gearpair response --preset fig7b --omega-range 0.3 1.6`, with the
    # default budget (reached: said in budget) and without one (18 distinct branches).
    model = preset("fig7b")
    diagram = response_diagram(model, 0.3, 1.6, max_branches=max_branches)
    assert _retraced(diagram, model) == []
    assert diagram.complete == (max_branches > 12)
    assert len(diagram.branches) == min(max_branches, len(diagram.branches)) and len(diagram.branches) >= 12
