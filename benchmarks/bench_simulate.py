"""Forcing periods simulated per second: gearpair against scipy solve_ivp restarted at events.

Both integrate paper eq. 2 with DOP853 at the same tolerances from the same state, in this
process; scipy is the careful user's script (tests/scipy_reference.py: region-by-region
right-hand sides, terminal events on u = ±1, restart at each). gearpair is measured warm;
its first call in the process (numba cache load) and a cold compile (fresh cache, in a
subprocess) are reported separately.

``--against REV`` also times another revision of gearpair (e.g. the last release, or the
commit before a refactoring) in alternating rounds with this one, each in its own warm
worker process, and prints the ratio of their best times.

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

from gearpair import preset, simulate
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


def against(rev: str, periods: int, rounds: int, processes: int = 3) -> None:
    """This tree's gearpair and revision ``rev``'s, timed in alternating rounds.

    Each version runs in ``processes`` worker processes (a process's speed can differ from
    another's by a few per cent: where the kernels land in memory), and its best time counts.
    """
    with tempfile.TemporaryDirectory() as tmp:
        other = checkout(rev, Path(tmp))
        workers = [(k, Worker(src, label)) for k, (src, label) in enumerate(((ROOT / "src", "this tree"), (other, rev)))
                   for _ in range(processes)]
        try:
            print(f"\nthis tree against {rev}: best of {rounds} alternating rounds in {processes} processes each, "
                  f"{periods} periods a run, rtol = atol = {RTOL:g}")
            print(f"{'case':46s} {'this, per s':>12s} {rev[:12]:>12s} {'ratio':>7s}  same result")
            for label, (name, omega) in CASES.items():
                best = [float("inf"), float("inf")]
                answers = [None, None]
                for r in range(rounds):
                    for k, w in (workers if r % 2 == 0 else workers[::-1]):
                        answers[k] = w.time(preset=name, omega=omega, periods=periods, rtol=RTOL, atol=ATOL, repeat=3)
                        best[k] = min(best[k], answers[k]["seconds"])
                same = answers[0]["y_end"] == answers[1]["y_end"] and answers[0]["stats"] == answers[1]["stats"]
                print(f"{label:46s} {periods / best[0]:12.0f} {periods / best[1]:12.0f} {best[1] / best[0]:6.3f}x  "
                      f"{'bitwise' if same else 'DIFFERENT'}")
        finally:
            for _, w in workers:
                w.close()
    print("ratio: the other revision's best time / this tree's (above 1: this tree is faster)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=2000, help="periods per gearpair run")
    parser.add_argument("--scipy-periods", type=int, default=30, help="periods per scipy run")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds (default 5)")
    parser.add_argument("--no-cold", action="store_true", help="skip the cold-compile measurement")
    parser.add_argument("--against", metavar="REV", help="also time this git revision of gearpair against this tree")
    parser.add_argument("--no-scipy", action="store_true", help="skip the comparison with scipy")
    args = parser.parse_args()

    t = time.perf_counter()
    simulate(preset("fig5"), transient=0, periods=1)
    first_call = time.perf_counter() - t
    print(f"gearpair first call in this process (import + numba cache load): {first_call:.2f} s")
    if not args.no_cold:
        print(f"gearpair cold compile (empty numba cache, fresh process):       {cold_compile_seconds():.2f} s")
    if not args.no_scipy:
        compare_with_scipy(args)
    if args.against:
        against(args.against, args.periods, args.rounds)


def compare_with_scipy(args) -> None:
    print(f"rtol = {RTOL:g}, atol = {ATOL:g}, DOP853 in both\n")
    print(f"{'case':46s} {'gearpair per s':>15s} {'(long run)':>11s} {'scipy per s':>12s} {'ratio':>7s} "
          f"{'(long)':>7s} {'|Δy|':>9s}")
    for label, (name, omega) in CASES.items():
        model = preset(name, omega=omega)

        def ours(n):
            return simulate(model, 0.0, 0.0, transient=n - 1, periods=1, samples_per_period=0, rtol=RTOL, atol=ATOL)

        m = args.scipy_periods
        # The same span from rest for both, measured in turns (this machine's speed drifts by
        # up to 1.5x over seconds): the ratio of the best times compares equal work.
        dt_same = dt_ref = dt_long = float("inf")
        for _ in range(args.rounds):
            t, same = best_of(lambda: ours(m), 10)
            dt_same = min(dt_same, t)
            t, ref = best_of(lambda: solve_reference_model(model, 0.0, 0.0, m * model.period,
                                                           rtol=RTOL, atol=ATOL), 1)
            dt_ref = min(dt_ref, t)
            dt_long = min(dt_long, best_of(lambda: ours(args.periods), 1)[0])
        diff = max(abs(same.y_end[0] - ref.u), abs(same.y_end[1] - ref.v))
        print(f"{label:46s} {m / dt_same:15.0f} {args.periods / dt_long:11.0f} {m / dt_ref:12.1f} "
              f"{dt_ref / dt_same:6.0f}x {(args.periods / dt_long) / (m / dt_ref):6.0f}x {diff:9.1e}")
    print(f"\nratio: scipy time / gearpair time over the same {args.scipy_periods} periods from rest "
          f"(includes gearpair's ~50 us per call). long: gearpair's rate over {args.periods} periods / scipy's "
          f"rate.\n|Δy|: difference of the two final states; "
          "the Fig. 10 motion is chaotic, so it grows from rounding level whatever the accuracy.")


if __name__ == "__main__":
    main()
