"""Another version of gearpair, timed beside this one in the same benchmark run.

``git archive REV src`` unpacks that revision's package into a temporary folder; a worker
process imports it from there (PYTHONPATH), warms it up and then answers timing requests on a
pipe. Two workers, one per version, are asked in alternating rounds, so that both see the same
machine: this machine's speed drifts by up to 1.5x over seconds.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_WORKER = r"""
import json, sys, time
from gearpair import preset, simulate
def run(req):
    model = preset(req["preset"], omega=req["omega"])
    # Only when asked: a revision from before the propagator has no integrator= (DOP853 was its only one).
    extra = {"integrator": req["integrator"]} if req.get("integrator") else {}
    def once():
        return simulate(model, 0.0, 0.0, transient=req["periods"] - 1, periods=1, samples_per_period=0,
                        rtol=req["rtol"], atol=req["atol"], **extra)
    once()
    best = float("inf")
    for _ in range(req["repeat"]):
        t = time.perf_counter()
        tr = once()
        best = min(best, time.perf_counter() - t)
    return {"seconds": best, "y_end": [float(x) for x in tr.y_end], "stats": dict(tr.stats)}
for line in sys.stdin:
    print(json.dumps(run(json.loads(line))), flush=True)
"""


class Worker:
    """A process running gearpair from ``src`` (a folder holding the ``gearpair`` package)."""

    def __init__(self, src: Path, label: str):
        self.label = label
        env = dict(os.environ, PYTHONPATH=str(src))
        self.proc = subprocess.Popen([sys.executable, "-c", _WORKER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True, env=env, cwd=tempfile.gettempdir())

    def time(self, **request) -> dict:
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the {self.label} worker ended without answering")
        return json.loads(line)

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=30)


def checkout(rev: str, into: Path) -> Path:
    """The ``src`` folder of revision ``rev`` of this repository, unpacked below ``into``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", rev, "src"], check=True,
                             capture_output=True).stdout
    tar = into / "src.tar"
    tar.write_bytes(archive)
    with tarfile.open(tar) as t:
        t.extractall(into, filter="data")
    return into / "src"
