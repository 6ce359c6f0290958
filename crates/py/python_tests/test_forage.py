"""`import forage`: the Python binding runs episodes like `forage-cli run --json`."""

import pytest

import forage


def test_run_returns_the_summary_and_is_deterministic():
    a = forage.run(strategy="m-agu", challenge="reoccurring", robots=6, seed=7, steps=1500)
    b = forage.run(strategy="m-agu", challenge="reoccurring", robots=6, seed=7, steps=1500)
    for key in ("delivered", "give_ups", "path_trips", "contacts", "steps_searching", "topology"):
        assert key in a
    assert (a["robots"], a["steps"], a["seed"], a["strategy"]) == (6, 1500, 7, "m-agu")
    assert a["steps_searching"] + a["steps_queueing"] + a["steps_in_tam"] + a["steps_on_path"] == 6 * 1500
    strip = lambda d: {k: v for k, v in d.items() if k not in ("wall_s", "robot_steps_per_s")}
    assert strip(a) == strip(b)


def test_timeseries_rows_and_topology():
    r = forage.run(robots=6, steps=600, topology="full", timeseries_every=100, challenge="constant-short")
    assert r["topology"] == "full" and r["messages_sent"] >= 0
    rows = r["timeseries"]
    assert [row["step"] for row in rows] == [1, 100, 200, 300, 400, 500, 600]
    assert all(sum(row["by_task"]) == 6 for row in rows)


def test_names_and_bad_input():
    assert "partition-sweep" in forage.scenarios()
    assert "m-agu" in forage.strategies() and "reoccurring" in forage.challenges()
    with pytest.raises(ValueError, match="allowed"):
        forage.run(strategy="fastest", steps=10)
    with pytest.raises(ValueError, match="delays.long"):
        forage.run(set=["delays.long=-5"], steps=10)
    assert forage.__version__
