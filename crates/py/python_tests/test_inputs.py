"""numpy scalars and arrays, ranges, tuples and pandas Series / Index wherever a number or a
list is taken: the same sweep, byte for byte, as with Python lists and numbers."""

import numpy as np
import pandas as pd

import forage


def test_numpy_ranges_and_series_give_the_same_sweep_as_lists(tmp_path):
    lists = forage.sweep(strategies=["m-agu", "greedy"], topologies=["none", "ring"],
                         robots=[4, 6], challenges=["step-up"], reps=2, seed=3, steps=300,
                         grid={"gama.beta": [0.3, 0.5]}, set={"gama.lambda": 0.8},
                         points=[2, 1], out=str(tmp_path / "lists"))
    kinds = forage.sweep(strategies=np.array(["m-agu", "greedy"]),
                         topologies=pd.Index(["none", "ring"]), robots=range(4, 7, 2),
                         challenges=pd.Series(["step-up"]), reps=np.int64(2), seed=np.uint64(3),
                         steps=np.int32(300), grid={"gama.beta": np.linspace(0.3, 0.5, 2)},
                         set={"gama.lambda": np.float64(0.8)}, points=np.array([2, 1]),
                         out=str(tmp_path / "kinds"))
    assert (tmp_path / "kinds" / "episodes.csv").read_bytes() == (
        tmp_path / "lists" / "episodes.csv").read_bytes()
    assert (tmp_path / "kinds" / "grid.json").read_bytes() == (
        tmp_path / "lists" / "grid.json").read_bytes()
    assert kinds.borda().equals(lists.borda())
    # Tuples and numpy arrays of robot indices trace the same robots.
    a = forage.run(robots=4, steps=300, topology="gama", robot_trace=(0, 2))
    b = forage.run(robots=4, steps=300, topology="gama", robot_trace=np.array([0, 2]))
    assert a.trace().equals(b.trace())


def test_strategies_by_model_and_the_folder_attribute(tmp_path):
    part = forage.strategies("partition")
    alloc = forage.strategies("allocation")
    assert "m-agu" in part and "d" not in part
    assert alloc[:3] == ["stay", "move", "d"] and "ss-tam-s" in alloc and "m-agu" not in alloc
    assert forage.strategies() == part + alloc
    try:
        forage.strategies("swarm")
    except forage.ForageError as e:
        assert e.key == "model" and e.allowed == ["partition", "allocation"]
    else:
        raise AssertionError("an unknown model was taken")
    import warnings

    s = forage.sweep(strategies=["m-agu"], topologies=["none"], robots=[4],
                     challenges=["step-up"], reps=1, steps=100, out=str(tmp_path / "s"))
    assert s.folder == str(tmp_path / "s")
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        assert s.dir == s.folder
    assert any(issubclass(x.category, DeprecationWarning) for x in w)
