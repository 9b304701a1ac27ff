"""Faults a long run must survive: a stop asked for, a killed process, damaged stores, lost workers,
two runs at once, a store edited by hand, foreign files under --overwrite.

Every resumed run is compared with an uninterrupted one, bitwise: a chunk's result depends on
its points only, so a store finished after any interruption must equal the store of a run that
never stopped; and a store read before it was finished must hold those same bits where it says
it computed, and nothing elsewhere.
"""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
import xarray as xr
import zarr

import gearpair
from gearpair.cli import main
from gearpair.io.datasets import IncompleteResult
from gearpair.stores import StoreError

CLI = [sys.executable, "-m", "gearpair"]
# Long enough per unit (0.1-0.5 s) that a stop lands mid-run, short enough for the suite.
SWEEP = ["bifurcation", "--preset", "fig10", "--range", "0.227", "0.219", "--points", "20", "--transient", "3000",
         "--periods", "16", "--no-progress"]
GRID = ["basins", "--u-points", "8", "--v-points", "6", "--transient", "2500", "--periods", "8", "--chunk-size", "6", "--workers",
        "1", "--no-progress"]


def _load(store):
    # Every value and attribute but `history`, the command line that made the store, which names
    # the store's own path (and the kept reference is made by another command line).
    with xr.open_zarr(store, consolidated=False) as ds:
        ds = ds.load()
    ds.attrs.pop("history")
    return ds


def _done(store, flags) -> int:
    """How many units another process has flagged done so far (0 while it lays the store out)."""
    try:
        return int(zarr.open_group(str(store), mode="r")[flags][:].sum())
    except Exception:  # noqa: BLE001 - the store is being written
        return 0


def _stop_after(argv, store, flags, units, sig):
    """Run the command in a process, send ``sig`` once ``units`` units are stored; its exit status and stderr."""
    proc = subprocess.Popen(CLI + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 180
    while _done(store, flags) < units:
        if proc.poll() is not None:
            pytest.fail(f"the run ended before it could be stopped: {proc.stderr.read()}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail("the run stored nothing in 180 s")
        time.sleep(0.02)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=180)
    return proc.returncode, err


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted sweep and grid stores (their datasets, and the grid's folder)."""
    folder = tmp_path_factory.mktemp("reference")
    assert main(SWEEP + ["--out", str(folder / "sweep.zarr")]) == 0
    assert main(GRID + ["--out", str(folder / "grid.zarr")]) == 0
    return {"sweep": _load(folder / "sweep.zarr"), "grid": _load(folder / "grid.zarr"), "grid_path": folder / "grid.zarr"}


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_stopped_sweep_says_how_to_resume_and_resumes_to_the_uninterrupted_store(tmp_path, reference, sig, status):
    store = tmp_path / "sweep.zarr"
    code, err = _stop_after(SWEEP + ["--out", str(store)], store, "done", 2, sig)
    assert code == status
    assert len(err.strip().splitlines()) == 1 and "run the same command with --resume" in err, err
    assert 2 <= _done(store, "done") < 20
    assert main(SWEEP + ["--out", str(store), "--resume"]) == 0
    xr.testing.assert_identical(_load(store), reference["sweep"])


def test_ctrl_c_during_a_grid_stops_after_the_chunk_in_flight(tmp_path, reference):
    store = tmp_path / "grid.zarr"
    code, err = _stop_after(GRID + ["--out", str(store)], store, "chunk_done", 1, signal.SIGINT)
    assert code == 130 and len(err.strip().splitlines()) == 1 and "chunks are stored" in err, err
    assert main(GRID + ["--out", str(store), "--resume"]) == 0
    xr.testing.assert_identical(_load(store), reference["grid"])


def test_a_killed_grid_resumes_to_the_uninterrupted_store(tmp_path, reference):
    # SIGKILL: no clean-up at all; a chunk may be half written (data, no flag). Resumed, the
    # store is the uninterrupted one.
    store = tmp_path / "grid.zarr"
    code, _ = _stop_after(GRID + ["--out", str(store)], store, "chunk_done", 2, signal.SIGKILL)
    assert code == -signal.SIGKILL
    assert _done(store, "chunk_done") < 8
    assert main(GRID + ["--out", str(store), "--resume"]) == 0
    xr.testing.assert_identical(_load(store), reference["grid"])


def _finished_grid(tmp_path, reference):
    import shutil

    return shutil.copytree(reference["grid_path"], tmp_path / "grid.zarr")


@pytest.mark.parametrize("damage", ["delete", "truncate", "alter", "flag"])
def test_a_damaged_chunk_is_refused_by_open_and_computed_again_by_resume(tmp_path, reference, capsys, damage):
    store = _finished_grid(tmp_path, reference)
    chunk = store / "period" / "1.0"  # Zarr format 2: chunk (1, 0) of rows x columns
    if damage == "delete":
        chunk.unlink()  # read back as fill values: a phantom "not periodic" attractor before
    elif damage == "truncate":
        chunk.write_bytes(chunk.read_bytes()[:5])
    elif damage == "alter":  # the same size, other numbers: only the digest can tell
        data = bytearray(chunk.read_bytes())
        data[-1] ^= 0xFF
        chunk.write_bytes(bytes(data))
    else:  # the done flag's own chunk: "error during blosc decompression: -1" before
        (store / "chunk_done" / "1").write_bytes(b"\x00garbage")
    name = "chunk_done" if damage == "flag" else "period"
    with pytest.raises(StoreError, match=f"chunk 1 does not match its digest .*'{name}'"):
        gearpair.open(store)
    if damage in ("truncate", "flag"):
        # The refusal promises that verify=False reads it: the chunk that does not decode is
        # then missing, as what was never computed is (before: "cannot be read as a Zarr store").
        with pytest.warns(IncompleteResult, match="7 of 8 chunks were computed"):
            unchecked = gearpair.open(store, verify=False)
        assert not unchecked.computed[1].any() and np.delete(unchecked.computed, 1, axis=0).all()
    assert main(GRID + ["--out", str(store), "--resume"]) == 0
    err = capsys.readouterr().err
    assert "chunk 1 did not verify" in err and "computed again" in err, err
    xr.testing.assert_identical(_load(store), reference["grid"])
    assert gearpair.open(store).complete


def test_a_store_with_an_array_gone_is_refused_naming_it(tmp_path, reference, capsys):
    store = _finished_grid(tmp_path, reference)
    (store / "poincare_u" / ".zarray").unlink()
    capsys.readouterr()
    assert main(GRID + ["--out", str(store), "--resume"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'poincare_u' is missing" in err, err


def test_resume_of_a_missing_store_and_of_a_user_folder_are_refused(tmp_path, capsys):
    assert main(GRID + ["--out", str(tmp_path / "none.zarr"), "--resume"]) == 2
    assert "does not exist: there is nothing to resume" in capsys.readouterr().err
    mine = tmp_path / "mine.zarr"
    mine.mkdir()
    (mine / "notes.txt").write_text("my data")
    for extra in ([], ["--overwrite"], ["--resume"]):
        assert main(GRID + ["--out", str(mine)] + extra) == 2
        assert capsys.readouterr().err.count("\n") == 1
    assert (mine / "notes.txt").read_text() == "my data" and sorted(p.name for p in mine.iterdir()) == ["notes.txt"]


# --------------------------------------------------------------------------- read before finished


def _open_incomplete(store):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        result = gearpair.open(store)
    said = [str(w.message) for w in seen if issubclass(w.category, IncompleteResult)]
    assert len(said) == 1 and "is incomplete" in said[0], said
    return result


@pytest.mark.parametrize("units", [1, 4])
def test_a_killed_grid_opens_as_an_incomplete_result_never_a_wrong_one(tmp_path, reference, units):
    # SIGKILL once `units` chunks are flagged (a later one may be half written: data, no flag).
    # Read as it is, the store is a result that says it is incomplete; where it says it computed,
    # it holds the uninterrupted run's bits; elsewhere nothing (masked, NaN, None), not period 0.
    store = tmp_path / "grid.zarr"
    code, _ = _stop_after(GRID + ["--out", str(store)], store, "chunk_done", units, signal.SIGKILL)
    assert code == -signal.SIGKILL
    flags = zarr.open_group(str(store), mode="r")["chunk_done"][:].astype(bool)
    basins = _open_incomplete(store)
    assert not basins.complete and units <= flags.sum() < flags.size
    rows = int(reference["grid"].attrs["rows_per_chunk"])
    np.testing.assert_array_equal(basins.computed, np.repeat(flags, rows)[:, None] & np.ones((1, 6), bool))
    ref = reference["grid"]
    done = basins.computed
    np.testing.assert_array_equal(np.ma.getdata(basins.period)[done], ref["period"].values[done])
    assert np.ma.getmaskarray(basins.period).tolist() == (~done).tolist()
    assert np.ma.getmaskarray(basins.labels).tolist() == (~done).tolist()
    assert all(t is None for t in basins.types[~done])
    full = gearpair.open(reference["grid_path"])
    found = {(a.period, a.type) for a in full.attractors}
    assert {(a.period, a.type) for a in basins.attractors} <= found
    assert sum(a.fraction for a in basins.attractors) == pytest.approx(1.0)  # shares of the computed points
    assert "incomplete" in repr(basins)


def test_a_killed_sweep_opens_with_its_never_computed_values_missing(tmp_path, reference):
    store = tmp_path / "sweep.zarr"
    code, _ = _stop_after(SWEEP + ["--out", str(store)], store, "done", 3, signal.SIGKILL)
    assert code == -signal.SIGKILL
    # A value cut short holds data but no flag: as if killed between the two, the last value
    # gets numbers; they must not show.
    zarr.open_group(str(store), mode="r+", use_consolidated=False)["u_max"][19] = 1.234
    d = _open_incomplete(store)
    ref = reference["sweep"]
    k = int(np.count_nonzero(d.computed))
    assert not d.complete and 3 <= k < 20 and d.computed[:k].all() and not d.computed[k:].any()
    np.testing.assert_array_equal(d.poincare[:k, :, 0], ref["poincare_u"].values[:k])
    np.testing.assert_array_equal(np.ma.getdata(d.period)[:k], ref["period"].values[:k])
    assert np.ma.getmaskarray(d.period)[k:].all() and np.isnan(d.poincare[k:]).all() and np.isnan(d.u_max[k:]).all()
    assert all(t is None for t in d.types[k:]) and all(s is None for s in d.status[k:])
    # Written to a file, it stays incomplete (complete = 0, the computed mask) and reads back so.
    d.to_xarray().to_netcdf(tmp_path / "d.nc", engine="scipy")
    with xr.open_dataset(tmp_path / "d.nc", engine="scipy") as ds:
        assert ds.attrs["complete"] == 0 and int(ds["computed"].sum()) == k
    back = gearpair.open(tmp_path / "d.nc")
    assert not back.complete and np.ma.getmaskarray(back.period).tolist() == (~d.computed).tolist()


# --------------------------------------------------------------------------- changed by hand


def _edit_json(path, change):
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))


def _model_edited(store):
    def change(attrs):  # the model said to be Ω = 0.9, everywhere it is written
        attrs["model_omega"] = 0.9
        model = json.loads(attrs["model_json"])
        model["omega"] = 0.9
        attrs["model_json"] = json.dumps(model)
    _edit_json(store / ".zattrs", change)
    return "attribute model_"


def _coordinate_scaled(store):
    group = zarr.open_group(str(store), mode="r+", use_consolidated=False)
    group["u0"][:] = 2 * group["u0"][:]
    return "values of u0"


def _dtype_changed(store):
    _edit_json(store / "period" / ".zarray", lambda meta: meta.update(dtype="<f4"))
    return "dtype of period"


def _consolidated_model_edited(store):
    # Only the consolidated copy, which xarray reads (gearpair reads and checks the files).
    _edit_json(store / ".zmetadata", lambda meta: meta["metadata"][".zattrs"].update(model_omega=0.9))
    return "attribute model_omega in .zmetadata"


@pytest.mark.parametrize("tamper", [_model_edited, _coordinate_scaled, _dtype_changed, _consolidated_model_edited])
def test_metadata_changed_by_hand_is_refused_at_open_and_at_resume(tmp_path, reference, capsys, tamper):
    store = _finished_grid(tmp_path, reference)
    what = tamper(store)
    files = {p: p.read_bytes() for p in store.rglob("*") if p.is_file()}
    with pytest.raises(StoreError, match=f"not what it was created with: the {what}"):
        gearpair.open(store)
    capsys.readouterr()
    assert main(GRID + ["--out", str(store), "--resume"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and what in err and "cannot resume it" in err, err
    assert {p: p.read_bytes() for p in store.rglob("*") if p.is_file()} == files  # nothing written
    assert type(gearpair.open(store, verify=False)).__name__ == "BasinsOfAttraction"  # when asked


def test_a_sweep_store_s_dtype_changed_is_refused_at_resume(tmp_path, reference, capsys):
    store = tmp_path / "sweep.zarr"
    short = SWEEP[:4] + ["0.227", "0.226", "--points", "2"] + SWEEP[8:] + ["--out", str(store)]
    assert main(short) == 0
    _edit_json(store / "period" / ".zarray", lambda meta: meta.update(dtype="<f4"))
    capsys.readouterr()
    assert main(short + ["--resume"]) == 1
    assert "the dtype of period changed" in capsys.readouterr().err
    with pytest.raises(StoreError, match="dtype of period"):
        gearpair.open(store)


# --------------------------------------------------------------------------- --overwrite


def test_overwrite_refuses_a_store_holding_files_gearpair_did_not_write(tmp_path, reference, capsys):
    # A folder whose attributes say gearpair_store, and a real store, each with a file of the
    # user's: refused naming it, nothing deleted (before: the folder was replaced, thesis.tex gone).
    fake = tmp_path / "fake.zarr"
    fake.mkdir()
    (fake / ".zattrs").write_text(json.dumps({"gearpair_store": "1"}))
    (fake / "thesis.tex").write_text("my thesis")
    real = _finished_grid(tmp_path, reference)
    (real / "period" / "notes.txt").write_text("mine")
    for store, name in ((fake, "thesis.tex"), (real, "period/notes.txt")):
        before = sorted(p.relative_to(tmp_path) for p in store.rglob("*"))
        capsys.readouterr()
        assert main(GRID + ["--out", str(store), "--overwrite"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"holds {name}" in err and "nothing in it is deleted" in err, err
        assert sorted(p.relative_to(tmp_path) for p in store.rglob("*")) == before
    assert (fake / "thesis.tex").read_text() == "my thesis"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fake.zarr", "grid.zarr"]  # no lock, no temporary


def test_overwrite_onto_a_plain_file_named_zarr_is_refused_early_leaving_no_temporary(tmp_path, capsys):
    mine = tmp_path / "x.zarr"
    mine.write_text("not a store")
    assert main(GRID + ["--out", str(mine), "--overwrite"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file, not a store gearpair wrote" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.zarr"] and mine.read_text() == "not a store"


def test_a_failed_commit_leaves_no_temporary_and_the_target_as_it_was(tmp_path):
    from gearpair.output import Output

    out = Output(tmp_path / "a.csv", (".csv",))
    with out.writing() as temp:
        temp.write_text("new")
    (tmp_path / "a.csv").write_text("the user's, made meanwhile")
    with pytest.raises(ValueError, match="appeared while this run was writing it"):
        out.commit()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]
    assert (tmp_path / "a.csv").read_text() == "the user's, made meanwhile"


def test_an_interrupted_response_writes_nothing_under_the_final_name(tmp_path, capsys, monkeypatch):
    # The output rule: a file is put under its final name only when complete. Before, Ctrl-C
    # (exit 130) committed the partial CSV with complete = 1. A stop asked for after a seed is
    # traced: the loop's third check raises, as a Ctrl-C there would.
    import gearpair.periodic.response as response

    calls = []
    real = response.check

    def ctrl_c(*args):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(response, "check", ctrl_c)
    out = tmp_path / "r.csv"
    code = main(["response", "--omega-range", "1.0", "1.4", "--seeds", "3", "--max-points", "2", "--out", str(out),
                 "--plot", str(tmp_path / "r.png")])
    captured = capsys.readouterr()
    assert code == 130 and "nothing was written: an interrupted search is incomplete" in captured.err, captured.err
    assert len(captured.err.strip().splitlines()) == 1 and "branch 0" in captured.out
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------- one writer


def test_two_runs_writing_one_new_store_one_wins_the_other_is_refused(tmp_path, reference):
    # The case: two runs of one command, different transients, the same new --out,
    # started together. Before: both exited 0 and the store held rows of each. Now the lock
    # lets one write; the other exits 2 (refused before any work, like a store that exists)
    # naming the writer.
    store = tmp_path / "same.zarr"
    transients = ("2500", "2400")  # 2500 is the reference run's
    runs = [subprocess.Popen(CLI + [*GRID[:6], t, *GRID[7:], "--out", str(store)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for t in transients]
    results = [(p.pid, *p.communicate(timeout=300), p.returncode) for p in runs]
    codes = sorted(r[3] for r in results)
    assert codes == [0, 2], results
    (winner,) = [r for r in results if r[3] == 0]
    (loser,) = [r for r in results if r[3] == 2]
    err = loser[2]
    assert len(err.strip().splitlines()) == 1, err
    # Refused by the lock (the usual case: both check their target together) or, when the winner
    # finished first, because the store exists; either way never both.
    assert (f"is in use by pid {winner[0]} on host {socket.gethostname()}" in err
            or "exists: pass --overwrite" in err), err
    transient = transients[results.index(winner)]
    assert str(zarr.open_group(str(store), mode="r").attrs["transient"]) == transient
    if transient == "2500":
        xr.testing.assert_identical(_load(store), reference["grid"])
    else:
        alone = tmp_path / "alone.zarr"
        assert main([*GRID[:6], transient, *GRID[7:], "--out", str(alone)]) == 0
        xr.testing.assert_identical(_load(store), _load(alone))
        shutil.rmtree(alone)
    assert gearpair.open(store).complete
    assert sorted(p.name for p in tmp_path.iterdir()) == ["same.zarr"]  # no lock, no temporary


def test_a_store_being_written_cannot_be_resumed_and_opens_as_incomplete_saying_so(tmp_path, capsys):
    store = tmp_path / "grid.zarr"
    # 32 chunks, each ten times the reference's work (about 1 s): stopped once the checks are made.
    long = GRID[:2] + ["32"] + GRID[3:6] + ["25000"] + GRID[7:]
    proc = subprocess.Popen(CLI + long + ["--out", str(store)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        deadline = time.monotonic() + 180
        while _done(store, "chunk_done") < 1 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        if proc.poll() is not None:
            pytest.fail(f"the run ended before the test could meet it: {proc.stderr.read()}")
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            assert not gearpair.open(store).complete
        assert any(f"being written by pid {proc.pid}" in str(w.message) for w in seen)
        assert main(long + ["--out", str(store), "--resume"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"is in use by pid {proc.pid} on host {socket.gethostname()}" in err, err
        assert proc.poll() is None  # refused while it ran
    finally:
        proc.send_signal(signal.SIGINT)  # a clean stop releases the lock
        _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert not (tmp_path / ".grid.zarr.lock").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grid.zarr"]


def test_a_stale_lock_is_taken_over_and_said(tmp_path, capsys):
    # A lock left by a run that is no longer running (killed: no clean-up) names a dead pid.
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    target = tmp_path / "run.csv"
    lock = tmp_path / ".run.csv.lock"
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": gone.pid, "started": "2026-01-01T00:00:00Z"}))
    (tmp_path / ".run.0123abcd.partial.csv").write_text("t,u")  # its temporary, named as gearpair names them
    (tmp_path / ".run.notours.partial.csv").write_text("kept")  # not a name gearpair gives
    argv = ["simulate", "--u0", "1.5", "--transient", "20", "--periods", "4", "--out", str(target)]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert f"took over the stale lock of pid {gone.pid} on host {socket.gethostname()}" in err, err
    assert "removed .run.0123abcd.partial.csv, the temporary of a run that was killed" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == [".run.notours.partial.csv", "run.csv"]
    # A live holder (this very test's parent, say) is never taken over: refused naming it.
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": os.getppid()}))
    assert main(argv[:-1] + [str(tmp_path / "run.csv"), "--overwrite"]) == 2
    assert f"is in use by pid {os.getppid()}" in capsys.readouterr().err
    assert lock.exists()


# --------------------------------------------------------------------------- Dask


@pytest.fixture
def cluster(tmp_path):
    """A Dask scheduler and two workers, each its own process (no nanny: a killed worker stays dead)."""
    pytest.importorskip("distributed")
    info = tmp_path / "scheduler.json"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--scheduler-file", str(info), "--no-dashboard"], **quiet)
    deadline = time.monotonic() + 60
    while not info.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.2)
    address = json.loads(info.read_text())["address"]
    workers = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--no-nanny",
                                 "--nthreads", "1", "--no-dashboard"], **quiet) for _ in range(2)]
    from distributed import Client

    with Client(address, set_as_default=False) as client:
        client.wait_for_workers(2, timeout=60)
    yield address, scheduler, workers
    for p in workers + [scheduler]:
        p.kill()
        p.wait()


def _grid_job():
    from gearpair import preset
    from gearpair.dynamics.basins import basins_of_attraction

    return lambda **kw: basins_of_attraction(preset("fig5"), (-3.0, 3.0), (-1.5, 1.5), (8, 6), transient=1500,
                                             periods=8, chunk_size=6, progress=False, **kw)


def test_a_dask_worker_killed_mid_run_changes_nothing(tmp_path, cluster):
    from gearpair.execution import DaskExecutor, SerialExecutor

    address, _, workers = cluster
    run = _grid_job()
    serial = run(executor=SerialExecutor(), store=tmp_path / "serial.zarr")

    def kill_one(k):
        if k is not None and workers[0].poll() is None:
            workers[0].kill()  # its tasks are run again on the other worker

    with DaskExecutor(address, lost_after=20) as ex:
        on_dask = run(executor=ex, store=tmp_path / "dask.zarr", on_chunk=kill_one)
    assert workers[0].poll() is not None
    np.testing.assert_array_equal(on_dask.labels, serial.labels)
    xr.testing.assert_identical(_load(tmp_path / "dask.zarr"), _load(tmp_path / "serial.zarr"))


def test_all_dask_workers_lost_stops_cleanly_and_the_store_resumes(tmp_path, cluster):
    from gearpair.execution import ClusterLost, DaskExecutor, SerialExecutor

    address, _, workers = cluster
    run = _grid_job()
    store = tmp_path / "dask.zarr"

    def kill_all(k):
        for w in workers:
            w.kill()

    start = time.monotonic()
    with DaskExecutor(address, lost_after=3) as ex, pytest.raises(ClusterLost, match="no Dask worker has been alive"):
        run(executor=ex, store=store, on_chunk=kill_all)
    assert time.monotonic() - start < 60  # a clean stop, not a hang
    assert 1 <= _done(store, "chunk_done") < 8
    resumed = run(executor=SerialExecutor(), store=store, resume=True)
    serial = run(executor=SerialExecutor(), store=tmp_path / "serial.zarr")
    np.testing.assert_array_equal(resumed.labels, serial.labels)
    xr.testing.assert_identical(_load(store), _load(tmp_path / "serial.zarr"))


# --------------------------------------------------------------------------- lock edge cases


def test_a_link_to_a_store_being_written_meets_its_lock(tmp_path):
    # The lock is keyed on the real path: a symbolic link to the target is the same target.
    # Before, the link's name had a lock of its own and --resume through it ran beside the writer.
    from gearpair.output import Output, TargetInUse

    writer = Output(tmp_path / "w.zarr", (".zarr",))
    try:
        (tmp_path / "wl.zarr").symlink_to("w.zarr")
        with pytest.raises(TargetInUse, match=f"is in use by pid {os.getpid()}"):
            Output(tmp_path / "wl.zarr", (".zarr",), resume=True)
        assert gearpair.output.lock_holder(tmp_path / "wl.zarr")["pid"] == os.getpid()
    finally:
        writer.release()
    loop = tmp_path / "loop.zarr"
    loop.symlink_to("loop.zarr")
    with pytest.raises(ValueError, match="is a symbolic link that cannot be resolved"):
        Output(loop, (".zarr",), resume=True)


@pytest.mark.parametrize("pid, why", [("abc", "its pid 'abc' is not a process id"),
                                      (0, "its pid 0 is not a process id"),  # os.kill(0, 0) succeeds
                                      (-1, "its pid -1 is not a process id"),
                                      (True, "its pid True is not a process id")])
def test_a_lock_with_no_process_id_is_refused_as_unreadable(tmp_path, pid, why):
    from gearpair.output import Output, TargetInUse, lock_holder

    lock = tmp_path / ".run.csv.lock"
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": pid}))
    with pytest.raises(TargetInUse) as info:
        Output(tmp_path / "run.csv", (".csv",))
    assert f"which is not a lock gearpair can read ({why}): remove it" in str(info.value)
    assert lock_holder(tmp_path / "run.csv") is None  # no live writer known
    assert sorted(p.name for p in tmp_path.iterdir()) == [".run.csv.lock"]


def test_every_refusal_by_a_live_lock_says_how_to_clear_it(tmp_path):
    # A same-host pid that is alive may be another program that reused a dead run's pid: the
    # refusal must say what to remove if that run is gone (before: only other hosts' did).
    from gearpair.output import Output, TargetInUse

    lock = tmp_path / ".run.csv.lock"
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": os.getppid()}))
    with pytest.raises(TargetInUse) as info:
        Output(tmp_path / "run.csv", (".csv",))
    assert str(info.value).endswith(f"if that run is gone, remove {lock}")
