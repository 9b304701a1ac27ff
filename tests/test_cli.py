"""The command line: its JSON interface, its files, and one-line refusals of bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from gearpair.cli import main
from gearpair.results import SPECIAL_KINDS

FAST = ["--transient", "60", "--periods", "8"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_document_has_the_documented_fields(capsys):
    code, out, err = run(capsys, "simulate", "--json", "--u0", "1.5", *FAST)
    assert code == 0, err
    doc = json.loads(out)
    for key in ("period", "type", "u_max", "u_min", "amplitude", "poincare", "stats", "status", "message",
                "deviation", "best_period", "model", "final_state"):
        assert key in doc
    assert doc["period"] == 1 and doc["type"] == "I"
    assert doc["amplitude"] == pytest.approx((doc["u_max"] - doc["u_min"]) / 2)
    assert len(doc["poincare"]) == 8 and all(len(p) == 2 for p in doc["poincare"])
    assert doc["stats"]["steps"] > 0
    assert doc["model"]["paper"]["f0"] == 0.3


def test_paper_flags_override_the_preset(capsys):
    code, out, _ = run(capsys, "simulate", "--json", "--omega", "1.2", "--f0", "0.75", *FAST)
    doc = json.loads(out)
    assert code == 0
    assert doc["model"]["omega"] == 1.2 and doc["model"]["f0"] == 0.75


def test_csv_netcdf_and_plot_are_written(capsys, tmp_path):
    csv_path, nc_path, png = tmp_path / "a.csv", tmp_path / "a.nc", tmp_path / "a.png"
    code, _, err = run(capsys, "simulate", *FAST, "--samples-per-period", "16", "--out", str(csv_path),
                       "--plot", str(png))
    assert code == 0, err
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    assert data.shape == (8 * 16, 3)
    assert csv_path.read_text().splitlines()[0] == "t,u,v"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    code, _, err = run(capsys, "simulate", *FAST, "--phase", "1.0", "--out", str(nc_path))
    assert code == 0, err
    import xarray as xr

    import gearpair

    # The file is the trajectory's CF Dataset: xarray reads it as it is, t a coordinate, units on
    # every variable, the version and the command line that made it.
    with xr.open_dataset(nc_path) as ds:
        assert ds.attrs["Conventions"] == "CF-1.10" and ds.attrs["gearpair_version"] == gearpair.__version__
        assert "simulate" in ds.attrs["history"] and "--phase 1.0" in ds.attrs["history"]
        assert "t" in ds.indexes and ds["poincare_u"].shape == (8,)
        assert all("units" in v.attrs and "long_name" in v.attrs for v in ds.variables.values())
        t = ds["poincare_t"].values
        omega = float(ds.attrs["model_omega"])
    # gearpair.open gives the Trajectory back, bit for bit (NetCDF-3 keeps float64 exactly).
    back = gearpair.open(nc_path)
    assert back.window.phase == 1.0 and np.array_equal(back.poincare_t, t)
    # Section points lie at Ωt = 1 + 2πk exactly.
    assert np.allclose(np.mod(omega * t - 1.0 + np.pi, 2 * np.pi) - np.pi, 0.0, atol=1e-12)


def test_physical_config_reports_metres(capsys, tmp_path):
    cfg = tmp_path / "gear.toml"
    cfg.write_text(
        "[physical]\nJ1 = 0.002\nJ2 = 0.004\nR1 = 0.03\nR2 = 0.045\nk0 = 3.0e8\nc = 200.0\n"
        "b = 5e-5\nomega_mesh = 6000.0\nk_cos = [6.0e7]\nM1 = 60.0\nM1_cos = [10.0]\n"
    )
    code, out, err = run(capsys, "simulate", "--config", str(cfg), "--json", *FAST)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["physical"]["x_max_m"] == pytest.approx(5e-5 * doc["u_max"])


def _bad_toml(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return str(path)


BAD_INPUT = [
    (["--zeta", "nan"], "zeta"),
    (["--zeta", "-0.1"], "zeta"),
    (["--omega", "0"], "omega"),
    (["--omega", "-1"], "omega"),
    (["--periods", "-3"], "periods"),
    (["--transient", "-1"], "transient"),
    (["--f1", "abc"], "--f1"),
    (["--out", "result.txt"], "--out"),
    (["--preset", "fig99"], "fig99"),
    (["--integrator", "nonsense"], "--integrator: invalid choice: 'nonsense' (choose from 'dop853', 'propagator')"),
]


@pytest.mark.parametrize("argv, word", BAD_INPUT)
def test_bad_input_gets_one_line_status_2_and_writes_nothing(capsys, tmp_path, argv, word):
    out_file, plot = tmp_path / "o.csv", tmp_path / "p.png"
    outputs = [] if "--out" in argv else ["--out", str(out_file), "--plot", str(plot)]
    # FAST first: the flag under test comes later and wins.
    code, out, err = run(capsys, "simulate", *FAST, *outputs, *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and word in err
    assert not out_file.exists() and not plot.exists()


@pytest.mark.parametrize(
    "text, word",
    [
        ("[paper]\neps = 0.03\nmu = 0.8\nf0 = 0.3\nf1 = 2.5\nomega = 0.61\nspeed = 3\n", "speed"),
        ("[paper\neps = 0.03\n", "bad.toml"),
        ("[model]\nzeta = 0.02\nomega = 'fast'\n", "omega"),
        ("[model]\nzeta = 0.02\nomega = 0.5\n[simulate]\nperiods = -4\n", "periods"),
    ],
)
def test_bad_config_files(capsys, tmp_path, text, word):
    plot = tmp_path / "p.png"
    code, out, err = run(capsys, "simulate", "--config", _bad_toml(tmp_path, text), "--plot", str(plot))
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and word in err
    assert not plot.exists()


def test_missing_config_and_mixed_sources(capsys, tmp_path):
    code, _, err = run(capsys, "simulate", "--config", str(tmp_path / "none.toml"))
    assert code == 2 and "none.toml" in err
    cfg = _bad_toml(tmp_path, "[model]\nzeta = 0.02\nomega = 0.5\n")
    code, _, err = run(capsys, "simulate", "--config", cfg, "--eps", "0.1")
    assert code == 2 and "--eps" in err


def test_solver_failure_exits_1_with_its_message(capsys):
    code, out, err = run(capsys, "simulate", "--max-steps", "20", *FAST)
    assert code == 1 and out == ""
    assert "maximum number of steps" in err


def test_real_process_exit_status_and_fast_start():
    # A real process: exit status 2 and a single stderr line, no traceback.
    proc = subprocess.run([sys.executable, "-m", "gearpair", "simulate", "--omega", "-1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "gearpair: error: omega must be finite and > 0, got -1.0"
    # --help must not pay for numba or matplotlib: the CLI module imports neither.
    probe = "import sys, gearpair.cli; print(any(m in sys.modules for m in ('numba', 'matplotlib', 'scipy')))"
    assert subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True).stdout.strip() == "False"


def test_orbit_json_fields_and_liouville(capsys):
    code, out, err = run(capsys, "orbit", "--u0", "1.5", "--v0", "0", "--json")
    assert code == 0, err
    doc = json.loads(out)
    for key in ("u0", "v0", "omega", "period", "type", "u_max", "u_min", "multipliers", "stable",
                "converged", "message"):
        assert key in doc
    assert doc["converged"] and doc["type"] == "I" and doc["stable"] and doc["period"] == 1
    mu = [complex(re, im) for re, im in doc["multipliers"]]
    # Liouville through the JSON interface: product = exp(-2ζT), to the 1e-8 of the tests.
    T = 2 * np.pi / doc["omega"]
    assert abs((mu[0] * mu[1]).real / np.exp(-2 * 0.024 * T) - 1) < 1e-8


def test_orbit_that_does_not_converge_exits_1(capsys):
    code, out, err = run(capsys, "orbit", "--u0", "-2", "--v0", "0", "--max-iter", "3")
    assert code == 1 and out == ""
    assert "did not converge" in err and len(err.strip().splitlines()) == 1


def test_response_json_schema(capsys, tmp_path):
    csv_path = tmp_path / "r.csv"
    code, out, err = run(capsys, "response", "--range", "1.0", "1.4", "--seeds", "3",
                         "--json", "--out", str(csv_path))
    assert code == 0, err
    doc = json.loads(out)
    assert doc["branches"]
    for branch in doc["branches"]:
        assert {"points", "special_points", "period"} <= set(branch)
        for p in branch["points"]:
            assert {"omega", "u_max", "u_min", "amplitude", "type", "stable"} <= set(p)
        for s in branch["special_points"]:
            assert s["kind"] in SPECIAL_KINDS and "omega" in s
    # The type II -> I grazing of Fig. 5 near Ω = 1.084 lies in this range.
    kinds = [(s["kind"], s["omega"]) for b in doc["branches"] for s in b["special_points"]]
    assert any(k == "grazing" and 1.07 < w < 1.1 for k, w in kinds)
    assert csv_path.read_text().splitlines()[0].startswith("branch,period,method,omega,u_max")
    assert doc["complete"] is True and doc["budget"] == []
    assert set(doc["seeds"]) == {"tried", "new", "known", "lower_period", "failed"}
    assert doc["seeds"]["tried"] == sum(doc["seeds"][k] for k in ("new", "known", "lower_period", "failed"))


def test_response_budget_is_said_in_the_text_output_and_failed_seeds_exit_0(capsys):
    # Two points per half-branch: the budget is reached, which the text output says on stderr
    # (one line per budget) and in its summary line; a seed that does not converge is counted,
    # not an error: the diagram exits 0.
    code, out, err = run(capsys, "response", "--range", "1.0", "1.4", "--seeds", "3", "--max-points", "2")
    assert code == 0
    assert err.startswith("gearpair: incomplete:") and "--max-points" in err
    assert out.strip().splitlines()[-1].startswith("incomplete:") and "did not converge (dropped)" in out
    code, out, err = run(capsys, "response", "--range", "1.0", "1.4", "--seeds", "3", "--json")
    assert code == 0 and err == ""


def test_response_max_period_reaches_the_paper_s_method(capsys):
    # --max-period was ignored by the analytic and pwl methods; Fig. 7(b)'s n = 2 motions need it.
    args = ("response", "--preset", "fig7b", "--range", "0.8", "0.95", "--method", "pwl", "--json")
    periods = {n: {b["period"] for b in json.loads(run(capsys, *args, "--max-period", str(n))[1])["branches"]}
               for n in (1, 2)}
    assert periods == {1: {1}, 2: {1, 2}}


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--range", "0.6", "0.6"], "empty"),
        (["--range", "0.6", "abc"], "--range"),
        (["--param", "f0", "--range", "0.1"], "--range"),
        (["--param", "speed", "--range", "0.1", "0.2"], "speed"),
        (["--param", "f0"], "range"),  # (no range for Ω takes the preset figure's; f0 has none)
        (["--range", "0.6", "0.7", "--seeds", "1"], "--seeds"),
        (["--range", "0.6", "0.7", "--seeds", "2.5"], "--seeds"),
        (["--range", "0.6", "0.7", "--max-points", "1"], "--max-points"),
        (["--range", "0.6", "0.7", "--max-branches", "0"], "--max-branches"),
        (["--range", "0.6", "0.7", "--max-period", "0", "--method", "analytic"], "--max-period"),
        (["--range", "0.6", "0.7", "--max-period", "2", "--method", "duffing", "--alpha", "1"], "--max-period"),
        (["--range", "-0.6", "0.7", "--method", "pwl"], "omega_start"),
    ],
)
def test_response_bad_ranges(capsys, tmp_path, argv, word):
    plot = tmp_path / "r.png"
    code, out, err = run(capsys, "response", *argv, "--plot", str(plot))
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and word in err
    assert not plot.exists()


def test_a_warning_repeated_at_every_value_is_said_once(capsys):
    # eps > 0.5 makes w(t) = 1 + 2 eps cos(Omega t) negative: every model of the sweep warns.
    code, out, err = run(capsys, "bifurcation", "--param", "eps", "--range", "0.55", "0.6", "--points", "5",
                         "--transient", "5", "--periods", "4", "--preset", "fig5")
    assert code == 0, err
    lines = err.strip().splitlines()
    assert len(lines) == 2 and "mesh stiffness w(t) reaches a minimum" in lines[0]
    assert "4 more StiffnessWarning like it were not shown" in lines[1]


def test_a_response_diagram_that_finds_nothing_says_so_and_exits_1(capsys, monkeypatch, tmp_path):
    import gearpair.periodic.response as response
    from gearpair.results import ResponseDiagram

    def nothing(model, start, stop, **kw):
        return ResponseDiagram(model, "omega", start, stop, (), "exact", None, "0 branches from 9 seeds")

    monkeypatch.setattr(response, "response_diagram", nothing)
    out_file = tmp_path / "r.csv"
    code, out, err = run(capsys, "response", "--range", "0.3", "0.4", "--out", str(out_file))
    assert code == 1 and out == ""
    assert err.startswith("gearpair: no periodic branch found for omega in [0.3, 0.4]") and err.count("\n") == 1
    assert not out_file.exists()


def test_outputs_appear_together_or_not_at_all(capsys, tmp_path, monkeypatch):
    # The figure fails to draw after the data was written to its temporary: neither appears,
    # and the file that was there is untouched.
    import gearpair.plotting

    (tmp_path / "o.csv").write_text("mine")

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(gearpair.plotting, "plot_trajectory", broken)
    code, out, err = run(capsys, "simulate", *FAST, "--out", str(tmp_path / "o.csv"), "--plot",
                         str(tmp_path / "p.png"), "--overwrite")
    assert code == 2 and "disk full" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.csv"] and (tmp_path / "o.csv").read_text() == "mine"


def test_overwrite_replaces_a_file_only_once_the_new_one_is_complete(capsys, tmp_path):
    target = tmp_path / "o.csv"
    target.write_text("old")
    code, _, err = run(capsys, "simulate", *FAST, "--out", str(target))
    assert code == 2 and "exists: pass --overwrite" in err and target.read_text() == "old"
    code, _, err = run(capsys, "simulate", *FAST, "--out", str(target), "--overwrite")
    assert code == 0, err
    assert target.read_text().startswith("t,u,v") and sorted(p.name for p in tmp_path.iterdir()) == ["o.csv"]


# --------------------------------------------------------------------------- issue 19


@pytest.mark.parametrize("old, new", [
    (["response", "--omega-range", "1.0", "1.4"], ["response", "--range", "1.0", "1.4"]),
    (["response", "--range", "1.0", "1.4", "--sweep-points", "3"], ["response", "--range", "1.0", "1.4", "--seeds", "3"]),
])
def test_the_old_response_spellings_are_aliases_of_the_current_names(capsys, old, new):
    # Kept for old scripts: each must mean exactly what its current name means.
    small = ["--seeds", "2", "--max-branches", "1", "--json"] if "--sweep-points" not in old else ["--max-branches", "1",
                                                                                                     "--json"]
    a, b = run(capsys, *old, *small), run(capsys, *new, *small)
    assert a[0] == b[0] == 0, (a[2], b[2])
    assert json.loads(a[1])["branches"] == json.loads(b[1])["branches"]


def test_the_keyword_sweep_points_is_an_alias_of_seeds():
    from gearpair import preset
    from gearpair.periodic import response_diagram

    a = response_diagram(preset("fig5"), 1.0, 1.4, sweep_points=3, max_branches=1, progress=False)
    b = response_diagram(preset("fig5"), 1.0, 1.4, seeds=3, max_branches=1, progress=False)
    assert a.seeds == b.seeds and len(a.branches) == len(b.branches)
    for x, y in zip(a.branches, b.branches):
        np.testing.assert_array_equal(x.values, y.values)


def test_basins_points_is_an_alias_of_u_points_and_v_points(capsys):
    argv = ["basins", "--transient", "5", "--periods", "4", "--workers", "1", "--json"]
    a = run(capsys, *argv, "--points", "3", "2")
    b = run(capsys, *argv, "--u-points", "3", "--v-points", "2")
    assert a[0] == b[0] == 0 and json.loads(a[1]) == json.loads(b[1])


def test_a_config_s_poincare_phase_is_an_alias_of_phase(capsys, tmp_path):
    docs = []
    for key in ("poincare_phase", "phase"):
        path = tmp_path / f"{key}.toml"
        path.write_text(f"[model]\nzeta = 0.02\nomega = 0.6\nf0 = 0.3\n[simulate]\n{key} = 1.0\n")
        code, out, err = run(capsys, "simulate", "--config", str(path), *FAST, "--json")
        assert code == 0, err
        docs.append(json.loads(out))
    assert docs[0]["poincare"] == docs[1]["poincare"] and docs[0]["phase"] == docs[1]["phase"] == 1.0


def test_the_default_blocks_follow_periods(capsys):
    # The Lyapunov estimate's default blocks are min(8, periods): a short valid window runs.
    code, out, err = run(capsys, "lyapunov", "--transient", "10", "--periods", "4", "--json")
    assert code == 0, err
    assert json.loads(out)["blocks"] == 4
    code, out, err = run(capsys, "map", "--x-range", "0.5", "0.6", "--y-range", "0.2", "0.3", "--x-points", "2",
                         "--y-points", "2", "--transient", "10", "--periods", "4", "--workers", "1")
    assert code == 0, err


def test_the_default_plot_periods_follow_periods(capsys, tmp_path):
    # The default is min(8, --periods): a valid --periods is never refused for a default.
    code, out, err = run(capsys, "simulate", "--transient", "60", "--periods", "4")
    assert code == 0, err
    plot = tmp_path / "p.png"
    code, out, err = run(capsys, "simulate", "--transient", "60", "--periods", "4", "--plot", str(plot))
    assert code == 0 and plot.exists(), err


def test_a_speed_on_the_command_line_satisfies_a_gears_table_without_one(capsys, tmp_path):
    gears = ("module_mm = 3\nteeth = [25, 40]\npressure_angle_deg = 20\nface_width_mm = 20\nbacklash_um = 100\n"
             "torque_Nm = 100\ndamping_ratio = 0.05\n")
    (tmp_path / "none.toml").write_text("[gears]\n" + gears)
    (tmp_path / "file.toml").write_text("[gears]\n" + gears + "speed_rpm = 1500\n")
    # The same model whichever says the speed: the file, or the command line for a file without one.
    a = run(capsys, "simulate", "--config", str(tmp_path / "none.toml"), "--speed-rpm", "1500", *FAST, "--json")
    b = run(capsys, "simulate", "--config", str(tmp_path / "file.toml"), *FAST, "--json")
    assert a[0] == b[0] == 0, (a[2], b[2])
    assert json.loads(a[1])["model"] == json.loads(b[1])["model"]
    assert json.loads(a[1])["poincare"] == json.loads(b[1])["poincare"]


def test_a_ctrl_c_no_loop_took_is_taken_before_anything_is_written(capsys, tmp_path, monkeypatch):
    # A Ctrl-C that arrives when no loop checks for it (here: right after the integration) must
    # not end in a result and exit 0: the outputs are not put in place, the status is 130.
    import os
    import signal

    import gearpair.integrate

    original = gearpair.integrate.simulate

    def interrupted(*args, **kwargs):
        result = original(*args, **kwargs)
        os.kill(os.getpid(), signal.SIGINT)  # within stoppable(): asks for a stop
        return result

    monkeypatch.setattr(gearpair.integrate, "simulate", interrupted)
    out_file = tmp_path / "t.csv"
    code, out, err = run(capsys, "simulate", *FAST, "--out", str(out_file))
    assert code == 130 and out == ""
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err and "nothing was written" in err
    assert list(tmp_path.iterdir()) == []


def test_work_estimated_past_an_hour_is_said_before_it_starts():
    # As an error, the warning shows it comes before any integration: the call returns at once.
    import warnings

    from gearpair import preset, simulate
    from gearpair.execution import PERIODS_PER_SECOND, LongRunWarning

    with warnings.catch_warnings():
        warnings.simplefilter("error", LongRunWarning)
        with pytest.raises(LongRunWarning, match=r"1e\+12 forcing periods \(propagator\) are estimated at about "
                                                 r"[0-9.]+ days, ending around"):
            simulate(preset("fig5"), transient=10**12, periods=2, samples_per_period=0)
    # The estimate is the periods over the documented rate: 1e12 / 2e5 per second is 57.9 days.
    assert 10**12 / PERIODS_PER_SECOND["propagator"] / 86400 == pytest.approx(57.87, abs=0.01)


def test_ctrl_c_during_the_first_compilation_stops_in_one_line(tmp_path):
    # An empty numba cache: the process really compiles (a minute or more); a SIGINT a few
    # seconds in must stop it with exit 130 and one line, not an llvmlite traceback and exit 0.
    import os
    import signal
    import time

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"))
    proc = subprocess.Popen([sys.executable, "-m", "gearpair", "simulate", "--out", str(tmp_path / "t.csv")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path)
    time.sleep(3.0)  # past the imports, inside the compilation
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert len(err.strip().splitlines()) == 1 and "compilation" in err and "Traceback" not in err, err
    assert not (tmp_path / "t.csv").exists()


def test_resume_refuses_a_chunk_size_the_store_does_not_have(capsys, tmp_path):
    # --resume keeps the store's chunking: another --chunk-size would change nothing, so it is
    # refused, and the store is left as it was.
    import hashlib

    store = tmp_path / "b.zarr"
    argv = ["basins", "--u-points", "4", "--v-points", "4", "--transient", "10", "--periods", "4", "--workers", "1",
            "--out", str(store)]
    assert run(capsys, *argv, "--chunk-size", "8")[0] == 0

    def digest():
        return {str(p.relative_to(store)): hashlib.sha256(p.read_bytes()).hexdigest()
                for p in sorted(store.rglob("*")) if p.is_file()}

    before = digest()
    code, out, err = run(capsys, *argv, "--chunk-size", "4", "--resume")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "is chunked in 2 rows, which --resume keeps: give chunk_size 8 or none" in err
    assert digest() == before
    assert run(capsys, *argv, "--chunk-size", "8", "--resume")[0] == 0


def test_a_lost_dask_scheduler_is_one_line(tmp_path):
    # distributed's client logs its reconnection attempts with their tracebacks (36 lines were
    # seen) before the run can say that the scheduler is lost: the run must say it in one line.
    import json as _json
    import os
    import time

    pytest.importorskip("distributed")
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    info = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--scheduler-file", str(info), "--no-dashboard"], **quiet)
    worker = None
    try:
        deadline = time.monotonic() + 60
        while not info.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.2)
        address = _json.loads(info.read_text())["address"]
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--no-nanny",
                                   "--nthreads", "1", "--no-dashboard"], env=dict(os.environ), **quiet)
        store = tmp_path / "lost.zarr"
        # A job of minutes on one worker: the scheduler goes away long before it ends.
        run = subprocess.Popen([sys.executable, "-m", "gearpair", "basins", "--scheduler", address, "--u-points", "100",
                                "--v-points", "100", "--transient", "5000", "--chunk-size", "100", "--out", str(store)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
        while not store.exists() and run.poll() is None and time.monotonic() < deadline + 60:
            time.sleep(0.1)
        time.sleep(2.0)
        scheduler.kill()
        out, err = run.communicate(timeout=180)
        assert run.returncode == 1, err
        assert len(err.strip().splitlines()) == 1 and "lost the Dask scheduler" in err, err
    finally:
        for p in (worker, scheduler):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()


def test_dop853_tolerances_change_a_dop853_run(capsys):
    # The refusal of --rtol with the propagator is for tolerances that would change nothing;
    # with DOP853 they are its step control (a looser one takes fewer steps).
    tight = json.loads(run(capsys, "simulate", *FAST, "--integrator", "dop853", "--rtol", "1e-12", "--json")[1])
    loose = json.loads(run(capsys, "simulate", *FAST, "--integrator", "dop853", "--rtol", "1e-6", "--json")[1])
    assert loose["stats"]["steps"] < tight["stats"]["steps"]
