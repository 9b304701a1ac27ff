"""Where the paper's method holds: its error against exact periodic orbits, and where the
simpler models mislead.  Regenerates the tables of docs/analytic.md:

    python tools/analytic_accuracy.py            # both studies (about a minute on 2 cores)
    python tools/analytic_accuracy.py --part eps # only the eps study

Exact orbits are found by shooting (`gearpair.periodic.shooting.find_orbit`, tol 1e-10) from the
method's own state at t = 0, and counted only when they converge to the same motion type and
period (otherwise the method has no exact counterpart there and the row says so).
"""

from __future__ import annotations

import argparse
import math
import warnings

import numpy as np

from gearpair import GearPair, preset, simulate, steady_state
from gearpair.periodic.analytic import (AnalyticWarning, impact_steady_states, linear_steady_states,
                                        lti_steady_state, pwl_steady_states, type1_steady_states)
from gearpair.periodic.shooting import find_orbit

EPS = (0.001, 0.01, 0.03, 0.1, 0.2)


def _exact(model, s):
    try:
        o = find_orbit(model, *s.state0, period=s.period)
    except Exception as exc:  # noqa: BLE001 - a study row, reported as text
        return None, f"shooting failed: {exc}"
    if not o.converged or o.type is not s.type:
        return None, f"shooting went to {o.type} (converged={o.converged})"
    return o, ""


def _mult_err(s, o):
    if s.multipliers.size != 2:
        return math.nan
    return float(np.max(np.abs(np.sort_complex(s.multipliers) - np.sort_complex(o.multipliers))))


def _rows(eps, f0, omegas, impacts=True):
    model0 = GearPair.paper(eps=eps, mu=0.8, f0=f0, f1=2.5, theta=0.0, omega=1.0)
    for om in omegas:
        m = model0.replace(omega=om)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AnalyticWarning)
            t1 = type1_steady_states(m)
            states = [s for s in t1 if s.valid]
            if impacts:
                states += impact_steady_states(m, periods=(1,), warn=False)
        if not states:
            why = "; ".join(s.message.split(";")[0] for s in t1 if not s.valid)
            print(f"| {eps} | {f0} | {om:.4g} | - | | | | | no motion found by the method; type I: {why} |")
        for s in states:
            o, why = _exact(m, s)
            if o is None:
                print(f"| {eps} | {f0} | {om:.4g} | {s.type} | | | | | {why} |")
                continue
            amp = abs(s.amplitude - o.amplitude) / o.amplitude
            umax = abs(s.u_max - o.u_max) / abs(o.u_max)
            if s.type.value in ("II", "III") and len(o.crossing_times) == len(s.crossing_times):
                ct = f"{np.max(np.abs(np.sort(s.crossing_times) - np.sort(o.crossing_times))):.2e}"
                me = f"{_mult_err(s, o):.2e}"
            else:
                ct, me = "-", "-"
            print(f"| {eps} | {f0} | {om:.4g} | {s.type} | {amp:.2e} | {umax:.2e} | {ct} | {me} | |")


def eps_study():
    print("| eps | f0 | Omega | type | amplitude rel. err. | u_max rel. err. | crossing times max err. | "
          "multipliers max err. | note |")
    print("|---|---|---|---|---|---|---|---|---|")
    for eps in EPS:
        _rows(eps, 0.3, list(dict.fromkeys([0.61, 0.8, round(1.0 - eps, 12), 1.0, 1.0 + eps])))  # eps = 0.2: 1 - eps = 0.8
    # type I where it exists at the resonance: Fig. 4(a), f0 = 0.75 (no impacts there)
    for eps in EPS:
        _rows(eps, 0.75, [1.0 - eps, 1.0, 1.0 + eps], impacts=False)


def _attractors(m, states=((0.0, 0.0), (1.5, 0.0), (-2.0, 0.0), (3.0, 0.0), (-1.0, 1.0))):
    out = []
    for u0, v0 in states:
        tr = simulate(m, u0=u0, v0=v0, transient=600, periods=16, samples_per_period=32)
        st = steady_state(tr)
        if st.period is None:
            out.append(("chaotic/unsettled", round(st.amplitude, 3)))
            continue
        key = (f"{st.type}{'' if st.period == 1 else f'(n={st.period})'}", round(st.amplitude, 3))
        if key not in out:
            out.append(key)
    return sorted(set(out), key=lambda k: k[1])


def models_study():
    print("Amplitudes (u_max - u_min)/2; the backlash-free models measure u from the contact point, so")
    print("amplitudes, not u_max, are comparable.")
    print()
    print("| case | Omega | exact eq. 4 (stable, by direct integration) | pwl eq. 28 (all) | linear (w periodic) | LTI |")
    print("|---|---|---|---|---|---|")
    for name in ("fig6a", "fig6b"):
        for om in (0.5, 0.7, 0.9, 1.0, 1.1, 1.3):
            m = preset(name, omega=om)
            ex = _attractors(m)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AnalyticWarning)
                pw = pwl_steady_states(m.replace(stiffness_cos=()), periods=(1, 2))
                li = linear_steady_states(m)
                lt = lti_steady_state(m)
            pws = ", ".join(sorted({f"{s.type}{'' if s.period == 1 else f'(n={s.period})'} {s.amplitude:.3f}"
                                    + ("" if s.stable else " (unst.)") for s in pw}))
            exs = ", ".join(f"{t} {u:.3f}" for t, u in ex)
            print(f"| {name} | {om} | {exs} | {pws} | {li[0].amplitude:.3f} | {lt.amplitude:.3f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("eps", "models", "all"), default="all")
    args = ap.parse_args(argv)
    if args.part in ("eps", "all"):
        eps_study()
        print()
    if args.part in ("models", "all"):
        models_study()


if __name__ == "__main__":
    main()
