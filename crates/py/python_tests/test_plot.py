"""Every `forage.plot` figure from a small sweep folder (and from Episodes): a non-empty PNG
with its axis labels; `python -m forage.report` writes them all with an index.html."""

import io
import subprocess
import sys

import pytest

import forage
from forage import plot

PLOT_GRID = dict(strategies=["m-agu", "greedy"], topologies=["none", "gama"], robots=[4, 6],
                 challenges=["step-down"], reps=2, seed=3, steps=600, baselines=True)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("plots") / "sweep"
    forage.sweep(**PLOT_GRID, out=str(out), bootstrap=20)
    return out


def png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=60)
    data = buf.getvalue()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000
    import matplotlib.image

    img = matplotlib.image.imread(io.BytesIO(data), format="png")
    assert img.shape[0] > 50 and img.shape[1] > 50
    assert img.std() > 0.01, "a blank picture"
    return data


def labels(fig):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]


def test_partitioning_share_over_time(folder):
    fig = plot.partitioning(folder, reps=2, every=50)
    png(fig)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("step", "share partitioning")
    assert {t.get_text() for t in ax.get_legend().get_texts()} >= {"m-agu", "greedy"}
    # The long delay of step-down (steps 0-300) is shaded.
    assert any(t.get_text().startswith("cache delay") for t in ax.get_legend().get_texts())


def test_partitioning_from_episodes():
    eps = [forage.run(strategy=s, robots=4, steps=600, seed=k, challenge="step-up",
                      timeseries_every=50) for s in ("m-agu", "never") for k in (1, 2)]
    fig = plot.partitioning(eps)
    png(fig)
    assert labels(fig)[0] == ("step", "share partitioning")


def test_robot_trace(folder):
    fig = plot.robot_trace(folder, robot=1)
    png(fig)
    assert [y for _, y in labels(fig)] == ["PnP", "gamma", "degree"]
    assert labels(fig)[2][0] == "learning event of robot 1"
    ep = forage.run(robots=4, steps=600, topology="gama", challenge="step-up", robot_trace=[0])
    png(plot.robot_trace(ep, robot=0))


def test_borda_tables(folder):
    fig = plot.borda(folder)
    png(fig)
    assert {ax.get_title() for ax in fig.axes} == {"m-agu", "greedy", "all strategies"}
    assert all(l == ("rank (cells)", "structure") for l in labels(fig))


def test_delivered_with_intervals(folder):
    fig = plot.delivered(folder)
    png(fig)
    assert labels(fig)[0] == ("team size (robots)", "delivered (mean, 95% CI)")
    assert len(fig.axes) == 2


def test_decision_curves(folder):
    fig = plot.decision(folder)
    png(fig)
    assert labels(fig) == [("t_Phi / (t_phi1 + t_phi2)", "P? (probability of partitioning)"),
                           ("t_M, time at the cache (steps)", "P_g per look"),
                           ("t_M, time at the cache (steps)", "G, given up by t_M")]
    png(plot.decision())


def test_report_writes_every_figure_and_an_index(folder, tmp_path):
    out = tmp_path / "report"
    r = subprocess.run([sys.executable, "-m", "forage.report", str(folder), "--out", str(out),
                        "--dpi", "50", "--reps", "1"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    names = {"partitioning", "robot_trace", "borda", "delivered", "decision"}
    for n in names:
        data = (out / f"{n}.png").read_bytes()
        assert data[:4] == b"\x89PNG" and len(data) > 2000
    index = (out / "index.html").read_text()
    assert all(f'src="{n}.png"' in index for n in names)
    assert "Borda ranking (borda.md)" in index and "not built yet" not in index
    bad = subprocess.run([sys.executable, "-m", "forage.report", str(tmp_path / "none")],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "sweep_dir:" in bad.stderr, bad.stderr
    # Refused before the report folder is made.
    assert not (tmp_path / "none").exists()


def test_report_of_a_sweep_without_gama_or_a_ranking_skips_those_figures(tmp_path):
    # One structure and no Gama (forage-cli reproduce's Table 5): no robot to trace for Fig. 33
    # and nothing to rank; every other figure is drawn and the report succeeds.
    sweep = tmp_path / "sweep"
    forage.sweep(strategies=["m-agu"], topologies=["none"], robots=[4], challenges=["step-down"],
                 reps=2, seed=3, steps=300, out=str(sweep))
    out = tmp_path / "report"
    r = subprocess.run([sys.executable, "-m", "forage.report", str(sweep), "--out", str(out),
                        "--dpi", "50", "--reps", "1"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "robot_trace: skipped (the sweep has no gama cell)" in r.stderr
    assert "borda: skipped (the sweep has one structure)" in r.stderr
    drawn = {p.stem for p in out.glob("*.png")}
    assert drawn == {"partitioning", "delivered", "decision"}, drawn
    index = (out / "index.html").read_text()
    assert 'src="robot_trace.png"' not in index and 'src="delivered.png"' in index


def test_the_report_of_a_folder_without_its_ranking_is_refused_before_drawing(folder, tmp_path):
    import shutil

    import forage.report

    cut = tmp_path / "sweep"
    shutil.copytree(folder, cut)
    (cut / "borda.csv").unlink()
    with pytest.raises(forage.ForageError) as e:
        forage.report.write(str(cut))
    assert e.value.key == "sweep_dir" and "borda.csv" in str(e.value)
    assert not (cut / "report").exists(), "nothing drawn"


#: Two challenges whose sorted order puts the grid's second in the middle, with a time series.
SERIES_GRID = dict(strategies=["m-agu", "greedy"], topologies=["none", "gama"], robots=[4],
                   challenges=["step-down", "step-up"], reps=1, seed=3, steps=300,
                   timeseries_every=100)


@pytest.fixture(scope="module")
def series_sweep(tmp_path_factory):
    return forage.sweep(**SERIES_GRID, out=str(tmp_path_factory.mktemp("series") / "sweep"),
                        bootstrap=20)


def test_partitioning_of_a_sweep_defaults_to_the_grids_first_challenge(series_sweep):
    for source in (series_sweep, series_sweep.folder):
        ax = plot.partitioning(source, reps=1).axes[0]
        assert ax.get_title() == "step-down, 4 robots, gama", source


@pytest.mark.parametrize("choice, allowed", [
    (dict(topology="full"), ["none", "gama"]),
    (dict(robots=99), ["4"]),
    (dict(challenge="reoccurring"), ["step-down", "step-up"]),
])
def test_partitioning_refuses_a_choice_the_sweep_does_not_hold(series_sweep, choice, allowed):
    (key, _), = choice.items()
    # From the Sweep's time series and from its folder: the keyword and what the sweep holds.
    for source in (series_sweep, series_sweep.folder):
        with pytest.raises(forage.ForageError) as e:
            plot.partitioning(source, reps=1, **choice)
        assert (e.value.key, e.value.allowed) == (key, allowed), (source, str(e.value))


def test_a_sweep_whose_temporary_folder_is_gone_says_what_to_pass():
    sw = forage.sweep(strategies=["m-agu"], topologies=["none", "gama"], robots=[4],
                      challenges=["step-down"], reps=1, seed=3, steps=300, bootstrap=20)
    assert sw.folder is None
    with pytest.raises(forage.ForageError) as e:
        plot.partitioning(sw)
    assert "temporary folder" in str(e.value)
    assert "timeseries_every=" in str(e.value) and "out=" in str(e.value)
    with pytest.raises(forage.ForageError) as e:
        plot.robot_trace(sw)
    assert "temporary folder" in str(e.value) and "out=" in str(e.value)
    # The decision curves read the grid the Sweep carries.
    png(plot.decision(sw))


def test_borda_of_a_folder_and_of_its_sweep_have_a_rank_per_structure(tmp_path):
    folder = tmp_path / "sweep"
    sw = forage.sweep(strategies=["m-agu"], topologies=["none", "ring", "full"], robots=[4],
                      challenges=["step-down"], reps=2, seed=3, steps=300, bootstrap=20,
                      out=str(folder))
    for source in (folder, sw):
        fig = plot.borda(source)
        assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["1", "2", "3"], source


def test_the_report_shows_a_python_sweeps_call_as_it_was_made(tmp_path):
    import html

    import forage.report

    from conftest import ROOT

    folder = tmp_path / "sweep"
    forage.sweep(scenario=str(ROOT / "scenarios" / "partition-small.toml"), strategies=["m-agu"],
                 topologies=["none"], robots=[4], challenges=["step-down"], reps=1, seed=3,
                 steps=300, out=str(folder))
    forage.report.write(str(folder), reps=1, dpi=30)
    command = (folder / "command.txt").read_text().strip()
    assert command.startswith("forage.sweep(scenario=")
    page = (folder / "report" / "index.html").read_text()
    assert f"<code>{html.escape(command)}</code>" in page, page[:600]


def test_a_grid_sweeps_figures_draw_one_setting_named_in_the_title(tmp_path):
    # The replicates of two settings of a grid key are not one sample: delivered and
    # partitioning draw one setting (each key's first unless `grid` names one) and say which;
    # they pooled both before.
    sw = forage.sweep(strategies=["m-agu"], topologies=["none", "gama"], robots=[4, 6],
                      challenges=["step-up"], reps=3, steps=1200, grid={"gama.beta": [0.15, 0.3]},
                      timeseries_every=200, out=str(tmp_path / "g"), bootstrap=1)
    df = sw.episodes
    for beta, words in [(None, "gama.beta 0.15"), (0.3, "gama.beta 0.3")]:
        fig = plot.delivered(sw, grid=None if beta is None else {"gama.beta": beta})
        ax = fig.axes[0]
        assert ax.get_title() == f"m-agu, step-up, {words}"
        want = df[(df["gama.beta"] == (beta or 0.15)) & (df["topology"] == "gama")]
        means = want.groupby("robots")["delivered"].mean().to_numpy()
        drawn = [c for c in ax.containers if c.get_label() == "gama"][0].lines[0].get_ydata()
        assert list(drawn) == pytest.approx(list(means), abs=1e-12)
        for source in (sw, sw.folder):
            fig = plot.partitioning(source, robots=4, grid=None if beta is None else
                                    {"gama.beta": beta})
            assert fig.axes[0].get_title() == f"step-up, 4 robots, gama, {words}"
    ts = sw.timeseries
    at = ts[(ts["gama.beta"] == 0.3) & (ts["topology"] == "gama") & (ts["robots"] == 4)]
    want = at.groupby("step")["partitioning"].mean().to_numpy()
    drawn = plot.partitioning(sw, robots=4, grid={"gama.beta": "0.3"}).axes[0].lines[0]
    assert list(drawn.get_ydata()) == pytest.approx(list(want), abs=1e-12)
    for bad, allowed in [({"gama.beta": 0.5}, ["0.15", "0.3"]), ({"gama.lambda": 1}, ["gama.beta"]),
                         ("beta", ["None", "a dict"])]:
        for fn in (plot.delivered, plot.partitioning):
            with pytest.raises(forage.ForageError) as e:
                fn(sw, grid=bad)
            assert e.value.key == "grid" and e.value.allowed == allowed, (fn, bad)
