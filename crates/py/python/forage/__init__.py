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
    """Every key of a scenario after its overrides, with its value and its doc.

    Parameters
    ----------
    name : str
        A built-in scenario (`forage.scenarios()`) or the path of a TOML file.
    set : list of str or dict, optional
        Overrides, "key=value" strings or {key: value} (numpy scalars allowed).

    Returns
    -------
    dict
        {dotted key: {"value": ..., "doc": ...}}, the doc taken from the parameter's definition.

    Raises
    ------
    ForageError
        An unknown scenario or key, a value out of its range (`.key` names it).

    Examples
    --------
    >>> forage.scenario("partition-small")["robot.speed"]["value"]
    0.0075
    """
    name = _args.text("name", name)
    overrides = _args.overrides(set)
    try:
        rows = _native.scenario_keys(name, overrides)
    except ForageError as e:
        # forage.run's keyword is `scenario`; this function's is `name`.
        raise _args.renamed(e, "scenario", "name") from None
    return {k: {"value": v, "doc": d} for k, v, d in rows}


def scenarios() -> List[str]:
    """The built-in scenario names.

    Returns
    -------
    list of str
        partition-sweep, partition-small, partition-large, partition-scale, allocation-small,
        allocation-large.

    Raises
    ------
    ForageError
        Never for this call (it takes no argument); listed for the API's uniformity.

    Examples
    --------
    >>> "partition-sweep" in forage.scenarios()
    True
    """
    return _native.scenarios()


def strategies(model: Optional[str] = None) -> List[str]:
    """The strategy names of one model or of both.

    Parameters
    ----------
    model : {"partition", "allocation"}, optional
        The task-partitioning model's (always, never, m-2011, ...) or the task-allocation
        model's (stay, move, d, ss, ...); None: both, partition's first.

    Returns
    -------
    list of str
        The names, as `forage.run(strategy=...)` and `forage.sweep(strategies=...)` take them.

    Raises
    ------
    ForageError
        `model` is neither "partition" nor "allocation".

    Examples
    --------
    >>> forage.strategies("allocation")[:3]
    ['stay', 'move', 'd']
    """
    if model is not None and model not in ("partition", "allocation"):
        raise ForageError(f"model: {model!r} is not a model (allowed: partition, allocation)",
                          "model", ["partition", "allocation"], "option")
    return _native.strategies(model)


def challenges() -> List[str]:
    """The built-in challenge names (a scenario may add schedules of its own).

    Returns
    -------
    list of str
        constant-short, constant-long, step-up, step-down, reoccurring, reoccurring-sls.

    Raises
    ------
    ForageError
        Never for this call; listed for the API's uniformity.

    Examples
    --------
    >>> "reoccurring" in forage.challenges()
    True
    """
    return _native.challenges()


def topologies() -> List[str]:
    """The communication structures, as written.

    Returns
    -------
    list of str
        none, ring, regular:K, small-world[:P], full, gama.

    Raises
    ------
    ForageError
        Never for this call; listed for the API's uniformity.

    Examples
    --------
    >>> "gama" in forage.topologies()
    True
    """
    return _native.topologies()


from . import decision  # noqa: E402  (needs _native loaded)
