"""`forage.run`, `Episode`, `forage.run_many`, names, `forage.scenario`: episodes like
`forage-cli run --json`, read through pandas."""

import math

import pandas as pd
import pytest

import forage


def strip(d):
    return {k: v for k, v in d.items() if k not in ("wall_s", "robot_steps_per_s")}


def test_run_returns_an_episode_mapping_over_its_summary_and_is_deterministic():
    a = forage.run(strategy="m-agu", challenge="reoccurring", robots=6, seed=7, steps=1500)
    b = forage.run(strategy="m-agu", challenge="reoccurring", robots=6, seed=7, steps=1500)
    assert isinstance(a, forage.Episode)
    for key in ("delivered", "give_ups", "path_trips", "contacts", "steps_searching", "topology"):
        assert key in a
    assert (a["robots"], a["steps"], a["seed"], a["strategy"]) == (6, 1500, 7, "m-agu")
    assert a["steps_searching"] + a["steps_queueing"] + a["steps_in_tam"] + a["steps_on_path"] == 6 * 1500
    assert a["steps_queueing"] == a["steps_queueing_tam"] + a["steps_queueing_landmark"]
    assert strip(a) == strip(b)
    with pytest.raises(TypeError):
        a["delivered"] = 0  # read-only
    # Every summary key is documented with its unit.
    assert set(a) <= set(forage.SUMMARY_KEYS)


def test_the_summary_echoes_overrides_changes_and_every_parameter():
    e = forage.run(robots=6, steps=900, challenge="reoccurring", set={"robot.speed": 0.02})
    s = e.summary
    assert s["set"] == ["robot.speed=0.02"]
    assert s["change_steps"] == [300, 600]
    assert s["schedule"] == [[0, 1000], [300, 10], [600, 1000]]
    p = s["parameters"]
    assert p["robot.speed"] == 0.02 and p["decision.alpha"] == 0.6 and p["delays.long"] == 1000
    assert set(p) == set(forage.scenario("partition-sweep"))


def test_timeseries_has_task_columns_as_shares():
    e = forage.run(robots=6, steps=600, topology="full", timeseries_every=100, challenge="constant-short")
    assert e["topology"] == "full" and e["messages_sent"] >= 0
    ts = e.timeseries()
    assert isinstance(ts, pd.DataFrame)
    assert list(ts.columns) == ["step", "cache_delay", "delivered", "partitioning",
                                "PS", "DC", "PC", "DN", "S", "H"]
    assert list(ts["step"]) == [1, 100, 200, 300, 400, 500, 600]
    tasks = ts[["PS", "DC", "PC", "DN", "S", "H"]].sum(axis=1)
    assert all(abs(t - 1.0) < 1e-12 for t in tasks)
    part = ts[["PS", "DC", "PC", "DN"]].sum(axis=1)
    assert all(abs(a - b) < 1e-12 for a, b in zip(part, ts["partitioning"]))
    assert ts["delivered"].is_monotonic_increasing
    with pytest.raises(forage.ForageError) as e_:
        forage.run(robots=6, steps=100, timeseries_every=None).timeseries()
    assert e_.value.key == "timeseries_every"


def test_trace_has_the_estimates_of_each_learning_event():
    e = forage.run(robots=6, steps=800, topology="gama", challenge="step-up", robot_trace=[0, 3])
    tr = e.trace()
    assert len(tr) > 0 and set(tr["robot"]) <= {0, 3}
    assert set(tr["task"]) <= {"PS", "DC", "PC", "DN", "S", "H"}
    assert (tr["step"] >= tr["began"]).all()
    assert set(tr["detection"].dropna()) <= {"up", "down"}
    for c in ("t_PS", "t_DC", "t_PC", "t_DN", "t_S", "t_H", "t_Phi"):
        assert c in tr.columns and (tr[c] > 0).all()
    assert ((tr["t_Phi"] - tr["t_S"] - tr["t_H"]).abs() < 1e-9).all()
    # PnP (Eq. 15, estimates reading) is (t_phi1 + t_phi2) / t_Phi of the estimates after the event.
    if e["parameters"]["gama.pnp_from"] == "estimates":
        pnp = (tr["t_PS"] + tr["t_DC"] + tr["t_PC"] + tr["t_DN"]) / tr["t_Phi"]
        assert ((pnp - tr["pnp"]).abs() < 1e-9).all()
    # Eq. 14 on the event's task: from the robot's previous event, the estimate moved alpha
    # of the way to t_m (every learning event of a traced robot is in its trace).
    alpha = e["parameters"]["decision.alpha"]
    checked = 0
    for _, rows in tr.groupby("robot"):
        prev = None
        for _, row in rows.iterrows():
            if prev is not None:
                col = "t_" + row["task"]
                assert row[col] == pytest.approx((1 - alpha) * prev[col] + alpha * row["t_m"])
                checked += 1
            prev = row
    assert checked > 0
    with pytest.raises(forage.ForageError) as e_:
        forage.run(robots=6, steps=100).trace()
    assert e_.value.key == "robot_trace"


def test_run_many_matches_run_and_takes_a_dataframe():
    configs = [dict(robots=6, steps=500, seed=s, strategy="greedy") for s in (1, 2, 3)]
    df = forage.run_many(configs, jobs=2)
    assert list(df["seed"]) == [1, 2, 3]
    one = forage.run(robots=6, steps=500, seed=2, strategy="greedy")
    assert df.loc[1, "delivered"] == one["delivered"]
    df2 = forage.run_many(pd.DataFrame(configs), progress=True)
    assert list(df2["delivered"]) == list(df["delivered"])


def test_names():
    assert "partition-sweep" in forage.scenarios()
    assert "m-agu" in forage.strategies() and "reoccurring" in forage.challenges()
    assert forage.topologies() == ["none", "ring", "regular:K", "small-world[:P]", "full", "gama"]
    assert forage.__version__


def test_scenario_lists_every_key_with_value_and_doc():
    sc = forage.scenario("partition-sweep", set=["delays.long=800"])
    assert sc["delays.long"]["value"] == 800
    assert "long cache delay" in sc["delays.long"]["doc"]
    assert sc["decision.give_up.k"]["value"] == -0.6
    assert all(v["doc"] for v in sc.values())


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
        assert counts == {"/arena": 1, "/frames": 13, "/learning": len(r.trace()),
                          "/timeseries": 7, "/scene": 14}
        assert last_delivered == r["delivered"]
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert meta["run"]["topology"] == "gama" and meta["run"]["seed"] == "3"
        assert int(meta["summary"]["delivered"]) == r["delivered"]
        assert [a.name for a in reader.iter_attachments()] == ["scenario.toml"]
    with pytest.raises(forage.ForageError, match="record_every"):
        forage.run(steps=10, mcap=str(tmp_path / "x.mcap"), record_every=0)
    assert not (tmp_path / "x.mcap").exists()
