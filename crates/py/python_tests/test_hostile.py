"""Hostile input through the Python API, the twin of the CLI's `tests/hostile_input.rs`: every
refusal is a `forage.ForageError` whose `.key` is the keyword of the function called, on one
line (control characters escaped), raised before any work and before any file or folder is
made: the temp folder (every entry's kind, mode and bytes) is unchanged. A seeded fuzz calls
the public functions with junk and accepts only a result or a ForageError."""

import math
import os
import random
import stat
import unicodedata
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import forage
from forage import _native
from forage import decision as d
from forage import report

EST = dict(t_PS=200.0, t_DC=200.0, t_PC=300.0, t_DN=300.0, t_S=800.0, t_H=1200.0)
#: One tiny cell: a sweep of 1 episode of 10 steps.
TINY = dict(strategies=["m-agu"], topologies=["none"], robots=[4], challenges=["step-down"],
            reps=1, seed=1, steps=10)
TOO_MANY_JOBS = 4 * (os.cpu_count() or 1) + 1
CONTROL = "\x1b[31m\n"


def snapshot(*dirs):
    """Every entry under `dirs`: its kind, mode and bytes (links as their target)."""
    out = {}
    for top in dirs:
        for root, subdirs, files in os.walk(top):
            for name in subdirs + files:
                p = os.path.join(root, name)
                st = os.lstat(p)
                if stat.S_ISLNK(st.st_mode):
                    what = ("link", os.readlink(p))
                elif stat.S_ISDIR(st.st_mode):
                    what = ("dir", None)
                else:
                    with open(p, "rb") as fh:
                        what = ("file", fh.read())
                out[p] = (what, stat.S_IMODE(st.st_mode))
    return out


def one_line(msg):
    return "\n" not in msg and "\r" not in msg and not any(
        unicodedata.category(c) in ("Cc", "Cs", "Zl", "Zp") for c in msg)


def refused(call, key, *dirs, starts=True):
    """`call()` raises a ForageError about `key`, on one line, and changes nothing in `dirs`."""
    before = snapshot(*dirs)
    with pytest.raises(forage.ForageError) as e:
        call()
    msg = str(e.value)
    assert e.value.key == key, f"key {e.value.key!r}, not {key!r}: {msg}"
    assert one_line(msg), repr(msg)
    if starts:
        assert msg.startswith(f"{key}:"), msg
    assert snapshot(*dirs) == before, f"a refused call changed the folder: {msg}"
    return e.value


@pytest.fixture
def room(tmp_path, monkeypatch):
    """A folder with a file and a subfolder in it, the working directory of the test."""
    (tmp_path / "keep.txt").write_text("keep\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "data.bin").write_bytes(b"\x00\x01")
    os.chmod(tmp_path / "sub" / "data.bin", 0o640)
    monkeypatch.chdir(tmp_path)
    return tmp_path


# -- 1. The key is the keyword of the function called. ----------------------------------------

def test_scenario_names_its_keyword_name(room):
    e = refused(lambda: forage.scenario("nosuch"), "name", room)
    assert "partition-sweep" in e.allowed
    refused(lambda: forage.scenario(3), "name", room)
    refused(lambda: forage.scenario(name=str(room / "missing.toml")), "name", room)
    bad = room / "bad.toml"
    bad.write_text('name = "s"\nsteps = 10\nrobots = 2\n[robot]\nspeed = -1\n')
    e = refused(lambda: forage.scenario(str(bad)), "name", room)
    assert e.origin == "scenario"
    # set keeps its own keyword; forage.run's keyword is still `scenario`.
    refused(lambda: forage.scenario(set=["delays.long=-5"]), "set", room)
    refused(lambda: forage.run(scenario="nosuch", robots=4, steps=10), "scenario", room)


def test_decision_overrides_name_the_keyword_given(room):
    refused(lambda: d.give_up("m-agu", 0.0, **EST, k=0.5), "k", room)
    refused(lambda: d.partition("m-agu", **EST, o=float("nan")), "o", room)
    refused(lambda: d.give_up("m-agu", 0.0, **EST, side=3), "side", room)
    refused(lambda: d.give_up(None, 0.0, **EST), "strategy", room)


def test_run_many_names_the_config_and_its_keyword(room):
    e = refused(lambda: forage.run_many([dict(robots=4, steps=10), dict(robts=4)]), "robts",
                room, starts=False)
    assert str(e).startswith("configs[1]: robts: not a keyword of forage.run"), str(e)
    e = refused(lambda: forage.run_many([dict(robots=4, steps=10, strategy="x")]), "strategy",
                room, starts=False)
    assert e.origin == "option" and str(e).startswith("configs[0]: strategy:")


# -- 2. forage.decision checks its inputs. ---------------------------------------------------

DECISION_BAD = [
    (lambda: d.learn("abc", 2), "old"),
    (lambda: d.learn(1, 2, alpha=5), "alpha"),
    (lambda: d.learn(1, 2, alpha=0), "alpha"),
    (lambda: d.learn(1, [2, float("nan")]), "measured"),
    (lambda: d.learn([[1], [1, 2]], 2), "old"),
    (lambda: d.learn(None, 2), "old"),
    (lambda: d.learn(True, 2), "old"),
    (lambda: d.learn(np.ones(3), np.ones(4)), "measured"),
    (lambda: d.partition_probability(1000, math.inf), "t_big_phi"),
    (lambda: d.partition_probability(1000, 2000, s=0.0), "s"),
    (lambda: d.partition_probability(-1, 2000), "t_phi_sum"),
    (lambda: d.give_up_probability(10, 300, 1000, -1), "m"),
    (lambda: d.give_up_probability(10, 300, 1000, 1, k=2**2000), "k"),
    (lambda: d.give_up_probability("10", 300, 1000, 1), "t_m"),
    (lambda: d.adaptive_m(1000, 2000, 300, o=[-5, 1]), "o"),
    (lambda: d.adaptive_give_up_probability(0, {"a": 1}, 2000), "t_hat"),
    (lambda: d.rescale(0.5, 2.0), "p_0"),
    (lambda: d.rescale(1j, 0.5), "p_t"),
    (lambda: d.params(alpha=[0.5, 0.6]), "alpha"),
    (lambda: d.params(greedy_eps=1.5), "greedy_eps"),
    (lambda: d.params(zeta=1), "zeta"),
    (lambda: d.give_up("m-agu", -5.0, **EST), "t_m"),
    (lambda: d.give_up("m-agu", 0.0, **dict(EST, t_S=float("inf"))), "t_S"),
    (lambda: d.partition("oracle", **EST, true_cache_delay="long"), "true_cache_delay"),
]


@pytest.mark.parametrize("call,key", DECISION_BAD, ids=[f"{i}-{k}" for i, (_, k) in
                                                         enumerate(DECISION_BAD)])
def test_decision_refuses_junk_naming_the_keyword(room, call, key):
    refused(call, key, room)


def test_decision_still_computes():
    assert d.learn(1, 2, alpha=1) == 2.0
    assert d.learn(np.array([100.0]), 200.0).tolist() == [160.0]
    assert d.rescale([0.0, 1.0], 0.5).tolist() == [0.0, 1.0]
    assert d.learn(2**70, 0.0, alpha=1) == 0.0


# -- 3. forage.borda refuses what it cannot rank honestly. ------------------------------------

def frame():
    return pd.DataFrame({
        "challenge": ["c"] * 4, "robots": [4] * 4, "strategy": ["s"] * 4,
        "topology": ["a", "b", "a", "b"], "rep": [0, 0, 1, 1],
        "delivered": [3.0, 5.0, 4.0, 6.0], "mean_degree": [0.0, 1.0, 0.0, 1.0]})


def test_borda_refuses_bad_points_and_frames(room):
    # Per strategy, then pooled ("all"), as Sweep.borda(); per=None: pooled only.
    t = forage.borda(frame())
    assert list(t["strategy"]) == ["s", "s", "all", "all"] and list(t["topology"]) == [
        "b", "a", "b", "a"]
    assert list(forage.borda(frame(), per=None)["topology"]) == ["b", "a"]
    refused(lambda: forage.borda(frame(), points=[math.inf]), "points", room)
    refused(lambda: forage.borda(frame(), points=[4, float("nan")]), "points", room)
    refused(lambda: forage.borda(frame(), points=[]), "points", room)
    refused(lambda: forage.borda(frame(), points="4,3"), "points", room)
    nan = frame()
    nan.loc[2, "delivered"] = float("nan")
    e = refused(lambda: forage.borda(nan), "episodes", room)
    assert "'delivered'" in str(e) and "nan" in str(e)
    inf = frame()
    inf.loc[1, "delivered"] = -math.inf
    refused(lambda: forage.borda(inf), "episodes", room)
    refused(lambda: forage.borda(frame().iloc[0:0]), "episodes", room)
    dup = pd.concat([frame(), frame().iloc[[3]]], ignore_index=True)
    e = refused(lambda: forage.borda(dup), "episodes", room)
    assert "rows 3 and 4" in str(e), str(e)
    refused(lambda: forage.borda(frame(), measure="strategy"), "measure", room)
    refused(lambda: forage.borda(frame(), by=3), "by", room)
    refused(lambda: forage.borda(frame(), by=["topology"]), "by", room)
    refused(lambda: forage.borda(frame(), cost="nosuch"), "cost", room)


# -- 4. Every argument is checked before a file or folder is made. ----------------------------

def test_sweep_refuses_before_making_its_folder(room):
    out = room / "sw"
    refused(lambda: forage.sweep(**TINY, jobs=TOO_MANY_JOBS, out=str(out)), "jobs", room)
    refused(lambda: forage.sweep(**TINY, jobs=-1, out=str(out)), "jobs", room)
    refused(lambda: forage.sweep(**TINY, points=[math.nan], out=str(out)), "points", room)
    refused(lambda: forage.sweep(**TINY, bootstrap=0, out=str(out)), "bootstrap", room)
    refused(lambda: forage.sweep(**dict(TINY, reps=10**6), out=str(out)), "reps", room)
    refused(lambda: forage.sweep(**TINY, resume="no", out=str(out)), "resume", room)
    refused(lambda: forage.sweep(**TINY, baselines="yes", out=str(out)), "baselines", room)
    refused(lambda: forage.sweep(**TINY, curves="c.csv", out=str(out)), "curves", room)
    refused(lambda: forage.sweep(**TINY, out=""), "out", room)
    refused(lambda: forage.sweep(**TINY, out="a\0b"), "out", room)
    refused(lambda: forage.sweep(**dict(TINY, strategies=["\udcff"]), out=str(out)),
            "strategies", room)
    refused(lambda: forage.sweep(**TINY, grid={"robot.speed": ["\udcff"]}, out=str(out)),
            "grid", room)
    refused(lambda: forage.sweep(**TINY, scenario=3, out=str(out)), "scenario", room)
    refused(lambda: forage.sweep(**TINY, out=str(room / "keep.txt")), "out", room)
    assert not out.exists()


def test_resume_refuses_before_touching_the_folder(room, small_sweep):
    refused(lambda: forage.sweep(out=str(small_sweep), resume=True, jobs=TOO_MANY_JOBS),
            "jobs", room, small_sweep)
    refused(lambda: forage.sweep(out=str(small_sweep), resume=True, reps=3), "reps", room,
            small_sweep)
    refused(lambda: forage.sweep(out=str(room / "nothing"), resume=True), "out", room)


def test_run_many_and_run_refuse_before_any_file(room):
    refused(lambda: forage.run_many([dict(robots=4, steps=10)], jobs=TOO_MANY_JOBS), "jobs",
            room)
    refused(lambda: forage.run_many([dict(robots=4, steps=10)], progress="yes"), "progress",
            room)
    mcap = room / "ep.mcap"
    refused(lambda: forage.run(robots=0, steps=10, mcap=str(mcap)), "robots", room)
    refused(lambda: forage.run(robots=100000, steps=1, mcap=str(mcap)), "scenario", room)
    refused(lambda: forage.run(robots=4, steps=10, mcap=""), "mcap", room)
    assert not mcap.exists()


def test_allocation_sweep_refuses_before_making_its_folder(room):
    out = room / "al"
    base = dict(scenario="allocation-small", strategies=["d"], topologies=["ring"], reps=1,
                steps=1000, out=str(out))
    refused(lambda: forage.sweep(**dict(base, jobs=TOO_MANY_JOBS)), "jobs", room)
    refused(lambda: forage.sweep(**dict(base, strategies=["nosuch"])), "strategies", room)
    refused(lambda: forage.sweep(**dict(base, topologies=["star"])), "topologies", room)
    refused(lambda: forage.sweep(**dict(base, reps=0)), "reps", room)
    refused(lambda: forage.sweep(**dict(base, curves=str(room / "no.csv"))), "curves", room)
    refused(lambda: forage.sweep(**dict(base, robots=[4])), "robots", room)
    refused(lambda: forage.sweep(**dict(base, resume="1")), "resume", room)
    assert not out.exists()


def test_report_refuses_before_making_its_folder(room, small_sweep):
    refused(lambda: report.write(str(room / "nothing")), "sweep_dir", room)
    refused(lambda: report.write(str(room)), "sweep_dir", room)
    refused(lambda: report.write(str(small_sweep), out=str(room / "r"), dpi=0), "dpi", room,
            small_sweep)
    refused(lambda: report.write(str(small_sweep), out=str(room / "r"), reps="3"), "reps",
            room, small_sweep)
    refused(lambda: report.write(None), "sweep_dir", room)


# -- 5. One line: a refused value cannot break or colour the line. ----------------------------

def test_messages_escape_control_characters(room):
    for call, key in [
        (lambda: forage.run(strategy=CONTROL, robots=4, steps=10), "strategy"),
        (lambda: forage.run(set={CONTROL: 1}, robots=4, steps=10), "set"),
        (lambda: forage.run(set=[f"robot.speed={CONTROL}"], robots=4, steps=10), "set"),
        (lambda: forage.scenario(CONTROL), "name"),
        (lambda: forage.sweep(**dict(TINY, topologies=[CONTROL]), out=str(room / "x")),
         "topologies"),
        (lambda: forage.sweep(**TINY, out=str(room / CONTROL), resume=True), "out"),
        (lambda: forage.curves(str(room / CONTROL)), "path"),
        (lambda: d.give_up(CONTROL, 0.0, **EST), "strategy"),
        (lambda: forage.run(strategy="\udcff", robots=4, steps=10), "strategy"),
    ]:
        e = refused(call, key, room)
        msg = str(e)
        assert "\x1b" not in msg and any(x in msg for x in ("\\x1b", "\\u{1b}", "\\udcff")), msg


# -- The fuzz: junk everywhere, and only results or ForageErrors come back. -------------------

JUNK = [None, "", "abc", CONTROL, "\udcff", "m-agu\x00", float("nan"), float("inf"),
        -float("inf"), -1, 0, -(2**70), 2**70, 10**400, 1.5, True, b"bytes", [], [[1, [2]]],
        [None], [float("nan")], {}, {"a": object()}, object(), (1, "a"), np.nan,
        np.array([1.0, np.inf]), np.int64(-3), "regular:-1", 1j]


CELL_KEY = dict(challenge="step-down", robots=4, grid=[], strategy="m-agu", topology="none",
                rep=0)
CELL_OPTIONS = dict(scenario="partition-sweep", set=[], strategy="m-agu", challenge="step-down",
                    robots=4, seed=1, steps=10, topology="none", timeseries_every=None)


def run_cell(index=0, key=None, **options):
    """`forage._run_cell` (what an executor runs) on a cell with these parts spoiled."""
    return forage._run_cell(dict(index=index, key=CELL_KEY if key is None else key,
                                 options=dict(CELL_OPTIONS, **options)))


def test_run_cell_refuses_junk_cells(room):
    assert run_cell()["index"] == 0
    refused(lambda: forage._run_cell(None), "cell", room)
    refused(lambda: forage._run_cell(dict(index=0, key=CELL_KEY)), "cell", room)
    refused(lambda: run_cell(index="x"), "cell", room)
    refused(lambda: run_cell(key=dict(CELL_KEY, rep=-1)), "cell", room)
    refused(lambda: run_cell(robots="x"), "robots", room)
    refused(lambda: run_cell(bogus=1), "bogus", room)


def fuzz_calls(room):
    """(name, function, fixed keywords, keywords to spoil) of the public API."""
    ep = dict(robots=4, steps=10, timeseries_every=None)
    small = frame()
    return [
        ("run", forage.run, ep, ["scenario", "strategy", "challenge", "robots", "seed",
                                 "topology", "set", "timeseries_every", "robot_trace", "mcap",
                                 "record_every"]),
        ("run_many", lambda configs=[ep], **kw: forage.run_many(configs, **kw), {},
         ["configs", "jobs", "progress"]),
        ("sweep", forage.sweep, dict(TINY, out=None),
         ["strategies", "topologies", "robots", "challenges", "reps", "seed", "grid",
          "baselines", "scenario", "set", "jobs", "timeseries_every", "bootstrap", "points",
          "executor", "resume", "curves"]),
        ("scenario", forage.scenario, {}, ["name", "set"]),
        ("_run_cell", run_cell, {}, ["index", "key", "scenario", "strategy", "robots", "seed",
                                     "steps", "topology", "set", "timeseries_every"]),
        ("curves", forage.curves, {}, ["path"]),
        ("borda", lambda episodes=small, **kw: forage.borda(episodes, **kw), {},
         ["episodes", "measure", "candidates", "by", "cost", "points", "order"]),
        ("learn", d.learn, dict(old=1.0, measured=2.0), ["old", "measured", "alpha"]),
        ("partition_probability", d.partition_probability,
         dict(t_phi_sum=1000.0, t_big_phi=2000.0), ["t_phi_sum", "t_big_phi", "s"]),
        ("give_up_probability", d.give_up_probability,
         dict(t_m=10.0, t_hat=300.0, t_phi_sum=1000.0, m=1.0),
         ["t_m", "t_hat", "t_phi_sum", "m", "k", "o"]),
        ("adaptive_m", d.adaptive_m, dict(t_phi_sum=1000.0, t_big_phi=2000.0, t_hat=300.0),
         ["t_phi_sum", "t_big_phi", "t_hat", "o"]),
        ("adaptive_give_up_probability", d.adaptive_give_up_probability,
         dict(t_m=10.0, t_hat=300.0, t_big_phi=2000.0), ["t_m", "t_hat", "t_big_phi", "k", "o"]),
        ("rescale", d.rescale, dict(p_t=0.5, p_0=0.1), ["p_t", "p_0"]),
        ("params", d.params, {}, ["alpha", "s", "k", "o", "m_2011", "greedy_eps",
                                  "oracle_crossover_delay"]),
        ("give_up", d.give_up, dict(EST, strategy="m-2011", t_m=10.0),
         ["strategy", "t_m", "t_PS", "t_H", "side", "reading", "alpha", "m_2011"]),
        ("partition", d.partition, dict(EST, strategy="oracle"),
         ["strategy", "t_DC", "true_cache_delay", "s", "oracle_crossover_delay"]),
    ]


def test_fuzz_junk_gives_results_or_forage_errors(room):
    rng = random.Random(20261221)
    calls = fuzz_calls(room)
    seen = {"refused": 0, "ran": 0}
    for case in range(400):
        name, fn, fixed, spoil = rng.choice(calls)
        kwargs = dict(fixed)
        for key in rng.sample(spoil, k=min(len(spoil), rng.choice((1, 1, 2)))):
            kwargs[key] = rng.choice(JUNK)
        label = f"case {case}: {name}({kwargs!r})"
        before = snapshot(room)
        try:
            fn(**kwargs)
        except forage.ForageError as e:
            seen["refused"] += 1
            msg = str(e)
            assert one_line(msg), f"{label}: {msg!r}"
            assert isinstance(e.key, str) and e.key, f"{label}: key {e.key!r}"
            assert snapshot(room) == before, f"{label}: a refused call changed the folder"
        except BaseException as e:  # noqa: BLE001 (a panic is a BaseException)
            pytest.fail(f"{label}: {type(e).__module__}.{type(e).__name__}: {e}")
        else:
            seen["ran"] += 1
            # A call that ran may write (an mcap, a sweep folder): start clean again.
            for p in snapshot(room):
                if p not in before and os.path.lexists(p):
                    if os.path.isdir(p) and not os.path.islink(p):
                        import shutil

                        shutil.rmtree(p, ignore_errors=True)
                    else:
                        os.remove(p)
    assert seen["refused"] > 200, seen


def test_allocation_episode_names_the_keyword_that_matches_nothing(room):
    s = forage.sweep(scenario="allocation-small", strategies=["d"], topologies=["ring"], reps=1,
                     steps=1000)
    refused(lambda: s.episode("x", "ring"), "strategy", room)
    refused(lambda: s.episode("d", "full"), "topology", room)
    e = refused(lambda: s.episode("d", "ring", 5), "rep", room)
    assert e.allowed == ["0"]
    refused(lambda: s.episode("d", "ring", -1), "rep", room)
    refused(lambda: s.episode("d", "ring", "0"), "rep", room)


def test_fuzz_plot_junk_gives_figures_or_forage_errors(room, small_sweep):
    import warnings

    from forage import plot

    al = forage.sweep(scenario="allocation-small", strategies=["d"], topologies=["ring"],
                      reps=1, steps=1000)
    ep = al.episode("d", "ring")
    folder = str(small_sweep)
    calls = [
        (plot.partitioning, dict(source=folder, reps=1),
         ["source", "robots", "topology", "challenge", "reps", "every"]),
        (plot.robot_trace, dict(source=folder),
         ["source", "robot", "strategy", "topology", "robots", "challenge", "rep"]),
        (plot.borda, dict(source=folder), ["source"]),
        (plot.delivered, dict(source=folder), ["source", "challenge", "measure"]),
        (plot.decision, {}, ["source", "strategies", "t_phi1", "t_phi2", "t_Phi"]),
        (plot.allocation, dict(sweep=al), ["sweep"]),
        (plot.curves, {}, ["source", "rates"]),
        (plot.rooms, dict(episodes=[ep]), ["episodes", "optimum", "titles"]),
    ]
    rng = random.Random(7)
    refusals = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for case in range(150):
            fn, fixed, spoil = rng.choice(calls)
            kwargs = dict(fixed)
            kwargs[rng.choice(spoil)] = rng.choice(JUNK)
            label = f"case {case}: plot.{fn.__name__}({kwargs!r})"
            before = snapshot(room, small_sweep)
            try:
                fn(**kwargs)
            except forage.ForageError as e:
                refusals += 1
                assert one_line(str(e)), f"{label}: {e!r}"
                assert snapshot(room, small_sweep) == before, label
            except BaseException as e:  # noqa: BLE001
                pytest.fail(f"{label}: {type(e).__module__}.{type(e).__name__}: {e}")
    assert refusals > 75, refusals


def test_a_pipe_in_place_of_a_sweep_file_is_refused_not_read(tmp_path):
    import forage.plot

    out = tmp_path / "p"
    forage.sweep(strategies=["greedy"], topologies=["none"], robots=[3], challenges=["step-down"],
                 reps=1, steps=100, out=str(out), bootstrap=10)
    (out / "episodes.csv").unlink()
    os.mkfifo(out / "episodes.csv")
    with pytest.raises(forage.ForageError) as e:
        forage.plot.delivered(str(out))
    assert "named pipe" in str(e.value) and "\n" not in str(e.value)


def test_numpy_and_pandas_inputs_are_checked_like_lists(room):
    # numpy arrays, ranges and Series are lists here, and refused for the same reasons: NaN
    # inside an array, a float array where integers are meant, an empty range, numpy's bools
    # where a number is meant; nothing is written.
    import numpy as np
    import pandas as pd

    out = str(room / "new")
    refused(lambda: forage.sweep(**dict(TINY, robots=np.array([4.0, 6.0])), out=out), "robots",
            room)
    refused(lambda: forage.sweep(**dict(TINY, robots=range(0)), out=out), "robots", room)
    refused(lambda: forage.sweep(**dict(TINY, robots=np.array([True])), out=out), "robots",
            room)
    refused(lambda: forage.sweep(**dict(TINY, reps=np.bool_(True)), out=out), "reps", room)
    refused(lambda: forage.sweep(**dict(TINY, robots=pd.Series([4, np.nan])), out=out),
            "robots", room)
    refused(lambda: forage.sweep(**TINY, points=np.array([3.0, np.nan]), out=out), "points",
            room)
    refused(lambda: forage.sweep(**dict(TINY, strategies=np.array([1, 2])), out=out),
            "strategies", room)
    e = refused(lambda: forage.sweep(**TINY, grid={"gama.beta": np.array([0.3, np.nan])},
                                     out=out), "grid", room, starts=False)
    assert "gama.beta" in str(e), str(e)
    refused(lambda: forage.run(robots=4, steps=10, robot_trace=np.array([0.5])), "robot_trace",
            room)
