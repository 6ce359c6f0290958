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
    assert a["steps_queueing"] == a["steps_queueing_tam"] + a["steps_queueing_landmark"]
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


def test_robot_trace_rows():
    r = forage.run(robots=6, steps=800, topology="gama", challenge="step-up", robot_trace=[0, 3])
    rows = r["robot_trace"]
    assert rows and {row["robot"] for row in rows} <= {0, 3}
    assert all(row["task"] in {"PS", "DC", "PC", "DN", "S", "H"} for row in rows)
    assert all(row["step"] >= row["began"] for row in rows)
    assert all(row["detection"] in (None, "up", "down") for row in rows)
    assert "robot_trace" not in forage.run(robots=6, steps=100)
    with pytest.raises(ValueError, match="robot_trace"):
        forage.run(steps=10, robot_trace="all")


def test_mcap_recording_reads_back_with_the_mcap_package(tmp_path):
    import json

    from mcap.reader import make_reader

    path = tmp_path / "episode.mcap"
    r = forage.run(robots=6, steps=600, topology="gama", challenge="step-up", seed=3,
                   robot_trace=True, timeseries_every=100, mcap=str(path), record_every=50)
    with open(path, "rb") as f:
        reader = make_reader(f)
        counts = {}
        last_delivered = 0
        for schema, channel, message in reader.iter_messages():
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            body = json.loads(message.data)
            if channel.topic == "/frames":
                assert schema.name == "forage.Frame"
                assert len(body["robots"]) == 6
                assert message.log_time == body["step"] * 10**9
                assert body["delivered"] >= last_delivered
                last_delivered = body["delivered"]
        assert counts == {"/arena": 1, "/frames": 13, "/learning": len(r["robot_trace"]),
                          "/timeseries": 7, "/scene": 14}
        assert last_delivered == r["delivered"]
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert meta["run"]["topology"] == "gama" and meta["run"]["seed"] == "3"
        assert int(meta["summary"]["delivered"]) == r["delivered"]
        assert [a.name for a in reader.iter_attachments()] == ["scenario.toml"]
    with pytest.raises(ValueError, match="record_every"):
        forage.run(steps=10, mcap=str(tmp_path / "x.mcap"), record_every=0)
    assert not (tmp_path / "x.mcap").exists()
