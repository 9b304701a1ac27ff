"""Results as xarray Datasets (issue 13): CF-1.10 files, read back exactly, figures that leave the
backend alone, short reprs.

The reference for a file read back is the result that was written: NetCDF-3 and Zarr keep float64
bit for bit, so the comparison is exact (no tolerance). The CF checks are the conventions' own
rules that the issue names: coordinates as coordinates, units and long_name on every variable,
Conventions, the version, the command line, and no global attribute named like a coordinate.
"""

import dataclasses

import matplotlib
import numpy as np
import pytest
import xarray as xr

import gearpair
from gearpair import preset, simulate
from gearpair.cli import main

SHORT = dict(transient=20, periods=8)


def _needs_units(var) -> bool:
    # CF: numbers carry units; strings and flag variables (codes with flag_meanings) need none.
    return var.dtype.kind not in "US" and "flag_values" not in var.attrs


def _cf(ds):
    assert ds.attrs["Conventions"] == "CF-1.10" and ds.attrs["gearpair_version"] == gearpair.__version__
    assert "history" in ds.attrs and "model_json" in ds.attrs
    missing = [n for n, v in ds.variables.items()
               if "long_name" not in v.attrs or (_needs_units(v) and "units" not in v.attrs)]
    assert missing == []
    # The encoder invents neither: a long_name that is only the variable's name spelled out
    # would be the old fallback ("1", name) that made this check pass whatever was written.
    assert [n for n, v in ds.variables.items() if v.attrs["long_name"] == n.replace("_", " ")] == []
    assert not set(ds.attrs) & set(ds.coords), "a global attribute is named like a coordinate"


@pytest.fixture(scope="module")
def trajectory():
    return simulate(preset("fig5"), 1.5, 0.0, samples_per_period=16, **SHORT)


def test_a_trajectory_is_a_cf_dataset_and_comes_back_bit_for_bit(trajectory, tmp_path):
    ds = trajectory.to_xarray()
    _cf(ds)
    assert "t" in ds.indexes and ds["u"].dims == ("t",) and "poincare_t" in ds.coords
    ds.to_netcdf(tmp_path / "t.nc", engine="scipy")
    back = gearpair.open(tmp_path / "t.nc")
    assert type(back) is type(trajectory) and back.model == trajectory.model and back.window == trajectory.window
    for name in ("t", "u", "v", "poincare_t", "poincare", "period_u_min", "period_u_max", "y_end"):
        np.testing.assert_array_equal(getattr(back, name), getattr(trajectory, name))
    np.testing.assert_array_equal(back.crossings.t, trajectory.crossings.t)
    assert back.stats == trajectory.stats and back.status is trajectory.status
    assert list(trajectory.to_dataframe().columns[:2]) == ["u", "v"]


def test_a_physical_model_keeps_its_physical_inputs(tmp_path):
    model = gearpair.GearPair.physical(J1=1e-3, J2=3e-3, R1=0.035, R2=0.056, k0=3e8, c=800, b=5e-5, omega_mesh=4000,
                                       M1=100, z1=25)
    ds = simulate(model, 1.0, 0.0, samples_per_period=8, **SHORT).to_xarray()
    assert ds.attrs["model_physical_J1"] == 1e-3 and ds.attrs["model_physical_z1"] == 25
    assert ds["x_m"].attrs["units"] == "m" and ds["t_s"].attrs["units"] == "s"
    ds.to_netcdf(tmp_path / "p.nc", engine="scipy")
    back = gearpair.open(tmp_path / "p.nc").model
    assert back == model and back.scales == model.scales and back.scales.inputs["k0"] == 3e8


def test_an_orbit_diagram_has_the_parameter_as_its_index_and_round_trips(tmp_path):
    from gearpair.dynamics import bifurcation_diagram

    d = bifurcation_diagram(preset("fig10"), "omega", start=0.227, stop=0.226, points=3, u0=0.75, v0=0.32, **SHORT)
    ds = d.to_xarray()
    _cf(ds)
    assert "omega" in ds.indexes and ds["poincare_u"].dims == ("omega", "section")
    ds.to_zarr(tmp_path / "d.zarr", consolidated=True, zarr_format=2)
    back = gearpair.open(tmp_path / "d.zarr")
    np.testing.assert_array_equal(back.poincare, d.poincare)
    assert back.types == d.types and back.status == d.status and back.window == d.window


def test_the_command_line_writes_the_dataset_and_its_stores_open_back(tmp_path, capsys):
    nc, store = tmp_path / "run.nc", tmp_path / "map.zarr"
    assert main(["simulate", "--u0", "1.5", "--transient", "20", "--periods", "4",
                 "--out", str(nc)]) == 0
    with xr.open_dataset(nc) as ds:
        _cf(ds)
        assert ds.attrs["history"].startswith("gearpair simulate --u0 1.5")
    assert main(["map", "--x-range", "0.6", "0.7", "--x-points", "2", "--y-range", "0.2", "0.3", "--y-points", "2",
                 "--transient", "20", "--periods", "8", "--workers", "1", "--no-progress", "--out", str(store)]) == 0
    capsys.readouterr()
    with xr.open_zarr(store) as ds:  # consolidated: no warning, no consolidated=False needed
        _cf(ds)
        assert {"omega", "f0"} <= set(ds.indexes) and ds["period"].dims == ("omega", "f0")
    pmap = gearpair.open(store)
    assert pmap.parameters == ("omega", "f0") and pmap.period.shape == (2, 2)


def test_plots_return_the_figure_and_never_change_the_backend(trajectory):
    before = matplotlib.get_backend()
    fig = trajectory.plot()
    assert isinstance(fig, matplotlib.figure.Figure) and len(fig.axes) == 3
    assert matplotlib.get_backend() == before
    from matplotlib.figure import Figure

    mine = Figure()
    axes = mine.subplots(1, 3)
    assert trajectory.plot(ax=axes, color="k") is mine
    with pytest.raises(ValueError, match="draws 3 panels"):
        trajectory.plot(ax=axes[0])


def test_reprs_are_a_few_lines_with_an_html_form(trajectory):
    text = repr(trajectory)
    assert len(text.splitlines()) < 10 and len(text) < 600
    assert trajectory._repr_html_().startswith("<div>")


def test_the_encoder_refuses_a_variable_without_units_or_long_name():
    # What makes the CF check above able to fail: a variable the encoding does not know and that
    # brings no units of its own is an error, not ("1", its name).
    from gearpair.encoding import describe

    with pytest.raises(ValueError, match="variable 'new_quantity' has no units"):
        describe(xr.Dataset({"new_quantity": ("x", np.zeros(2))}))
    with pytest.raises(ValueError, match="variable 'new_quantity' has no long_name"):
        describe(xr.Dataset({"new_quantity": ("x", np.zeros(2), {"units": "m"})}))
    ds = describe(xr.Dataset({"new_quantity": ("x", np.zeros(2), {"units": "m", "long_name": "a length"}),
                              "u_max": ("x", np.zeros(2))}))
    assert ds["new_quantity"].attrs["units"] == "m" and ds["u_max"].attrs["long_name"] == "largest u over the window"


def test_every_grid_result_is_cf_and_incomplete_ones_say_so(tmp_path):
    # Basins carry the attractor variables (before: units and long_name invented for them).
    from gearpair.dynamics import basins_of_attraction
    from gearpair.execution import SerialExecutor

    b = basins_of_attraction(preset("fig5"), points=(2, 2), executor=SerialExecutor(), progress=False, **SHORT)
    ds = b.to_xarray()
    _cf(ds)
    assert ds.attrs["complete"] == 1 and "computed" not in ds
    # A complete result declares no fill: its files are as before (ints stay ints when read).
    ds.to_netcdf(tmp_path / "complete.nc", engine="scipy")
    with xr.open_dataset(tmp_path / "complete.nc", engine="scipy") as back:
        assert back["period"].dtype.kind == "i" and back["type"].dtype.kind == "i"
    # Incomplete (as read from an interrupted store): what was never computed is missing for a
    # plain xarray reader of the file (before: period 0 "not periodic", type 0, status 0 there).
    computed = np.array([[False, False], [True, True]])
    part = dataclasses.replace(b, computed=computed, labels=np.ma.masked_array(b.labels, mask=~computed),
                               period=np.ma.masked_array(b.period, mask=~computed),
                               types=np.where(computed, b.types, None))
    ds = part.to_xarray()
    _cf(ds)
    ds.to_netcdf(tmp_path / "part.nc", engine="scipy")
    with xr.open_dataset(tmp_path / "part.nc", engine="scipy") as plain:
        for name in ("period", "type", "label"):
            assert np.isnan(plain[name].values[0]).all(), name
            np.testing.assert_array_equal(plain[name].values[1], ds[name].values[1])
    back = gearpair.open(tmp_path / "part.nc")  # gearpair restores the result
    assert not back.complete and back.types[0].tolist() == [None, None]
    np.testing.assert_array_equal(back.computed, computed)
    assert np.ma.allequal(back.period, part.period) and back.period.mask[0].all()
    assert back.types[1].tolist() == list(b.types[1])


def test_open_refuses_what_gearpair_did_not_write_naming_the_path(tmp_path):
    folder = tmp_path / "plain"
    folder.mkdir()
    text = tmp_path / "notes.nc"
    text.write_text("not NetCDF")
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("i", np.zeros(2))}).to_netcdf(other, engine="scipy")
    for path, why in ((folder, "is a folder without Zarr metadata"), (text, "cannot be read as a NetCDF-3 file"),
                      (other, "was not written by gearpair")):
        with pytest.raises(ValueError, match=f"{path.name}.* {why}.*expected a .nc file or a .zarr store"):
            gearpair.open(path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        gearpair.open(tmp_path / "none.nc")


def test_a_physical_sweep_store_keeps_its_attributes_and_opens_verified(tmp_path, capsys):
    # Appending the physical results to a finished sweep store replaced its global attributes
    # with none (xarray's append): it was then "not a store written by gearpair", its model gone.
    from pathlib import Path

    config = Path(__file__).parents[1] / "examples" / "spur-pair.toml"
    store = tmp_path / "sweep.zarr"
    # --speed-range, since issue 19b refuses --range (in Omega) for a model from gear data: these
    # rpm are Omega 0.8 and 0.82 of this pair (its PhysicalScales).
    argv = ["bifurcation", "--config", str(config), "--speed-range", "11353.5", "11637.3", "--points", "2",
            "--transient", "30",
            "--periods", "8", "--no-progress", "--out", str(store)]
    assert main(argv) == 0
    d = gearpair.open(store)
    assert d.complete and d.physical is not None and d.model.scales is not None
    assert main(argv + ["--resume"]) == 0, capsys.readouterr().err
    np.testing.assert_array_equal(gearpair.open(store).physical["dynamic_factor"], d.physical["dynamic_factor"])
