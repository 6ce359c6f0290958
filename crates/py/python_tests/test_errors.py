"""Every bad-argument class raises `forage.ForageError` (a ValueError) naming the keyword,
with the allowed values, in Python's words (keywords, not flags)."""

import pandas as pd
import pytest

import forage
from conftest import SMALL

RUN = dict(robots=4, steps=10)

CASES = [
    # forage.run: names checked by forage-lab's RunOptions and the scenario.
    ("unknown strategy", lambda: forage.run(strategy="fastest", **RUN), "strategy", "m-agu"),
    ("unknown topology", lambda: forage.run(topology="star", **RUN), "topology", "gama"),
    ("bad topology parameter", lambda: forage.run(topology="regular:0", **RUN), "topology", None),
    ("unknown challenge", lambda: forage.run(challenge="monsoon", **RUN), "challenge", "step-up"),
    ("unknown scenario", lambda: forage.run(scenario="nowhere", **RUN), "scenario", "partition-sweep"),
    # Integers: the CLI's u32 / u64 ranges, no OverflowError, no bools or floats.
    ("negative robots", lambda: forage.run(robots=-1, steps=10), "robots", None),
    ("robots beyond u32", lambda: forage.run(robots=2**40, steps=10), "robots", None),
    ("float robots", lambda: forage.run(robots=4.5, steps=10), "robots", None),
    ("bool robots", lambda: forage.run(robots=True, steps=10), "robots", None),
    ("zero robots", lambda: forage.run(robots=0, steps=10), "robots", None),
    # A team the arena cannot hold: the scenario's geometry says why.
    ("too many robots for the arena", lambda: forage.run(robots=100000, steps=1), "scenario", None),
    ("negative seed", lambda: forage.run(seed=-1, **RUN), "seed", None),
    ("seed beyond u64", lambda: forage.run(seed=2**64, **RUN), "seed", None),
    ("zero steps", lambda: forage.run(robots=4, steps=0), "steps", None),
    ("zero timeseries_every", lambda: forage.run(timeseries_every=0, **RUN), "timeseries_every", None),
    ("zero record_every", lambda: forage.run(record_every=0, **RUN), "record_every", None),
    ("robot_trace text", lambda: forage.run(robot_trace="all", **RUN), "robot_trace", None),
    ("robot_trace empty", lambda: forage.run(robot_trace=[], **RUN), "robot_trace", None),
    ("robot_trace not a robot", lambda: forage.run(robot_trace=[9], **RUN), "robot_trace", None),
    ("strategy not a string", lambda: forage.run(strategy=3, **RUN), "strategy", None),
    ("mcap not a path", lambda: forage.run(mcap=3, **RUN), "mcap", None),
    # set: the scenario's own checks.
    ("set out of range", lambda: forage.run(set=["delays.long=-5"], **RUN), "set", None),
    ("set unknown key", lambda: forage.run(set={"robot.sped": 1}, **RUN), "set", None),
    ("set without =", lambda: forage.run(set=["robot.speed"], **RUN), "set", None),
    ("set not a list", lambda: forage.run(set=3, **RUN), "set", None),
    ("set decision param", lambda: forage.run(set={"decision.alpha": 2.0}, **RUN), "set", None),
    # run_many.
    ("configs empty", lambda: forage.run_many([]), "configs", None),
    ("configs a dict", lambda: forage.run_many({"robots": 4}), "configs", None),
    ("configs unknown keyword", lambda: forage.run_many([dict(robts=4)]), "robts", None),
    ("configs bad value", lambda: forage.run_many([RUN, dict(RUN, strategy="x")]), "strategy", None),
    ("configs bad robots", lambda: forage.run_many([dict(robots=-2)]), "robots", None),
    ("jobs negative", lambda: forage.run_many([RUN], jobs=-1), "jobs", None),
    # sweep: the grid's checks (forage-lab's GridSpec).
    ("sweep no strategies", lambda: forage.sweep(**dict(SMALL, strategies=[])), "strategies", None),
    ("sweep unknown strategy", lambda: forage.sweep(**dict(SMALL, strategies=["x"])), "strategies", "m-agu"),
    ("sweep unknown topology", lambda: forage.sweep(**dict(SMALL, topologies=["star"])), "topologies", "gama"),
    ("sweep unknown challenge", lambda: forage.sweep(**dict(SMALL, challenges=["x"])), "challenges", "step-up"),
    ("sweep no robots", lambda: forage.sweep(**dict(SMALL, robots=[])), "robots", None),
    ("sweep zero robots", lambda: forage.sweep(**dict(SMALL, robots=[0])), "robots", None),
    ("sweep zero reps", lambda: forage.sweep(**dict(SMALL, reps=0)), "reps", None),
    ("sweep grid without values", lambda: forage.sweep(**SMALL, grid={"robot.speed": []}), "grid", None),
    ("sweep grid bad key", lambda: forage.sweep(**SMALL, grid={"robot.sped": [1]}), "grid", None),
    ("sweep grid bad value", lambda: forage.sweep(**SMALL, grid={"robot.speed": [-1]}), "grid", None),
    ("sweep set bad value", lambda: forage.sweep(**SMALL, set=["delays.long=-5"]), "set", None),
    ("sweep grid not a dict", lambda: forage.sweep(**SMALL, grid=["robot.speed"]), "grid", None),
    ("sweep executor", lambda: forage.sweep(**SMALL, executor=object()), "executor", None),
    ("sweep resume without out", lambda: forage.sweep(resume=True), "out", None),
    ("sweep points", lambda: forage.sweep(**SMALL, points="4,3"), "points", None),
    # A refusal that names an option says its keyword, not its flag.
    ("sweep grid of an option", lambda: forage.sweep(**SMALL, grid={"strategy": ["greedy"]}), "grid", "strategies=[V1, V2, ...] in place of the override"),
    ("sweep set and grid of one key", lambda: forage.sweep(**SMALL, set={"robot.speed": 0.1}, grid={"robot.speed": [0.1, 0.2]}), "grid", "each scenario key once, by `set` or by `grid`"),
    # borda, scenario.
    ("borda not a DataFrame", lambda: forage.borda([1, 2]), "episodes", None),
    ("borda unknown column", lambda: forage.borda(pd.DataFrame({"topology": ["a"]}), measure="x"), "measure", "topology"),
    # forage.scenario's keyword is `name` (forage.run's is `scenario`).
    ("scenario unknown", lambda: forage.scenario("nowhere"), "name", "partition-sweep"),
    ("scenario bad set", lambda: forage.scenario(set=["delays.long=-5"]), "set", None),
]


@pytest.mark.parametrize("name,call,key,allowed", CASES, ids=[c[0] for c in CASES])
def test_bad_arguments_raise_forage_error_naming_the_keyword(name, call, key, allowed):
    with pytest.raises(forage.ForageError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert e.value.key == key, f"{name}: key {e.value.key!r}: {e.value}"
    msg = str(e.value)
    assert msg.startswith(f"{key}:") or msg.startswith("configs["), msg
    assert "--" not in msg, f"a flag in a Python message: {msg}"
    assert "OverflowError" not in msg
    if allowed is not None:
        assert allowed in e.value.allowed, e.value.allowed


def test_a_sweep_folder_is_not_overwritten(small_sweep):
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(**SMALL, out=str(small_sweep))
    assert e.value.key == "out" and "resume=True" in str(e.value)
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(out=str(small_sweep / "nothing-here"), resume=True)
    assert e.value.key == "out"


def test_errors_pickle_with_their_key():
    import pickle

    e = forage.ForageError("robots: bad", "robots", ["an integer >= 1"], "option")
    f = pickle.loads(pickle.dumps(e))
    assert (str(f), f.key, f.allowed, f.origin) == ("robots: bad", "robots", ["an integer >= 1"], "option")


def test_errors_carry_the_origin_of_the_refused_value(tmp_path):
    # A keyword's value: the keyword, in Python's words.
    with pytest.raises(forage.ForageError) as e:
        forage.run(robots=4, steps=10, strategy="fastest")
    assert (e.value.origin, e.value.key) == ("option", "strategy")
    assert str(e.value).startswith('strategy: "fastest" is not a known strategy; allowed: ')
    assert "m-agu" in e.value.allowed
    with pytest.raises(forage.ForageError) as e:
        forage.run(robots=0, steps=10)
    assert (e.value.origin, e.value.key) == ("option", "robots")
    # A key of a scenario file: the file and the key.
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "s"\nsteps = 10\nrobots = 2\n[robot]\nspeed = -1\n')
    with pytest.raises(forage.ForageError) as e:
        forage.run(scenario=str(bad), robots=2, steps=10)
    assert (e.value.origin, e.value.key, e.value.allowed) == ("scenario", "scenario", ["[0.0001, 0.2]"])
    assert str(e.value) == (f"scenario: {bad}: `robot.speed` = -1 is outside the allowed range; "
                            "allowed: [0.0001, 0.2]")
    # An override: set={...} and grid={...} in Python's words.
    with pytest.raises(forage.ForageError) as e:
        forage.run(set={"comms.loss": 1.5}, **RUN)
    assert (e.value.origin, e.value.key) == ("override", "set")
    assert str(e.value).startswith("set: `comms.loss` = 1.5; allowed: a probability in [0, 1] "
                                   '(from set={"comms.loss": 1.5}, on built-in:partition-sweep)'), str(e.value)
    with pytest.raises(forage.ForageError) as e:
        forage.sweep(**SMALL, grid={"comms.loss": [0.5, 1.5]})
    assert (e.value.origin, e.value.key) == ("override", "grid")
    assert '(from grid={"comms.loss": [..., 1.5, ...]}' in str(e.value), str(e.value)
    # Not about one value: no origin.
    assert forage.ForageError("x", "out").origin is None
