"""forage: a swarm-robot foraging simulator (Rust), for analysts.

    import forage
    ep = forage.run(strategy="m-agu", topology="gama", robots=10, steps=5000)
    ep["delivered"], ep.timeseries(), ep.trace()
    sw = forage.sweep(strategies=["m-agu"], robots=[10], reps=5, out="runs/s")
    sw.episodes, sw.borda(), forage.borda(sw.episodes)

Every function checks its arguments by the CLI's rules and raises `ForageError` (a
`ValueError` with `.key` and `.allowed`). The summary keys and their units are in
`SUMMARY_KEYS`. `forage.decision` has the decision maths over numpy arrays, `forage.plot` the
figures, `python -m forage.report SWEEP_DIR` writes them all.
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from . import _args, _native
from ._episode import SUMMARY_KEYS, TASKS, Episode, run, run_many
from ._errors import ForageError
from ._allocation import AllocationSweep, curves
from ._sweep import Sweep, _run_cell, borda, sweep, sweep_defaults, verify

__version__: str = _native.__version__

__all__ = [
    "AllocationSweep", "Episode", "ForageError", "SUMMARY_KEYS", "Sweep", "TASKS", "borda", "verify",
    "challenges", "curves",
    "decision", "run", "run_many", "scenario", "scenarios", "strategies", "sweep",
    "sweep_defaults", "topologies",
]


def scenario(name: str = "partition-sweep",
             set: Union[Sequence[str], Mapping[str, Any], None] = None) -> Dict[str, Dict[str, Any]]:
    """Every key of the scenario `name` (built-in or a TOML path) after the overrides `set`:
    {dotted key: {"value": ..., "doc": ...}}, the doc taken from the parameter's definition."""
    name = _args.text("name", name)
    overrides = _args.overrides(set)
    try:
        rows = _native.scenario_keys(name, overrides)
    except ForageError as e:
        # forage.run's keyword is `scenario`; this function's is `name`.
        raise _args.renamed(e, "scenario", "name") from None
    return {k: {"value": v, "doc": d} for k, v, d in rows}


def scenarios() -> List[str]:
    """The built-in scenario names."""
    return _native.scenarios()


def strategies(model: Optional[str] = None) -> List[str]:
    """The strategy names: of the task-partitioning model (`model="partition"`: always,
    never, m-2011, ...), of the task-allocation model (`"allocation"`: stay, move, d, ss, ...),
    or of both (None, partition's first)."""
    if model is not None and model not in ("partition", "allocation"):
        raise ForageError(f"model: {model!r} is not a model (allowed: partition, allocation)",
                          "model", ["partition", "allocation"], "option")
    return _native.strategies(model)


def challenges() -> List[str]:
    """The built-in challenge names (a scenario may add schedules of its own)."""
    return _native.challenges()


def topologies() -> List[str]:
    """The communication structures, as written: none, ring, regular:K, small-world[:P], full,
    gama."""
    return _native.topologies()


from . import decision  # noqa: E402  (needs _native loaded)
