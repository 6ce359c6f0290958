"""`forage.sweep` (a sweep folder of forage-lab, in-process or through an executor) and
`forage.borda` (the Borda count of any DataFrame of episodes)."""

from __future__ import annotations

import io
import os
import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Literal, Mapping, Optional, Sequence, Union, overload

import numpy as np

from . import _args, _native, _progress, _schema
from ._errors import ForageError

if TYPE_CHECKING:
    import numpy as np
    import pandas as pd

    from ._allocation import AllocationSweep

def sweep_defaults(scenario: Optional[str] = None) -> Dict[str, Any]:
    """What `forage.sweep` runs where a keyword is not given, as forage-lab holds it.

    Parameters
    ----------
    scenario : str, optional
        The scenario whose sweep to describe (None: the default one, partition-sweep).

    Returns
    -------
    dict
        {"kind": "partition" or "allocation", "grid": the grid (strategies, topologies, robots,
        challenges, reps, seed, ...), "bootstrap": a topology sweep's resamples}; the same
        defaults as `forage-cli sweep`.

    Raises
    ------
    ForageError
        An unknown scenario.

    Examples
    --------
    >>> forage.sweep_defaults()["grid"]["reps"]
    20
    """
    return _native.sweep_defaults(_args.text("scenario", scenario, none=True))


_RANK_WORDS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth",
               "ninth", "tenth")


def _rank_word(i: int) -> str:
    return _RANK_WORDS[i] if i < len(_RANK_WORDS) else f"rank_{i + 1}"


def borda_columns(t: pd.DataFrame) -> pd.DataFrame:
    """A `borda.csv` table with a rank column per structure (the file has at least five) and
    float `points` and `links_held`: what `Sweep.borda()` and `forage.plot.borda` show."""
    n = int(t["topology"].nunique()) if "topology" in t.columns else 0
    extra = [c for c in t.columns[2:] if c in _RANK_WORDS[n:]]
    t = t.drop(columns=extra)
    for c in ("points", "links_held"):
        if c in t.columns:
            t[c] = t[c].astype(float)
    return t


def grid_columns(df: pd.DataFrame) -> List[str]:
    """A sweep frame's grid keys: the columns between `robots` and `strategy`, where
    `Sweep.episodes` and `.timeseries` put them (none when the frame has not both)."""
    cols = [str(c) for c in df.columns]
    if "robots" in cols and "strategy" in cols and cols.index("robots") < cols.index("strategy"):
        return cols[cols.index("robots") + 1:cols.index("strategy")]
    return []


class Sweep:
    """A finished sweep: `.episodes` (the rows of `episodes.csv` as a DataFrame), `.timeseries`
    (the folder's `timeseries.csv.gz`, long format: one row per episode and recorded step, the
    episode's key columns first; None for a sweep made without `timeseries_every`), `.borda()`
    (the Borda tables of `borda.csv`), `.borda_md` (`borda.md`), `.folder` (the sweep folder,
    None for a temporary one), `.grid` (`grid.json`), `.to_xarray()`.

    `.timeseries` columns after the key and `step`: `cache_delay` (steps), `delivered` (so far),
    `partitioning` and `PS`, `DC`, `PC`, `DN`, `S`, `H` (shares of the team; the file holds the
    robot counts), then the team's learning: `t_PS` ... `t_H` (the mean estimate of each
    activity over the robots that learned it, steps), `t_DC_sd` (its spread across the team),
    `degree` and `aimed_degree` (links per robot held and aimed for)."""

    def __init__(self, episodes, timeseries, borda_table, borda_md: str, folder: Optional[str],
                 grid: Dict[str, Any], ran: int):
        self.episodes = episodes
        self.timeseries = timeseries
        self._borda = borda_table
        self.borda_md = borda_md
        self.folder = folder
        self.grid = grid
        self.ran = ran

    @property
    def dir(self) -> Optional[str]:
        """The former name of `.folder` (it shadowed the built-in `dir`), kept for old scripts."""
        warnings.warn("Sweep.dir is now Sweep.folder", DeprecationWarning, stacklevel=2)
        return self.folder

    def borda(self) -> pd.DataFrame:
        """The Borda tables of the sweep (`borda.csv`).

        Returns
        -------
        pandas.DataFrame
            Per strategy and over all (`strategy` = "all"): each structure's rank counts (`first`,
            `second`, ..., one column per structure), `points` (float) and `links_held`; the same as
            `forage.borda(sw.episodes)`.

        Raises
        ------
        ForageError
            Never for a finished sweep; listed for the API's uniformity.

        Examples
        --------
        >>> sw.borda()[sw.borda()["strategy"] == "all"]["points"].sum() > 0
        True
        """
        return borda_columns(self._borda.copy())

    def to_xarray(self) -> Any:
        """The sweep as an xarray Dataset over the grid's dimensions.

        Returns
        -------
        xarray.Dataset
            Every numeric measure of `.episodes` over the dimensions `challenge`, `robots`, the
            grid's keys, `strategy`, `topology`, `rep` (NaN where a combination has no episode,
            such as the baselines' cells); with a time series, its columns too, named `ts_<column>`,
            over those dimensions and `step`.

        Raises
        ------
        ForageError
            xarray is not installed (`pip install xarray`).

        Examples
        --------
        >>> ds = sw.to_xarray()
        >>> ds["delivered"].mean("rep").sel(topology="gama")  # doctest: +SKIP
        """
        try:
            import xarray as xr
        except ImportError:
            raise ForageError("to_xarray: needs xarray (pip install xarray)", "xarray",
                              ["xarray installed"]) from None
        import pandas as pd

        dims = ["challenge", "robots"] + [k for k, _ in self.grid["grid"]] + [
            "strategy", "topology", "rep"]
        eps = self.episodes
        measures = [c for c in eps.columns
                    if c not in dims and pd.api.types.is_numeric_dtype(eps[c])]
        ds = xr.Dataset.from_dataframe(eps.set_index(dims)[measures])
        if self.timeseries is not None and len(self.timeseries):
            ts = self.timeseries.set_index(dims + ["step"])
            ts = ts[[c for c in ts.columns if pd.api.types.is_numeric_dtype(ts[c])]]
            ds = xr.merge([ds, xr.Dataset.from_dataframe(ts.add_prefix("ts_"))])
        ds.attrs.update(scenario=self.grid["scenario"], seed=self.grid["seed"],
                        folder=str(self.folder or ""))
        return ds

    def verify(self, sample: Any = 20, jobs: Any = None) -> Dict[str, Any]:
        """Checks the finished folder as `forage-cli sweep --verify` does.

        Parameters
        ----------
        sample : int or "all", default 20
            How many rows to run again (a seeded sample), or every row.
        jobs : int, optional
            Worker threads (None: all cores).

        Returns
        -------
        dict
            {"ok", "rows", "rerun", "problems" (line, key, reason), "differ" (line, key, columns),
            "report"}: every row of `episodes.csv` against its digest, then the sample re-run and
            compared byte for byte.

        Raises
        ------
        ForageError
            A sweep in a temporary folder (nothing left to verify), or a bad argument.

        Examples
        --------
        >>> sw.verify(sample=5)["ok"]
        True
        """
        return verify(self.folder, sample=sample, jobs=jobs)

    def __repr__(self) -> str:
        return f"<Sweep {len(self.episodes)} episodes in {self.folder or 'a temporary folder'}>"


def verify(out: Any, sample: Any = 20, jobs: Any = None) -> Dict[str, Any]:
    """Checks a finished sweep folder, as `forage-cli sweep --verify OUT --sample N` does.

    Parameters
    ----------
    out : str or os.PathLike
        The sweep folder.
    sample : int or "all", default 20
        How many rows to run again (a seeded sample), or every row.
    jobs : int, optional
        Worker threads (None: all cores).

    Returns
    -------
    dict
        {"ok", "rows", "rerun", "problems" (line, key, reason), "differ" (line, key, columns),
        "report"}.

    Raises
    ------
    ForageError
        Not a finished sweep folder, or a bad argument.

    Examples
    --------
    >>> forage.verify("runs/s", sample=5)["ok"]
    True
    """
    if out is None:
        raise ForageError("out: a sweep in a temporary folder is gone; sweep with out= to verify",
                          "out", ["a sweep folder"])
    folder = _args.path("out", out, none=False)
    if isinstance(sample, str) and sample == "all":
        n = None
    else:
        n = _args.integer("sample", sample, 0, 1_000_000)
    jobs = _args.jobs(jobs)
    return _native.sweep_verify(folder, n, jobs)


def _grid(grid: Any) -> List[list]:
    if grid is None:
        return []
    if not isinstance(grid, Mapping):
        raise ForageError("grid: a dict {scenario key: [values]}", "grid",
                          ["a dict {scenario key: [values]}"])
    out = []
    for k, values in grid.items():
        if not isinstance(k, str) or not k:
            raise ForageError(f"grid: {k!r} is not a scenario key", "grid", ["a scenario key"])
        seq = _args.sequence(values)
        values = [values] if seq is None else seq
        _args.text("grid", k)
        values = [_args.text("grid", _args._toml(v)) for v in values]
        if not values:
            raise ForageError(f"grid: `{k}` has no values (allowed: a list of at least one "
                              "value)", "grid", ["a list of at least one value"])
        out.append([k, values])
    return out


def _read_csv(path: str, key: str = "out"):
    import pandas as pd

    _args.regular_file(key, path)
    # Keep every field as written (readaptation_steps is text; numbers stay numbers).
    return pd.read_csv(path, dtype={"readaptation_steps": str}, keep_default_na=False,
                       float_precision="round_trip")


@overload
def sweep(strategies: Union[str, Sequence[str], None] = None,
          topologies: Union[str, Sequence[str], None] = None,
          robots: Union[int, Sequence[int], "np.ndarray", "pd.Series", "pd.Index", range, None] = None,
          challenges: Union[str, Sequence[str], None] = None,
          reps: Optional[int] = None, seed: Optional[int] = None,
          grid: Optional[Mapping[str, Any]] = None, baselines: Optional[bool] = None,
          out: Union[str, "os.PathLike[str]", None] = None, resume: bool = False, executor: Any = None, *,
          scenario: Literal["allocation-small", "allocation-large"], steps: Optional[int] = None,
          set: Union[Sequence[str], Mapping[str, Any], None] = None, jobs: Optional[int] = None,
          timeseries_every: Optional[int] = None, progress: Any = False,
          bootstrap: Optional[int] = None, points: Optional[Sequence[float]] = None,
          curves: Optional[str] = None) -> "AllocationSweep": ...
@overload
def sweep(strategies: Union[str, Sequence[str], None] = None,
          topologies: Union[str, Sequence[str], None] = None,
          robots: Union[int, Sequence[int], "np.ndarray", "pd.Series", "pd.Index", range, None] = None,
          challenges: Union[str, Sequence[str], None] = None,
          reps: Optional[int] = None, seed: Optional[int] = None,
          grid: Optional[Mapping[str, Any]] = None, baselines: Optional[bool] = None,
          out: Union[str, "os.PathLike[str]", None] = None, resume: Literal[False] = False, executor: Any = None, *,
          scenario: Optional[Literal["partition-sweep", "partition-small", "partition-large",
                                    "partition-scale"]] = None, steps: Optional[int] = None,
          set: Union[Sequence[str], Mapping[str, Any], None] = None, jobs: Optional[int] = None,
          timeseries_every: Optional[int] = None, progress: Any = False,
          bootstrap: Optional[int] = None, points: Optional[Sequence[float]] = None,
          curves: Optional[str] = None) -> Sweep: ...
@overload
def sweep(strategies: Union[str, Sequence[str], None] = None,
          topologies: Union[str, Sequence[str], None] = None,
          robots: Union[int, Sequence[int], "np.ndarray", "pd.Series", "pd.Index", range, None] = None,
          challenges: Union[str, Sequence[str], None] = None,
          reps: Optional[int] = None, seed: Optional[int] = None,
          grid: Optional[Mapping[str, Any]] = None, baselines: Optional[bool] = None,
          out: Union[str, "os.PathLike[str]", None] = None, resume: bool = False, executor: Any = None, *,
          scenario: Optional[str] = None, steps: Optional[int] = None,
          set: Union[Sequence[str], Mapping[str, Any], None] = None, jobs: Optional[int] = None,
          timeseries_every: Optional[int] = None, progress: Any = False,
          bootstrap: Optional[int] = None, points: Optional[Sequence[float]] = None,
          curves: Optional[str] = None) -> Union[Sweep, "AllocationSweep"]: ...
def sweep(strategies: Union[str, Sequence[str], None] = None,
          topologies: Union[str, Sequence[str], None] = None,
          robots: Union[int, Sequence[int], "np.ndarray", "pd.Series", "pd.Index", range, None] = None,
          challenges: Union[str, Sequence[str], None] = None,
          reps: Optional[int] = None, seed: Optional[int] = None,
          grid: Optional[Mapping[str, Any]] = None, baselines: Optional[bool] = None,
          out: Union[str, "os.PathLike[str]", None] = None, resume: bool = False, executor: Any = None, *,
          scenario: Optional[str] = None, steps: Optional[int] = None,
          set: Union[Sequence[str], Mapping[str, Any], None] = None, jobs: Optional[int] = None,
          timeseries_every: Optional[int] = None, progress: Any = False,
          bootstrap: Optional[int] = None, points: Optional[Sequence[float]] = None,
          curves: Optional[str] = None) -> Union[Sweep, "AllocationSweep"]:
    """Runs a sweep through forage-lab's entry point and returns it.

    The topology sweep (MODEL.md §4): `strategies` x `topologies` x `robots` x `challenges` x
    `reps` replicates with paired seeds, `grid` extra dimensions; an allocation `scenario`
    (allocation-small, allocation-large) runs the task-allocation comparison instead (`strategies`
    x `topologies` x `reps` against the optimum of `curves`). A keyword not given takes
    forage-lab's default, the CLI's (`forage.sweep_defaults()`).

    Parameters
    ----------
    strategies, topologies, challenges : str or list of str, optional
        Names (`challenges="all"`: every built-in one). numpy arrays and Series are lists.
    robots : int or list of int, optional
        Team sizes (a range, numpy array or Series too).
    reps, seed, steps : int, optional
        Replicates per cell, the sweep seed, the episode length.
    grid : dict, optional
        Extra dimensions {scenario key: [values]}.
    baselines : bool, optional
        Add always and never under constant-short (the switching reference).
    out : str or os.PathLike, optional
        The sweep folder (the one `forage-cli sweep --out` writes, byte for byte); None: a
        temporary folder.
    resume : bool, default False
        Continue the sweep saved in `out` (its grid; keywords given must agree).
    executor : concurrent.futures.Executor, optional
        Runs the cells (a Dask `Client.get_executor()`); None: in-process on rayon.
    scenario : str, optional
        A built-in scenario or a TOML path.
    set : list of str or dict, optional
        Overrides of the scenario.
    jobs : int, optional
        Worker threads in-process (None: all cores).
    timeseries_every : int, optional
        Keep each episode's time series and learning, a row every this many steps, in the
        folder's `timeseries.csv.gz` (`.timeseries`, `.to_xarray()`); a resume keeps the
        folder's interval (given again, it must be the same).
    progress : bool or callable, default False
        True: a bar with rate and ETA through sys.stderr; a callable gets (done, total).
    bootstrap : int, optional
        Resamples of the Borda winner (default 1,000).
    points : list of float, optional
        Borda points by rank (default the thesis's).
    curves : str, optional
        The curves CSV an allocation sweep measures its distances to.

    Returns
    -------
    Sweep or AllocationSweep
        A `Sweep` (`.episodes`, `.borda()`, `.timeseries`, `.folder`) for a topology sweep, an
        `AllocationSweep` (`.episodes`, `.table()`, `.optimum`) for an allocation scenario.

    Raises
    ------
    ForageError
        A bad keyword (naming it), a keyword the sweep does not take, a resume whose values differ
        from the folder's; nothing is written then.
    KeyboardInterrupt
        A Ctrl-C: the sweep stops within about a second, its finished rows kept in the folder's
        journal; `resume=True` continues it.

    Examples
    --------
    >>> sw = forage.sweep(strategies=["m-agu", "greedy"], robots=[10, 20], reps=5, out="runs/py")
    >>> sw.episodes.groupby(["strategy", "topology"])["delivered"].mean()  # doctest: +SKIP
    """
    import pandas as pd

    # Every keyword is checked before a folder is made (a refused call changes no file).
    resume = _args.flag("resume", resume)
    progress = _progress.handler("progress", progress)
    out = _args.path("out", out)
    if resume and out is None:
        raise ForageError("out: resume=True needs the folder of the sweep to continue", "out",
                          ["a sweep folder"])
    jobs = _args.jobs(jobs)
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ForageError("executor: not a concurrent.futures.Executor (no submit)", "executor",
                          ["None", "a concurrent.futures.Executor"])
    opt = lambda v, f: None if v is None else f(v)  # noqa: E731
    request = {
        "scenario": _args.text("scenario", scenario, none=True),
        "set": opt(set, _args.overrides),
        "strategies": opt(strategies, lambda v: _args.texts("strategies", v)),
        "topologies": opt(topologies, lambda v: _args.texts("topologies", v)),
        "robots": opt(robots, lambda v: _args.integers("robots", v, 1, _args.U32)),
        "challenges": opt(challenges, lambda v: _args.texts("challenges", v)),
        "reps": _args.integer("reps", reps, 0, _args.U64, none=True),
        "steps": _args.integer("steps", steps, 1, _args.U64, none=True),
        "seed": _args.integer("seed", seed, 0, _args.U64, none=True),
        "grid": opt(grid, lambda v: [tuple(d) for d in _grid(v)]),
        "baselines": opt(baselines, lambda v: _args.flag("baselines", v)),
        "bootstrap": _args.integer("bootstrap", bootstrap, 0, _args.U64, none=True),
        "points": _args.points(points),
        "curves": _args.path("curves", curves),
        "timeseries_every": _args.integer("timeseries_every", timeseries_every, 1, _args.U64,
                                          none=True),
    }
    given = {k: v for k, v in dict(scenario=scenario, strategies=strategies,
                                    topologies=topologies, robots=robots, challenges=challenges,
                                    reps=reps, seed=seed, grid=grid, baselines=baselines,
                                    steps=steps, set=set, curves=curves,
                                    timeseries_every=timeseries_every).items() if v is not None}
    command = _args.command("forage.sweep", given)
    with _args.sweep_folder(out, "forage-sweep-") as folder:
        r = _native.sweep_run(request, folder, resume, jobs, executor, progress, command)
        if r["kind"] == "allocation":
            from ._allocation import AllocationSweep

            result = AllocationSweep(r)
            result.folder = out
            return result
        episodes = _schema.readaptation(_read_csv(os.path.join(folder, "episodes.csv")))
        table = pd.read_csv(_args.regular_file("out", os.path.join(folder, "borda.csv")),
                            float_precision="round_trip")
        saved = _native.grid_of(folder)
        grid_saved = saved["grid"]
        # The order borda.csv breaks ties by, for forage.borda of these episodes.
        episodes.attrs["candidate_order"] = list(saved["candidate_order"])
        timeseries = _read_timeseries(folder, grid_saved)
    return Sweep(episodes, timeseries, table, r["borda_md"], out, grid_saved, r["ran"])


#: The activities whose robot counts the time series holds, in MODEL.md's order.
_TASKS = ("PS", "DC", "PC", "DN", "S", "H")


def _read_timeseries(folder: str, grid: Dict[str, Any]):
    """The folder's `timeseries.csv.gz` (None for a grid that keeps none), with `partitioning`
    and the robots per activity as shares of the team, as `Episode.timeseries()` gives them."""
    import pandas as pd

    path = os.path.join(folder, "timeseries.csv.gz")
    if grid.get("timeseries_every") is None:
        return None
    _args.regular_file("out", path)
    df = pd.read_csv(path, compression="gzip", keep_default_na=False,
                     float_precision="round_trip")
    n = df["robots"].astype(float)
    for c in ("partitioning",) + _TASKS:
        df[c] = df[c] / n
    return df


def _run_cell(cell: Dict[str, Any]) -> Dict[str, Any]:
    """One cell of a sweep, run here: what an executor runs (picklable by reference)."""
    from ._executor import run_cell

    return run_cell(cell)


def _rankable(df, by, candidates) -> bool:
    """Whether a cell of `df` (its rows grouped by `by`) holds two or more candidates; `True`
    where a column is unknown, so that the call that refuses it is made."""
    if candidates not in df.columns or any(b not in df.columns for b in by):
        return True
    if not by:
        return df[candidates].nunique() >= 2
    return bool((df.groupby(list(by))[candidates].nunique() >= 2).any())


def borda(episodes, measure: str = "delivered", candidates: str = "topology",
          by: Optional[Sequence[str]] = None, cost: Optional[str] = None,
          points: Optional[Sequence[float]] = None, order: Optional[Sequence[str]] = None,
          per: Optional[str] = "strategy") -> pd.DataFrame:
    """The Borda count (forage-lab's) of a DataFrame of episodes.

    In each cell (a group of the `by` columns) the `candidates` are ranked by their mean
    `measure`, ties broken by mean `cost` (default: links held, mean_degree * robots / 2, where
    those columns are there), then by `order` (default: the order they first appear); cells with
    fewer than two candidates are not ranked.

    Parameters
    ----------
    episodes : pandas.DataFrame
        Episodes (e.g. `Sweep.episodes`).
    measure : str, default "delivered"
        The column ranked (higher is better).
    candidates : str, default "topology"
        The column of the candidates.
    by : list of str, default ("challenge", "robots")
        The columns that make one cell (for `Sweep.episodes`: robots, the grid's keys and
        challenge, taken in borda.csv's order of cells).
    cost : str, optional
        The tie-break column (the cheaper first).
    points : list of float, optional
        Points by rank (default 4/3/2/0/0 for five candidates, 3/2/1/0 for four).
    order : list of str, optional
        The last tie-break (default: the sweep's order of structures for `Sweep.episodes`,
        which carries it in `.attrs["candidate_order"]`, as `borda.csv`; else the candidates'
        order of first appearance).
    per : str or None, default "strategy"
        The standings of each value of this column (where the frame has it and it is neither
        the candidates nor in `by`), then the pooled ones under "all"; None: pooled only.

    Returns
    -------
    pandas.DataFrame
        The standings, best first: (`per`,) the candidate, its rank counts (`first`, `second`,
        ..., one per candidate), `points` (float) and the mean cost (`links_held`).

    Raises
    ------
    ForageError
        Not a DataFrame, an unknown column, a NaN measure, a duplicate episode, no cell to rank.

    Examples
    --------
    >>> forage.borda(sw.episodes).equals(sw.borda())  # doctest: +SKIP
    True
    """
    import pandas as pd

    if (order is None and candidates == "topology" and isinstance(episodes, pd.DataFrame)
            and isinstance(episodes.attrs.get("candidate_order"), list)):
        # A sweep's episodes: ties broken in the grid's order of structures, as borda.csv.
        order = episodes.attrs["candidate_order"]
    if by is None and isinstance(episodes, pd.DataFrame):
        # A sweep's cells: robots, its grid keys (the columns between robots and strategy,
        # where `Sweep.episodes` puts them) and challenge, in forage-lab's order of a cell's key,
        # the grid's values as text: a candidate's costs are then added over its cells in
        # borda.csv's order, bit for bit.
        cols = [str(c) for c in episodes.columns]
        grid = grid_columns(episodes)
        by = [c for c in ("robots",) if c in cols] + grid + [
            c for c in ("challenge",) if c in cols]
        if grid:
            episodes = episodes.copy()
            for key in grid:
                episodes[key] = episodes[key].map(str)
    elif by is None:
        by = ["challenge", "robots"]
    if per is not None and not isinstance(per, str):
        raise ForageError(f"per: {per!r} is not a column name", "per",
                          ["None", "a column name"])
    listed = isinstance(by, (str, list, tuple))
    by_names = ([by] if isinstance(by, str) else list(by)) if listed else []
    if (per is not None and isinstance(episodes, pd.DataFrame) and per in episodes.columns and per != candidates and per not in by_names):
        # A `by` that is not a list goes through as given: the pooled call refuses it.
        parts = []
        for value, group in episodes.groupby(per, sort=False):
            if listed and not _rankable(group, by_names, candidates):
                # One candidate in every cell (a baseline strategy): nothing to rank, as
                # borda.csv ranks it not.
                continue
            t = borda(group, measure, candidates, by_names if listed else by, cost, points,
                      order, per=None)
            t.insert(0, per, value)
            parts.append(t)
        # The pooled cells by `per` first, as forage-lab's key puts the strategy first.
        pooled = borda(episodes, measure, candidates, [per] + by_names if listed else by, cost,
                       points, order, per=None)
        pooled.insert(0, per, "all")
        parts.append(pooled)
        # The pooled standings have every rank column; a value with fewer candidates has 0s.
        out = pd.concat(parts, ignore_index=True)[list(pooled.columns)]
        rank_columns = [c for c in pooled.columns if c in _RANK_WORDS]
        out[rank_columns] = out[rank_columns].fillna(0).astype("int64")
        return out

    if not isinstance(episodes, pd.DataFrame):
        raise ForageError("episodes: a DataFrame of episodes (e.g. Sweep.episodes)", "episodes",
                          ["a DataFrame"])
    if episodes.empty:
        raise ForageError("episodes: has no rows (allowed: a DataFrame of episodes)", "episodes",
                          ["a DataFrame with at least one row"])
    columns = [str(c) for c in episodes.columns]
    if isinstance(by, str):
        by = [by]
    elif isinstance(by, (list, tuple)):
        by = list(by)
    else:
        raise ForageError(f"by: {by!r} is not a column name or a list of them", "by", columns)
    for key, col in [("measure", measure), ("candidates", candidates)] + [("by", b) for b in by]:
        if not isinstance(col, str) or col not in episodes.columns:
            raise ForageError(f"{key}: {col!r} is not a column of episodes", key, columns)
    if candidates in by or len(set(by)) != len(by):
        raise ForageError(f"by: {by!r} repeats a column or holds the candidates' column "
                          f"{candidates!r}", "by", [c for c in columns if c != candidates])
    if cost is not None and (not isinstance(cost, str) or cost not in episodes.columns):
        raise ForageError(f"cost: {cost!r} is not a column of episodes", "cost", columns)
    points = _args.points(points)
    if order is not None and not isinstance(order, (list, tuple)):
        raise ForageError(f"order: {order!r} is not a list of candidates", "order",
                          ["a list of candidates"])
    df = episodes.copy()
    if cost is None:
        if "mean_degree" in df.columns and "robots" in df.columns:
            df["_cost"] = _finite_column(df, "mean_degree", "episodes") * \
                _finite_column(df, "robots", "episodes") / 2.0
        else:
            df["_cost"] = 0.0
    else:
        df["_cost"] = _finite_column(df, cost, "cost")
    df[measure] = _finite_column(df, measure, "measure")
    for col in [candidates] + by:
        if df[col].isna().any():
            row = df.index[df[col].isna()][0]
            raise ForageError(f"episodes: column {col!r} is empty at row {row!r} (a cell's key "
                              "cannot be missing)", "episodes", ["a key in every row"])
    _refuse_duplicates(df, by, candidates)
    if order is None:
        order = list(dict.fromkeys(str(c) for c in df[candidates]))
    cells = []
    groups = df.groupby(by, sort=True) if by else [((), df)]
    for _, g in groups:
        if "rep" in g.columns:
            g = g.sort_values("rep", kind="stable")
        m = g.groupby(candidates, sort=True).agg(mean=(measure, _sequential_mean),
                                                 cost=("_cost", _sequential_mean))
        if len(m) >= 2:
            cells.append([(str(c), float(r["mean"]), float(r["cost"])) for c, r in m.iterrows()])
    if not cells:
        raise ForageError("episodes: no cell with two or more candidates to rank", "episodes",
                          ["a DataFrame with at least two candidates in a cell"])
    standings = _native.borda_standings(cells, points, [str(o) for o in order])
    ranks = max(len(s[1]) for s in standings)
    rows = []
    for cand, counts, pts, c in standings:
        row = {candidates: cand}
        for i in range(ranks):
            row[_rank_word(i)] = int(counts[i]) if i < len(counts) else 0
        row["points"] = float(pts)
        row["links_held" if cost is None else cost] = c
        rows.append(row)
    return pd.DataFrame(rows)


def _sequential_mean(x) -> float:
    """The mean with the values added one after the other in their order, as forage-lab's Borda
    count adds them (by replicate), so that `forage.borda` gives `borda.csv`'s numbers bit for
    bit (pandas' mean adds pairwise)."""
    a = np.asarray(x, dtype=float)
    return float(np.add.accumulate(a)[-1] / len(a))


def _finite_column(df, col: str, key: str):
    """The column `col` of `df` as floats. A column that is not numeric is refused under `key`
    (the keyword that chose it: `measure`, `cost`; `episodes` for the default cost's columns),
    a NaN or infinite value under `episodes` (the frame holds it)."""
    import pandas as pd

    raw = df[col]
    kind = raw.dtype.kind
    values = pd.to_numeric(raw, errors="coerce") if kind == "O" else raw
    if kind not in "iufO" or (values.isna() & raw.notna()).any():
        raise ForageError(f"{key}: column {col!r} of episodes is not numeric", key,
                          ["a column of finite numbers"])
    values = values.astype(float)
    bad = ~np.isfinite(values.to_numpy())
    if bad.any():
        i = int(bad.argmax())
        raise ForageError(f"episodes: column {col!r} holds {float(values.iloc[i])!r} at row "
                          f"{df.index[i]!r} (allowed: finite numbers)", "episodes",
                          ["finite numbers in the measure and cost columns"])
    return values


#: The columns that tell one episode of a cell from another (`episodes.csv`'s key: the grid's
#: dimensions are dotted scenario keys).
_IDENTITY = ("scenario", "strategy", "rep", "seed")


def _refuse_duplicates(df, by: List[str], candidates: str) -> None:
    """Refuses two rows of one episode: the same `by`, `candidates`, scenario, grid values,
    strategy and replicate (`rep` or `seed`). A frame without `rep` and `seed` cannot tell
    replicates apart and is not checked."""
    if "rep" not in df.columns and "seed" not in df.columns:
        return
    key = list(dict.fromkeys(by + [candidates] + [c for c in df.columns if isinstance(c, str)
                                                  and (c in _IDENTITY or "." in c)]))
    again = df.duplicated(subset=key, keep="first").to_numpy()
    if again.any():
        j = int(again.argmax())
        same = (df[key] == df[key].iloc[j]).all(axis=1).to_numpy()
        i = int(same.argmax())
        # numpy's scalars as Python's (np.int64(3) reads as 3).
        rows = [getattr(x, "item", lambda x=x: x)() for x in (df.index[i], df.index[j])]
        raise ForageError(f"episodes: rows {rows[0]!r} and {rows[1]!r} are the same episode "
                          f"(the same {', '.join(map(str, key))}); a cell counts each episode "
                          "once", "episodes", ["one row per episode"])
