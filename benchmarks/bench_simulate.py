"""Forcing periods simulated per second: the propagator, the DOP853 kernel and scipy, in one run.

All three integrate paper eq. 2 from the same state at rtol = atol = 1e-9 (the propagator is
accurate to rounding whatever the tolerances), in this process, in alternating rounds (this
machine's speed drifts by up to 1.5x over seconds), and each one's best time counts:

- the propagator (gearpair's default): ``simulate(..., integrator="propagator")``, its table
  cache cleared before every run, so that each run pays its set-up (reported on its own too,
  in microseconds and in periods of the DOP853 kernel);
- the DOP853 kernel: ``simulate(..., integrator="dop853")``;
- scipy: the careful user's script (tests/scipy_reference.py: region-by-region right-hand
  sides, terminal events on u = ±1, restart at each), over ``--scipy-periods`` periods.

gearpair is measured warm; its first call in the process (numba cache load) and a cold compile
(fresh cache, in a subprocess) are reported separately.

``--against REV`` also times another revision of gearpair (e.g. the last release, or the
commit before a refactoring) in alternating rounds with this one, each in its own warm
worker process, with each side's default integrator, and prints the ratio of their best times.

Run from the repository's root:  python -m benchmarks.bench_simulate [--against REV] [--rounds N]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gearpair import preset, simulate
from gearpair.integrate import propagator_tables
from tests.scipy_reference import solve_reference_model

from ._workers import ROOT, Worker, checkout

CASES = {
    "Fig. 10, Ω = 0.2205 (chaotic, many impacts)": ("fig10", 0.2205),
    "Fig. 5, Ω = 0.61 (period-1, type II)": ("fig5", 0.61),
}
RTOL = 1e-9
ATOL = 1e-9


def best_of(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def cold_compile_seconds() -> float:
    """Time of the first simulate() in a fresh process with an empty numba cache."""
    code = ("import time; t = time.perf_counter(); from gearpair import preset, simulate; "
            "simulate(preset('fig5'), transient=0, periods=1); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def against(rev: str, periods: int, rounds: int, processes: int = 3, integrator: str | None = None,
            other_integrator: str | None = None) -> None:
    """This tree's gearpair and revision ``rev``'s, timed in alternating rounds.

    Each version runs in ``processes`` worker processes (a process's speed can differ from
    another's by a few per cent: where the kernels land in memory), and its best time counts.
    ``integrator`` / ``other_integrator``: the ``integrator=`` passed to this tree's / the other
    revision's ``simulate`` (None: not passed, its default; a revision from before the
    propagator has no such argument).
    """
    with tempfile.TemporaryDirectory() as tmp:
        other = checkout(rev, Path(tmp))
        workers = []
        try:
            # One at a time, each answering a first short run before the next starts: the first
            # of a version compiles its kernels (a cold cache for the other revision), the
            # others load them from its cache instead of all compiling at once.
            for k, (src, label) in enumerate(((ROOT / "src", "this tree"), (other, rev))):
                for _ in range(processes):
                    workers.append((k, Worker(src, label)))
                    for name, omega in CASES.values():
                        workers[-1][1].time(preset=name, omega=omega, periods=2, rtol=RTOL, atol=ATOL, repeat=1,
                                            integrator=(integrator, other_integrator)[k])
            print(f"\nthis tree against {rev}: best of {rounds} alternating rounds in {processes} processes each, "
                  f"{periods} periods a run, rtol = atol = {RTOL:g}")
            print(f"integrator: this tree {integrator or 'default'}, {rev} {other_integrator or 'default'}")
            print(f"{'case':46s} {'this, per s':>12s} {rev[:12]:>12s} {'ratio':>7s}  same result")
            for label, (name, omega) in CASES.items():
                best = [float("inf"), float("inf")]
                answers = [None, None]
                for r in range(rounds):
                    for k, w in (workers if r % 2 == 0 else workers[::-1]):
                        answers[k] = w.time(preset=name, omega=omega, periods=periods, rtol=RTOL, atol=ATOL, repeat=3,
                                            integrator=(integrator, other_integrator)[k])
                        best[k] = min(best[k], answers[k]["seconds"])
                # The counters both revisions have (a later one may count more things).
                a, b = answers[0]["stats"], answers[1]["stats"]
                same = answers[0]["y_end"] == answers[1]["y_end"] and all(a[k] == b[k] for k in a.keys() & b.keys())
                print(f"{label:46s} {periods / best[0]:12.0f} {periods / best[1]:12.0f} {best[1] / best[0]:6.3f}x  "
                      f"{'bitwise' if same else 'DIFFERENT'}")
        finally:
            for _, w in workers:
                w.close()
    print("ratio: the other revision's best time / this tree's (above 1: this tree is faster)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=2000, help="periods per gearpair run (default 2000)")
    parser.add_argument("--scipy-periods", type=int, default=30, help="periods per scipy run (default 30)")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds (default 5)")
    parser.add_argument("--no-cold", action="store_true", help="skip the cold-compile measurement")
    parser.add_argument("--against", metavar="REV", help="also time this git revision of gearpair against this tree")
    parser.add_argument("--integrator", choices=("propagator", "dop853"),
                        help="with --against: this tree's integrator (default: its default, the propagator)")
    parser.add_argument("--other-integrator", choices=("propagator", "dop853"),
                        help="with --against: the other revision's integrator (default: not passed, its default)")
    parser.add_argument("--only-against", action="store_true",
                        help="with --against: skip the three-way comparison, time only the two revisions")
    args = parser.parse_args()

    t = time.perf_counter()
    simulate(preset("fig5"), transient=0, periods=1)
    first_call = time.perf_counter() - t
    print(f"gearpair first call in this process (import + numba cache load): {first_call:.2f} s")
    if not args.no_cold:
        print(f"gearpair cold compile (empty numba cache, fresh process):       {cold_compile_seconds():.2f} s")
    if not (args.against and args.only_against):
        compare(args)
    if args.against:
        against(args.against, args.periods, args.rounds, integrator=args.integrator,
                other_integrator=args.other_integrator)


def setup_seconds(model, repeat: int = 20) -> tuple[float, int]:
    """The propagator's set-up for ``model`` (tables for runs from t = 0): best time, panels."""
    from gearpair._kernels.propagator import prepare
    from gearpair.system import kernel_inputs

    par, harm = kernel_inputs(model)
    best, out = best_of(lambda: prepare(par, harm, 0.0), repeat)
    return best, out[0].shape[1]


def compare(args) -> None:
    n, m = args.periods, args.scipy_periods
    print(f"rtol = {RTOL:g}, atol = {ATOL:g}; best of {args.rounds} alternating rounds; the propagator's runs "
          f"include its set-up\n")
    print(f"{'case':46s} {'propagator/s':>13s} {'DOP853/s':>10s} {'scipy/s':>8s} {'prop/DOP853':>12s} "
          f"{'prop/scipy':>11s} {'DOP853/scipy':>13s} {'set-up':>18s} {'|Δy| prop-DOP853':>17s}")
    for label, (name, omega) in CASES.items():
        model = preset(name, omega=omega)

        def run(integrator, periods):
            if integrator == "propagator":
                propagator_tables.cache_clear()
            return simulate(model, 0.0, 0.0, transient=periods - 1, periods=1, samples_per_period=0, rtol=RTOL,
                            atol=ATOL, integrator=integrator)

        def scipy_run():
            return solve_reference_model(model, 0.0, 0.0, m * model.period, rtol=RTOL, atol=ATOL)

        codes = [("propagator", lambda: run("propagator", n)), ("dop853", lambda: run("dop853", n)),
                 ("scipy", scipy_run)]
        best = {k: float("inf") for k, _ in codes}
        out = {}
        for r in range(args.rounds):
            for k, fn in (codes if r % 2 == 0 else codes[::-1]):
                t, out[k] = best_of(fn, 1 if k == "scipy" else 3)
                best[k] = min(best[k], t)
        rate = {"propagator": n / best["propagator"], "dop853": n / best["dop853"], "scipy": m / best["scipy"]}
        t_setup, panels = setup_seconds(model)
        dop_period = best["dop853"] / n
        diff = float(np.max(np.abs(out["propagator"].y_end - out["dop853"].y_end)))
        print(f"{label:46s} {rate['propagator']:13.0f} {rate['dop853']:10.0f} {rate['scipy']:8.1f} "
              f"{rate['propagator'] / rate['dop853']:11.2f}x {rate['propagator'] / rate['scipy']:10.0f}x "
              f"{rate['dop853'] / rate['scipy']:12.0f}x {t_setup * 1e6:6.0f} us = {t_setup / dop_period:4.2f} P "
              f"{diff:17.1e}")
        print(f"{'':46s} ({panels} panels a period; stats of the propagator's run: {out['propagator'].stats})")
    print(f"\nrates over {n} periods from rest (propagator, DOP853; each run a simulate() call: ~50 us of Python "
          f"included) and {m} periods (scipy). set-up: building the propagator's tables for one parameter value, "
          f"in us and in periods of the DOP853 kernel (P). |Δy|: the two gearpair codes' final states; the Fig. 10 "
          "motion is chaotic, so it grows from rounding level whatever the accuracy (tests/test_propagator.py "
          "compares periodic motions: 1e-9 after 2000 periods).")


if __name__ == "__main__":
    main()
