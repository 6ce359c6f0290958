"""One tidy schema over every DataFrame the package returns: the key columns first in
`episodes.csv`'s order, counts as integers, readaptation steps as numeric columns, no column
holding lists, Borda tables with one rank column per candidate and float points, and
`forage.borda`'s default equal to `Sweep.borda()`."""

import numpy as np
import pandas as pd

import forage
from forage import _schema

COUNTS = {"delivered", "give_ups", "abandons", "path_trips", "cache_transfers", "contacts",
          "travels", "set_offs", "door_give_ups", "messages", "messages_sent",
          "messages_received", "detections", "learning_events", "activity_ends", "first",
          "second", "third", "rep", "robots", "step", "steps", "n"}


def check(name, df, keys=_schema.KEYS, counts=True):
    assert isinstance(df, pd.DataFrame), name
    cols = list(df.columns)
    present = [k for k in keys if k in cols]
    # The keys it has lead, in the documented order (grid keys may sit after robots).
    lead = [c for c in cols if c in keys]
    assert lead == present, f"{name}: keys {lead} not in the order {present}"
    if present:
        assert cols.index(present[-1]) - cols.index(present[0]) <= len(present) + 3, (name, cols)
    for c in cols:
        if counts and c in COUNTS:
            assert df[c].dtype.kind in "iu" or str(df[c].dtype) in ("Int64", "UInt64"), \
                f"{name}: count {c} is {df[c].dtype}"
        if df[c].dtype == object:
            assert not any(isinstance(v, (list, tuple, dict)) for v in df[c]), \
                f"{name}: {c} holds lists"
    assert "readaptation_steps" not in cols, name
    for c in cols:
        if c.startswith("readaptation_"):
            assert df[c].dtype.kind == "f", (name, c)


def test_every_dataframe_follows_one_schema(tmp_path):
    ep = forage.run(robots=4, steps=6000, topology="gama", robot_trace=True,
                    timeseries_every=500, challenge="step-up")
    check("Episode.timeseries()", ep.timeseries(), ("step",))
    check("Episode.trace()", ep.trace(), _schema.TRACE_KEYS)
    rm = forage.run_many([dict(robots=4, steps=6000, seed=s, challenge="reoccurring")
                          for s in (1, 2)])
    check("run_many", rm)
    assert {"readaptation_1", "readaptation_2"} <= set(rm.columns)
    sw = forage.sweep(strategies=["m-agu", "greedy"], topologies=["none", "ring", "full"],
                      robots=[4], challenges=["step-up"], reps=2, steps=6000,
                      grid={"gama.beta": [0.3, 0.5]}, timeseries_every=1000,
                      out=str(tmp_path / "s"))
    check("Sweep.episodes", sw.episodes)
    assert "readaptation_1" in sw.episodes.columns
    assert list(sw.episodes.columns[:4]) == ["scenario", "challenge", "robots", "gama.beta"]
    check("Sweep.timeseries", sw.timeseries, _schema.KEYS)
    b = sw.borda()
    check("Sweep.borda()", b)
    assert [c for c in b.columns if c in ("first", "second", "third", "fourth")] == [
        "first", "second", "third"], "three candidates, three rank columns"
    assert b["points"].dtype.kind == "f"
    mine = forage.borda(sw.episodes)
    pd.testing.assert_frame_equal(mine, b)
    assert mine.equals(b)
    assert mine["points"].dtype.kind == "f"
    # Bit for bit also where pandas' pairwise mean and forage-lab's running sum differ (40
    # replicates of gama's fractional links a cell: equal only with the running sum) and where
    # read_csv's fast float parser does not round-trip.
    many = forage.sweep(strategies=["m-agu"], topologies=["none", "gama"], robots=[6],
                        challenges=["step-up"], reps=40, steps=1000, out=str(tmp_path / "many"))
    assert forage.borda(many.episodes).equals(many.borda())
    al = forage.sweep(scenario="allocation-small", strategies=["d", "p"], topologies=["ring"],
                      reps=2, steps=3000, out=str(tmp_path / "a"))
    check("AllocationSweep.episodes", al.episodes)
    assert list(al.episodes.columns[:4]) == ["strategy", "topology", "rep", "seed"]
    # Means per configuration (n is a count).
    check("AllocationSweep.table()", al.table(), counts=False)
    assert al.table()["n"].dtype.kind in "iu"
    check("Episode.periods()", al.episode("d", "ring").periods(), ("period", "end_step"))
    check("forage.curves()", forage.curves(), ("kind", "curve", "robots"))
    assert np.issubdtype(al.episodes["delivered"].dtype, np.integer)
