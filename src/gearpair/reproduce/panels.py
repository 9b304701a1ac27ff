"""Every panel of the paper's figures 4-12: what it is computed from, how it is drawn, and the
claims of sect. 6 it carries.

Each panel function takes the run's `Context` and returns a `PanelResult`: a matplotlib Figure
(drawn as the paper draws it: stable solid, unstable dashed, direct integration as dots, the
paper's method overlaid on the exact continuation), an xarray Dataset of what was drawn, and
its claims. Figures are made with ``matplotlib.figure.Figure``, never pyplot, so a run changes
no backend.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from ..encoding import type_codes
from ..plotting.response import TYPE_COLOURS, draw_response, legend_handles, title_model
from ..presets import preset
from .claims import RESONANCE_SIGMA, bend, claim, coexisting, gap_to_dots, peak, points, share
from .compute import Context, dataset as _dataset
from .route import FIG10_CLAIMS, draw_fig10, draw_fig11, fig11_claims

__all__ = ["PANELS", "Panel", "PanelResult", "GROUPS"]

QUANTITY = "u_max"  # what the response diagrams draw against Ω


@dataclass(frozen=True)
class PanelResult:
    figure: object  # matplotlib.figure.Figure
    data: object  # xarray.Dataset
    claims: list


@dataclass(frozen=True)
class Panel:
    name: str
    title: str  # the caption, with every parameter that differs between panels
    draw: object  # Context -> (Figure, Dataset)
    claims: object  # Context -> list of Claim: computed without drawing (the verdicts alone)

    def make(self, ctx: Context) -> PanelResult:
        figure, data = self.draw(ctx)
        return PanelResult(figure, data, self.claims(ctx))


# Drawing and data helpers ---------------------------------------------------------------------

def _figure(ncols: int = 1, width: float = 7.5, height: float = 4.6):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width * ncols if ncols > 1 else width, height), layout="constrained")
    axes = fig.subplots(1, ncols)
    return fig, axes


def _suptitle(fig, title: str, fontsize: float = 9) -> None:
    """The figure's title, each line wrapped to the figure's width: constrained layout does not
    wrap a suptitle, and a long one was cut at the figure's edges. (DejaVu Sans averages about
    0.55 em a character.)"""
    import textwrap

    chars = max(20, int(fig.get_figwidth() * 72 / (0.55 * fontsize)))
    fig.suptitle("\n".join(textwrap.fill(line, chars) for line in title.split("\n")), fontsize=fontsize)


def _draw_diagrams(ax, exact, approx=None, dots=None, xlim=None):
    """Exact branches coloured by type (special points marked); the paper's method as a pale
    band beneath them, so the exact colours and dashes stay visible and a gap between the two
    shows as band without line; direct integration as dots coloured by the type of motion
    reached, crosses where it is not periodic. Returns the legend handles."""
    from matplotlib.lines import Line2D

    if approx is not None:
        draw_response(ax, approx, QUANTITY, specials=False, dots=False, underlay=True)
    draw_response(ax, exact, QUANTITY, dots=False)
    handles = legend_handles(diagrams=[exact] + ([approx] if approx is not None else []))
    if approx is not None:
        handles.append(Line2D([], [], color="0.55", lw=5, alpha=0.35, label=f"paper's method ({approx.method}), "
                              "beneath"))
    if dots is not None:
        kinds = np.array(dots["contact"])
        periodic = np.asarray(dots["period"]) > 0
        for t, c in TYPE_COLOURS.items():
            for regular, marker, what in ((True, ".", "periodic"), (False, "x", "not periodic")):
                ok = (kinds == (t if t != "None" else "")) & (periodic == regular)
                if ok.any():
                    ax.plot(dots["values"][ok], dots["u_max"][ok], marker, color=c, ms=4 if regular else 3.5,
                            mew=0.9, zorder=3, ls="")
        handles.append(Line2D([], [], marker=".", color="k", ls="", label="direct integration: periodic (colour: "
                              "its type)"))
        if (~periodic).any():
            handles.append(Line2D([], [], marker="x", color="k", ls="", label="direct integration: not periodic "
                                  "(colour: its contacts)"))
    if xlim is not None:
        ax.set_xlim(*xlim)
    return handles


def _response_figure(title: str, exact, approx=None, dots=None, zoom=None, sections: bool = False):
    """One response diagram; with ``zoom`` (an Ω range), a second panel magnifying it; with
    ``sections``, a second panel of the dots' Poincaré points (an orbit diagram)."""
    second = bool(zoom) or sections
    fig, axes = _figure(2 if second else 1, width=7.5 if not second else 6.2)
    axes = np.atleast_1d(axes)
    handles = _draw_diagrams(axes[0], exact, approx, dots)
    axes[0].legend(handles=handles, fontsize=6.5, loc="upper right")
    if sections:
        _draw_sections(axes[1], dots)
        axes[1].set_xlim(*axes[0].get_xlim())
    if zoom:
        _draw_diagrams(axes[1], exact, approx, dots, xlim=zoom)
        ok = [y for b in exact.branches for x, y in zip(b.values, b.u_max) if zoom[0] <= x <= zoom[1]]
        if ok:
            axes[1].set_ylim(min(ok) - 0.1 * np.ptp(ok) - 0.05, max(ok) + 0.1 * np.ptp(ok) + 0.05)
        axes[1].set_title(f"Ω = {zoom[0]:g} to {zoom[1]:g} magnified", fontsize=8)
    _suptitle(fig, title)
    return fig


def _diagram_vars(prefix: str, diagram) -> dict:
    """Data variables of a response diagram along the dimension ``{prefix}_point``."""
    dim = f"{prefix}_point"
    p = points(diagram, period=None)
    periods = np.concatenate([np.full(len(b), b.period) for b in diagram.branches]) if diagram.branches else np.zeros(0)
    u_min = np.concatenate([b.u_min for b in diagram.branches]) if diagram.branches else np.zeros(0)
    kinds = [t for b in diagram.branches for t in b.types]
    method = diagram.method
    return {
        f"{prefix}_omega": (dim, p["omega"], {"long_name": f"forcing frequency Ω ({method})", "units": "1"}),
        f"{prefix}_u_max": (dim, p["u_max"], {"long_name": f"largest u over the period ({method})", "units": "1"}),
        f"{prefix}_u_min": (dim, u_min, {"long_name": f"smallest u over the period ({method})", "units": "1"}),
        f"{prefix}_stable": (dim, p["stable"].astype(np.int8), {"long_name": "1 if stable", "units": "1"}),
        f"{prefix}_type": (dim, type_codes(kinds), {"long_name": "motion type code (0 none, 1 I, 2 II, 3 III, 4 IV)",
                                                    "units": "1"}),
        f"{prefix}_period": (dim, periods.astype(np.int32), {"long_name": "period n in forcing periods", "units": "1"}),
        f"{prefix}_branch": (dim, p["branch"].astype(np.int32), {"long_name": "branch index", "units": "1"}),
    }


def _dots_vars(prefix: str, dots: dict) -> dict:
    dim = f"{prefix}_dot"
    return {
        f"{prefix}_omega": (dim, dots["values"], {"long_name": "forcing frequency Ω (direct integration)", "units": "1"}),
        f"{prefix}_u_max": (dim, dots["u_max"], {"long_name": "largest u over the window", "units": "1"}),
        f"{prefix}_u_min": (dim, dots["u_min"], {"long_name": "smallest u over the window", "units": "1"}),
        f"{prefix}_period": (dim, np.asarray(dots["period"], np.int32), {"long_name": "period n, 0 if not periodic",
                                                                           "units": "1"}),
        f"{prefix}_sweep": (dim, dots["sweep"].astype(np.int8), {"long_name": "1 swept up, -1 swept down", "units": "1"}),
    }


def _history_vars(prefix: str, tr, periods: float | None = None) -> dict:
    dim = f"{prefix}_t"
    t, u, v = tr.t, tr.u, tr.v
    if periods is not None:
        keep = t >= t[-1] - periods * tr.model.period
        t, u, v = t[keep], u[keep], v[keep]
    return {
        f"{prefix}_time": (dim, t, {"long_name": "normalized time t", "units": "1"}),
        f"{prefix}_u": (dim, u, {"long_name": "relative displacement u (backlash units)", "units": "1"}),
        f"{prefix}_v": (dim, v, {"long_name": "velocity u'", "units": "1"}),
    }


def _title(name: str, text: str) -> str:
    return f"Fig. {name[3:-1]}({name[-1]}): {text}\n{title_model(preset(name))}"


def _pct(x: float) -> str:
    return f"{100 * x:.3g} %"


# Fig. 4: the constant forcing ---------------------------------------------------------------

def _fig4(name: str, f0_text: str, dots: bool = False):
    def draw(ctx: Context):
        exact, approx = ctx.exact(name), ctx.approximate(name)
        d = ctx.dots(name) if dots else None
        title = _title(name, f"effect of the constant forcing, f0 = {f0_text}"
                       + (": the exact periodic branches and what direct integration reaches" if dots else ""))
        fig = _response_figure(title, exact, approx, d, sections=dots)
        variables = _diagram_vars("exact", exact) | _diagram_vars("analytic", approx)
        if d is not None:
            variables |= _dots_vars("direct", d) | {"direct_poincare_u": (
                ("direct_dot", "direct_section"), d["poincare_u"], {"long_name": "u on the Poincaré section Ωt ≡ 0 "
                                                                    "over each dot's window", "units": "1"})}
        return fig, _dataset(name, variables)

    return draw


def _draw_sections(ax, dots):
    """The direct-integration sweep as an orbit diagram: each value's Poincaré points (u),
    coloured by the contacts of the motion; a chaotic attractor is a band, a period-n motion
    n points."""
    from matplotlib.lines import Line2D

    kinds = np.array(dots["contact"])
    periodic = np.asarray(dots["period"]) > 0
    handles = []
    for t, c in TYPE_COLOURS.items():
        ok = kinds == t
        if not ok.any():
            continue
        P = dots["poincare_u"][ok]
        ax.plot(np.repeat(dots["values"][ok], P.shape[1]), P.ravel(), ".", ms=1.6, color=c, alpha=0.8)
        handles.append(Line2D([], [], marker=".", ls="", color=c, label=f"type {t} contacts"))
    chaotic = dots["values"][~periodic]
    if chaotic.size:  # a tick under each value whose window is not periodic
        ax.plot(chaotic, np.zeros_like(chaotic), "|", color="k", ms=8, transform=ax.get_xaxis_transform())
        handles.append(Line2D([], [], marker="|", ls="", color="k", ms=8, label="tick: not periodic"))
    ax.set_xlabel("Ω")
    ax.set_ylabel("u on the Poincaré section")
    ax.set_title("direct integration, swept up and down: the Poincaré points of each value", fontsize=8)
    ax.legend(handles=handles, fontsize=6.5, loc="upper right")


def _fig4a_claims(ctx, near: float = 1.0):
    d = ctx.exact("fig4a")
    p = points(d, None)
    impacting = int(np.isin(p["type"], ["II", "III", "IV"]).sum())
    return [
        claim("For relatively large values of f0, only type I periodic motions, involving no gear-teeth impacts, "
              "are possible.", "no point of any exact branch is of type II, III or IV",
              {"points": len(p["omega"]), "impacting_points": impacting}, impacting == 0,
              f"{impacting} of {len(p['omega'])} exact periodic points involve impacts", key="fig4a-type-I-only",
              panels=("fig4a",)),
        resonance_claim(d, near),
    ]


def resonance_claim(diagram, near: float = 1.0):
    """Fig. 4(a): the type I resonance lies within 0.1 of Ω = ``near`` (the paper: 1)."""
    omega_peak, u_peak = peak(diagram, types=("I",))
    return claim(f"For this type of motions, the resonance occurs in the vicinity of Ω = {near:g}, since the system "
                 "is essentially linear.", f"the largest stable type I u_max lies within 0.1 of Ω = {near:g}",
                 {"omega_peak": omega_peak, "u_max_peak": u_peak}, abs(omega_peak - near) <= 0.1,
                 f"the type I peak u_max = {u_peak:.4g} is at Ω = {omega_peak:.4g}", key="fig4a-resonance",
                 panels=("fig4a",))


def _fig4b(ctx: Context):
    # One colour per motion type in every panel: the two values of f0 get a panel each.
    fig, axes = _figure(2, width=6.2)
    for ax, (name, f0) in zip(axes, (("fig4b-0.6", 0.6), ("fig4b-0.3", 0.3))):
        handles = _draw_diagrams(ax, ctx.exact(name), ctx.approximate(name))
        ax.set_title(f"f0 = {f0}", fontsize=9)
        ax.legend(handles=handles, fontsize=6.5, loc="upper right")
    fig.suptitle("Fig. 4(b): effect of the constant forcing, f0 = 0.6 and 0.3\n"
                 + title_model(preset("fig4b-0.3")).replace("f0 = 0.3", "f0 = 0.6, 0.3"), fontsize=9)
    variables = {}
    for name, tag in (("fig4b-0.6", "f0_0.6"), ("fig4b-0.3", "f0_0.3")):
        variables |= _diagram_vars(f"exact_{tag}", ctx.exact(name)) | _diagram_vars(f"analytic_{tag}",
                                                                                   ctx.approximate(name))
    return fig, _dataset("fig4b", variables)


def _withdrawal_claim(ctx):
    """Figs. 4(a-c): one sentence, judged over the four values of f0 the panels draw."""
    f0s = (("fig4a", 0.75), ("fig4b-0.6", 0.6), ("fig4b-0.3", 0.3), ("fig4c", 0.075))
    shares = {f0: share(ctx.exact(name), ("I",)) for name, f0 in f0s}
    impacts = {f0: {t: share(ctx.exact(name), (t,)) for t in ("II", "III")} for name, f0 in f0s[2:]}
    order = [shares[f0] for _, f0 in f0s]
    holds = (all(a >= b - 1e-9 for a, b in zip(order, order[1:])) and order[-1] < order[0]
             and all(min(v.values()) > 0 for v in impacts.values()))
    return claim("As the value of f0 decreases, the type I motions withdraw gradually, giving way to type II and III "
                 "motions.", "the share of the Ω range with a stable type I motion does not grow as f0 falls "
                 "(0.75, 0.6, 0.3, 0.075) and falls from first to last, and stable type II and III motions exist at "
                 "f0 = 0.3 and 0.075", {"type_I_share": shares, "type_II_III_share": impacts}, holds,
                 "stable type I over " + ", ".join(f"{_pct(shares[f0])} at f0 = {f0}" for _, f0 in f0s)
                 + "; stable type II and III over " + ", ".join(
                     f"{_pct(v['II'])} and {_pct(v['III'])} at f0 = {f0}" for f0, v in impacts.items()),
                 key="fig4-type-I-withdraws", panels=("fig4a", "fig4b", "fig4c"))


def _fig4b_claims(ctx):
    low = ctx.exact("fig4b-0.3")
    soft, hard = bend(low, "II"), bend(low, "III")
    n_stable, at = coexisting(low)
    return [
        _withdrawal_claim(ctx),
        claim("The type II solution branches exhibit softening behavior, while the type III branches present "
              "hardening behavior.", "along the f0 = 0.3 branches u_max correlates negatively with Ω on type II "
              "points and positively on type III points", {"correlation_II": soft, "correlation_III": hard},
              soft < 0 < hard, f"correlation of u_max with Ω: {soft:+.2f} on type II, {hard:+.2f} on type III",
              key="fig4b-bending", panels=("fig4b",)),
        claim("As a result of the bending in the solution branches, multiple stable solutions may coexist, making "
              "possible the appearance of classical jump phenomena.", "at some Ω of the f0 = 0.3 diagram at "
              "least two stable motions coexist", {"most_stable": n_stable, "omega": at}, n_stable >= 2,
              f"{n_stable} stable motions coexist at Ω = {at:.4g}", key="fig4b-coexistence", panels=("fig4b",)),
    ]


def _fig4c_claims(ctx):
    return [_withdrawal_claim(ctx)]


def _fig4d_claims(ctx):
    d, a = ctx.exact("fig4d"), ctx.approximate("fig4d")
    s = ctx.settings
    exact_ii = share(d, ("II",))
    analytic_ii = share(a, ("II",))
    omegas = np.round(np.linspace(0.68, 1.2, s.start_omegas), 4)
    rows = ctx.starts_grid("fig4d", tuple(omegas))
    periodic_ii = sum(1 for r in rows if r["period"] in (1, 2) and r["type"] == "II")
    one_sided_chaos = sum(1 for r in rows if not r["period"] and r["type"] == "II")
    lyap = {w: float(ctx.lyapunov("fig4d", w).exponents[0]) for w in (0.8, 1.0)}
    # The sweep (Fig. 4(d)'s dots) meets subharmonic type II motions the diagram (n <= 2) does not follow.
    dots = ctx.dots("fig4d")
    sweep_ii = sorted({(int(p), round(float(w), 3)) for w, p, c in zip(dots["values"], dots["period"], dots["contact"])
                       if p and c == "II"})
    sweep_periods = sorted({p for p, _ in sweep_ii})
    sweep_omegas = [w for _, w in sweep_ii]
    text = "With f0 = 0.03, type I gives way to stable type II (and III) periodic motions."
    return [
        claim(text, "the exact diagram or direct integration from a grid of starts finds a stable type II "
              "periodic motion of period 1 or 2 (the periods the paper draws)", {"exact_stable_type_II_share": exact_ii, "analytic_stable_type_II_share": analytic_ii,
                                  "starts": len(rows), "ended_periodic_type_II": periodic_ii,
                                  "ended_non_periodic_one_sided": one_sided_chaos, "lambda1": lyap,
                                  "sweep_periodic_type_II": sweep_ii},
              exact_ii > 0 or periodic_ii > 0,
              f"exact continuation: stable type II over {_pct(exact_ii)} of the range (the paper's method: "
              f"{_pct(analytic_ii)}); of {len(rows)} starts at Ω = {', '.join(f'{w:g}' for w in omegas)}, "
              f"{periodic_ii} end on a periodic type II motion of period 1 or 2 and {one_sided_chaos} on a "
              f"non-periodic motion with impacts on one side only; λ1 = {lyap[0.8]:+.3f} at Ω = 0.8, {lyap[1.0]:+.3f} at 1.0"
              + (" (chaotic: what the paper draws as type II there is a chaotic attractor of single-sided impacts)"
                 if one_sided_chaos and min(lyap.values()) > 0 else "")
              + (f"; the sweep meets periodic type II motions only of period {', '.join(map(str, sweep_periods))} "
                 f"(subharmonics the paper does not draw), at Ω = {min(sweep_omegas):g} to {max(sweep_omegas):g}"
                 if sweep_ii else "; the sweep meets no periodic type II motion"), key="fig4d-type-II",
              panels=("fig4d",)),
    ]


# Fig. 5: the method against direct integration ------------------------------------------------

def _resonance(name: str) -> tuple[float, float]:
    eps = preset(name).paper["eps"]
    return 1 - RESONANCE_SIGMA * eps, 1 + RESONANCE_SIGMA * eps


def _agreement_claim(name: str, ctx: Context, text: str):
    window = _resonance(name)
    gap, n = gap_to_dots(ctx.approximate(name), ctx.dots(name), window)
    return claim(text, f"every period-1 dot of direct integration with |Ω - 1| <= {RESONANCE_SIGMA:g}ε lies within "
                 "5 % in u_max of a stable curve of the paper's method",
                 {"largest_relative_gap": gap, "dots_compared": n, "omega_window": window}, n > 0 and gap <= 0.05,
                 f"largest gap {_pct(gap)} over {n} dots in Ω = [{window[0]:.3g}, {window[1]:.3g}]",
                 key=f"{'fig5a' if name == 'fig5' else name}-agreement", panels=("fig5a" if name == "fig5" else name,))


def _fig5a(ctx: Context):
    name = "fig5"
    exact, approx, dots = ctx.exact(name), ctx.approximate(name), ctx.dots(name)
    fig = _response_figure("Fig. 5(a): the paper's method against direct integration (dots), f0 = 0.3 (the paper's "
                           "text; its caption's 0.03 is Fig. 4(d)'s case)\n" + title_model(preset(name)), exact, approx,
                           dots)
    data = _dataset("fig5a", _diagram_vars("exact", exact) | _diagram_vars("analytic", approx)
                    | _dots_vars("direct", dots))
    return fig, data


def _fig5a_claims(ctx: Context):
    name = "fig5"
    at = [str(t) for t in _types_at(ctx.exact(name), 0.61)]
    return [
        _agreement_claim(name, ctx, "The agreement between the analytical and the numerical results (dots) in the "
                         "frequency range expressed by equation (3) is quite good."),
        claim("This forcing value (f0 = 0.3) was chosen because it gives rise to type I, II and III motions "
              "(at Ω = 0.61).", "the exact diagram has stable motions of types I, II and III at Ω = 0.61",
              {"stable_types_at_0.61": at, "f0": preset(name).paper["f0"]}, {"I", "II", "III"} <= set(at),
              f"stable motions at Ω = 0.61: types {', '.join(sorted(at)) or 'none'}. Fig. 5 is computed with "
              "f0 = 0.3, as the paper's text says; its caption's f0 = 0.03 is Fig. 4(d)'s case, which has no type I "
              "or stable periodic type II motion and could not show Fig. 5(b-d)", key="fig5a-types",
              panels=("fig5a",)),
    ]


def _types_at(diagram, omega: float) -> list:
    found = []
    for b in diagram.branches:
        for k in range(len(b) - 1):
            if min(b.values[k], b.values[k + 1]) <= omega <= max(b.values[k], b.values[k + 1]) and b.stable[k]:
                found.append(b.types[k].value if b.types[k] is not None else "")
    return found


def _fig5_state(motion: str):
    """The paper's method's stable period-1 motion of a type at Ω = 0.61 (None if it has none),
    and the direct integration started on its state."""
    from ..periodic import analytic

    model = preset("fig5", omega=0.61)
    solver = {"I": analytic.type1_steady_states, "II": analytic.type2_steady_states,
              "III": analytic.type3_steady_states}[motion]
    kwargs = {} if motion == "I" else {"periods": (1,)}
    found = [s for s in solver(model, **kwargs) if s.valid and s.stable and s.period == 1]
    return model, (found[0] if found else None)


def _fig5_history(motion: str):
    panel = "bcd"["I II III".split().index(motion)]

    def draw(ctx: Context):
        model, state = _fig5_state(motion)
        fig, ax = _figure()
        ax.set_title(f"Fig. 5({panel}): type {motion} motion at Ω = 0.61, the paper's method (line) and direct "
                     f"integration (dots)\n{title_model(model)}", fontsize=9)
        if state is None:
            ax.text(0.5, 0.5, f"the paper's method finds no stable type {motion} motion", ha="center",
                    transform=ax.transAxes)
            return fig, _dataset(f"fig5{panel}", {})
        T = model.period
        tr = ctx.history("fig5", 0.61, transient=400, periods=2, start=tuple(state.state0), samples=32)
        t = tr.t - tr.t[0]
        u_method = state.u(tr.t)
        ax.plot(t / T, u_method, "-", color=TYPE_COLOURS[motion], lw=1.5, label=f"paper's method (type {motion})")
        ax.plot(t[::2] / T, tr.u[::2], ".", color="k", ms=3.5, label="direct integration")
        for b in (-1, 1):
            ax.axhline(b, color="0.6", lw=0.8, ls=":", label="contact boundaries u = ±1" if b == 1 else None)
        ax.set_xlabel("t / T (after 400 periods)")
        ax.set_ylabel("u")
        ax.legend(fontsize=7)
        data = _dataset(f"fig5{panel}", _history_vars("direct", tr) | {
            "method_u": ("direct_t", u_method, {"long_name": "u(t) of the paper's method", "units": "1"})})
        return fig, data

    def claims(ctx: Context):
        text = (f"Response histories of the type {motion} motion obtained at Ω = 0.61 by the present method "
                "(continuous line) and by direct integration (dots) agree.")
        key = f"fig5{panel}-history"
        _, state = _fig5_state(motion)
        if state is None:
            return [claim(text, "the method has a stable motion of this type", {}, False,
                          f"the paper's method finds no stable type {motion} motion at Ω = 0.61", key=key,
                          panels=(f"fig5{panel}",))]
        tr = ctx.history("fig5", 0.61, transient=400, periods=2, start=tuple(state.state0), samples=32)
        u_method = state.u(tr.t)
        gap = float(np.max(np.abs(u_method - tr.u)) / (np.max(tr.u) - np.min(tr.u)))
        ended = str(_steady_type(tr))
        return [claim(text, "the direct integration started on the method's state stays a motion of that type, and "
                      "the two histories differ by at most 5 % of the peak-to-peak u",
                      {"largest_gap_over_range": gap, "direct_type": ended}, gap <= 0.05 and ended == motion,
                      f"direct integration from the method's state ends on a type {ended} motion; largest "
                      f"difference {_pct(gap)} of the peak-to-peak range", key=key, panels=(f"fig5{panel}",))]

    return draw, claims


def _steady_type(tr) -> str:
    from ..steady import steady_state

    st = steady_state(tr, max_period=2)
    return st.type.value if st.type is not None else ""


# Figs. 6-9, 12: response diagrams and the comparisons between them ---------------------------

def _diagram_panel(name: str, caption: str, dots: bool = False, zoom=None):
    def draw(ctx: Context):
        exact, approx = ctx.exact(name), ctx.approximate(name)
        d = ctx.dots(name) if dots else None
        fig = _response_figure(_title(name, caption), exact, approx, d, zoom=zoom)
        variables = _diagram_vars("exact", exact) | _diagram_vars(ctx.method(name), approx)
        if d is not None:
            variables |= _dots_vars("direct", d)
        return fig, _dataset(name, variables)

    return draw


def _stiffness_claims_weak(ctx):
    # Figs. 7(a), 6(a), 4(b) at f0 = 0.3 are one sequence in ε (ζ, θ, f̂1 = εf1 held): ε = 0, 0.001, 0.03.
    p0, pa, pb = (peak(ctx.exact(n))[1] for n in ("fig7a", "fig6a", "fig4b-0.3"))
    da, db = abs(pa - p0) / p0, abs(pb - p0) / p0
    return [claim("Comparison of Fig. 4(b) (f0 = 0.3, ε = 0.03) with Fig. 6(a) (ε = 0.001) shows that the influence "
                  "of the stiffness time variation on the response weakens for relatively small values of ε.",
                  "the largest stable u_max departs less from that of constant stiffness (ε = 0, Fig. 7(a)) at "
                  "ε = 0.001 than at ε = 0.03", {"u_max_peak": {"0": p0, "0.001": pa, "0.03": pb},
                                                  "departure": {"0.001": da, "0.03": db}}, da < db,
                  f"peak u_max {p0:.4g} at ε = 0, {pa:.4g} at ε = 0.001 ({_pct(da)} off), {pb:.4g} at ε = 0.03 "
                  f"({_pct(db)} off)", key="fig6a-weak-variation", panels=("fig6a",))]


def _stiffness_claims_strong(ctx):
    # Every stable motion counts, period 2 included: the paper draws n = 1 only, and at ε = 0.2
    # stable n = 2 motions of types II and III reach far larger u_max than any n = 1 motion.
    names = (("fig6a", 0.001), ("fig4b-0.3", 0.03), ("fig6b", 0.2))
    iii = {eps: share(ctx.exact(n), ("III",), stable=None, period=None) for n, eps in names}
    iii_1 = {eps: share(ctx.exact(n), ("III",), stable=None) for n, eps in names}
    peaks = {eps: peak(ctx.exact(n), period=None)[1] for n, eps in names}
    peaks_1 = {eps: peak(ctx.exact(n), period=1)[1] for n, eps in names}
    order = lambda d: [d[e] for _, e in names]  # noqa: E731
    falls = lambda xs: all(x >= y - 1e-9 for x, y in zip(xs, xs[1:])) and xs[-1] < xs[0]  # noqa: E731
    return [claim("An increase in the value of ε causes a gradual elimination of type III motions and a reduction "
                  "in the maximum response amplitude.", "as ε grows (0.001, 0.03, 0.2) the share of the range with "
                  "type III motions (of any period) and the largest u_max of all stable motions (of any period) both "
                  "do not grow, and both fall from first to last",
                  {"type_III_share": iii, "u_max_peak": peaks, "type_III_share_period_1": iii_1,
                   "u_max_peak_period_1": peaks_1},
                  falls(order(iii)) and falls(order(peaks)),
                  "type III (any period) over " + ", ".join(f"{_pct(iii[e])} at ε = {e:g}" for _, e in names)
                  + "; largest stable u_max " + ", ".join(f"{peaks[e]:.4g}" for _, e in names)
                  + ". Counting the period-1 motions only, as the paper draws them: type III over "
                  + ", ".join(_pct(iii_1[e]) for _, e in names) + ", peak u_max "
                  + ", ".join(f"{peaks_1[e]:.4g}" for _, e in names)
                  + (" (the paper's reading holds for them)" if falls(order(iii_1)) and falls(order(peaks_1)) else ""),
                  key="fig6b-strong-variation", panels=("fig6b",)), *_simple_models_claims(ctx)]


SIMPLE_CASES = ("fig4a", "fig4b-0.6", "fig4b-0.3", "fig4c", "fig4d", "fig6a", "fig6b")
"""The diagrams of Figs. 4 and 6, on which sect. 6 judges the simpler models of sect. 5."""

DUFFING_ALPHAS = (-1.0, 1.0)
"""Eq. 26's cubic coefficient α is not given by the paper: α = O(1) as its ε-scaling assumes, of
either sign (softening and hardening); a case counts as failed when both fail."""


def _misses(ctx, name: str, model) -> dict:
    """Whether a model without backlash misses the exact diagram's essential behaviour: its
    largest stable amplitude (u_max - u_min)/2 is more than 20 % off, or it disagrees on whether
    two stable motions coexist anywhere, or the exact has stable impact motions (types II, III:
    contact lost, which a model without backlash cannot do) over more than 10 % of the range."""
    exact = ctx.exact(name)
    amp = lambda d: max((float(b.amplitude[b.stable].max()) for b in d.branches if b.period == 1  # noqa: E731
                         and b.stable.any()), default=float("nan"))
    a_exact, a_model = amp(exact), amp(model)
    gap = abs(a_model - a_exact) / a_exact
    both_coexist = (coexisting(exact)[0] >= 2, coexisting(model)[0] >= 2)
    impacts = share(exact, ("II", "III"))
    return {"amplitude_exact": a_exact, "amplitude_model": a_model, "relative_gap": gap,
            "coexistence_exact_model": both_coexist, "exact_impact_share": impacts,
            "fails": bool(not gap <= 0.2 or both_coexist[0] != both_coexist[1] or impacts > 0.1)}


def _simple_models_claims(ctx):
    panels = ("fig4a", "fig4b", "fig4c", "fig4d", "fig6a", "fig6b")
    linear = {n: _misses(ctx, n, ctx.simple(n, "linear")) for n in SIMPLE_CASES}
    duffing = {n: {a: _misses(ctx, n, ctx.simple(n, "duffing", a)) for a in DUFFING_ALPHAS} for n in SIMPLE_CASES}
    lin_fail = [n for n, v in linear.items() if v["fails"]]
    duf_fail = [n for n, v in duffing.items() if all(x["fails"] for x in v.values())]
    half = len(SIMPLE_CASES) / 2
    gaps = lambda rows: ", ".join(f"{n} {_pct(v['relative_gap'])}" for n, v in rows)  # noqa: E731
    return [
        claim("The commonly employed linear gear-pair models (sect. 5.1) will fail to capture the essential dynamic "
              "behavior of the gear-pair system in most of the cases (Figs. 4 and 6).", "in more than half of the "
              f"{len(SIMPLE_CASES)} diagrams of Figs. 4 and 6 the linear model (w = 1 + 2ε cos Ωt, no backlash) "
              "misses the exact behaviour: its largest stable amplitude is more than 20 % off, or it disagrees on "
              "coexisting stable motions, or the exact has stable impact motions over more than 10 % of the range",
              {"cases": linear, "failed": lin_fail}, len(lin_fail) > half,
              f"fails in {len(lin_fail)} of {len(SIMPLE_CASES)} ({', '.join(lin_fail) or 'none'}); amplitude gap "
              + gaps(linear.items()), key="sect6-linear-models", panels=panels),
        claim("The non-linear model with equation of motion (26) will also provide poor results in most instances, "
              "because the solutions of system (27) yield response like the classical Duffing oscillator.",
              f"in more than half of the diagrams the Duffing model (eq. 26, α = {DUFFING_ALPHAS[0]:g} and "
              f"{DUFFING_ALPHAS[1]:g}, each) misses the exact behaviour by the same test as the linear model",
              {"cases": duffing, "failed": duf_fail}, len(duf_fail) > half,
              f"fails for both signs of α in {len(duf_fail)} of {len(SIMPLE_CASES)} ({', '.join(duf_fail) or 'none'})"
              "; amplitude gap at α = +1: " + gaps((n, v[1.0]) for n, v in duffing.items()),
              key="sect6-duffing-model", panels=panels),
    ]


def _pwl_accurate_claims(ctx):
    a, b = ctx.exact("fig7a"), ctx.exact("fig6a")
    (wa, pa), (wb, pb) = peak(a), peak(b)
    rel = abs(pa - pb) / pb
    return [claim("The results of the model that ignores the mesh stiffness variations (eq. 28) become quite accurate "
                  "for relatively small values of ε (Fig. 7(a) against Fig. 6(a)).",
                  "the largest stable u_max of eq. 28 is within 5 % of that at ε = 0.001, at an Ω within 0.02",
                  {"eq28_peak": [wa, pa], "eps_0.001_peak": [wb, pb], "relative_difference": rel},
                  rel < 0.05 and abs(wa - wb) < 0.02,
                  f"peak u_max {pa:.4g} at Ω = {wa:.4g} (eq. 28) against {pb:.4g} at {wb:.4g} (ε = 0.001)",
                  key="fig7a-eq28-accurate", panels=("fig7a", "fig6a"))]


def _forcing_claims(ctx):
    a, b = ctx.exact("fig7a"), ctx.exact("fig7b")
    type1 = {"0.075": share(a, ("I",)), "0.4": share(b, ("I",))}
    low = {"0.075": share(a, ("I",), below=0.8), "0.4": share(b, ("I",), below=0.8)}
    impacts = share(b, ("II", "III"))
    doublings = [round(s.value, 5) for br in b.branches if br.period == 1 for s in br.special_points
                 if s.kind == "period_doubling" and br.types[s.index] is not None and br.types[s.index].value == "II"]
    n2 = sum(1 for br in b.branches if br.period == 2)
    return [
        claim("An increase in f̂1 brings a gradual withdrawal of type I motions, especially those lying originally in "
              "the low-frequency range, and a domination of type III and II motions.",
              "at f̂1 = 0.4 stable type I covers less of the range (and of Ω < 0.8) than at 0.075, and stable type "
              "II or III motions cover more of it than type I", {"type_I_share": type1, "type_I_share_below_0.8": low,
                                                                 "type_II_III_share_at_0.4": impacts},
              type1["0.4"] < type1["0.075"] and low["0.4"] <= low["0.075"] and impacts > type1["0.4"],
              f"stable type I over {_pct(type1['0.075'])} → {_pct(type1['0.4'])} of the range "
              f"({_pct(low['0.075'])} → {_pct(low['0.4'])} below Ω = 0.8); types II/III over {_pct(impacts)} at 0.4",
              key="fig7b-type-I-withdraws", panels=("fig7a", "fig7b")),
        claim("At some frequency value, the type II periodic motions lose stability through a period-doubling "
              "bifurcation; n = 2 subharmonic motions appear in that frequency range.",
              "a period doubling on a type II point of a period-1 branch, and a period-2 branch",
              {"type_II_period_doublings": doublings, "period_2_branches": n2}, bool(doublings) and n2 > 0,
              f"period doublings of type II motions at Ω = {', '.join(map(str, doublings)) or 'none'}; "
              f"{n2} period-2 branch(es)", key="fig7b-period-doubling", panels=("fig7b",)),
    ]


def _phase_claims(ctx):
    a, b = ctx.exact("fig8a"), ctx.exact("fig8b")
    pa, pb = peak(a)[1], peak(b)[1]
    ta = {t: round(share(a, (t,)), 4) for t in ("I", "II", "III", "IV")}
    tb = {t: round(share(b, (t,)), 4) for t in ("I", "II", "III", "IV")}
    rel = abs(pa - pb) / max(pa, pb)
    moved = max(abs(ta[t] - tb[t]) for t in ta)
    return [claim("A change in the strength of the out-of-phase forcing component, represented by θ, has an important "
                  "influence on the form of the response diagrams.", "between θ = π/4 and π/2 the largest stable "
                  "u_max changes by more than 10 %, or the share of the range of some stable motion type by more "
                  "than 0.1", {"u_max_peak": {"pi/4": pa, "pi/2": pb}, "stable_share": {"pi/4": ta, "pi/2": tb}},
                  rel > 0.1 or moved > 0.1, f"peak u_max {pa:.4g} (θ = π/4) against {pb:.4g} (π/2), "
                  f"{_pct(rel)}; largest change of a type's share {moved:.3g}", key="fig8-phase",
                  panels=("fig8a", "fig8b"))]


def _damping_claims(ctx):
    a, b = ctx.exact("fig9a"), ctx.exact("fig9b")
    pa, pb = peak(a)[1], peak(b)[1]
    return [claim("The larger the value of the damping parameter, the smaller the solution amplitude.",
                  "the largest stable u_max at μ = 0.8 is smaller than at μ = 0.1",
                  {"u_max_peak": {"mu_0.8": pa, "mu_0.1": pb}}, pa < pb,
                  f"peak u_max {pa:.4g} at μ = 0.8 against {pb:.4g} at μ = 0.1", key="fig9-damping",
                  panels=("fig9a", "fig9b"))]


def _type4_claims(ctx):
    claims = _damping_claims(ctx)
    for label, d in (("exact", ctx.exact("fig9a")), ("paper's method", ctx.approximate("fig9a"))):
        iv = [(b, k) for b in d.branches for k in range(len(b)) if b.types[k] is not None and b.types[k].value == "IV"]
        neutral = max((abs(abs(b.multipliers[k]).max() - 1) for b, k in iv), default=float("nan"))
        claims.append(claim(f"With f0 = 0 type IV motions (no contact) exist and are neutrally stable (sect. 3.4; "
                            f"{label}).", "type IV points exist and their largest |multiplier| is 1 to 1e-6",
                            {"type_IV_points": len(iv), "largest_deviation_from_1": neutral,
                             "share": share(d, ("IV",), stable=None)},
                            bool(iv) and neutral <= 1e-6,
                            f"{len(iv)} type IV points over {_pct(share(d, ('IV',), stable=None))} of the range; "
                            f"largest | |multiplier| - 1 | = {neutral:.2g}",
                            key=f"fig9a-type-IV-{'exact' if label == 'exact' else 'method'}", panels=("fig9a",)))
    return claims


def _higher_harmonics_claims(name: str):
    def claims(ctx):
        d = ctx.dots(name)
        a = ctx.approximate(name)
        low = (d["values"] < 0.7) & (d["period"] == 1)
        excess, at = 0.0, float("nan")
        for omega, u in zip(d["values"][low], d["u_max"][low]):
            curve = [b.u_max[k] for b in a.branches for k in range(len(b) - 1)
                     if min(b.values[k], b.values[k + 1]) <= omega <= max(b.values[k], b.values[k + 1])]
            if curve and u - max(curve) > excess:
                excess, at = float(u - max(curve)), float(omega)
        return [
            claim("The results obtained by direct integration demonstrate the existence of superharmonic resonances "
                  "in the low forcing frequency range.", "below Ω = 0.7 some dot's u_max exceeds every curve of the "
                  "paper's method at its Ω by more than 0.05", {"largest_excess": excess, "omega": at}, excess > 0.05,
                  f"direct integration exceeds the method's curves by up to {excess:.3g} in u_max (at Ω = {at:.4g})",
                  key=f"{name}-superharmonics", panels=(name,)),
            _agreement_claim(name, ctx, "Even in this case, the results show good agreement in the range of the "
                             "resonance expressed by condition (3)."),
        ]

    return claims


# The registry -----------------------------------------------------------------------------------

_FIG5 = {m: _fig5_history(m) for m in ("I", "II", "III")}

PANELS: dict[str, Panel] = {p.name: p for p in (
    Panel("fig4a", "Fig. 4(a): constant forcing f0 = 0.75", _fig4("fig4a", "0.75"), _fig4a_claims),
    Panel("fig4b", "Fig. 4(b): constant forcing f0 = 0.6 and 0.3", _fig4b, _fig4b_claims),
    Panel("fig4c", "Fig. 4(c): constant forcing f0 = 0.075", _fig4("fig4c", "0.075"), _fig4c_claims),
    Panel("fig4d", "Fig. 4(d): constant forcing f0 = 0.03", _fig4("fig4d", "0.03", dots=True), _fig4d_claims),
    Panel("fig5a", "Fig. 5(a): the paper's method against direct integration, f0 = 0.3", _fig5a, _fig5a_claims),
    Panel("fig5b", "Fig. 5(b): type I motion at Ω = 0.61", *_FIG5["I"]),
    Panel("fig5c", "Fig. 5(c): type II motion at Ω = 0.61", *_FIG5["II"]),
    Panel("fig5d", "Fig. 5(d): type III motion at Ω = 0.61", *_FIG5["III"]),
    Panel("fig6a", "Fig. 6(a): stiffness variation ε = 0.001",
          _diagram_panel("fig6a", "effect of the stiffness variation, ε = 0.001"), _stiffness_claims_weak),
    Panel("fig6b", "Fig. 6(b): stiffness variation ε = 0.2",
          _diagram_panel("fig6b", "effect of the stiffness variation, ε = 0.2"), _stiffness_claims_strong),
    Panel("fig7a", "Fig. 7(a): eq. 28, f̂1 = 0.075",
          _diagram_panel("fig7a", "piecewise-linear model eq. 28, f̂1 = 0.075"), _pwl_accurate_claims),
    Panel("fig7b", "Fig. 7(b): eq. 28, f̂1 = 0.4",
          _diagram_panel("fig7b", "piecewise-linear model eq. 28, f̂1 = 0.4", zoom=(0.3, 0.56)), _forcing_claims),
    Panel("fig8a", "Fig. 8(a): forcing phase θ = π/4",
          _diagram_panel("fig8a", "effect of the forcing phase, θ = π/4"), _phase_claims),
    Panel("fig8b", "Fig. 8(b): forcing phase θ = π/2",
          _diagram_panel("fig8b", "effect of the forcing phase, θ = π/2"), _phase_claims),
    Panel("fig9a", "Fig. 9(a): damping μ = 0.8", _diagram_panel("fig9a", "effect of damping, μ = 0.8"),
          _type4_claims),
    Panel("fig9b", "Fig. 9(b): damping μ = 0.1", _diagram_panel("fig9b", "effect of damping, μ = 0.1"),
          _damping_claims),
    Panel("fig10a", "Fig. 10(a): n = 1 at Ω = 0.226", partial(draw_fig10, "fig10a"), FIG10_CLAIMS["fig10a"]),
    Panel("fig10b", "Fig. 10(b): n = 2 at Ω = 0.22195", partial(draw_fig10, "fig10b"), FIG10_CLAIMS["fig10b"]),
    Panel("fig10c", "Fig. 10(c): n = 4 at Ω = 0.2215", partial(draw_fig10, "fig10c"), FIG10_CLAIMS["fig10c"]),
    Panel("fig10d", "Fig. 10(d): boundary crisis, at Ω = 0.221314 and just below the model's crisis",
          partial(draw_fig10, "fig10d"), FIG10_CLAIMS["fig10d"]),
    Panel("fig10e", "Fig. 10(e): intermittency, at Ω = 0.221314 and just below the model's crisis",
          partial(draw_fig10, "fig10e"), FIG10_CLAIMS["fig10e"]),
    Panel("fig10f", "Fig. 10(f): Ω = 0.2203, chaos", partial(draw_fig10, "fig10f"), FIG10_CLAIMS["fig10f"]),
    Panel("fig11", "Fig. 11: Poincaré sections at Ω = 0.221314 and just below the model's crisis", draw_fig11,
          fig11_claims),
    Panel("fig12a", "Fig. 12(a): higher stiffness harmonics",
          _diagram_panel("fig12a", "higher stiffness harmonics, the paper's method against direct integration of "
                         "eq. 2", dots=True), _higher_harmonics_claims("fig12a")),
    Panel("fig12b", "Fig. 12(b): higher stiffness and forcing harmonics",
          _diagram_panel("fig12b", "higher stiffness and forcing harmonics, the paper's method against direct "
                         "integration of eq. 2", dots=True), _higher_harmonics_claims("fig12b")),
)}

GROUPS = {group: [n for n in PANELS if n.rstrip("abcdef") == group] for group in
          sorted({n.rstrip("abcdef") for n in PANELS})}
"""A figure's name selects its panels (``fig10`` selects fig10a-fig10f)."""
