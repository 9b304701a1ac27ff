"""Figs. 10 and 11: the route to chaos, drawn and judged where the paper puts each event and
where the model has it.

The paper's Ω values are kept for every panel; where the model has the paper's phenomenon at
another Ω (the crisis of the n = 4 cascade 0.04 % lower, the end of the chaotic attractor
above 0.2203), the panel is drawn at both values and the claim is judged at both: `supported
at a shifted value` when it fails at the paper's value and holds at the model's, the model's
value found by the measure the rule uses (`Context.crisis`, `Context.second_crisis`).
"""

from __future__ import annotations

import numpy as np

from ..plotting.response import title_model
from ..presets import PRESETS
from .claims import Shift, above, both, claim
from .compute import ATTRACTOR_OMEGA, BAND, Context, dataset as _dataset

__all__ = ["FIG10_OMEGA", "draw_fig10", "draw_fig11", "FIG10_CLAIMS", "fig11_claims", "growth_omegas"]

FIG10_OMEGA = {"fig10a": 0.226, "fig10b": 0.22195, "fig10c": 0.2215, "fig10d": 0.221314, "fig10e": 0.221314,
               "fig10f": 0.2203}
PAPER_CRISIS = 0.221314
PAPER_CHAOS = 0.2203
WINDOW_E = 80.0  # periods Fig. 10(e) draws: enough to see the n = 4 pattern and the chaos, few enough to read
# Regular (n = 4-like) and irregular section points, in every panel; neither is a motion type's
# colour (I blue, II orange, III red, IV green), which mean the same in every panel of the run.
REGULAR, IRREGULAR = "C4", "C5"
POINTS = "C4"  # Poincaré points on a history


def _pct(x: float) -> str:
    return f"{100 * x:.3g} %"


def _start_text() -> str:
    return f"Ω decreased gradually from 0.2262, (u, u') = {PRESETS['fig10'].start} there"


# Measures ---------------------------------------------------------------------------------------

def section_numbers(ctx: Context, omega: float) -> tuple[dict, str]:
    """Regular and irregular intervals of the section at Ω (the cascade's state, after
    ``history_transient`` periods, over ``history_periods``)."""
    sec = ctx.section("fig10", omega)
    runs = [b - a for a, b, r in sec.intervals if r]
    chaotic = [b - a for a, b, r in sec.intervals if not r]
    values = {"omega": omega, "regular_share": float(sec.regular.mean()), "regular_intervals": len(runs),
              "irregular_intervals": len(chaotic), "longest_regular": max(runs, default=0),
              "mean_irregular": float(np.mean(chaotic)) if chaotic else 0.0, "sections": int(sec.regular.size)}
    said = (f"Ω = {omega:.7g}: {_pct(values['regular_share'])} of {sec.regular.size} sections regular (n = 4 within "
            f"0.1), {len(runs)} regular interval(s) (longest {values['longest_regular']}) and {len(chaotic)} "
            f"irregular")
    return values, said


def intermittent(values: dict) -> bool:
    """The rule of intermittency: the section switches back and forth."""
    return values["regular_intervals"] >= 2 and values["irregular_intervals"] >= 2


def chaotic_here(ctx: Context, omega: float) -> tuple[bool | None, dict]:
    """Whether the motion the cascade reached at Ω is chaotic and off the n = 4 band: not
    periodic, λ1 > 0 by two error bars, and |u| beyond `BAND` in the drawn window."""
    from ..steady import steady_state

    tr = ctx.history("fig10", omega, periods=64)
    st = steady_state(tr)
    lam = ctx.lyapunov("fig10", omega)
    sec = ctx.section("fig10", omega)
    reach = float(np.abs(sec.trajectory.u).max())
    values = {"omega": omega, "period": st.period or 0, "lambda1": float(lam.exponents[0]),
              "error": float(lam.error[0]), "largest_abs_u": reach}
    return both(not st.period, above(lam.exponents[0], lam.error[0]), reach > BAND), values


def _lam_text(v: dict) -> str:
    return f"λ1 = {v['lambda1']:+.4f} ± {v['error']:.1g}"


def growth_omegas(ctx: Context) -> list[float]:
    """From just below the model's crisis down to the lowest Ω where the chaos is an attractor."""
    bracket = ctx.second_crisis()["bracket"]  # (highest Ω where starts settle, lowest where none does)
    end = bracket[1] if bracket else PAPER_CHAOS
    grid = [w for w in (0.2212, 0.2210, 0.2208, 0.2206, 0.2205, 0.2204, 0.2203) if w >= end]
    return [ctx.crisis()["below"], *grid]


def _median(xs, cap):
    return float(np.median([cap if x is None else x for x in xs]))


def _spearman(x, y) -> float:
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1]) if len(x) > 2 else float("nan")


TREND = 0.8
"""Rank correlation with Ω a sequence must reach to count as falling steadily as Ω falls (out of
1: six points in order; 0.8 allows up to three neighbouring pairs swapped in six, 0.83)."""


def falls_with_omega(omegas, values) -> tuple[bool, float]:
    """The one rule of 'progressively' / 'gradually' over a sequence of Ω: the values fall as Ω
    falls, a monotone trend by rank correlation (>= `TREND`); and the rank correlation."""
    rho = _spearman(list(omegas), list(values))
    return bool(np.isfinite(rho) and rho >= TREND), rho


# Claims ------------------------------------------------------------------------------------------

def _period_claim(name: str, n: int):
    omega = FIG10_OMEGA[name]

    def claims(ctx: Context):
        from ..steady import steady_state

        st = steady_state(ctx.history("fig10", omega, periods=64))
        values = {"period": st.period or 0, "best_period": st.best_period, "deviation": st.deviation,
                  "type": str(st.type.value) if st.type else ""}
        return [claim(f"The response at Ω = {omega:g} is an n = {n} periodic motion.", f"the settled window is "
                      f"periodic with n = {n}", values,
                      st.period == n, f"period {st.period or 'none (not periodic)'}, type "
                      f"{st.type.value if st.type else '-'}, deviation {st.deviation:.1e}", key=f"{name}-period",
                      panels=(name,))]

    return claims


def crisis_claim(ctx: Context):
    crisis = ctx.crisis()
    at_paper, vp = chaotic_here(ctx, PAPER_CRISIS)
    at_model, vm = chaotic_here(ctx, crisis["below"])
    shift = Shift("Ω", PAPER_CRISIS, crisis["omega"], "the n = 4 cascade's band followed down in steps of 1e-6, "
                  f"1e-7, 1e-8 until the motion leaves |u| <= {BAND} within {crisis['periods']} periods; the rule "
                  f"applied at {crisis['below']:g}, the cascade's first value below it")
    return claim(
        f"At about Ω = {PAPER_CRISIS} the n = 4 motion undergoes a boundary crisis and exhibits apparently chaotic "
        "response.", "the motion the cascade reaches is not periodic, λ1 > 0 by two error bars, and it leaves the "
        f"n = 4 band (|u| > {BAND}): at the paper's Ω, and just below the model's crisis",
        {"paper": vp, "model": vm, "crisis": crisis}, at_paper,
        f"at Ω = {PAPER_CRISIS}: period {vp['period'] or 'none'}, {_lam_text(vp)}, |u| <= {vp['largest_abs_u']:.3f} "
        f"(the n = 4 motion, stable); the model's crisis is at Ω = {crisis['omega']:.7f} ({100 * shift.relative:+.3f} "
        f"%); at {crisis['below']:g}: period {vm['period'] or 'none'}, {_lam_text(vm)}, |u| up to "
        f"{vm['largest_abs_u']:.3f}", key="fig10d-crisis", panels=("fig10d",), shift=shift, holds_shifted=at_model)


def intermittency_claim(ctx: Context):
    crisis = ctx.crisis()
    vp, sp = section_numbers(ctx, PAPER_CRISIS)
    vm, sm = section_numbers(ctx, crisis["below"])
    shift = Shift("Ω", PAPER_CRISIS, crisis["below"], f"the cascade's first value below the model's crisis at "
                  f"{crisis['omega']:.7f}")
    return claim(
        "Immediately below the frequency interval where the n = 4 motion is stable, the response switches "
        "temporarily between intervals of regular motion, resembling the n = 4 motion, and chaotic response "
        "(intermittent chaos).", "the Poincaré section switches back and forth: at least two regular and two "
        "irregular intervals (regular: the point returns within 0.1 after 4 sections, in runs of at least 8)",
        {"paper": vp, "model": vm}, intermittent(vp), f"{sp}; {sm}", key="fig10e-intermittency",
        panels=("fig10d", "fig10e", "fig11"), shift=shift, holds_shifted=intermittent(vm))


def small_chaos_claim(ctx: Context):
    crisis = ctx.crisis()
    vp, sp = section_numbers(ctx, PAPER_CRISIS)
    vm, sm = section_numbers(ctx, crisis["below"])
    rule = lambda v: v["irregular_intervals"] > 0 and v["regular_share"] > 0.5  # noqa: E731
    return claim(
        "The intervals of the chaotic motion are small at the beginning (just below the n = 4 window) relative to "
        "the intervals of the regular response.", "there are irregular intervals, and more than half of the "
        "sections lie in regular ones", {"paper": vp, "model": vm}, rule(vp), f"{sp}; {sm}: chaos dominates at once",
        key="fig11-small-chaotic-intervals", panels=("fig10d", "fig11"),
        shift=Shift("Ω", PAPER_CRISIS, crisis["below"], "the cascade's first value below the model's crisis"),
        holds_shifted=rule(vm))


def gradual(omegas, shares) -> tuple[bool, dict]:
    """The rule of 'increase gradually ... until completely chaotic' on the regular shares of the
    sections over decreasing Ω: they fall with Ω (`falls_with_omega`), to at most 1 % at the last,
    and no single step between neighbours carries more than half of the fall (an abrupt change
    followed by a plateau is not gradual)."""
    trend, rho = falls_with_omega(omegas, shares)
    fall = shares[0] - shares[-1]
    step = max((a - b for a, b in zip(shares, shares[1:])), default=0.0)
    ok = trend and shares[-1] <= 0.01 and fall > 0 and step <= 0.5 * fall
    return bool(ok), {"rank_correlation": rho, "largest_step": step, "fall": fall}


def growth_claim(ctx: Context):
    model_range = growth_omegas(ctx)
    paper_range = [PAPER_CRISIS, 0.2212, 0.2210, 0.2208, 0.2206, 0.2205, 0.2204, PAPER_CHAOS]

    def rule(omegas):
        rows = [section_numbers(ctx, w)[0] for w in omegas]
        ok, values = gradual(omegas, [r["regular_share"] for r in rows])
        return rows[0]["irregular_intervals"] > 0 and ok, {"rows": rows, **values}

    at_paper, vp = rule(paper_range)
    at_model, vm = rule(model_range)
    table = lambda v: (", ".join(f"{r['omega']:.7g}: {_pct(r['regular_share'])}" for r in v["rows"])  # noqa: E731
                       + f" (rank correlation {v['rank_correlation']:.2f}; the largest step "
                       f"{100 * v['largest_step']:.3g} of the {100 * v['fall']:.3g} percentage points of the fall)")
    return claim(
        "The intervals of the chaotic motion increase gradually, by decreasing the value of Ω, up until about "
        f"Ω = {PAPER_CHAOS}, where the motion becomes completely chaotic.", "the first Ω has irregular intervals, "
        f"the share of regular sections falls with Ω (rank correlation >= {TREND}) to at most 1 % at the last, and "
        "no single step between neighbouring Ω carries more than half of the fall: over the paper's range "
        "(0.221314 to 0.2203) and the model's (just below its crisis to the lowest Ω where its chaos is an "
        "attractor)", {"paper": vp, "model": vm}, at_paper,
        f"regular share, the paper's range: {table(vp)}; the model's: {table(vm)}",
        key="fig10-chaotic-intervals-grow", panels=("fig10d", "fig10f"),
        shift=Shift("Ω", PAPER_CHAOS, model_range[-1], "the lowest Ω of the grid where every start on the chaotic "
                    "attractor stays chaotic (Context.second_crisis)"), holds_shifted=at_model)


def chaos_claims(ctx: Context):
    s = ctx.settings
    w = ctx.chaos_window(PAPER_CHAOS)
    second = ctx.second_crisis()
    lifetimes = second["lifetimes"][PAPER_CHAOS]
    settled = [x for x in lifetimes if x is not None]
    attractor_omegas = [om for om, xs in second["lifetimes"].items() if all(x is None for x in xs)]
    lowest = min(attractor_omegas, default=None)
    # At the model's value the rule needs a start of its own: the starts above come from the
    # attractor of ATTRACTOR_OMEGA, where they stay chaotic by construction. So: an Ω below that
    # one, and from the state the cascade reached there the motion stays chaotic as long.
    testable = lowest is not None and lowest < ATTRACTOR_OMEGA and round(lowest, 7) in ctx._cascade_grid()
    own = ctx.cascade_lifetime(lowest) if testable else None
    holds_model = testable and own is None
    own_text = ("" if lowest is None or lowest >= ATTRACTOR_OMEGA else
                f"; from the cascade's own state there it {'stays chaotic' if own is None else f'settles after {own} periods'}")
    life = "does not settle" if w["lifetime"] is None else f"settles on n = 1 after {w['lifetime']} periods"
    return [
        claim(f"At about Ω = {PAPER_CHAOS} the motion becomes completely chaotic (over an integration window).",
              "λ1 > 0 by two error bars, over the periods before the motion the cascade reached settles (all of "
              "lyapunov_periods if it does not)", w, above(w["lambda1"], w["error"]),
              f"from the cascade's state the motion {life}; over its first {w['periods']} periods "
              f"{_lam_text(w)}", key="fig10f-chaotic", panels=("fig10f",)),
        claim(f"At Ω = {PAPER_CHAOS} the motion is completely chaotic: a chaotic attractor, not a transient.",
              f"from every one of {len(lifetimes)} states on the chaotic attractor of Ω = {ATTRACTOR_OMEGA} the motion stays "
              f"chaotic for {s.lifetime_periods} periods", {"lifetimes": lifetimes, "max_periods": s.lifetime_periods,
                                                            "by_omega": second["lifetimes"]},
              not settled, f"at {PAPER_CHAOS}: {len(settled)} of {len(lifetimes)} starts settle on an n = 1 motion, "
              f"after {', '.join(map(str, settled)) or '-'} periods (a chaotic transient); the lowest Ω where every "
              f"start stays chaotic is {lowest}{own_text}", key="fig10f-attractor", panels=("fig10f",),
              shift=Shift("Ω", PAPER_CHAOS, lowest, f"the lowest Ω of the grid where every start on the chaotic "
                          f"attractor of {ATTRACTOR_OMEGA} stays chaotic; there the rule is applied to a start not "
                          f"taken from that attractor: the state the Fig. 10 cascade reached (it must stay chaotic "
                          f"for {s.lifetime_periods} periods, and the Ω must lie below {ATTRACTOR_OMEGA})"),
              holds_shifted=holds_model),
        second_crisis_claim(ctx),
    ]


def second_crisis_claim(ctx: Context):
    s = ctx.settings
    second = ctx.second_crisis()
    rows = second["lifetimes"]
    bracket = second["bracket"]
    below = [w for w in rows if bracket is not None and w <= bracket[0]]
    medians = {w: _median(rows[w], float("inf")) for w in below}
    shorter, rho = falls_with_omega(list(medians), list(medians.values()))
    settles = bool(below) and all(any(x is not None for x in rows[w]) for w in below)
    at_paper = bracket is not None and bracket[1] < PAPER_CHAOS and settles and shorter
    at_model = bracket is not None and settles and shorter
    said = ", ".join(f"{w:g}: {'> ' + str(s.lifetime_periods) if not np.isfinite(m) else f'{m:.0f}'}"
                     for w, m in medians.items())
    return claim(
        f"At some Ω below {PAPER_CHAOS} the chaotic response settles to an n = 1 motion through another boundary "
        "crisis; below the crisis value the transition from chaotic to periodic response is completed in a "
        "progressively shorter time.", f"from {s.lifetime_starts} states on the chaotic attractor of Ω = {ATTRACTOR_OMEGA}: "
        f"above the crisis every start stays chaotic for {s.lifetime_periods} periods, below it some settle at "
        "every Ω, the crisis lies below the paper's 0.2203, and the median lifetime falls with Ω (rank correlation "
        f">= {TREND})", {"lifetimes": rows, "bracket": bracket, "median_lifetimes": medians, "rank_correlation": rho},
        at_paper, (f"crisis between Ω = {bracket[0]:g} and {bracket[1]:g} (above the paper's 0.2203)" if bracket
                   else "no crisis in the grid") + f"; median lifetimes below it: {said}; rank correlation {rho:.2f}",
        key="fig10-second-crisis", panels=("fig10f",),
        shift=Shift("Ω", PAPER_CHAOS, second["omega"], "the midpoint of the grid's bracket of the crisis (the "
                    "paper's value is an upper bound: 'some smaller value' than 0.2203)"), holds_shifted=at_model)


FIG10_CLAIMS = {
    "fig10a": _period_claim("fig10a", 1),
    "fig10b": _period_claim("fig10b", 2),
    "fig10c": _period_claim("fig10c", 4),
    "fig10d": lambda ctx: [crisis_claim(ctx), intermittency_claim(ctx), small_chaos_claim(ctx), growth_claim(ctx)],
    "fig10e": lambda ctx: [intermittency_claim(ctx)],
    "fig10f": lambda ctx: [*chaos_claims(ctx), growth_claim(ctx)],
}


def fig11_claims(ctx: Context):
    return [intermittency_claim(ctx), small_chaos_claim(ctx)]


# Drawing -------------------------------------------------------------------------------------------

def _figure(nrows, ncols, width, height, **kw):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    return fig, fig.subplots(nrows, ncols, squeeze=False, **kw)


def _history_vars(prefix: str, t, u, v) -> dict:
    dim = f"{prefix}_t"
    return {
        f"{prefix}_time": (dim, t, {"long_name": "normalized time t", "units": "1"}),
        f"{prefix}_u": (dim, u, {"long_name": "relative displacement u (backlash units)", "units": "1"}),
        f"{prefix}_v": (dim, v, {"long_name": "velocity u'", "units": "1"}),
    }


def _section_vars(prefix: str, sec) -> dict:
    dim = f"{prefix}_section"
    P = sec.trajectory.poincare
    return {
        f"{prefix}_section_time": (dim, sec.trajectory.poincare_t, {"long_name": "time of the section point",
                                                                    "units": "1"}),
        f"{prefix}_section_u": (dim, P[:, 0], {"long_name": "u on the section Ωt ≡ 0", "units": "1"}),
        f"{prefix}_section_v": (dim, P[:, 1], {"long_name": "u' on the section", "units": "1"}),
        f"{prefix}_regular": (dim, sec.regular.astype(np.int8), {"long_name": "1 in a regular interval",
                                                                 "units": "1"}),
    }


def _walls(ax, vertical=False):
    for b in (-1, 1):
        (ax.axvline if vertical else ax.axhline)(b, color="0.6", lw=0.8, ls=":")


def _short(ax_t, ax_p, tr, shown: int, label: str):
    """A short history and its phase portrait with the Poincaré points, one per period."""
    T = tr.model.period
    keep = tr.t <= tr.t[0] + shown * T
    ax_t.plot((tr.t[keep] - tr.t[0]) / T, tr.u[keep], lw=1.0, color="k")
    k = (tr.poincare_t - tr.t[0]) / T
    here = k <= shown
    ax_t.plot(k[here], tr.poincare[here, 0], "o", ms=4, color=POINTS, label="Poincaré points (Ωt ≡ 0 mod 2π)")
    _walls(ax_t)
    ax_t.set_xlabel(f"t / T (after {label})")
    ax_t.set_ylabel("u")
    ax_t.legend(fontsize=7, loc="upper right")
    ax_p.plot(tr.u[keep], tr.v[keep], lw=0.6, color="0.35")
    P = tr.poincare[here]
    distinct = len(np.unique(np.round(P, 3), axis=0))
    ax_p.plot(P[:, 0], P[:, 1], "o", ms=6, color=POINTS, mfc="none", mew=1.5,
              label=f"{len(P)} Poincaré points, {distinct} distinct")
    _walls(ax_p, vertical=True)
    ax_p.set_xlabel("u")
    ax_p.set_ylabel("u'")
    ax_p.legend(fontsize=7, loc="upper right")
    ax_p.set_title("phase portrait", fontsize=9)


def _section_strip(ax, sec, omega: float, label: str):
    """A long history as its section points against the period: regular and irregular intervals
    coloured, the regular ones shaded."""
    T = sec.trajectory.model.period
    t0 = sec.trajectory.t[0]
    k = (sec.trajectory.poincare_t - t0) / T
    P = sec.trajectory.poincare
    for a, b, r in sec.intervals:
        if r:
            ax.axvspan(k[a], k[min(b, len(k)) - 1] + 1, color=REGULAR, alpha=0.12, lw=0)
    reg = sec.regular
    ax.plot(k[reg], P[reg, 0], ".", ms=1.5, color=REGULAR, label=f"regular ({reg.sum()} points)")
    ax.plot(k[~reg], P[~reg, 0], ".", ms=1.5, color=IRREGULAR, label=f"irregular ({(~reg).sum()} points)")
    ax.set_ylabel("u on the section")
    ax.set_xlabel(f"t / T (after {_transient(sec)} periods; {label})")
    ax.set_xlim(0, len(k))
    ax.legend(fontsize=7, loc="upper right", markerscale=5)
    ax.set_title(f"Ω = {omega:.7g}", fontsize=9, loc="left")


def _transient(sec) -> int:
    return int(round(sec.trajectory.window.transient))


def draw_fig10(name: str, ctx: Context):
    """The panel ``name`` (fig10a ... fig10f): figure and data."""
    s = ctx.settings
    omega = FIG10_OMEGA[name]
    letter = name[-1]
    after = f"{s.history_transient} periods; {_start_text()}"
    if name in ("fig10a", "fig10b", "fig10c"):
        tr = ctx.history("fig10", omega, periods=64)
        fig, axes = _figure(1, 2, 12, 4.4, gridspec_kw={"width_ratios": [1.8, 1]})
        _short(axes[0, 0], axes[0, 1], tr, 16, after)
        n = {"a": 1, "b": 2, "c": 4}[letter]
        fig.suptitle(f"Fig. 10({letter}): n = {n} at Ω = {omega:g}: {n} distinct Poincaré point(s) per n periods\n"
                     f"{title_model(tr.model)}", fontsize=9)
        T = tr.model.period
        keep = tr.t <= tr.t[0] + 16 * T
        return fig, _dataset(name, _history_vars("direct", tr.t[keep], tr.u[keep], tr.v[keep]))
    crisis = ctx.crisis()
    model_omega = crisis["below"]
    if name == "fig10d":
        fig, axes = _figure(2, 1, 12, 6.6)
        data = {}
        for ax, w, tag, label in ((axes[0, 0], PAPER_CRISIS, "paper", "the paper's value"),
                                  (axes[1, 0], model_omega, "model", f"just below the model's crisis at "
                                                                     f"{crisis['omega']:.7f}")):
            sec = ctx.section("fig10", w)
            _section_strip(ax, sec, w, label)
            data |= _section_vars(tag, sec)
        fig.suptitle(f"Fig. 10(d): boundary crisis: {s.history_periods} periods of the section, regular (n = 4 "
                     f"within 0.1) and irregular intervals\n{title_model(ctx.history('fig10', omega).model)}",
                     fontsize=9)
        return fig, _dataset(name, data)
    if name == "fig10e":
        fig, axes = _figure(2, 1, 12, 6.6)
        data = {}
        for ax, w, tag in ((axes[0, 0], PAPER_CRISIS, "paper"), (axes[1, 0], model_omega, "model")):
            sec = ctx.section("fig10", w)
            tr = sec.trajectory
            T = tr.model.period
            runs = [(a, b) for a, b, r in sec.intervals if r]
            a, b = max(runs, key=lambda ab: ab[1] - ab[0]) if runs else (0, 0)
            # 80 periods around the end of the longest regular interval: the regular motion, then
            # the burst of chaos that ends it.
            k = (tr.t - tr.t[0]) / T
            lo = max(0.0, min(b - 40.0, k[-1] - WINDOW_E))
            keep = (k >= lo) & (k <= lo + WINDOW_E)
            kk = (tr.poincare_t - tr.t[0]) / T
            regular_t = np.zeros(keep.sum(), bool)
            for ra, rb in runs:
                regular_t |= (k[keep] >= kk[ra]) & (k[keep] < kk[min(rb, len(kk)) - 1] + 1)
            u = tr.u[keep]
            ax.plot(k[keep], np.where(regular_t, u, np.nan), lw=0.6, color=REGULAR, label="regular interval")
            ax.plot(k[keep], np.where(regular_t, np.nan, u), lw=0.6, color=IRREGULAR, label="irregular interval")
            _walls(ax)
            ax.set_xlim(lo, lo + WINDOW_E)
            ax.set_xlabel(f"t / T (after {_transient(sec)} periods)")
            ax.set_ylabel("u")
            ax.legend(fontsize=7, loc="upper right")
            ax.set_title(f"Ω = {w:.7g}" + (" (the paper's value)" if tag == "paper" else
                                           f" (just below the model's crisis at {crisis['omega']:.7f})"),
                         fontsize=9, loc="left")
            data |= _history_vars(tag, tr.t[keep], tr.u[keep], tr.v[keep])
        fig.suptitle(f"Fig. 10(e): intermittent chaos: {WINDOW_E:g} periods around the end of the longest regular "
                     "interval\n"
                     f"{title_model(ctx.history('fig10', omega).model)}", fontsize=9)
        return fig, _dataset(name, data)
    # fig10f: chaos at 0.2203, and how long it lasts
    tr = ctx.history("fig10", omega, periods=64)
    w = ctx.chaos_window(omega)
    fig, axes = _figure(2, 2, 12, 7.6, gridspec_kw={"width_ratios": [1.8, 1]})
    _short(axes[0, 0], axes[0, 1], tr, 16, after)
    gs = axes[1, 0].get_gridspec()
    for ax in axes[1]:
        ax.remove()
    ax = fig.add_subplot(gs[1, :])
    from ..dynamics.stroboscopic import StroboscopicMap

    span = (w["lifetime"] or s.lifetime_periods) + 1000
    strip = StroboscopicMap(tr.model).window(*ctx.cascade(omega), transient=0, periods=span).points
    k = np.arange(len(strip))
    chaotic = k < (w["lifetime"] if w["lifetime"] is not None else len(k))
    ax.plot(k[chaotic], strip[chaotic, 0], ".", ms=1.5, color=IRREGULAR, label="chaotic")
    ax.plot(k[~chaotic], strip[~chaotic, 0], ".", ms=3, color=REGULAR, label="settled: n = 1")
    if w["lifetime"] is not None:
        ax.axvline(w["lifetime"], color="k", lw=0.8, ls="--", label=f"settles after {w['lifetime']} periods")
    ax.set_xlabel("t / T (from the state the cascade reached at Ω = 0.2203)")
    ax.set_ylabel("u on the section")
    ax.legend(fontsize=7, loc="upper right", markerscale=3)
    ax.set_title(f"the whole run: λ1 = {w['lambda1']:+.4f} ± {w['error']:.1g} over its first {w['periods']} "
                 "periods, then an n = 1 motion", fontsize=9, loc="left")
    fig.suptitle(f"Fig. 10(f): chaotic response at Ω = {omega:g}, a chaotic transient\n{title_model(tr.model)}",
                 fontsize=9)
    T = tr.model.period
    keep = tr.t <= tr.t[0] + 16 * T
    data = _history_vars("direct", tr.t[keep], tr.u[keep], tr.v[keep]) | {
        "run_section_u": ("run_section", strip[:, 0], {"long_name": "u on the section, from the cascade's state",
                                                       "units": "1"})}
    return fig, _dataset(name, data)


def draw_fig11(ctx: Context):
    crisis = ctx.crisis()
    fig, axes = _figure(2, 2, 10.4, 9.2)
    data = {}
    for row, (w, tag, label) in enumerate(((PAPER_CRISIS, "paper", "the paper's value"),
                                           (crisis["below"], "model", f"just below the model's crisis at "
                                                                       f"{crisis['omega']:.7f}"))):
        sec = ctx.section("fig10", w)
        for col, regular in enumerate((True, False)):
            ax = axes[row, col]
            P = sec.points(regular)
            ax.plot(P[:, 0], P[:, 1], ".", ms=2.5, color=REGULAR if regular else IRREGULAR)
            if not len(P):
                ax.text(0.5, 0.5, "no irregular interval: the n = 4 motion is stable here", ha="center",
                        va="center", transform=ax.transAxes, fontsize=8)
            ax.set_xlabel("u")
            ax.set_ylabel("u'")
            ax.set_title(f"Ω = {w:.7g} ({label}):\n{'regular' if regular else 'irregular'} intervals, "
                         f"{len(P)} points", fontsize=8)
        data |= _section_vars(tag, sec)
    # The same axes in each column, so the regular points' place in the chaotic set shows.
    for col in range(2):
        lims = [axes[r, col] for r in range(2) if len(axes[r, col].lines[0].get_xdata())]
        if lims:
            x = (min(a.get_xlim()[0] for a in lims), max(a.get_xlim()[1] for a in lims))
            y = (min(a.get_ylim()[0] for a in lims), max(a.get_ylim()[1] for a in lims))
            for r in range(2):
                axes[r, col].set_xlim(*x)
                axes[r, col].set_ylim(*y)
    fig.suptitle("Fig. 11: Poincaré sections (u, u') during intervals of regular and irregular response\n"
                 f"{title_model(ctx.section('fig10', PAPER_CRISIS).trajectory.model)}", fontsize=9)
    return fig, _dataset("fig11", data)
