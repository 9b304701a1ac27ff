"""Where the propagator's time goes: `perf` over its compiled functions, on the Fig. 10 chaotic case.

perf sees numba's machine code as anonymous memory. This script compiles the kernels in its own
process (an empty numba cache, so that each function's LLVM module is at hand), writes the symbol
map perf reads (``/tmp/perf-<pid>.map``: address, size, name of every compiled function of
``gearpair._kernels``), then runs the benchmark's Fig. 10 case (2000 periods from rest, the
propagator, tables built each run) while ``perf record`` samples this process, and prints the
share of each function. Inlined helpers count in their caller.

Needs Linux ``perf`` (Debian: ``apt-get install linux-perf``). The compile takes about 1.5 minutes.

Run from the repository's root:  python -m benchmarks.profile_propagator [--seconds N]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

_REEXEC = "GEARPAIR_PROFILE_CHILD"


def _short(mangled: str) -> str:
    """``module.function`` from numba's mangled name (``_ZN8gearpair8_kernels10propagator5_rootB...``)."""
    m = re.search(r"_ZN(?:7cpython)?((?:\d+[A-Za-z_]\w*?)+?)B\d", mangled)
    if not m:
        return mangled[:60]
    body, parts, i = m.group(1), [], 0
    while i < len(body):
        j = i
        while body[j].isdigit():
            j += 1
        n = int(body[i:j])
        parts.append(body[j:j + n])
        i = j + n
    return ("wrapper of " if "7cpython" in mangled[:12] else "") + ".".join(parts[-2:])


def write_perf_map() -> int:
    """Write /tmp/perf-<pid>.map for every compiled function of gearpair's kernels; returns how many."""
    import gearpair._kernels as kernels
    from numba.core.registry import CPUDispatcher

    rows = {}
    for path in sorted(Path(kernels.__file__).parent.glob("*.py")):
        module = sys.modules.get(f"gearpair._kernels.{path.stem}")
        if module is None:
            continue
        for obj in vars(module).values():
            if not isinstance(obj, CPUDispatcher):
                continue
            for overload in obj.overloads.values():
                library = overload.library
                final = getattr(library, "_final_module", None)
                if final is None:
                    continue
                for fn in final.functions:
                    if fn.is_declaration:
                        continue
                    try:
                        address = library.get_pointer_to_function(fn.name)
                    except Exception:  # a function LLVM dropped
                        continue
                    if address:
                        rows[address] = _short(fn.name)
    ordered = sorted(rows.items())
    with open(f"/tmp/perf-{os.getpid()}.map", "w") as fh:
        for k, (address, name) in enumerate(ordered):
            size = min(ordered[k + 1][0] - address, 1 << 20) if k + 1 < len(ordered) else 1 << 16
            fh.write(f"{address:x} {size:x} {name}\n")
    return len(ordered)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="seconds sampled (default 10)")
    args = parser.parse_args()
    if not args.seconds > 0:
        parser.error(f"--seconds must be > 0, got {args.seconds}")
    if shutil.which("perf") is None:
        print("profile_propagator: perf is not installed (Debian: apt-get install linux-perf)", file=sys.stderr)
        sys.exit(2)
    if os.environ.get(_REEXEC) is None:
        # A fresh numba cache: functions loaded from the cache carry no LLVM module to map.
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache, **{_REEXEC: "1"})
            sys.exit(subprocess.call([sys.executable, "-m", "benchmarks.profile_propagator", *sys.argv[1:]], env=env))

    from gearpair import preset, simulate

    model = preset("fig10", omega=0.2205)
    t = time.perf_counter()
    simulate(model, 0.0, 0.0, transient=10, periods=1, samples_per_period=0)
    perf_map = Path(f"/tmp/perf-{os.getpid()}.map")
    try:
        print(f"compiled in {time.perf_counter() - t:.0f} s; {write_perf_map()} functions mapped")
        _sample(model, args.seconds)
    finally:
        perf_map.unlink(missing_ok=True)  # perf has read it by now: leave nothing behind


def _sample(model, seconds: float) -> None:
    """Sample ``seconds`` of the Fig. 10 runs with perf and print each function's share."""
    from gearpair import simulate
    from gearpair.integrate import propagator_tables

    def run():
        propagator_tables.cache_clear()
        return simulate(model, 0.0, 0.0, transient=1999, periods=1, samples_per_period=0)

    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "perf.data"
        perf = subprocess.Popen(["perf", "record", "-q", "-o", str(data), "-p", str(os.getpid()), "--", "sleep",
                                 str(seconds)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        done = threading.Event()
        runs = [0]

        def work():
            while not done.is_set():
                run()
                runs[0] += 1

        time.sleep(0.5)  # perf attaching
        worker = threading.Thread(target=work, daemon=True)
        worker.start()
        perf.wait()
        done.set()
        worker.join()
        stats = run().stats
        report = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--sort", "symbol", "--stdio"],
                                capture_output=True, text=True).stdout
    print(f"Fig. 10, Ω = 0.2205: {runs[0]} runs of 2000 periods sampled; per run {stats}")
    print("share of the samples (inlined helpers count in their caller):")
    shown = 0
    for line in report.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        share, _, rest = line.strip().partition("  ")
        symbol = re.split(r"\s{2,}", rest.replace("[.]", "").strip())[0]
        print(f"  {share:>7s}  {symbol}")
        shown += 1
        if shown == 15:
            break


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:
        print("profile_propagator: stopped", file=sys.stderr)
        sys.exit(130)
