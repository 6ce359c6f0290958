"""Every public function has a numpydoc docstring (Parameters when it takes any, Returns,
Raises, Examples), and the simple examples print what they say."""

import inspect

import forage
import forage.decision as d
import forage.plot as plot

PUBLIC = [forage.run, forage.run_many, forage.sweep, forage.sweep_defaults, forage.verify,
          forage.borda, forage.curves, forage.scenario, forage.scenarios, forage.strategies,
          forage.challenges, forage.topologies, forage.Episode.timeseries, forage.Episode.trace,
          forage.Episode.periods, forage.Sweep.borda, forage.Sweep.verify,
          forage.AllocationSweep.table, forage.AllocationSweep.episode,
          forage.AllocationSweep.verify, plot.partitioning, plot.robot_trace, plot.borda,
          plot.delivered, plot.decision, plot.allocation, plot.curves, plot.rooms, d.learn,
          d.partition_probability, d.give_up_probability, d.adaptive_m,
          d.adaptive_give_up_probability, d.rescale, d.params, d.give_up, d.partition]


def test_every_public_function_has_a_numpydoc_docstring():
    for f in PUBLIC:
        doc = inspect.getdoc(f) or ""
        params = [p for p in inspect.signature(f).parameters if p != "self"]
        sections = ["Returns", "Raises", "Examples"] + (["Parameters"] if params else [])
        for s in sections:
            assert f"\n{s}\n{'-' * len(s)}\n" in doc, f"{f.__qualname__}: no {s} section"
        for p in params:
            name = p.lstrip("*")
            assert name in doc.split("Returns\n")[0], f"{f.__qualname__}: {p} undocumented"


def test_the_simple_examples_hold():
    assert d.learn(100.0, 200.0) == 160.0
    assert d.partition_probability(1000.0, 1000.0) == 0.5
    assert round(d.give_up_probability(100.0, 100.0, 200.0, 1.0), 4) == 0.0474
    assert round(float(d.adaptive_m(200.0, 300.0, 50.0)), 2) == 9.95
    assert d.adaptive_give_up_probability(0.0, 200.0, 300.0) == 1.0
    assert d.partition("always", t_PS=1, t_DC=1, t_PC=1, t_DN=1, t_S=1, t_H=1) == 1.0
    assert d.params(alpha=0.5)["alpha"] == 0.5
    assert forage.scenario("partition-small")["robot.speed"]["value"] == 0.0075
    assert forage.strategies("allocation")[:3] == ["stay", "move", "d"]
    assert len(forage.curves()) == 160
    assert forage.run(robots=4, steps=500, timeseries_every=100).timeseries()["step"].tolist() == [
        1, 100, 200, 300, 400, 500]
    assert forage.sweep_defaults()["grid"]["reps"] == 20
