"""`forage.run` and `forage.run_many`: one episode as an `Episode`, many as a DataFrame."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Optional, Sequence, Union

from . import _args, _native, _progress, _schema
from ._errors import ForageError

if TYPE_CHECKING:
    import pandas as pd

TASKS = ("PS", "DC", "PC", "DN", "S", "H")

#: The keys of an episode's summary, with their units (the keys of `forage-cli run --json`).
SUMMARY_KEYS: Dict[str, str] = {
    "delivered": "objects delivered to the nests (count)",
    "delivered_per_robot": "objects delivered per robot (count / robot)",
    "robots": "team size (robots)",
    "steps": "episode length (steps)",
    "scenario": "scenario name",
    "strategy": "strategy name",
    "challenge": "challenge name",
    "topology": "communication structure",
    "messages_sent": "messages sent; a broadcast to k neighbours counts k (count)",
    "messages_received": "messages received (count)",
    "mean_degree": "links held per robot, averaged over robots and steps (links)",
    "detections": "Gama detections, up or down (count)",
    "estimate_spread": "sd across robots of the estimate t_DC, averaged over the episode (steps)",
    "seed": "episode seed",
    "give_ups": "cache activities ended by leaving for the path (count)",
    "abandons": "abandon transitions after failed searches (count)",
    "path_trips": "path traversals (count)",
    "cache_transfers": "objects taken out of a cache (count)",
    "contacts": "robot-robot contact starts (count)",
    "blocked_sightings": "looks at a wanted element hidden by a robot (count)",
    "steps_searching": "robot-steps searching (robot-steps)",
    "steps_queueing": "robot-steps waiting at a busy TAM or landmark (robot-steps)",
    "steps_queueing_tam": "robot-steps waiting at a busy TAM (robot-steps)",
    "steps_queueing_landmark": "robot-steps waiting at a busy path landmark (robot-steps)",
    "steps_in_tam": "robot-steps inside TAMs (robot-steps)",
    "steps_on_path": "robot-steps at a landmark or on the path (robot-steps)",
    "cache_activities": "cache activities (DC, PC) that ended (count)",
    "give_up_share": "share of cache activities that ended in a give-up (0-1)",
    "median_give_up_steps": "median t_M of the give-ups, 0 when none (steps)",
    "mean_cache_activity_steps": "mean duration of the cache activities (steps)",
    "partitioning_share": "mean share of the team partitioning, PS/DC/PC/DN (0-1)",
    "readaptation_steps": "per change of the delay, steps until the share partitioning moved "
                          "half way to its new level; None when it did not (steps)",
    "learning_events": "uses of Eq. 14, own and heard (count)",
    "activity_ends": "activity ends, own experience (count)",
    "substeps": "physics substeps per model step (count)",
    "wall_s": "wall-clock time of the episode, not reproducible (s)",
    "robot_steps_per_s": "robot-steps per wall-clock second (1/s)",
    # Echoed by the Python binding:
    "set": "the scenario overrides given (key=value strings)",
    "schedule": "the cache-delay schedule: [start step, delay] pieces (steps)",
    "change_steps": "the steps at which the cache delay changes (steps)",
    "parameters": "every scenario parameter in force: {dotted key: value}",
}


class Episode(Mapping):
    """One finished episode: a read-only mapping over its summary (`episode["delivered"]`),
    with `.summary` (a dict), `.timeseries()` and `.trace()` (pandas DataFrames).

    Summary keys and units: see `forage.SUMMARY_KEYS`.
    """

    def __init__(self, result: Dict[str, Any], overrides: Sequence[str] = ()):
        summary = dict(result["summary"])
        summary["set"] = list(overrides)
        summary["schedule"] = [list(p) for p in result["schedule"]]
        summary["change_steps"] = list(result["change_steps"])
        summary["parameters"] = dict(result["parameters"])
        self._summary = summary
        self._ts = result["timeseries"]
        self._trace = result["trace"]
        self._traced = bool(result["traced"])
        self._every = result["timeseries_every"]
        self._allocation = result.get("allocation")

    @property
    def summary(self) -> Dict[str, Any]:
        """The summary (a copy): the counters and measures, the overrides (`set`), the
        schedule and its change steps, and every parameter in force (`parameters`)."""
        out = dict(self._summary)
        out["parameters"] = dict(self._summary["parameters"])
        return out

    def __getitem__(self, key: str) -> Any:
        return self._summary[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._summary)

    def __len__(self) -> int:
        return len(self._summary)

    def __repr__(self) -> str:
        s = self._summary
        return (f"<Episode {s['strategy']} {s['topology']} {s['challenge']} {s['robots']} robots "
                f"{s['steps']} steps seed {s['seed']}: delivered {s['delivered']}>")

    @property
    def allocation(self) -> Optional[Dict[str, Any]]:
        """Task allocation (MODEL.md §3): `rooms`, `rates` (percent), `delivered_per_room`,
        `travels`, `failed_travels` (turned back in a hallway), `produced`, `final_robots` and
        `periods` (a list of dicts); None for a task-partitioning episode."""
        return None if self._allocation is None else dict(self._allocation)

    def periods(self) -> pd.DataFrame:
        """Task allocation: one row per closed period of 1,000 steps.

        Returns
        -------
        pandas.DataFrame
            `period`, `end_step`, then per room (by its name) `delivered_<room>` (U_i),
            `robots_<room>` (on its floor), `tam_robots_<room>` (as its TAMs count them),
            `produced_<room>`, and `in_hallways`.

        Raises
        ------
        ForageError
            The episode is not a task-allocation episode.

        Examples
        --------
        >>> forage.run(scenario="allocation-small", strategy="move").periods().columns[:2].tolist()
        ['period', 'end_step']
        """
        import pandas as pd

        if self._allocation is None:
            raise ForageError("periods: this is not a task-allocation episode (its scenario's "
                              "model is partition)", "scenario",
                              ["allocation-small", "allocation-large", "a model = \"allocation\" file"])
        names = self._allocation["rooms"]
        rows = []
        for p in self._allocation["periods"]:
            row = {"period": p["period"], "end_step": p["end_step"]}
            for k, name in enumerate(names):
                row[f"delivered_{name}"] = p["delivered"][k]
                row[f"robots_{name}"] = p["robots"][k]
                row[f"tam_robots_{name}"] = p["tam_robots"][k]
                row[f"produced_{name}"] = p["produced"][k]
            row["in_hallways"] = p["in_hallways"]
            rows.append(row)
        return pd.DataFrame(rows)

    def timeseries(self) -> pd.DataFrame:
        """The time series (a row every `timeseries_every` steps).

        Returns
        -------
        pandas.DataFrame
            `step`, `cache_delay` (steps), `delivered` (so far), `partitioning` (share of the team in
            PS, DC, PC or DN) and the share of the team in each task: `PS`, `DC`, `PC`, `DN`, `S`,
            `H` (task allocation: robots per room too).

        Raises
        ------
        ForageError
            The episode recorded no time series (run it with `timeseries_every=K`).

        Examples
        --------
        >>> forage.run(robots=4, steps=500, timeseries_every=100).timeseries()["step"].tolist()
        [1, 100, 200, 300, 400, 500]
        """
        import pandas as pd

        if self._every is None:
            raise ForageError("timeseries_every: this episode recorded no time series; run it "
                              "with timeseries_every=K", "timeseries_every", ["an integer >= 1"])
        n = float(self._summary["robots"])
        df = pd.DataFrame({k: self._ts[k] for k in ("step", "cache_delay", "delivered")})
        df["partitioning"] = [p / n for p in self._ts["partitioning"]]
        for t in TASKS:
            df[t] = [c / n for c in self._ts[t]]
        # Task allocation: robots per room (floor and TAMs' counts), full sources, hallways.
        for k in ("robots", "tam_robots", "full_sources"):
            for i in range(3):
                col = f"{k}_{i}"
                if col in self._ts:
                    df[col] = self._ts[col]
        if "in_hallways" in self._ts:
            df["in_hallways"] = self._ts["in_hallways"]
        return df

    def trace(self) -> pd.DataFrame:
        """The learning events of the traced robots.

        Returns
        -------
        pandas.DataFrame
            `step`, `robot`, `emitter`, `task`, `pnp`, `gamma`, `detection` ("up", "down" or None),
            `aimed_degree`, `degree`, `t_m`, `began`, `completed`, and the robot's estimates after
            the event: `t_PS`, `t_DC`, `t_PC`, `t_DN`, `t_S`, `t_H` and `t_Phi` = t_S + t_H (steps).

        Raises
        ------
        ForageError
            The episode traced no robot (run it with `robot_trace=True` or a list).

        Examples
        --------
        >>> forage.run(robots=4, steps=2000, topology="gama", robot_trace=[0]).trace()["robot"].unique()
        array([0])
        """
        import pandas as pd

        if not self._traced:
            raise ForageError("robot_trace: this episode traced no robot; run it with "
                              "robot_trace=True or a list of robots", "robot_trace",
                              ["True", "a list of robot indices"])
        df = pd.DataFrame(self._trace)
        df["t_Phi"] = df["t_S"] + df["t_H"]
        order = ["step", "robot", "emitter", "task", "pnp", "gamma", "detection", "aimed_degree",
                 "degree", "t_m", "began", "completed", "t_PS", "t_DC", "t_PC", "t_DN", "t_S",
                 "t_H", "t_Phi"]
        return _schema.integers(_schema.ordered(df, order), ["aimed_degree"])


def run(scenario: str = "partition-sweep", strategy: Optional[str] = None,
        challenge: Optional[str] = None, robots: Optional[int] = None, seed: int = 1,
        steps: Optional[int] = None, topology: Optional[str] = None,
        set: Union[Sequence[str], Mapping[str, Any], None] = None,
        timeseries_every: Optional[int] = 100, robot_trace: Union[bool, Sequence[int], None] = None,
        mcap: Optional[str] = None, record_every: int = 10) -> Episode:
    """Runs one episode, as `forage-cli run` does, and returns it as an `Episode`.

    Parameters
    ----------
    scenario : str, default "partition-sweep"
        A built-in scenario or a TOML path.
    strategy, challenge, topology : str, optional
        Names (`forage.strategies()`, `forage.challenges()`, `forage.topologies()`); the
        scenario's when not given.
    robots : int, optional
        Team size (the scenario's when not given).
    seed : int, default 1
        The episode seed.
    steps : int, optional
        Episode length (the scenario's when not given).
    set : list of str or dict, optional
        Overrides, "key=value" or {key: value} (see `forage.scenario`).
    timeseries_every : int or None, default 100
        A time-series row every K steps (None: none).
    robot_trace : bool or list of int, optional
        True for every robot, or the robots whose learning events to keep.
    mcap : str or os.PathLike, optional
        Record the episode to this MCAP file, a frame every `record_every` steps.
    record_every : int, default 10
        Steps between recorded frames.

    Returns
    -------
    Episode
        `ep["delivered"]`, `ep.summary`, `ep.timeseries()`, `ep.trace()`, `ep.periods()`.

    Raises
    ------
    ForageError
        A bad argument, naming the keyword (`.key`) and what is allowed (`.allowed`).

    Examples
    --------
    >>> ep = forage.run(strategy="m-agu", topology="gama", robots=10, steps=5000)
    >>> ep["delivered"] >= 0
    True
    """
    options = _args.run_options(scenario, strategy, challenge, robots, seed, steps, topology,
                                set, timeseries_every, robot_trace, record_every)
    mcap = _args.path("mcap", mcap)
    if mcap is not None:
        # A recording holds the learning events of the traced robots and the time series.
        if options["robot_trace"] is None:
            options = dict(options, robot_trace=[])
    result = _native.run(options, mcap)
    if mcap is not None and robot_trace in (None, False):
        result["traced"] = False
    return Episode(result, options["set"])


def _configs(configs: Any) -> List[dict]:
    try:
        import pandas as pd

        if isinstance(configs, pd.DataFrame):
            rows = configs.to_dict("records")
            configs = [{k: (None if _isnan(v) else _py(v)) for k, v in r.items()} for r in rows]
    except ImportError:  # pragma: no cover
        pass
    if isinstance(configs, Mapping) or not isinstance(configs, Iterable):
        raise ForageError("configs: a list of dicts of forage.run's keywords, or a DataFrame",
                          "configs", ["a list of dicts", "a DataFrame"])
    configs = list(configs)
    if not configs:
        raise ForageError("configs: is empty (allowed: at least one configuration)", "configs",
                          ["at least one configuration"])
    out = []
    for i, c in enumerate(configs):
        if not isinstance(c, Mapping):
            raise ForageError(f"configs[{i}]: {c!r} is not a dict", "configs", ["a dict"])
        try:
            _args.unknown("forage.run", list(c), _args.RUN_KEYWORDS)
            out.append(_args.run_options(**c))
        except ForageError as e:
            raise ForageError(f"configs[{i}]: {e}", e.key, e.allowed, e.origin) from None
    return out


def _isnan(v: Any) -> bool:
    return isinstance(v, float) and v != v


def _py(v: Any) -> Any:
    """numpy scalars as Python numbers."""
    item = getattr(v, "item", None)
    return item() if callable(item) and not isinstance(v, (list, tuple, str)) else v


def run_many(configs: Any, jobs: Optional[int] = None, progress: Any = False) -> pd.DataFrame:
    """Runs many episodes on rayon (the GIL released), one summary row each, in order.

    Parameters
    ----------
    configs : list of dict or pandas.DataFrame
        `forage.run`'s keywords per episode (a DataFrame's columns are the keywords).
    jobs : int, optional
        Worker threads (None: all cores).
    progress : bool or callable, default False
        True for a bar with rate and ETA (tqdm where installed, else a line on sys.stderr), or a
        callable receiving (done, total) as episodes finish.

    Returns
    -------
    pandas.DataFrame
        One row per configuration: the key columns first, then the measures
        (`forage.SUMMARY_KEYS`), `readaptation_1`, ... as numbers.

    Raises
    ------
    ForageError
        A bad configuration, naming its index (`configs[3]: ...`).
    KeyboardInterrupt
        A Ctrl-C: it stops within about a second.

    Examples
    --------
    >>> df = forage.run_many([dict(robots=4, steps=300, seed=s) for s in range(4)])
    >>> len(df)
    4
    """
    import pandas as pd

    options = _configs(configs)
    jobs = _args.jobs(jobs)
    results = _native.run_many(options, jobs, _progress.handler("progress", progress))
    rows = []
    for o, r in zip(options, results):
        row = dict(r["summary"])
        row["set"] = ";".join(o["set"])
        row["change_steps"] = ";".join(str(c) for c in r["change_steps"])
        rows.append(row)
    df = pd.DataFrame(rows)
    # Key columns first, then the measures in SUMMARY_KEYS' order; readaptation as numbers.
    df = _schema.ordered(df, list(_schema.KEYS) + [k for k in SUMMARY_KEYS if k not in _schema.KEYS])
    return _schema.readaptation(df)


def _keys_doc() -> str:
    # Indented as the docstrings' own lines, so that inspect.getdoc dedents them all alike.
    return "\n\n    Notes\n    -----\n    Summary keys (units):\n\n" + "\n".join(
        f"        {k}: {v}" for k, v in SUMMARY_KEYS.items())


# The docstrings list every summary key with its unit (one definition: SUMMARY_KEYS).
for _f in (run, Episode):
    _f.__doc__ = (_f.__doc__ or "").rstrip() + _keys_doc()
