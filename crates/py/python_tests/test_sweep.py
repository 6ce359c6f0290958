"""`forage.sweep` writes the sweep folder `forage-cli sweep` writes: byte-identical
`episodes.csv` in-process and through a Dask cluster, interchangeable resumes, `forage-cli
borda` reads it; `forage.borda` ranks as forage-lab does."""

import concurrent.futures
import os

import pandas as pd
import pytest

import forage
from conftest import SMALL, cli_args, run_cli


def read(p):
    with open(p, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def cli_sweep(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "sweep"
    run_cli(cli, "sweep", *cli_args(SMALL), "--out", str(out), "--quiet", "--bootstrap", "50")
    return out


def test_episodes_csv_is_byte_identical_to_the_cli(cli_sweep, tmp_path):
    out = tmp_path / "py"
    sw = forage.sweep(**SMALL, out=str(out), jobs=2, bootstrap=50)
    assert read(out / "episodes.csv") == read(cli_sweep / "episodes.csv")
    for f in ("borda.csv", "borda_cells.csv", "borda.md"):
        assert read(out / f) == read(cli_sweep / f), f
    assert len(sw.episodes) == 8 and sw.ran == 8
    assert list(sw.episodes.columns[:8]) == ["scenario", "challenge", "robots", "strategy",
                                             "topology", "rep", "seed", "steps"]
    # The same rows without a folder.
    tmp = forage.sweep(**SMALL, jobs=1, bootstrap=50)
    assert tmp.folder is None
    pd.testing.assert_frame_equal(tmp.episodes, sw.episodes)
    assert set(sw.borda()["strategy"]) == {"m-agu", "greedy", "all"}


def test_the_same_sweep_through_a_dask_cluster(cli_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    dask = pytest.importorskip("dask")
    # The cluster's scratch space in the test's folder, not /tmp's (dask's default).
    with dask.config.set({"temporary-directory": str(tmp_path / "dask-scratch")}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        sw = forage.sweep(**SMALL, out=str(tmp_path / "dask"), executor=client.get_executor(),
                          bootstrap=50, timeseries_every=100)
        assert len(client.scheduler_info()["workers"]) == 2
    assert read(tmp_path / "dask" / "episodes.csv") == read(cli_sweep / "episodes.csv")
    ts = sw.timeseries
    assert len(ts) == 8 * 4 and list(ts.columns[:6]) == ["challenge", "robots", "strategy",
                                                         "topology", "rep", "step"]


def test_a_thread_pool_is_an_executor_too(cli_sweep, tmp_path):
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        forage.sweep(**SMALL, out=str(tmp_path / "threads"), executor=ex, bootstrap=50)
    assert read(tmp_path / "threads" / "episodes.csv") == read(cli_sweep / "episodes.csv")


def test_an_executor_is_handed_the_cells_in_batches(cli_sweep, tmp_path, monkeypatch):
    # 8 cells in batches of 3: three calls of map_cells, each with its batch's cells only;
    # the same bytes as one batch.
    import forage._executor as executor_mod

    batches = []
    original = executor_mod.map_cells

    def spy(ex, cells):
        batches.append(len(cells))
        return original(ex, cells)

    monkeypatch.setattr(executor_mod, "map_cells", spy)
    monkeypatch.setenv("FORAGE_EXECUTOR_BATCH", "3")
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        forage.sweep(**SMALL, out=str(tmp_path / "batches"), executor=ex, bootstrap=50)
    assert batches == [3, 3, 2]
    assert read(tmp_path / "batches" / "episodes.csv") == read(cli_sweep / "episodes.csv")
    assert read(tmp_path / "batches" / "borda.md") == read(cli_sweep / "borda.md")


def test_a_row_of_another_sweep_handed_back_for_a_cell_is_refused(cli_sweep, tmp_path,
                                                                   monkeypatch):
    # A caching executor that hands back, for one cell, the row of a sweep with another seed
    # (its key the same): the row is refused, nothing of it is written, and a resume runs the
    # cell again to the CLI's bytes.
    import forage._executor as executor_mod

    original = executor_mod.run_cell

    def stale(cell):
        result = original(cell)
        if cell["index"] == 1:
            result["episode"][6] = str(int(result["episode"][6]) + 1)
        return result

    monkeypatch.setattr(executor_mod, "run_cell", stale)
    out = tmp_path / "stale"
    with concurrent.futures.ThreadPoolExecutor(1) as ex, \
            pytest.raises(forage.ForageError, match="a seed other than the cell's paired seed"):
        forage.sweep(**SMALL, out=str(out), executor=ex, bootstrap=50)
    assert not (out / "episodes.csv").exists()
    monkeypatch.setattr(executor_mod, "run_cell", original)
    forage.sweep(out=str(out), resume=True, bootstrap=50)
    assert read(out / "episodes.csv") == read(cli_sweep / "episodes.csv")


def test_an_executor_cell_refuses_a_scenario_edited_since_the_sweep_began(tmp_path,
                                                                          monkeypatch):
    # The folder records its scenario; a cell run on an executor reads the file again and
    # refuses a text that is not the recorded one (it ran the edited file before).
    import forage._executor as executor_mod
    from conftest import ROOT

    scenario = tmp_path / "mine.toml"
    text = (ROOT / "scenarios" / "partition-small.toml").read_text()
    scenario.write_text(text)
    batches = []
    original = executor_mod.map_cells

    def spy(ex, cells):
        batches.append(len(cells))
        if len(batches) == 2:
            scenario.write_text(text + "\n# edited\n")
        return original(ex, cells)

    monkeypatch.setattr(executor_mod, "map_cells", spy)
    monkeypatch.setenv("FORAGE_EXECUTOR_BATCH", "4")
    out = tmp_path / "a"
    with concurrent.futures.ThreadPoolExecutor(2) as ex, \
            pytest.raises(forage.ForageError, match="not the scenario its sweep recorded"):
        forage.sweep(**SMALL, scenario=str(scenario), out=str(out), executor=ex, bootstrap=20)
    assert batches == [4, 4]
    assert not (out / "episodes.csv").exists()
    # The first batch's rows are kept for a resume.
    assert len(read(out / "episodes.partial.csv").splitlines()) == 1 + 4


def test_resume_is_interchangeable_with_the_cli(cli, cli_sweep, tmp_path):
    # A Python sweep interrupted (its executor fails half way) is finished by the CLI ...
    class Failing(concurrent.futures.ThreadPoolExecutor):
        n = 0

        def submit(self, fn, *args):
            Failing.n += 1
            if Failing.n > 3:
                raise RuntimeError("cluster lost")
            return super().submit(fn, *args)

    a = tmp_path / "a"
    with Failing(1) as ex, pytest.raises(RuntimeError, match="cluster lost"):
        forage.sweep(**SMALL, out=str(a), executor=ex, bootstrap=50)
    assert not (a / "episodes.csv").exists()
    run_cli(cli, "sweep", "--resume", str(a), "--quiet", "--bootstrap", "50")
    assert read(a / "episodes.csv") == read(cli_sweep / "episodes.csv")
    assert read(a / "borda.md") == read(cli_sweep / "borda.md")
    # The folder recorded its ranking: another one on resume is refused, naming the keyword.
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(out=str(a), resume=True, bootstrap=51)
    assert e.value.key == "bootstrap" and "50" in str(e.value)
    # ... and a CLI sweep's folder resumes from Python (finished: nothing more to run).
    sw = forage.sweep(out=str(cli_sweep), resume=True, bootstrap=50)
    assert sw.ran == 0 and len(sw.episodes) == 8
    # The grid keywords given on resume must agree with the saved grid.
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(out=str(cli_sweep), resume=True, seed=6)
    assert e.value.key == "seed"
    # forage-cli borda reads the Python folder.
    md = run_cli(cli, "borda", str(a / "episodes.csv"), "--bootstrap", "50").stdout
    assert "### Borda ranking: m-agu" in md


def test_borda_ranks_as_forage_lab(small_sweep):
    ep = pd.read_csv(small_sweep / "episodes.csv")
    table = pd.read_csv(small_sweep / "borda.csv")
    ep = ep[ep["strategy"] != "always"]
    for strategy in ("m-agu", "greedy"):
        mine = forage.borda(ep[(ep["strategy"] == strategy) & (ep["challenge"] == "step-down")],
                            per=None)
        lab = table[table["strategy"] == strategy].reset_index(drop=True)
        assert list(mine["topology"]) == list(lab["topology"])
        assert list(mine["points"]) == list(lab["points"])
        ranks = [c for c in mine.columns if c not in ("topology", "points", "links_held")]
        assert len(ranks) == lab["topology"].nunique(), "one rank column per candidate"
        for c in ranks:
            assert list(mine[c]) == list(lab[c])
        assert mine["links_held"].tolist() == pytest.approx(lab["links_held"].tolist())
    # Any measure and candidates.
    s = forage.borda(ep, measure="give_ups", candidates="strategy", by=["topology", "challenge"])
    assert set(s["strategy"]) <= {"m-agu", "greedy", "never"}


def test_grid_dimensions_and_baselines_through_an_executor(cli, tmp_path):
    grid = {"robot.speed": [0.03, 0.025]}
    run_cli(cli, "sweep", *cli_args(SMALL), "--grid", "robot.speed=0.03,0.025", "--baselines",
            "--out", str(tmp_path / "cli"), "--quiet", "--bootstrap", "20")
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        sw = forage.sweep(**SMALL, grid=grid, baselines=True, out=str(tmp_path / "py"),
                          executor=ex, bootstrap=20)
    assert read(tmp_path / "py" / "episodes.csv") == read(tmp_path / "cli" / "episodes.csv")
    assert read(tmp_path / "py" / "borda.md") == read(tmp_path / "cli" / "borda.md")
    assert "robot.speed" in sw.episodes.columns and len(sw.episodes) == 2 * (8 + 2 * 2)


def test_verify_checks_every_digest_and_names_an_edited_row(tmp_path):
    out = tmp_path / "v"
    sw = forage.sweep(**SMALL, out=str(out), bootstrap=50)
    v = sw.verify(sample="all")
    assert v["ok"] and v["problems"] == [] and v["differ"] == []
    n = len(sw.episodes)
    assert v["report"].strip() == f"{n} rows match their digests; {n} of {n} re-run rows identical"
    assert forage.verify(str(out), sample=2)["rerun"] == 2
    # One edited number: named by line, and the re-run differs in that column.
    p = out / "episodes.csv"
    lines = p.read_text().splitlines()
    header = lines[0].split(",")
    fields = lines[2].split(",")
    i = header.index("delivered")
    fields[i] = str(int(fields[i]) + 1)
    lines[2] = ",".join(fields)
    p.write_text("\n".join(lines) + "\n")
    v = forage.verify(str(out), sample="all")
    assert not v["ok"]
    assert v["problems"] == [{"line": 3, "key": v["problems"][0]["key"], "reason": "differs from its digest"}]
    assert [d["line"] for d in v["differ"]] == [3] and v["differ"][0]["columns"] == ["delivered"]
    with pytest.raises(forage.ForageError) as e:
        forage.verify(str(out), sample=-1)
    assert e.value.key == "sample"


def test_the_default_seed_and_grid_are_the_clis(cli, tmp_path):
    # forage-lab holds the defaults: a sweep given no seed is the CLI's given none (2026).
    grid = {k: v for k, v in SMALL.items() if k != "seed"}
    args = cli_args(SMALL)
    i = args.index("--seed")
    del args[i:i + 2]
    run_cli(cli, "sweep", *args, "--out", str(tmp_path / "cli"), "--quiet", "--bootstrap", "50")
    forage.sweep(**grid, out=str(tmp_path / "py"), bootstrap=50)
    for f in ("episodes.csv", "borda.csv", "borda.md", "grid.json"):
        assert read(tmp_path / "py" / f) == read(tmp_path / "cli" / f), f
    d = forage.sweep_defaults()
    assert d["kind"] == "partition" and d["grid"]["seed"] == 2026 and d["bootstrap"] == 1000
    assert d["grid"]["strategies"] == ["greedy", "m-agu", "m-2011"]
    a = forage.sweep_defaults("allocation-small")
    assert a["kind"] == "allocation" and a["grid"]["seed"] == 1 and a["grid"]["reps"] == 30
    # What a sweep does not take is forage-lab's refusal, named by the keyword.
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(scenario="allocation-small", robots=[4], out=str(tmp_path / "r"))
    assert e.value.key == "robots" and "allocation sweep" in str(e.value)
    assert not (tmp_path / "r").exists()
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(**grid, curves="c.csv", out=str(tmp_path / "c"))
    assert e.value.key == "curves"


def test_borda_of_a_sweep_with_baselines_ranks_its_strategies(tmp_path):
    # The baselines' cells have one structure each: nothing to rank there, as in borda.csv
    # (forage.borda refused the whole table before).
    sw = forage.sweep(**SMALL, baselines=True, out=str(tmp_path / "b"), bootstrap=20)
    mine = forage.borda(sw.episodes)
    assert set(mine["strategy"]) == set(sw.borda()["strategy"])
    assert not {"always", "never"} & set(mine["strategy"])


@pytest.mark.parametrize("topologies", [["ring", "regular:2"], ["small-world", "ring"]])
def test_borda_of_a_sweep_breaks_ties_as_its_borda_table(topologies):
    # Ties after cost go by the grid's order of structures in borda.csv; forage.borda of the
    # sweep's episodes used their order of appearance (by name), and could name another winner.
    sw = forage.sweep(**dict(SMALL, topologies=topologies, robots=[6]), bootstrap=1)
    assert forage.borda(sw.episodes).equals(sw.borda())


def test_borda_of_a_grid_sweeps_episodes_is_its_table_bit_for_bit(tmp_path):
    # forage-lab adds a candidate's links over its cells in their key's order (strategy, robots,
    # grid values as text, challenge); forage.borda added them by challenge first, and gama's
    # fractional links then differed in the last bits. Grid values whose text and numeric
    # orders differ (10 < 9 as text) and two challenges and team sizes make the order matter.
    sw = forage.sweep(strategies=["m-agu", "greedy"], topologies=["none", "ring", "gama"],
                      robots=[4, 6], challenges=["step-up", "reoccurring"], reps=3, steps=1500,
                      grid={"gama.high_degree": [10, 9]}, out=str(tmp_path / "g"), bootstrap=1)
    mine = forage.borda(sw.episodes)
    pd.testing.assert_frame_equal(mine, sw.borda(), check_exact=True)
