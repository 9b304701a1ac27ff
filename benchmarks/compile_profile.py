"""Where a cold start's time goes: numba's compilation per kernel and per specialization.

Runs a gearpair command in a fresh process with an empty numba cache (``NUMBA_CACHE_DIR`` a new
temporary folder) and records numba's ``numba:compile`` events there: one per function and
argument types compiled, nested (a kernel types its callees inside its own compilation).
Prints, for each function and signature, its *own* time (its event minus the events nested
in it) and its inclusive time, then the command's wall time and the part of it spent outside
any compilation (imports, the computation itself, writing the output).

Run from the repository's root (the default commands are the README's first one and a plain
``simulate`` of a preset)::

    python -m benchmarks.compile_profile                       # both default commands
    python -m benchmarks.compile_profile -- simulate --preset fig5
    python -m benchmarks.compile_profile --warm -- simulate --preset fig5   # cache filled first
    python -m benchmarks.compile_profile --src /tmp/old/src                  # another revision

Timings on this 2-core machine depend on its load: compare commands measured in one run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

DEFAULT_COMMANDS = (
    ["reproduce", "fig5a", "fig10c", "--quick", "--out", "{tmp}/figures", "--overwrite"],
    ["simulate", "--preset", "fig5"],
)

# Runs in the child process: numba's compile events around gearpair's command line.
_CHILD = r"""
import json, sys, time
t_start = time.perf_counter()
from numba.core import event

records = []   # [name, signature, start, end, depth]
stack = []

class Recorder(event.Listener):
    def on_start(self, ev):
        d = ev.data["dispatcher"]
        name = f"{d.py_func.__module__}.{d.py_func.__qualname__}"
        sig = ", ".join(str(a) for a in ev.data["args"])
        stack.append(len(records))
        records.append([name, sig, time.perf_counter(), None, len(stack) - 1])

    def on_end(self, ev):
        records[stack.pop()][3] = time.perf_counter()

event.register("numba:compile", Recorder())
from gearpair.cli import main
t_main = time.perf_counter()
try:
    code = main(sys.argv[2:])
except SystemExit as exc:
    code = exc.code
t_end = time.perf_counter()
with open(sys.argv[1], "w") as fh:
    json.dump({"records": records, "import": t_main - t_start, "wall": t_end - t_start, "code": code}, fh)
"""


def profile(command: list[str], warm: bool = False, src: Path = ROOT / "src") -> dict:
    """The compile events of ``gearpair COMMAND`` run once in a fresh process with an empty cache
    (``warm``: run twice, the second one measured, so the cache is filled); gearpair imported
    from ``src``."""
    with tempfile.TemporaryDirectory() as tmp:
        argv = [a.replace("{tmp}", tmp) for a in command]
        env = dict(os.environ, NUMBA_CACHE_DIR=os.path.join(tmp, "numba-cache"),
                   PYTHONPATH=str(src) + os.pathsep + os.environ.get("PYTHONPATH", ""))
        out = os.path.join(tmp, "events.json")
        for _ in range(2 if warm else 1):
            t = time.perf_counter()
            proc = subprocess.run([sys.executable, "-c", _CHILD, out, *argv], env=env, cwd=tmp,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            wall = time.perf_counter() - t
        if proc.returncode != 0 or not os.path.exists(out):
            raise RuntimeError(f"gearpair {' '.join(argv)} failed:\n{proc.stderr[-2000:]}")
        with open(out) as fh:
            data = json.load(fh)
    data["process"] = wall
    return data


def own_times(records: list) -> list[tuple[str, str, float, float, int]]:
    """(name, signature, own seconds, inclusive seconds, depth) per compile event."""
    own = [r[3] - r[2] for r in records]
    last_at_depth: dict[int, int] = {}  # records start in order: a record's parent is the last one a level up
    for k, r in enumerate(records):
        if r[4] > 0:
            own[last_at_depth[r[4] - 1]] -= r[3] - r[2]
        last_at_depth[r[4]] = k
    return [(r[0], r[1], own[k], r[3] - r[2], r[4]) for k, r in enumerate(records)]


def report(command: list[str], data: dict, top: int) -> None:
    rows = own_times(data["records"])
    compiling = sum(r[3] for r in rows if r[4] == 0)
    print(f"\n$ gearpair {' '.join(command)}")
    print(f"process {data['process']:.1f} s (exit {data['code']}): import {data['import']:.1f} s, compiling "
          f"{compiling:.1f} s in {len(rows)} specializations of "
          f"{len({r[0] for r in rows})} functions, the rest {data['wall'] - data['import'] - compiling:.1f} s")
    by_function: dict[str, list] = {}
    for name, sig, own, incl, depth in rows:
        entry = by_function.setdefault(name, [0.0, 0])
        entry[0] += own
        entry[1] += 1
    print(f"{'own s':>7s} {'specs':>5s}  function (own time summed over its specializations)")
    for name, (own, n) in sorted(by_function.items(), key=lambda kv: -kv[1][0])[:top]:
        print(f"{own:7.2f} {n:5d}  {name.removeprefix('gearpair.')}")
    dupes = {name: [r for r in rows if r[0] == name] for name, (_, n) in by_function.items() if n > 1}
    if dupes:
        print("functions compiled for more than one signature:")
        for name, rs in dupes.items():
            print(f"  {name.removeprefix('gearpair.')}:")
            for _, sig, own, incl, _ in rs:
                print(f"      {own:6.2f} s own  {sig[:150]}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=25, help="functions listed per command (default 25)")
    parser.add_argument("--warm", action="store_true", help="measure a second run (cache filled by the first)")
    parser.add_argument("command", nargs="*", help="a gearpair command line (after --); default: the README's "
                        "first command and simulate --preset fig5")
    parser.add_argument("--src", type=Path, default=ROOT / "src",
                        help="the folder holding the gearpair package to profile (default: this tree's src; "
                             "another revision's: git archive REV src | tar -x -C DIR, then DIR/src)")
    args = parser.parse_args()
    commands = [args.command] if args.command else [list(c) for c in DEFAULT_COMMANDS]
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores: above ~1.5 the times below are inflated)")
    for command in commands:
        report(command, profile(command, args.warm, args.src), args.top)


if __name__ == "__main__":
    main()
