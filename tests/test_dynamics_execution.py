"""The execution layer: serial, threads and Dask give identical stores; an interrupted job resumes."""

import numpy as np
import pytest
import xarray as xr

from gearpair import preset
from gearpair.dynamics import (basins_of_attraction, bifurcation_diagram, bifurcation_diagrams, lyapunov_exponents,
                               parameter_map)
from gearpair.execution import DaskExecutor, Progress, SerialExecutor, ThreadExecutor, executor
from gearpair.results import MotionType, Status
from gearpair.system import with_parameter

# Small grids keep each job near a second; the full-size ones are in benchmarks/bench_dynamics.py.
BASIN = dict(u_range=(-3.0, 3.0), v_range=(-1.5, 1.5), points=(10, 8), transient=200, periods=16)
MAP = dict(transient=150, periods=32)
SWEEPS = [{"values": [0.2262, 0.2258]}, {"values": [0.2216, 0.2212], "u0": 1.0}, {"parameter": "f0", "values": [0.0, 0.02]}]


def _map(ex, **kw):
    model = preset("fig10")
    return parameter_map(model, ("omega", np.linspace(0.2195, 0.2265, 6)), ("f0", np.array([0.0, 0.05, 0.1])),
                         executor=ex, progress=False, **(MAP | kw))


@pytest.fixture(scope="module")
def serial_basins():
    return basins_of_attraction(preset("fig5"), executor=SerialExecutor(), progress=False, chunk_size=16, **BASIN)


def _same_basins(a, b):
    np.testing.assert_array_equal(a.labels, b.labels)
    np.testing.assert_array_equal(a.period, b.period)
    assert len(a.attractors) == len(b.attractors)
    for x, y in zip(a.attractors, b.attractors):
        assert (x.period, x.type, x.fraction) == (y.period, y.type, y.fraction)
        np.testing.assert_array_equal(x.points, y.points)


def test_fig5_basins_hold_the_three_coexisting_period_1_motions(serial_basins):
    # The paper's Fig. 5: at Ω = 0.61 type I, II and III period-1 motions coexist.
    b = serial_basins
    found = {(a.period, a.type) for a in b.attractors}
    assert {(1, MotionType.I), (1, MotionType.II), (1, MotionType.III)} <= found
    assert sum(a.fraction for a in b.attractors) == pytest.approx(1.0)
    assert b.labels.shape == (10, 8) and b.labels.min() >= 0
    # Every point carries the label of an attractor, and each attractor's share is its label's.
    for a in b.attractors:
        assert np.count_nonzero(b.labels == a.label) == round(a.fraction * b.labels.size)
    # A run started exactly on an attractor's Poincaré point stays on it: a one-point grid
    # there finds the same attractor (period, type, points to the match tolerance).
    for a in (a for a in b.attractors if a.period):
        (u, v) = a.points[0]
        alone = basins_of_attraction(preset("fig5"), executor=SerialExecutor(), progress=False,
                                     **(BASIN | {"u_range": (u, u), "v_range": (v, v), "points": (1, 1)}))
        (only,) = alone.attractors
        assert alone.labels[0, 0] == 0 and (only.period, only.type) == (a.period, a.type)
        assert np.min(np.linalg.norm(only.points - a.points[0], axis=1)) < 1e-3


def test_threads_give_the_serial_result(serial_basins):
    with ThreadExecutor(2) as ex:
        threaded = basins_of_attraction(preset("fig5"), executor=ex, progress=False, chunk_size=16, **BASIN)
        sweeps = bifurcation_diagrams(preset("fig10"), SWEEPS, executor=ex, transient=60, periods=8)
    _same_basins(serial_basins, threaded)
    for s, d in zip(SWEEPS, sweeps):
        alone = bifurcation_diagram(preset("fig10"), transient=60, periods=8, **s)
        np.testing.assert_array_equal(alone.poincare, d.poincare)
        assert alone.parameter == d.parameter


def test_dask_cluster_gives_the_serial_result(serial_basins):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with DaskExecutor(cluster) as ex:
            assert ex.workers == 2
            on_dask = basins_of_attraction(preset("fig5"), executor=ex, progress=False, chunk_size=16, **BASIN)
            pmap = _map(ex, chunk_size=3)
            sweeps = bifurcation_diagrams(preset("fig10"), SWEEPS, executor=ex, transient=60, periods=8)
    _same_basins(serial_basins, on_dask)
    alone = [bifurcation_diagram(preset("fig10"), transient=60, periods=8, **s) for s in SWEEPS]
    for a, b in zip(sweeps, alone):
        np.testing.assert_array_equal(a.poincare, b.poincare)
        np.testing.assert_array_equal(a.period, b.period)
    serial = _map(SerialExecutor(), chunk_size=3)
    for name in ("period", "types", "u_max", "u_min", "lyapunov", "lyapunov_error", "status"):
        np.testing.assert_array_equal(getattr(pmap, name), getattr(serial, name))


def test_map_points_are_single_runs_of_their_parameters():
    # Each map point is the window of its own model from (u0, v0): the same numbers as
    # lyapunov_exponents() and the sweep's classification of that one run.
    pmap = _map(ThreadExecutor(2))
    model = preset("fig10")
    for i, j in ((0, 0), (3, 1), (5, 2)):
        m = with_parameter(with_parameter(model, "omega", pmap.values[0][i]), "f0", pmap.values[1][j])
        r = lyapunov_exponents(m, 0.0, 0.0, transient=MAP["transient"], periods=MAP["periods"])
        assert pmap.lyapunov[i, j] == r.exponents[0] and pmap.lyapunov_error[i, j] == r.error[0]
        d = bifurcation_diagram(m, "omega", [m.omega], lyapunov=True, **MAP)
        assert pmap.period[i, j] == d.period[0] and pmap.u_max[i, j] == d.u_max[0]
    assert np.all(pmap.lyapunov[pmap.period > 0] < 0.0)
    assert all(s is Status.SUCCESS for s in pmap.status.ravel())


def test_interrupted_job_resumes_without_recomputing_finished_chunks(tmp_path):
    whole = tmp_path / "whole.zarr"
    cut = tmp_path / "cut.zarr"
    _map(SerialExecutor(), store=whole, chunk_size=3)  # 6 rows of 3 points: 6 chunks of one row

    class Killed(Exception):
        pass

    def kill_after_two(k):
        if k == 1:
            raise Killed

    with pytest.raises(Killed):
        _map(SerialExecutor(), store=cut, chunk_size=3, on_chunk=kill_after_two)
    assert xr.open_zarr(cut, consolidated=False)["chunk_done"].values.tolist() == [1, 1, 0, 0, 0, 0]
    with pytest.raises(ValueError, match="exists: pass overwrite=True to replace it, or resume=True"):
        _map(SerialExecutor(), store=cut, chunk_size=3)
    computed = []
    with ThreadExecutor(2) as ex:
        resumed = _map(ex, store=cut, chunk_size=3, resume=True, on_chunk=computed.append)
    assert computed == [2, 3, 4, 5]
    a = xr.open_zarr(whole, consolidated=False).load()
    b = xr.open_zarr(cut, consolidated=False).load()
    xr.testing.assert_identical(a, b)
    np.testing.assert_array_equal(resumed.period, a["period"].values)
    # A store made for another job is never resumed.
    with pytest.raises(ValueError, match="holds a different job"):
        _map(SerialExecutor(), store=cut, chunk_size=3, resume=True, periods=16)


def test_unreachable_scheduler_is_a_clear_error():
    with pytest.raises(ValueError, match=r"--scheduler: no Dask scheduler answered at 'tcp://127.0.0.1:9' within"):
        DaskExecutor("tcp://127.0.0.1:9", timeout=2.0)


def test_executor_choice_and_bad_workers():
    assert isinstance(executor(workers=1), SerialExecutor)
    with executor(workers=2) as ex:
        assert isinstance(ex, ThreadExecutor) and ex.workers == 2
    with pytest.raises(ValueError, match=r"--workers must be an integer >= 1, got 0"):
        executor(workers=0)


def test_progress_bar_shows_rate_and_time_left_on_a_terminal_only():
    import io

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    term = Terminal()
    with Progress(10, "basins", stream=term) as bar:
        for _ in range(10):
            bar.update(1)
    text = term.getvalue()
    # tqdm's line: done/total, the rate, and elapsed<left.
    assert "10/10" in text and "points/s" in text and "<" in text
    pipe = io.StringIO()
    with Progress(10, "basins", stream=pipe) as bar:
        bar.update(10)
    assert pipe.getvalue() == ""


def test_killed_process_resumes_to_the_uninterrupted_store(tmp_path):
    # A real interruption: `gearpair map` in a subprocess, SIGKILLed once two of its chunks are
    # stored; the resumed run computes only the others and the store equals an uninterrupted one.
    import os
    import signal
    import subprocess
    import sys
    import time

    store = tmp_path / "killed.zarr"
    import zarr

    grid = ["--x-range", "0.2195", "0.2265", "--x-points", "6", "--y-range", "0", "0.1", "--y-points", "4"]
    window = ["--transient", "600", "--periods", "64"]
    proc = subprocess.Popen([sys.executable, "-m", "gearpair", "map", "--preset", "fig10", *grid, *window,
                             "--workers", "1", "--chunk-size", "4", "--out", str(store)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    done = []
    try:
        while proc.poll() is None:
            if (store / "chunk_done").exists():
                try:
                    done = zarr.open_group(str(store), mode="r")["chunk_done"][:].tolist()
                except Exception:  # metadata half-written at this instant: look again
                    done = []
                if sum(done) >= 2:
                    os.kill(proc.pid, signal.SIGKILL)
                    break
            time.sleep(0.05)
    finally:
        proc.wait()
    if sum(done) < 2 or sum(done) == len(done):
        pytest.skip(f"the subprocess finished before it could be interrupted ({proc.stderr.read()!r})")
    finished = [k for k, d in enumerate(xr.open_zarr(store, consolidated=False)["chunk_done"].values) if d]
    from gearpair.presets import PRESETS

    # the command line starts a preset's map from the preset's start state (Fig. 10 has one)
    u0, v0 = PRESETS["fig10"].start or (0.0, 0.0)
    kw = dict(transient=600, periods=64, progress=False, chunk_size=4, u0=u0, v0=v0)
    axes = (("omega", np.linspace(0.2195, 0.2265, 6)), ("f0", np.linspace(0.0, 0.1, 4)))
    computed = []
    from gearpair.output import StaleLockWarning

    # The killed run's lock names a dead process: taken over, and said.
    with pytest.warns(StaleLockWarning, match=f"took over the stale lock of pid {proc.pid} "):
        parameter_map(preset("fig10"), *axes, executor=SerialExecutor(), store=store, resume=True,
                      on_chunk=computed.append, **kw)
    assert sorted(computed) == [k for k in range(6) if k not in finished]
    whole = tmp_path / "whole.zarr"
    parameter_map(preset("fig10"), *axes, executor=SerialExecutor(), store=whole, **kw)
    # Identical but for `history`: the command line that made the killed store (the Python API
    # made the other).
    a, b = xr.open_zarr(whole, consolidated=False).load(), xr.open_zarr(store, consolidated=False).load()
    assert a.attrs.pop("history") == "gearpair (Python API)" and b.attrs.pop("history").startswith("gearpair map")
    xr.testing.assert_identical(a, b)
