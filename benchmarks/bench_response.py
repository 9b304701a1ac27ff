"""The Fig. 5 response diagram (Ω in [0.3, 1.6], all branches) against brute-force sweeps.

The diagram: seeds by direct integration, shooting, continuation of every branch (stable and
unstable), special points. The brute-force peer is what a user does without continuation:
a direct-integration sweep up and down Ω at the same resolution (one Ω per branch point),
each value following the attractor with a transient and a window, run with gearpair's own
integrator and, extrapolated from a few values, with scipy solve_ivp restarted at events.
Brute force sees only stable motions.

Run from the repository's root:  python -m benchmarks.bench_response [--transient N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gearpair import preset, simulate
from gearpair.periodic import response_diagram
from tests.scipy_reference import solve_reference_model

START, STOP = 0.3, 1.6


def brute_force(model, values, transient, window):
    """Sweep up then down, each value starting where the previous ended."""
    for sweep in (values, values[::-1]):
        y = (0.0, 0.0)
        for omega in sweep:
            y = simulate(model.replace(omega=omega), *y, transient=transient, periods=window,
                         samples_per_period=0, rtol=1e-10, atol=1e-12).y_end


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--transient", type=int, default=300, help="periods per brute-force value (default 300)")
    parser.add_argument("--window", type=int, default=32, help="sampled periods per value (default 32)")
    parser.add_argument("--scipy-values", type=int, default=3, help="values timed with scipy (default 3)")
    args = parser.parse_args()
    model = preset("fig5")

    response_diagram(model, START, STOP, sweep_points=4)  # compile / load caches
    t = time.perf_counter()
    diagram = response_diagram(model, START, STOP)
    t_diagram = time.perf_counter() - t
    n_points = sum(len(b) for b in diagram.branches)
    unstable = sum(int((~b.stable).sum()) for b in diagram.branches)
    specials = [s.kind for b in diagram.branches for s in b.special_points]
    print(f"response diagram, Fig. 5, Ω in [{START}, {STOP}]: {t_diagram:.2f} s warm "
          f"(target < 10 s); {len(diagram.branches)} branch(es), {n_points} points "
          f"({unstable} unstable), {specials.count('fold')} folds, {specials.count('grazing')} grazings, "
          f"{specials.count('period_doubling')} period doublings")

    values = np.linspace(START, STOP, n_points)
    t = time.perf_counter()
    brute_force(model, values, args.transient, args.window)
    t_brute = time.perf_counter() - t
    print(f"brute force, gearpair integrator: {2 * n_points} values x {args.transient + args.window} periods: "
          f"{t_brute:.2f} s = {t_brute / t_diagram:.1f}x the diagram's time")

    periods = args.transient + args.window
    t = time.perf_counter()
    for omega in values[:: max(1, n_points // args.scipy_values)][: args.scipy_values]:
        m = model.replace(omega=omega)
        solve_reference_model(m, 0.0, 0.0, periods * m.period, rtol=1e-10, atol=1e-12)
    per_value = (time.perf_counter() - t) / args.scipy_values
    t_scipy = per_value * 2 * n_points
    print(f"brute force, scipy solve_ivp restarted at events: {per_value:.2f} s per value, "
          f"extrapolated {t_scipy:.0f} s = {t_scipy / t_diagram:.0f}x the diagram's time")


if __name__ == "__main__":
    main()
