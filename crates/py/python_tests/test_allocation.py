"""The task-allocation world from Python (MODEL.md §3): `forage.run` on the allocation
scenarios returns the rooms, travels and periods, and refuses a strategy of the other model."""

import os

import pytest

import forage
from conftest import run_cli


def test_run_allocation_small_gives_rooms_travels_and_periods():
    ep = forage.run(scenario="allocation-small", strategy="move", steps=3000, seed=2,
                    timeseries_every=500)
    al = ep.allocation
    assert al["rooms"] == ["red", "gray", "blue"]
    assert al["rates"] == [20, 40, 80]
    assert sum(al["delivered_per_room"]) == ep["delivered"]
    assert al["travels"] > 0
    periods = ep.periods()
    assert list(periods["period"]) == [1, 2, 3]
    assert list(periods["end_step"]) == [1000, 2000, 3000]
    assert (periods["delivered_red"] + periods["delivered_gray"] + periods["delivered_blue"]).sum() \
        <= ep["delivered"]
    ts = ep.timeseries()
    assert {"robots_0", "robots_1", "robots_2", "in_hallways"} <= set(ts.columns)
    counted = ts["robots_0"] + ts["robots_1"] + ts["robots_2"] + ts["in_hallways"]
    assert (counted == 16).all()


def test_stay_keeps_the_start_and_partition_episodes_have_no_periods():
    ep = forage.run(scenario="allocation-large", steps=2000)
    periods = ep.periods()
    assert list(periods["robots_red"]) == [1, 1]
    assert list(periods["robots_gray"]) == [15, 15]
    assert list(periods["tam_robots_blue"]) == [16, 16]
    part = forage.run(scenario="partition-small", steps=200)
    assert part.allocation is None
    with pytest.raises(forage.ForageError):
        part.periods()


def test_a_strategy_of_the_other_model_is_refused():
    with pytest.raises(forage.ForageError) as e:
        forage.run(scenario="allocation-small", strategy="m-agu", steps=100)
    assert "stay, move" in str(e.value)


def test_an_allocation_sweep_compares_strategies_and_structures():
    s = forage.sweep(scenario="allocation-small", strategies=["d", "ss", "p-s"],
                     topologies=["full", "ring"], reps=2, steps=3000)
    assert isinstance(s, forage.AllocationSweep)
    # The built-in curves' (the calibrated world's, docs/data/allocation-curves.csv) optimum.
    assert s.optimum == [3, 5, 8]
    assert len(s.episodes) == 3 * 2 * 2
    t = s.table()
    assert list(t["n"]) == [2] * 6
    d = t[t["strategy"] == "d"]
    assert d["delivered"].nunique() == 1 and d["travels"].nunique() == 1
    assert (s.episodes["distance"] >= 0).all()
    # A set-off ends in a travel, a turn-back or a give-up, or is under way at the end.
    e = s.episodes
    assert (e["set_offs"] >= e["travels"] + e["door_give_ups"]).all()
    assert (t["set_offs"] >= t["travels"]).all() and "door_give_ups" in t
    assert "Optimum" in s.markdown and "Cooperation: phi 2.609" in s.markdown


ALLOC = dict(scenario="allocation-small", strategies=["d", "p"], topologies=["ring", "full"],
             reps=2, steps=2000)


def _interrupt(folder, keep):
    """A finished allocation folder put back to `keep` episodes done, the next one torn (each
    kept row's digest is on disk before it, as after a kill)."""
    (folder / "digests.csv").rename(folder / "digests.partial.csv")
    for done, partial in (("episodes.csv", "episodes.partial.csv"),
                          ("timings.csv", "timings.partial.csv")):
        lines = (folder / done).read_text().splitlines()
        text = "\n".join(lines[:keep + 1]) + "\n" + lines[keep + 1][:10]
        (folder / partial).write_text(text)
        (folder / done).unlink()
    for f in ("allocation.md", "allocation.csv"):
        (folder / f).unlink()


def test_an_allocation_sweep_resumes_its_folder_to_the_same_bytes(tmp_path, cli):
    a = tmp_path / "a"
    whole = forage.sweep(**ALLOC, out=str(a))
    assert whole.folder == str(a) and whole.ran == 8
    want = {f: (a / f).read_text() for f in ("episodes.csv", "allocation.md", "allocation.csv")}
    assert whole.markdown == want["allocation.md"]
    _interrupt(a, 3)
    again = forage.sweep(out=str(a), resume=True)
    assert again.ran == 5
    assert {f: (a / f).read_text() for f in want} == want
    assert again.episodes.equals(whole.episodes)
    # The CLI resumes a folder Python began, to the same bytes.
    _interrupt(a, 5)
    run_cli(cli, "sweep", "--resume", str(a), "--quiet")
    assert {f: (a / f).read_text() for f in want} == want
    # A keyword that disagrees with the folder is refused by name; nothing runs.
    _interrupt(a, 6)
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(out=str(a), resume=True, reps=3)
    assert e.value.key == "reps"
    assert not (a / "allocation.md").exists()
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(**ALLOC, out=str(a))
    assert "resume" in str(e.value)


def test_an_allocation_sweep_refuses_partition_keywords():
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(scenario="allocation-small", robots=[10])
    assert e.value.key == "robots"


def test_the_allocation_figure_is_built_from_a_small_sweep():
    import forage.plot

    s = forage.sweep(scenario="allocation-small", strategies=["d", "p"], topologies=["ring"],
                     reps=2, steps=2000)
    fig = forage.plot.allocation(s)
    assert len(fig.axes) == 2
    assert fig.axes[1].get_xticklabels()[0].get_text() == "d"
    # Both panels carry the standard error of the mean (docstring: "mean and standard error"):
    # read the error bars back and compare them with sd / sqrt(n) of the episodes.
    t = s.table().set_index("strategy")
    for ax, col in ((fig.axes[0], "delivered"), (fig.axes[1], "distance")):
        bars = [c for c in ax.containers if getattr(c, "errorbar", None) is not None]
        assert len(bars) == 1, f"{col}: one bar series with error bars"
        (segments,) = bars[0].errorbar.lines[2]
        halves = [abs(seg[1][1] - seg[0][1]) / 2 for seg in segments.get_segments()]
        want = [float(t.loc[k, f"{col}_sd"]) / (float(t.loc[k, "n"]) ** 0.5) for k in ["d", "p"]]
        assert halves == pytest.approx(want), (col, halves, want)
    assert float(t.loc["p", "distance_sd"]) > 0, "the test needs a spread to see"


def test_the_reference_curves_come_with_their_concave_envelopes():
    c = forage.curves()
    assert list(c.columns) == ["kind", "curve", "robots", "f_mean", "f_se", "s_mean", "s_se", "n",
                               "f_envelope"]
    assert len(c) == 5 * 32 and c.attrs["first_period"] == 2
    assert (c["f_envelope"] >= c["f_mean"] - 1e-12).all()
    at40 = c[c["curve"] == "40"].set_index("robots")
    # The measured 40 % curve rises at 28 robots (its concavity exception at 27): 27 lies
    # below the chord; the first point is on the envelope.
    assert at40.loc[27, "f_envelope"] > at40.loc[27, "f_mean"] + 0.1
    assert at40.loc[1, "f_envelope"] == at40.loc[1, "f_mean"]
    s = at40["f_envelope"].diff().dropna()
    assert (s.diff().dropna() <= 1e-9).all(), "concave"


def test_a_bad_curves_file_is_refused_naming_it(tmp_path):
    bad = tmp_path / "c.csv"
    bad.write_text("kind,curve\nrate,20\n")
    with pytest.raises(forage.ForageError) as e:
        forage.curves(bad)
    assert "c.csv" in str(e.value)
    with pytest.raises(forage.ForageError):
        forage.curves(tmp_path / "missing.csv")


def test_the_curves_and_rooms_figures_and_an_episode_run_again(tmp_path):
    import forage.plot

    s = forage.sweep(scenario="allocation-small", strategies=["d", "p"], topologies=["ring"],
                     reps=2, steps=3000, out=tmp_path / "sw")
    assert s.envelope_optimum == [3, 5, 8]
    t = s.table()
    assert {"at_optimum", "distance_median"} <= set(t.columns)
    assert ((t["at_optimum"] >= 0) & (t["at_optimum"] <= 1)).all()
    ep = s.episode("p", "ring", 1)
    row = s.episodes[(s.episodes["strategy"] == "p") & (s.episodes["rep"] == 1)].iloc[0]
    assert ep["delivered"] == row["delivered"] and ep.allocation["travels"] == row["travels"]
    with pytest.raises(forage.ForageError) as e:
        s.episode("ss", "ring")
    assert "p / ring" in e.value.allowed
    fig = forage.plot.rooms([s.episode("d", "ring"), ep], optimum=s.optimum)
    panels = [a for a in fig.axes if a.get_visible()]
    assert len(panels) == 2 and len(panels[1].lines) == 3 + 3
    # Each room is drawn in the colour it is named after, its optimum line too.
    from matplotlib.colors import to_rgb

    for panel in panels:
        rooms_lines = [ln for ln in panel.lines if ln.get_linestyle() != "--"]
        assert [to_rgb(ln.get_color()) for ln in rooms_lines] == [
            to_rgb("red"), to_rgb("gray"), to_rgb("blue")]
        dashed = [ln for ln in panel.lines if ln.get_linestyle() == "--"]
        assert [to_rgb(ln.get_color()) for ln in dashed] == [
            to_rgb("red"), to_rgb("gray"), to_rgb("blue")]
    fig = forage.plot.curves(rates=[20, 80])
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 4


def test_the_report_of_an_allocation_sweep_leaves_the_folder_as_it_was(tmp_path):
    import hashlib
    import os

    import forage.report

    out = tmp_path / "sw"
    forage.sweep(scenario="allocation-small", strategies=["d", "ss"], topologies=["ring"],
                 reps=1, steps=2000, out=out)
    files = [f for f in os.listdir(out) if os.path.isfile(out / f)]
    digest = {f: hashlib.sha256((out / f).read_bytes()).hexdigest() for f in files}
    paths = forage.report.write(str(out))
    assert sorted(os.path.basename(p) for p in paths) == ["allocation.png", "curves.png",
                                                          "index.html", "rooms.png"]
    page = (out / "report" / "index.html").read_text()
    assert "allocation.md" in page and "Optimum" in page
    assert digest == {f: hashlib.sha256((out / f).read_bytes()).hexdigest() for f in files}


def test_the_report_of_an_unfinished_allocation_sweep_is_refused_and_runs_nothing(cli, tmp_path):
    import hashlib
    import subprocess

    import forage.report

    out = tmp_path / "sw"
    # A sweep that stops after its second row (FORAGE_FAULT: by rows, not by time).
    r = subprocess.run([cli, "sweep", "--scenario", "allocation-small", "--strategies", "d,p",
                        "--topologies", "ring", "--reps", "2", "--steps", "1000", "--out",
                        str(out), "--quiet"], env={**os.environ, "FORAGE_FAULT": "after-row:2"},
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 86, r.stderr
    assert not (out / "episodes.csv").exists(), "stopped before the last episode"

    def files():
        return {f: hashlib.sha256((out / f).read_bytes()).hexdigest() for f in os.listdir(out)
                if os.path.isfile(out / f)}

    before = files()
    with pytest.raises(forage.ForageError) as e:
        forage.report.write(str(out))
    assert e.value.key == "sweep_dir"
    assert "unfinished" in str(e.value) and "resume=True" in str(e.value)
    assert files() == before
    assert not (out / "report").exists()


def test_an_executor_is_refused_for_an_allocation_sweep_before_its_folder_is_made(tmp_path):
    import concurrent.futures

    out = tmp_path / "sw"
    small = dict(scenario="allocation-small", strategies=["d"], topologies=["ring"], reps=1,
                 steps=1000, out=out)
    with concurrent.futures.ThreadPoolExecutor(1) as ex:
        with pytest.raises(forage.ForageError) as e:
            forage.sweep(**small, executor=ex)
        assert e.value.key == "executor" and e.value.allowed == ["None"]
        assert not out.exists()
        # The same call without the executor makes the folder.
        s = forage.sweep(**small)
        assert s.ran == 1
        # A resume of the allocation folder is refused the executor as well, and runs nothing.
        before = sorted(os.listdir(out))
        with pytest.raises(forage.ForageError) as e:
            forage.sweep(out=out, resume=True, executor=ex)
        assert e.value.key == "executor"
        assert sorted(os.listdir(out)) == before
