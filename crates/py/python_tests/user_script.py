"""A user's script, type-checked by mypy in scripts/test-all (not run by pytest): the public
API's annotations must let it through without a cast."""

from pathlib import Path

import numpy as np

import forage
import forage.plot

sw = forage.sweep(strategies=["m-agu", "greedy"], robots=np.arange(10, 21, 10), reps=2,
                  out=Path("runs/typed"))
table = sw.borda()
print(sw.episodes.groupby("topology")["delivered"].mean(), table, sw.folder)
al = forage.sweep(scenario="allocation-small", reps=2)
print(al.optimum, al.table(), al.episode("d", "ring").periods())
either = forage.sweep(scenario="my-scenario.toml")
if isinstance(either, forage.AllocationSweep):
    print(either.near)
else:
    print(either.borda_md)
ep = forage.run(robots=4, topology="gama", robot_trace=True)
print(ep["delivered"], ep.timeseries(), ep.trace())
fig = forage.plot.delivered(sw)
fig.savefig("delivered.png")
ticks: list[tuple[int, int]] = []
forage.run_many([dict(robots=4, steps=100)], progress=lambda d, t: ticks.append((d, t)))
print(forage.strategies(model="allocation"), forage.borda(sw.episodes))
print(forage.decision.partition_probability(1000.0, 2000.0))
