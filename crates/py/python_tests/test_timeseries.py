"""A sweep's time series kept in its folder (`timeseries_every`): the file the CLI writes, read
back as `Sweep.timeseries`; a crashed sweep resumed, an executor's sweep and an uninterrupted one
hold the same bytes; `Sweep.to_xarray()` over the grid's dimensions."""

import concurrent.futures
import os
import subprocess

import numpy as np
import pytest

import forage
from conftest import SMALL, cli_args, run_cli

EVERY = 100
KEYS = ["challenge", "robots", "strategy", "topology", "rep", "step"]


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    out = tmp_path_factory.mktemp("ts") / "whole"
    return forage.sweep(**SMALL, timeseries_every=EVERY, out=str(out), bootstrap=50)


def series_bytes(folder):
    with open(os.path.join(folder, "timeseries.csv.gz"), "rb") as f:
        return f.read()


def test_the_series_has_one_row_per_episode_and_sample_with_the_key_first(whole):
    ts = whole.timeseries
    assert list(ts.columns[:6]) == KEYS
    assert len(ts) == len(whole.episodes) * 4  # steps 1, 100, 200, 300
    assert sorted(set(ts["step"])) == [1, 100, 200, 300]
    tasks = ["PS", "DC", "PC", "DN", "S", "H"]
    assert np.allclose(ts[tasks].sum(axis=1), 1.0), "shares of the team"
    assert ((ts["partitioning"] >= 0) & (ts["partitioning"] <= 1)).all()
    assert (ts[["t_PS", "t_DC", "t_PC", "t_DN", "t_S", "t_H"]] > 0).all().all()
    # The last sample of each episode is its row's delivered count.
    last = ts[ts["step"] == 300].set_index(KEYS[:5])["delivered"]
    rows = whole.episodes.set_index(KEYS[:5])["delivered"]
    assert (last.sort_index() == rows.sort_index()).all()
    # A resume of the finished folder reads the same series back (it keeps the folder's every).
    again = forage.sweep(out=whole.folder, resume=True)
    assert again.ran == 0 and again.timeseries.equals(ts)


def test_a_crashed_cli_sweep_resumed_in_python_and_an_executor_sweep_give_the_same_bytes(
        whole, cli, tmp_path):
    crashed = tmp_path / "crashed"
    args = [cli, "sweep", *cli_args(SMALL), "--bootstrap", "50", "--quiet", "--jobs", "1",
            "--timeseries-every", str(EVERY), "--out", str(crashed)]
    r = subprocess.run(args, env={**os.environ, "FORAGE_FAULT": "after-digest:3"},
                       capture_output=True, timeout=600)
    assert r.returncode != 0 and not (crashed / "timeseries.csv.gz").exists()
    resumed = forage.sweep(out=str(crashed), resume=True)
    assert resumed.ran == 6
    assert series_bytes(crashed) == series_bytes(whole.folder)
    assert resumed.timeseries.equals(whole.timeseries)
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        via = forage.sweep(**SMALL, timeseries_every=EVERY, out=str(tmp_path / "ex"),
                           bootstrap=50, executor=ex)
    assert series_bytes(via.folder) == series_bytes(whole.folder)
    cli_out = tmp_path / "cli"
    run_cli(cli, "sweep", *cli_args(SMALL), "--bootstrap", "50", "--quiet",
            "--timeseries-every", str(EVERY), "--out", str(cli_out))
    assert series_bytes(cli_out) == series_bytes(whole.folder)


def test_a_resume_with_another_interval_and_an_allocation_sweep_are_refused(whole, tmp_path):
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(out=whole.folder, resume=True, timeseries_every=50)
    assert e.value.key == "timeseries_every" and "differs" in str(e.value)
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(scenario="allocation-small", timeseries_every=50, out=str(tmp_path / "a"))
    assert e.value.key == "timeseries_every"
    assert not (tmp_path / "a").exists()
    plain = forage.sweep(**SMALL, out=str(tmp_path / "plain"), bootstrap=50)
    assert plain.timeseries is None
    assert plain.episodes.equals(whole.episodes), "recording the series changes no row"


def test_to_xarray_lays_the_sweep_over_its_dimensions(whole):
    xr = pytest.importorskip("xarray")
    ds = whole.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert list(ds["delivered"].dims) == KEYS[:5]
    assert list(ds["ts_t_DC"].dims) == KEYS
    row = whole.episodes.iloc[3]
    cell = dict(challenge=row["challenge"], robots=row["robots"], strategy=row["strategy"],
                topology=row["topology"], rep=row["rep"])
    assert ds["delivered"].sel(cell).item() == row["delivered"]
    assert ds["ts_delivered"].sel(cell).sel(step=300).item() == row["delivered"]
    assert ds.sizes["step"] == 4 and ds.attrs["scenario"] == "partition-sweep"
