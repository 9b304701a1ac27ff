"""What the figures are computed from, each computed once per run and shared between panels.

A `Context` holds the run's `Settings` and caches every diagram, sweep and history by what it
depends on, so that a claim comparing two figures (Fig. 6(b) against Fig. 6(a) and 4(b), say)
reuses what those figures computed.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass

import numpy as np

from ..presets import PRESETS, preset

__all__ = ["Settings", "QUICK", "FULL", "Context", "dataset"]


@dataclass(frozen=True)
class Settings:
    """Resolution of a run (`QUICK` for ``--quick``, `FULL` otherwise)."""

    seeds: int  # seeding integrations of the response diagrams, up and down
    max_period: int  # largest n of the branches followed (the paper shows n = 1, 2)
    max_branches: int
    max_points: int | None  # per continuation; None: gearpair's default (scales with the range)
    accuracy: float  # geometric step control: chords within this of the curve in u_max
    dots: int  # direct-integration values per sweep direction (the paper's dots)
    dot_transient: int  # periods each dot discards
    starts: int  # a starts x starts grid of initial states where a claim needs many starts
    start_omegas: int  # frequencies of that grid
    lyapunov_periods: int
    history_transient: int  # Fig. 10: periods before the drawn window, from the cascade's state
    history_periods: int  # Fig. 10 (d, e) and 11: the long windows of intermittency
    lifetime_periods: int  # how long a chaotic transient is followed before it counts as an attractor
    lifetime_starts: int

    def as_dict(self) -> dict:
        return asdict(self)


# The windows of Fig. 10 and 11 (history_periods, lifetime_*) are the same at both resolutions:
# what they measure on a chaotic orbit (how many regular intervals, how long a transient lasts)
# moves with the window's length, so a shorter quick window would change verdicts, not just
# drawing; they cost seconds.
QUICK = Settings(seeds=8, max_period=2, max_branches=8, max_points=600, accuracy=4e-3, dots=30, dot_transient=300,
                 starts=3, start_omegas=3, lyapunov_periods=4000, history_transient=1000, history_periods=6000,
                 lifetime_periods=30000, lifetime_starts=5)
FULL = Settings(seeds=24, max_period=2, max_branches=24, max_points=None, accuracy=1e-3, dots=80, dot_transient=600,
                starts=5, start_omegas=6, lyapunov_periods=20000, history_transient=1000, history_periods=6000,
                lifetime_periods=30000, lifetime_starts=5)


CASCADE_TARGETS = (0.226, 0.22195, 0.2215, 0.221314, 0.2205, 0.2203)
"""The Ω of Fig. 10's panels, and 0.2205, where the chaotic attractor the lifetimes start on lives."""

BAND = 1.55
"""|u| the n = 4 cascade's motions stay within (n = 4 at 0.2215: u in [-1.492, 1.470]; the banded
chaos at its end: [-1.494, 1.474]); the large chaotic attractor beyond its crisis reaches 1.7."""

CRISIS_SEARCH = (0.2213, 0.2212)
"""Where the crisis of the n = 4 cascade is looked for (the paper's value 0.221314 just above)."""

CRISIS_PERIODS = 3000
"""Periods a motion must stay within `BAND` to count as still on the cascade's band."""

ATTRACTOR_OMEGA = 0.2206
"""Ω whose chaotic attractor supplies the starts of the lifetimes (`Context.second_crisis`)."""

SECOND_CRISIS_GRID = (0.2206, 0.2205, 0.2204, 0.2203, 0.2202, 0.2201, 0.2200, 0.2199)
"""Ω at which the lifetime of the chaos is measured, to locate the second crisis (back to n = 1)."""


def dataset(title: str, variables: dict, **attrs):
    """An xarray Dataset of a panel's data from {name: (dims, values, attributes)}."""
    import xarray as xr

    return xr.Dataset({k: xr.Variable(dims, data, a) for k, (dims, data, a) in variables.items()},
                      attrs={"title": title, **attrs})


def omega_range(name: str) -> tuple[float, float]:
    return PRESETS[name].omega_range


class Context:
    """The run's computations, cached."""

    def __init__(self, settings: Settings):
        self.settings = settings
        self._cache: dict = {}

    def _cached(self, key, compute):
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    # Response diagrams -------------------------------------------------------------------------
    def exact(self, name: str):
        """The exact response diagram of a preset over its Ω range (shooting and continuation)."""
        from ..periodic import response_diagram

        s = self.settings
        return self._cached(("exact", name), lambda: response_diagram(
            preset(name), *omega_range(name), seeds=s.seeds, max_period=s.max_period, max_branches=s.max_branches,
            max_points=s.max_points, accuracy=s.accuracy))

    def approximate(self, name: str):
        """The paper's method: its semi-analytical solution (eq. 4), or eq. 28's exact
        piecewise-linear solution for the ε = 0 presets of Fig. 7."""
        from ..periodic.analytic import AnalyticWarning, response

        s = self.settings
        method = self.method(name)

        def compute():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AnalyticWarning)  # its range of validity is a claim checked here
                return response(preset(name), method, *omega_range(name), seeds=s.seeds, max_period=s.max_period,
                                max_branches=s.max_branches, max_points=s.max_points, accuracy=s.accuracy)

        return self._cached(("approximate", name), compute)

    def simple(self, name: str, method: str, alpha: float | None = None):
        """The response diagram of one of sect. 5's simpler models (``linear``: no backlash;
        ``duffing``: eq. 26 with its cubic coefficient ``alpha``) over the preset's range."""
        from ..periodic.analytic import AnalyticWarning, response

        s = self.settings

        def compute():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AnalyticWarning)
                return response(preset(name), method, *omega_range(name), seeds=s.seeds, max_period=1,
                                max_branches=s.max_branches, max_points=s.max_points, accuracy=s.accuracy,
                                **({} if alpha is None else {"alpha": alpha}))

        return self._cached(("simple", name, method, alpha), compute)

    def start(self, name: str, omega: float) -> tuple[float, float]:
        """Where a direct integration at Ω starts: for Fig. 10, the state the paper's procedure
        reaches there (see `cascade`); otherwise the preset's start state, or rest."""
        if name == "fig10":
            return self.cascade(omega)
        return PRESETS[name].start or (0.0, 0.0)

    def cascade(self, omega: float) -> tuple[float, float]:
        """Fig. 10 as the paper made it: from the preset's start at Ω = 0.2262, Ω decreased
        gradually, each value starting where the previous ended (steps of 1e-4, of 1e-5 between
        0.2216 and 0.2212 where the n = 4 motion and the large chaotic attractor coexist), so the
        attractor followed is the cascade's, not whichever a start at Ω itself falls into."""
        from ..dynamics.bifurcation import bifurcation_diagram

        def compute():
            grid = np.concatenate([np.arange(0.2262, 0.22160, -1e-4), np.arange(0.2216, 0.22120, -1e-5),
                                   np.arange(0.2212, 0.22019, -1e-4), list(CASCADE_TARGETS)])
            grid = np.unique(np.round(grid, 7))[::-1]
            sweep = bifurcation_diagram(preset("fig10"), "omega", grid, u0=PRESETS["fig10"].start[0],
                                        v0=PRESETS["fig10"].start[1], transient=300, periods=8,
                                        first_transient=2000)
            return {round(float(w), 7): (float(u), float(v)) for w, (u, v) in zip(sweep.values, sweep.final_states)}

        states = self._cached(("cascade",), compute)
        key = round(float(omega), 7)
        if key not in states:
            raise ValueError(f"Ω = {omega} is not on the Fig. 10 cascade's grid (one of {sorted(CASCADE_TARGETS)})")
        return states[key]

    @staticmethod
    def method(name: str) -> str:
        return "pwl" if PRESETS[name].form == "model" else "analytic"

    # Direct integration ------------------------------------------------------------------------
    def dots(self, name: str) -> dict:
        """Direct integration of the preset's equation swept up and down its Ω range, each value
        starting where the previous ended (the paper's dots): values, u_max, u_min, period, type."""
        from ..dynamics.bifurcation import bifurcation_diagram
        from ..steady import motion_type

        s = self.settings

        def compute():
            lo, hi = omega_range(name)
            parts = [bifurcation_diagram(preset(name), "omega", np.linspace(a, b, s.dots), transient=s.dot_transient,
                                         periods=32, first_transient=3 * s.dot_transient)
                     for a, b in ((lo, hi), (hi, lo))]
            return {
                "values": np.concatenate([p.values for p in parts]),
                "u_max": np.concatenate([p.u_max for p in parts]),
                "u_min": np.concatenate([p.u_min for p in parts]),
                "period": np.concatenate([p.period for p in parts]),
                "type": [str(t) if t is not None else "" for p in parts for t in p.types],
                # The contact pattern of every dot, periodic or not (a chaotic motion with impacts
                # on one side only is of type II by the same rule of u_min and u_max).
                "contact": [str(motion_type(a, b).value) for p in parts for a, b in zip(p.u_min, p.u_max)],
                "sweep": np.repeat([1, -1], s.dots),
                "poincare_u": np.concatenate([p.poincare[:, :, 0] for p in parts]),  # (values, periods)
            }

        return self._cached(("dots", name), compute)

    def history(self, name: str, omega: float, transient: int | None = None, periods: int = 64,
                start=None, samples: int = 64):
        """A direct integration at Ω from the preset's start state, after ``transient`` periods."""
        from ..integrate import simulate

        s = self.settings
        start = self.start(name, omega) if start is None else start
        transient = s.history_transient if transient is None else transient
        return self._cached(("history", name, omega, transient, periods, tuple(start), samples), lambda: simulate(
            preset(name, omega=omega), *start, transient=transient, periods=periods, samples_per_period=samples))

    def lyapunov(self, name: str, omega: float, start=None):
        from ..dynamics.lyapunov import lyapunov_exponents

        s = self.settings
        start = self.start(name, omega) if start is None else start
        return self._cached(("lyapunov", name, omega, tuple(start)), lambda: lyapunov_exponents(
            preset(name, omega=omega), *start, transient=1000, periods=s.lyapunov_periods))

    def section(self, name: str, omega: float, period: int = 4, tol: float = 0.1):
        from ..dynamics.maps import interval_section

        s = self.settings
        start = self.start(name, omega)
        return self._cached(("section", name, omega, period, tol), lambda: interval_section(
            preset(name, omega=omega), *start, transient=s.history_transient, periods=s.history_periods,
            period=period, tol=tol, samples_per_period=32))

    def lifetimes(self, name: str, omega: float, attractor_omega: float) -> list:
        """Periods until the motion at Ω settles, from states on the chaotic attractor of a
        nearby Ω (None: not settled within ``lifetime_periods``): how long a chaos lasts."""
        from ..dynamics.stroboscopic import StroboscopicMap
        from ..dynamics.transients import transient_lifetime

        s = self.settings
        start = self.start(name, attractor_omega)

        def compute():
            on = StroboscopicMap(preset(name, omega=attractor_omega)).window(*start, transient=600, periods=400).points
            states = on[:: len(on) // s.lifetime_starts][: s.lifetime_starts]
            model = preset(name, omega=omega)
            return [transient_lifetime(model, float(u), float(v), max_periods=s.lifetime_periods) for u, v in states]

        return self._cached(("lifetimes", name, omega, attractor_omega), compute)

    def starts_grid(self, name: str, omegas) -> list[dict]:
        """Direct integration from a grid of starts at each Ω: where every start ends."""
        from ..integrate import simulate
        from ..steady import motion_type, steady_state

        s = self.settings

        def compute():
            rows = []
            grid = [(u, v) for u in np.linspace(-2.0, 2.0, s.starts) for v in np.linspace(-1.0, 1.0, s.starts)]
            for omega in omegas:
                model = preset(name, omega=float(omega))
                for u0, v0 in grid:
                    tr = simulate(model, u0, v0, transient=s.dot_transient * 2, periods=64, samples_per_period=0)
                    st = steady_state(tr)
                    rows.append({"omega": float(omega), "u0": u0, "v0": v0, "period": st.period or 0,
                                 "type": str(motion_type(st.u_min, st.u_max).value),
                                 "u_min": float(st.u_min), "u_max": float(st.u_max)})
            return rows

        return self._cached(("starts", name, tuple(omegas)), compute)

    # Fig. 10: the crises ---------------------------------------------------------------------
    def escapes(self, omega: float, start, periods: int = CRISIS_PERIODS):
        """Integrate ``periods`` periods at Ω from ``start``: (period of the first |u| > `BAND`,
        or None if it stays within; the state at the end)."""
        from ..integrate import simulate

        tr = simulate(preset("fig10", omega=omega), *start, transient=0, periods=periods, samples_per_period=32)
        out = np.flatnonzero(np.abs(tr.u) > BAND)
        return (None if out.size == 0 else int((tr.t[out[0]] - tr.t[0]) / tr.model.period)), tuple(tr.y_end)

    def crisis(self) -> dict:
        """The boundary crisis that ends the n = 4 cascade, as the paper's procedure meets it.

        Along the cascade's grid (Ω decreased gradually) the last value whose state stays within
        `BAND` for `CRISIS_PERIODS` periods starts a march down in steps of 1e-6, then 1e-7 and
        1e-8 from the lowest Ω where the band still held, each step started from the state the
        previous one ended on (the paper's gradual decrease, finer): the crisis is where the
        band, followed, is left for the large chaotic attractor. Returns the crisis Ω (the upper
        end of the final bracket: the lowest Ω where the band held), the bracket, and ``below``:
        the highest grid value below the crisis, where Figs. 10(d, e) and 11 are drawn for the
        model."""

        def compute():
            hi, lo = CRISIS_SEARCH
            grid = [w for w in self._cascade_grid() if lo <= w <= hi]
            state, held = None, None
            for w in grid:  # descending
                escape, _ = self.escapes(w, self.cascade(w))
                if escape is not None:
                    below = w
                    break
                state, held = self.cascade(w), w
            else:
                raise RuntimeError(f"the n = 4 cascade's band holds down to Ω = {lo}: no crisis in {CRISIS_SEARCH}")
            if held is None:
                raise RuntimeError(f"the motion is off the cascade's band already at Ω = {hi}")
            # The grid's step (1e-5) can leave the band's basin before the band itself is gone
            # (the two attractors coexist just above the crisis), and so can any jump in Ω: the
            # band is followed down in steps of 1e-6, then 1e-7 and 1e-8 from the last Ω where
            # it held, each step from the state the previous one ended on.
            top, bottom = held, None
            for step in (1e-6, 1e-7, 1e-8):
                w = top - step
                while w > lo:
                    escape, end = self.escapes(w, state)
                    if escape is not None:
                        bottom = w
                        break
                    top, state = w, end
                    w = top - step
                if bottom is None:
                    raise RuntimeError(f"the n = 4 cascade's band, followed, holds down to Ω = {lo}: no crisis in "
                                       f"{CRISIS_SEARCH}")
            below = max(w for w in grid if w < top)
            return {"omega": top, "bracket": (bottom, top), "grid_bracket": (below, held), "below": below,
                    "band": BAND, "periods": CRISIS_PERIODS}

        return self._cached(("crisis",), compute)

    def _cascade_grid(self):
        self.cascade(CASCADE_TARGETS[0])
        return sorted(self._cache[("cascade",)], reverse=True)

    def chaos_window(self, omega: float) -> dict:
        """How long the motion the cascade reached at Ω stays chaotic, and λ1 over that part.

        The lifetime (periods until the section settles, `transient_lifetime`) is measured from
        the cascade's state; λ1 is averaged over the periods before it (all of
        ``lyapunov_periods`` when the motion does not settle within ``lifetime_periods``), so
        the window holds the chaotic motion and not the end of a transient."""
        from ..dynamics.lyapunov import lyapunov_exponents

        s = self.settings
        start = self.cascade(omega)

        def compute():
            model = preset("fig10", omega=omega)
            life = self.cascade_lifetime(omega)
            periods = s.lyapunov_periods if life is None else max(16, int(0.9 * life))
            lam = lyapunov_exponents(model, *start, transient=0, periods=periods)
            return {"lifetime": life, "periods": periods, "lambda1": float(lam.exponents[0]),
                    "error": float(lam.error[0])}

        return self._cached(("chaos_window", omega), compute)

    def cascade_lifetime(self, omega: float) -> int | None:
        """Periods until the motion the cascade reached at Ω settles (`transient_lifetime`;
        None: still chaotic after ``lifetime_periods``)."""
        from ..dynamics.transients import transient_lifetime

        def compute():
            return transient_lifetime(preset("fig10", omega=omega), *self.cascade(omega),
                                      max_periods=self.settings.lifetime_periods)

        return self._cached(("cascade_lifetime", omega), compute)

    def second_crisis(self) -> dict:
        """The crisis that ends the chaotic attractor (the return to n = 1): lifetimes of the
        chaos at each Ω of `SECOND_CRISIS_GRID`, from states on the chaotic attractor of
        Ω = 0.2206; the crisis lies between the lowest Ω where every start stays chaotic for
        ``lifetime_periods`` and the next one below (None when the grid does not bracket it)."""
        rows = {w: self.lifetimes("fig10", w, ATTRACTOR_OMEGA) for w in SECOND_CRISIS_GRID}
        chaotic = [w for w in SECOND_CRISIS_GRID if all(x is None for x in rows[w])]
        lowest = min(chaotic, default=None)
        below = [w for w in SECOND_CRISIS_GRID if lowest is not None and w < lowest]
        bracket = (max(below), lowest) if below else None
        return {"lifetimes": rows, "bracket": bracket,
                "omega": None if bracket is None else 0.5 * sum(bracket)}
