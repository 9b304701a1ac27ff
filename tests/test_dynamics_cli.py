"""The global-dynamics commands: JSON interface, files, and one-line refusals of bad input."""

import json

import numpy as np
import pytest
import xarray as xr

from gearpair.cli import main

FIG10 = ["--preset", "fig10"]
FAST = ["--transient", "40", "--periods", "8"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_bifurcation_json_has_the_documented_fields(capsys, tmp_path):
    out_file, plot = tmp_path / "sweep.nc", tmp_path / "sweep.png"
    code, out, err = run(capsys, "bifurcation", *FIG10, "--range", "0.2262", "0.2250", "--points", "4",
                         "--u0", "0.75", "--v0", "0.32", "--transient", "300", "--periods", "16", "--lyapunov", "--json",
                         "--out", str(out_file), "--plot", str(plot))
    assert code == 0, err
    doc = json.loads(out)
    assert doc["parameter"] == "omega" and len(doc["points"]) == 4
    p = doc["points"][0]
    for key in ("omega", "period", "type", "u_max", "u_min", "poincare", "lyapunov", "lyapunov_error"):
        assert key in p
    assert [q["omega"] for q in doc["points"]] == pytest.approx([0.2262, 0.2258, 0.2254, 0.2250])
    assert len(p["poincare"]) == 16 and p["lyapunov"][0] >= p["lyapunov"][1]
    assert p["period"] == 1 and p["type"] == "III"
    ds = xr.open_dataset(out_file, engine="scipy")
    assert ds["poincare_u"].shape == (4, 16) and ds.attrs["parameter"] == "omega"
    np.testing.assert_allclose(ds["omega"].values, [q["omega"] for q in doc["points"]])
    assert plot.stat().st_size > 0


def test_bifurcation_sweeps_up_any_parameter_and_writes_csv(capsys, tmp_path):
    out_file = tmp_path / "f0.csv"
    code, out, err = run(capsys, "bifurcation", *FIG10, "--param", "f0", "--range", "0", "0.1", "--points", "3",
                         *FAST, "--json", "--out", str(out_file))
    assert code == 0, err
    doc = json.loads(out)
    assert [p["f0"] for p in doc["points"]] == [0.0, 0.05, 0.1]
    assert "lyapunov" not in doc["points"][0]
    lines = out_file.read_text().splitlines()
    assert lines[0].startswith("f0,section,u,v") and len(lines) == 1 + 3 * 8


def test_lyapunov_json(capsys):
    code, out, err = run(capsys, "lyapunov", *FIG10, "--omega", "0.2205", "--transient", "100", "--periods", "200",
                         "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc["exponents"]) == 2 and doc["exponents"][0] > 0 > doc["exponents"][1]
    assert len(doc["error"]) == 2
    assert doc["sum"] == pytest.approx(doc["minus_two_zeta"], abs=1e-9)  # Liouville, see test_dynamics


def test_basins_and_map_commands(capsys, tmp_path):
    store = tmp_path / "b.zarr"
    code, out, err = run(capsys, "basins", "--u-points", "4", "--v-points", "3", "--transient", "150", "--periods", "8",
                         "--workers", "2", "--json", "--out", str(store), "--chunk-size", "6")
    assert code == 0, err
    doc = json.loads(out)
    assert sum(a["fraction"] for a in doc["attractors"]) == pytest.approx(1.0)
    assert xr.open_zarr(store, consolidated=False)["chunk_done"].values.tolist() == [1, 1]
    # Run again: refused without --resume; with it, nothing left to compute and the same answer.
    code, _, err = run(capsys, "basins", "--u-points", "4", "--v-points", "3", "--transient", "150", "--periods", "8",
                       "--out", str(store), "--chunk-size", "6")
    assert code == 2 and "exists: pass --overwrite to replace it, or --resume to continue it" in err
    code, out2, err = run(capsys, "basins", "--u-points", "4", "--v-points", "3", "--transient", "150", "--periods", "8",
                          "--out", str(store), "--chunk-size", "6", "--resume", "--json")
    assert code == 0 and json.loads(out2)["attractors"] == doc["attractors"]
    code, out, err = run(capsys, "map", *FIG10, "--x-range", "0.2205", "0.2265", "--x-points", "2",
                         "--y-range", "0", "0.1", "--y-points", "2", "--transient", "100", "--periods", "16",
                         "--workers", "1", "--json", "--plot", str(tmp_path / "map.png"))
    assert code == 0, err
    doc = json.loads(out)
    assert doc["parameters"] == ["omega", "f0"] and sum(doc["period_fractions"].values()) == pytest.approx(1.0)
    assert "lyapunov_max" in doc
    assert (tmp_path / "map.png").stat().st_size > 0


def test_figures_of_lyapunov_basins_and_sections(capsys, tmp_path):
    from gearpair import preset
    from gearpair.dynamics import interval_section
    from gearpair.plotting import plot_section

    code, _, err = run(capsys, "lyapunov", *FIG10, "--transient", "20", "--periods", "16",
                       "--plot", str(tmp_path / "l.png"), "--out", str(tmp_path / "l.csv"))
    assert code == 0, err
    assert len((tmp_path / "l.csv").read_text().splitlines()) == 17
    code, _, err = run(capsys, "basins", "--u-points", "3", "--v-points", "2", "--transient", "20", "--periods", "4",
                       "--workers", "1", "--plot", str(tmp_path / "b.png"))
    assert code == 0, err
    s = interval_section(preset("fig10", omega=0.2212), transient=10, periods=40, samples_per_period=4)
    plot_section(s).savefig(tmp_path / "s.png")
    assert all((tmp_path / f).stat().st_size > 0 for f in ("l.png", "b.png", "s.png"))


@pytest.mark.parametrize("argv, message", [
    (["bifurcation", "--range", "0.227", "0.219", "--points", "0"], "--points must be an integer >= 1, got 0"),
    (["bifurcation", "--range", "0.227", "abc"], "invalid float value: 'abc'"),
    (["bifurcation", "--range", "nan", "0.219"], "range START must be finite, got nan"),
    (["bifurcation", "--omega", "0.2", "--range", "0.227", "0.219"], "--omega cannot be combined"),
    (["bifurcation", "--param", "gamma", "--range", "0", "1"], "invalid choice: 'gamma'"),
    (["basins", "--points", "0", "10"], "--points NU must be an integer >= 1, got 0"),  # the old name, an alias
        (["bifurcation", "--range", "0.227", "0.219", "--phase", "7"], "phase must be in [0, 2π), got 7.0"),
        (["bifurcation", "--range", "0.227", "0.219", "--rtol", "0"], "rtol must be finite and in [1e-14, 0.01], got 0.0"),
        (["bifurcation", "--range", "0.227", "0.219", "--lyapunov", "--blocks", "1"], "blocks must be an integer in 2..128, got 1"),
    (["map", "--x-range", "0.2", "0.3", "--y-range", "0", "1", "--y-points", "0"],
     "--y-points must be an integer >= 1, got 0"),
    (["map", "--x-range", "0.2", "0.3", "--y-range", "0", "1", "--workers", "0"],
     "--workers must be an integer >= 1, got 0"),
    (["basins", "--u-points", "3", "--v-points", "3", "--resume", "--out", "x.nc"], "--resume needs a .zarr store"),
    (["map", "--x-range", "0.2", "0.3", "--y-range", "0", "1", "--integrator", "rk4"],
     "--integrator: invalid choice: 'rk4' (choose from 'dop853', 'propagator')"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(capsys, tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    extra = [] if "--out" in argv else ["--out", "never.zarr"]
    code, out, err = run(capsys, *argv, *extra)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_resume_needs_a_store(capsys):
    code, out, err = run(capsys, "basins", "--resume")
    assert code == 2 and "--resume needs --out" in err


def test_unreachable_scheduler_exit_2_nothing_written(capsys, tmp_path):
    out_file = tmp_path / "never.zarr"
    code, out, err = run(capsys, "basins", "--u-points", "3", "--v-points", "3", "--scheduler", "tcp://127.0.0.1:9",
                         "--out", str(out_file))
    assert code == 2
    assert "no Dask scheduler answered at 'tcp://127.0.0.1:9'" in err and len(err.strip().splitlines()) == 1
    assert not out_file.exists()


def test_bifurcation_zarr_store_refuses_overwrite_and_resumes(capsys, tmp_path):
    store = tmp_path / "sweep.zarr"
    argv = ["bifurcation", *FIG10, "--range", "0.2262", "0.2258", "--points", "2", *FAST, "--out", str(store)]
    code, _, err = run(capsys, *argv, "--json")
    assert code == 0, err
    code, _, err = run(capsys, *argv)
    assert code == 2 and "exists: pass --overwrite to replace it, or --resume to continue it" in err
    code, out, err = run(capsys, *argv, "--resume", "--json")
    assert code == 0, err
    assert len(json.loads(out)["points"]) == 2
    assert xr.open_zarr(store, consolidated=False)["done"].values.tolist() == [1, 1]


def test_scheduler_address_runs_the_same_basins(capsys):
    distributed = pytest.importorskip("distributed")
    argv = ["basins", "--u-points", "3", "--v-points", "3", "--transient", "100", "--periods", "8", "--chunk-size", "3", "--json"]
    code, local, err = run(capsys, *argv, "--workers", "1")
    assert code == 0, err
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as c:
        code, remote, err = run(capsys, *argv, "--scheduler", c.scheduler_address)
    assert code == 0, err
    assert json.loads(remote) == json.loads(local)
