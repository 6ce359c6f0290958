"""The task-allocation comparison (MODEL.md §3.5, §4): `forage.sweep(scenario=
"allocation-small")` runs strategies x structures x replicates with paired seeds and returns
an `AllocationSweep`."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence

from . import _args, _native
from ._errors import ForageError

#: The thesis's 21 configurations: these strategies over these structures.
STRATEGIES = ("d", "ss", "ss-s", "ss-tam", "ss-tam-s", "p", "p-s")
TOPOLOGIES = ("full", "regular:3", "ring")


class AllocationSweep:
    """A finished task-allocation comparison: `.episodes` (one row per episode: `strategy`,
    `topology`, `rep`, `delivered`, `travels`, `distance` to the nearest distribution within
    one SE of the optimum, mean over the last three periods; `settling` period or NaN;
    `messages`), `.table()` (per configuration: means and sds), `.optimum` (the best
    distribution), `.near` (every one within one SE), `.curves` (where the curves came from),
    `.markdown` (the report `forage-cli sweep` writes as `allocation.md`)."""

    def __init__(self, r: Dict[str, Any]):
        import pandas as pd

        self.episodes = pd.DataFrame(r["rows"])
        self.scenario = r["scenario"]
        self.robots = r["robots"]
        self.rates = list(r["rates"])
        self.optimum = list(r["optimum"])
        self.near = [list(d) for d in r["near"]]
        self.curves = r["curves"]
        self.markdown = r["markdown"]

    def table(self):
        """Per configuration (in the order run): n, and the mean and sd of delivered, travels,
        distance and messages, and the share of replicates whose marginal utilities settled."""
        df = self.episodes
        g = df.groupby(["strategy", "topology"], sort=False)
        out = g.agg(n=("delivered", "size"), delivered=("delivered", "mean"),
                    delivered_sd=("delivered", "std"), travels=("travels", "mean"),
                    travels_sd=("travels", "std"), distance=("distance", "mean"),
                    distance_median=("distance", "median"), messages=("messages", "mean"),
                    settled=("settling", lambda s: float(s.notna().mean())))
        return out.reset_index()

    def __repr__(self) -> str:
        return (f"<AllocationSweep {self.scenario}: {len(self.episodes)} episodes, optimum "
                f"{'-'.join(map(str, self.optimum))}>")


def is_allocation(scenario: Optional[str], overrides: List[str]) -> bool:
    """Whether `scenario` (with `overrides`) is a task-allocation scenario."""
    if scenario is None:
        return False
    keys = _native.scenario_keys(scenario, overrides)
    return any(k == "model" and v == "allocation" for k, v, _ in keys)


def sweep(scenario: str, strategies: Any, topologies: Any, reps: Any, seed: Any, steps: Any,
          overrides: List[str], jobs: int, curves: Optional[str], out: Optional[str]) -> AllocationSweep:
    """Runs the comparison (`forage.sweep` with an allocation scenario)."""
    strategies = list(STRATEGIES) if strategies is None else _args.texts("strategies", strategies)
    topologies = list(TOPOLOGIES) if topologies is None else _args.texts("topologies", topologies)
    reps = _args.integer("reps", 30 if reps is None else reps, 1, 100_000)
    seed = _args.integer("seed", 1 if seed is None else seed)
    steps = _args.integer("steps", steps, 1, _args.U64, none=True)
    curves = _args.path("curves", curves)
    r = _native.allocation_sweep(scenario, overrides, strategies, topologies, reps, seed, steps,
                                 jobs, curves)
    result = AllocationSweep(r)
    if out is not None:
        os.makedirs(out, exist_ok=True)
        result.table().to_csv(os.path.join(out, "allocation-table.csv"), index=False)
        with open(os.path.join(out, "allocation.md"), "w") as f:
            f.write(result.markdown)
    return result


def refuse_partition_keywords(given: Dict[str, Any]) -> None:
    """The keywords an allocation sweep does not take yet."""
    for k in ("robots", "challenges", "grid", "baselines", "bootstrap", "points", "executor",
              "timeseries_every"):
        if given.get(k) not in (None, False):
            raise ForageError(f"{k}: not available for an allocation sweep yet", k,
                              ["strategies", "topologies", "reps", "seed", "steps", "set",
                               "jobs", "curves", "out"])
    if given.get("resume"):
        raise ForageError("resume: not available for an allocation sweep yet", "resume",
                          ["False"])
