"""Figures (matplotlib), each from a finished sweep folder (a path or a `Sweep`) or from
`Episode` objects:

- `partitioning`: the share of robots partitioning over time per strategy, the schedule's
  long cache delay shaded (the thesis's Fig. 30);
- `robot_trace`: one robot's PnP, gamma with its detections, and aimed / realised degree over
  its learning events (Fig. 33);
- `borda`: the Borda tables (structures x rank counts, with points);
- `delivered`: delivered objects per structure and team size with 95% intervals;
- `decision`: P? and the give-up curves of the strategies under both readings (Fig. 19);
- `allocation`: the task-allocation comparison (delivered and final distance per strategy
  and structure) from an `AllocationSweep`;
- `curves`: the diminishing returns f(r) and s(r) per production rate with their SEs and
  concave envelopes (the thesis's Fig. 22);
- `rooms`: the robots per room over the periods of allocation episodes, the optimum dashed.

Every function returns a `matplotlib.figure.Figure` (no pyplot state: it works under any
backend); `fig.savefig(path)` writes it. Figures from a sweep folder that need time series
or traces re-run the folder's own cells (the same paired seeds), since a sweep folder keeps
only per-episode rows.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _args, _native
from ._episode import TASKS, Episode
from ._errors import ForageError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

Source = Any


def _short(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."


def _figure(w: float, h: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(w, h), layout="constrained")


def _folder(source: Source) -> Optional[str]:
    from ._sweep import Sweep

    if isinstance(source, Sweep):
        if source.folder is None:
            return None
        return source.folder
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source)
    return None


def _episodes(source: Source):
    """The episode rows of a source: a folder, a Sweep, a DataFrame or Episodes."""
    import pandas as pd

    from ._sweep import Sweep, _read_csv

    if isinstance(source, Sweep):
        return source.episodes
    if isinstance(source, pd.DataFrame):
        return source
    folder = _folder(source)
    if folder is not None:
        path = os.path.join(folder, "episodes.csv")
        if not os.path.exists(path):
            raise ForageError(f"source: {folder} holds no episodes.csv (a finished sweep folder)",
                              "source", ["a finished sweep folder", "a Sweep", "Episodes"])
        return _read_csv(path, "source")
    eps = _episode_list(source)
    rows = []
    for e in eps:
        row = {k: v for k, v in e.summary.items() if k not in ("parameters", "schedule")}
        row["rep"] = row["seed"]
        rows.append(row)
    return pd.DataFrame(rows)


def _episode_list(source: Source,
                  instead: str = "run it with out=DIR and pass it") -> List[Episode]:
    """The Episodes of `source`; a Sweep here is one whose folder is gone: the error says what
    to pass `instead`."""
    from ._sweep import Sweep

    if isinstance(source, Episode):
        return [source]
    if isinstance(source, (list, tuple)) and source and all(isinstance(e, Episode) for e in source):
        return list(source)
    if isinstance(source, Sweep):
        raise ForageError("source: this Sweep ran in a temporary folder (out=None), which is "
                          f"gone, and the figure reads the folder: {instead}", "source",
                          ["a Sweep run with out=DIR", "a sweep folder", "a list of Episodes"])
    raise ForageError("source: a sweep folder, a Sweep or a list of Episodes", "source",
                      ["a sweep folder", "a Sweep", "a list of Episodes"])


def _grid(folder: str) -> Dict[str, Any]:
    try:
        return _native.grid_of(folder)["grid"]
    except ForageError as e:
        raise _args.renamed(e, "out", "source") from None


def _pick(values: Sequence[Any], want: Any, prefer: Sequence[Any] = ()) -> Any:
    if want is not None:
        return want
    for p in prefer:
        if p in values:
            return p
    return values[len(values) // 2] if values else None


def _cells(folder: str, every: Optional[int], **match: Any) -> List[dict]:
    try:
        cells = _native.folder_cells(folder, every)
    except ForageError as e:
        raise _args.renamed(e, "out", "source") from None
    return [c for c in cells if all(c["key"][k] == v for k, v in match.items() if v is not None)]


def _shade(ax, schedule: Sequence[Sequence[int]], steps: int, label: bool = True) -> None:
    """Shades the pieces of the schedule with the longest delay."""
    if not schedule:
        return
    delays = [d for _, d in schedule]
    long = max(delays)
    if long == min(delays):
        return
    first = True
    for i, (start, d) in enumerate(schedule):
        end = schedule[i + 1][0] if i + 1 < len(schedule) else steps
        if d == long and end > start:
            ax.axvspan(start, min(end, steps), color="0.85", zorder=0,
                       label=f"cache delay {long} steps" if first and label else None)
            first = False


def partitioning(source: Source, robots: Optional[int] = None, topology: Optional[str] = None,
                 challenge: Optional[str] = None, reps: int = 3, every: int = 50,
                 grid: Optional[Dict[str, Any]] = None) -> Figure:
    """The share of robots partitioning (PS, DC, PC, DN) over time, one line per strategy: Fig. 30.

    Parameters
    ----------
    source : Sweep, sweep folder path, Episode or list of Episodes
        From Episodes (with time series): grouped by strategy. From a sweep folder: the first
        `reps` replicates of each strategy re-run with a time series every `every` steps (a
        `Sweep` with `.timeseries` is used as it is).
    robots : int, optional
        The team size (default: the middle one).
    topology : str, optional
        The structure (default gama where there is one).
    challenge : str, optional
        The challenge (default the grid's first).
    reps : int, default 3
        Replicates re-run per strategy.
    every : int, default 50
        Steps between samples of a re-run.
    grid : dict, optional
        A sweep's grid setting drawn, key to value (default each key's first): one setting,
        named in the title.

    Returns
    -------
    matplotlib.figure.Figure
        The mean over replicates per strategy, the long cache delay shaded.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.partitioning(sw).savefig("partitioning.png")  # doctest: +SKIP
    """
    import pandas as pd

    from ._sweep import Sweep

    robots = _args.integer("robots", robots, 1, _args.U32, none=True)
    topology = _args.text("topology", topology, none=True)
    challenge = _args.text("challenge", challenge, none=True)
    reps = _args.integer("reps", reps, 1, 100_000)
    every = _args.integer("every", every, 1, _args.U64)
    series: Dict[str, List[Any]] = {}
    title = ""
    schedule: Sequence[Sequence[int]] = []
    steps = 0
    if isinstance(source, Sweep) and source.timeseries is not None and len(source.timeseries):
        ts = source.timeseries
        setting = _grid_choice(source.grid["grid"], grid)
        ts = _of_setting(ts, setting)
        # Each choice among the values the series holds, narrowed one keyword at a time, so
        # that a choice it does not hold is refused naming its keyword.
        present = _in_order(set(ts["challenge"]), source.grid["challenges"])
        challenge = _pick(present, challenge, source.grid["challenges"])
        _held("challenge", challenge, present)
        ts = ts[ts["challenge"] == challenge]
        sizes = sorted(int(r) for r in set(ts["robots"]))
        robots = _pick(sizes, robots)
        _held("robots", robots, sizes)
        ts = ts[ts["robots"] == robots]
        present = _in_order(set(ts["topology"]), source.grid["topologies"])
        topology = _pick(present, topology, ("gama",))
        _held("topology", topology, present, _same_topology)
        ts = ts[[_same_topology(t, topology) for t in ts["topology"]]]
        for s, g in ts.groupby("strategy", sort=False):
            m = g.groupby("step")["partitioning"].mean()
            series[s] = [m.index.to_numpy(), m.to_numpy()]
        g = source.grid
        schedule = _native.schedule_of(g["scenario"], g["set"], challenge, g["steps"])
        steps = int(ts["step"].max())
    elif (folder := _folder(source)) is not None:
        g = _grid(folder)
        setting = _grid_choice(g["grid"], grid)
        challenge = _pick(g["challenges"], challenge, g["challenges"][:1])
        _held("challenge", challenge, g["challenges"])
        robots = _pick(sorted(g["robots"]), robots)
        _held("robots", robots, sorted(g["robots"]))
        topology = _pick(g["topologies"], topology, ("gama",))
        _held("topology", topology, g["topologies"], _same_topology)
        texts = [v for _, v in setting]
        cells = [c for c in _cells(folder, every, challenge=challenge, robots=robots)
                 if c["key"]["rep"] < reps and c["key"]["strategy"] in g["strategies"]
                 and _same_topology(c["key"]["topology"], topology)
                 and c["key"]["grid"] == texts]
        if not cells:
            raise ForageError(f"source: no cells of {challenge}, {robots} robots, {topology} in "
                              f"{folder}", "source", [])
        results = _native.run_many([c["options"] for c in cells], 0, None)
        by: Dict[str, List[Tuple[Any, Any]]] = {}
        for c, r in zip(cells, results):
            t = r["timeseries"]
            by.setdefault(c["key"]["strategy"], []).append(
                (np.asarray(t["step"]), np.asarray(t["partitioning"]) / c["key"]["robots"]))
        for s, runs in by.items():
            series[s] = [runs[0][0], np.mean([p for _, p in runs], axis=0)]
        schedule = results[0]["schedule"]
        steps = results[0]["summary"]["steps"]
    else:
        eps = _episode_list(source, "run it with timeseries_every=K (the figure reads "
                                    ".timeseries) or with out=DIR (its cells are re-run)")
        setting = _grid_choice([], grid)
        by = {}
        for e in eps:
            ts = e.timeseries()
            by.setdefault(e["strategy"], []).append((ts["step"].to_numpy(),
                                                     ts["partitioning"].to_numpy()))
        for s, runs in by.items():
            n = min(len(p) for _, p in runs)
            series[s] = [runs[0][0][:n], np.mean([p[:n] for _, p in runs], axis=0)]
        schedule = eps[0]["schedule"]
        steps = eps[0]["steps"]
        robots, topology, challenge = eps[0]["robots"], eps[0]["topology"], eps[0]["challenge"]
    fig = _figure(7, 3.6)
    ax = fig.add_subplot()
    _shade(ax, schedule, steps)
    for s, (x, y) in series.items():
        ax.plot(x, y, label=s, lw=1.4)
    ax.set_xlim(0, steps)
    ax.set_ylim(0, 1)
    ax.set_xlabel("step")
    ax.set_ylabel("share partitioning")
    ax.set_title(f"{challenge}, {robots} robots, {topology}{_setting_words(setting)}")
    ax.legend(loc="best", fontsize="small")
    return fig


def _same_topology(a: str, b: str) -> bool:
    return a == b or a.split(":")[0] == b.split(":")[0]


def _in_order(values: Any, order: Sequence[str]) -> List[str]:
    """The names `values` in the grid's `order` (a structure matched by its name without
    parameters), those it does not list after them, sorted."""
    rank = {v: next((i for i, o in enumerate(order) if _same_topology(v, o)), len(order))
            for v in values}
    return sorted(rank, key=lambda v: (rank[v], v))


def _held(key: str, value: Any, present: Sequence[Any], same: Any = None) -> None:
    """Refuses the choice `value` of the keyword `key` that is not among the values the sweep
    holds (`present`, compared by `same`, default equality), naming them."""
    if any(value == p if same is None else same(p, value) for p in present):
        return
    allowed = [str(p) for p in present]
    raise ForageError(f"{key}: {value!r} is not in the sweep (allowed: {', '.join(allowed)})",
                      key, allowed)


def _same_value(text: str, value: Any) -> bool:
    """Whether a grid value (its text) is `value`: the same text, or the same number."""
    if str(value) == text:
        return True
    try:
        return float(text) == float(value)
    except (TypeError, ValueError):
        return False


def _grid_choice(keys: Sequence[Tuple[str, Sequence[str]]], grid: Any) -> List[Tuple[str, str]]:
    """Each grid key's value a figure draws: the one `grid` gives (a dict of key to value),
    else the key's first, as a (key, text) list in the grid's order. A figure draws one
    setting: the replicates of two settings are not one sample."""
    if grid is None:
        grid = {}
    if not isinstance(grid, dict):
        raise ForageError(f"grid: {grid!r} is not a dict of a grid key to one of its values",
                          "grid", ["None", "a dict"])
    names = [k for k, _ in keys]
    for k in grid:
        if k not in names:
            raise ForageError(f"grid: {k!r} is not a grid key of the sweep (allowed: "
                              f"{', '.join(names) or 'none'})", "grid", names)
    out = []
    for k, values in keys:
        if k not in grid:
            out.append((k, values[0]))
            continue
        text = next((v for v in values if _same_value(v, grid[k])), None)
        if text is None:
            raise ForageError(f"grid: {k} = {grid[k]!r} is not in the sweep (allowed: "
                              f"{', '.join(values)})", "grid", list(values))
        out.append((k, text))
    return out


def _frame_grid(df: Any) -> List[Tuple[str, List[str]]]:
    """A sweep's grid keys and values from its episode or series frame: the columns between
    `robots` and `strategy`, where `Sweep.episodes` and `.timeseries` put them."""
    from ._sweep import grid_columns

    return [(k, [str(v) for v in dict.fromkeys(df[k])]) for k in grid_columns(df)]


def _of_setting(df: Any, choice: Sequence[Tuple[str, str]]) -> Any:
    """The rows of `df` at the grid setting `choice`."""
    for k, text in choice:
        df = df[[_same_value(text, v) for v in df[k]]]
    return df


def _setting_words(choice: Sequence[Tuple[str, str]]) -> str:
    """The grid setting as a title's suffix (empty without a grid)."""
    return "".join(f", {k} {v}" for k, v in choice)


def robot_trace(source: Source, robot: int = 0, strategy: Optional[str] = None,
                topology: str = "gama", robots: Optional[int] = None,
                challenge: Optional[str] = None, rep: int = 0) -> Figure:
    """One robot's PnP, Gama's gamma with its detections and its aimed and realised degree: Fig. 33.

    Parameters
    ----------
    source : Episode or sweep folder path
        An Episode traced with `robot_trace`, or a sweep folder whose cell is re-run.
    robot : int, default 0
        The robot.
    strategy : str, optional
        The cell's strategy (default m-agu).
    topology : str, default "gama"
        The cell's structure.
    robots, challenge : optional
        The cell's team size and challenge (defaults: the grid's).
    rep : int, default 0
        The cell's replicate.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels over the robot's learning events.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.robot_trace(forage.run(topology="gama", robot_trace=[0]))  # doctest: +SKIP
    """
    robot = _args.integer("robot", robot, 0, _args.U32)
    strategy = _args.text("strategy", strategy, none=True)
    topology = _args.text("topology", topology)
    robots = _args.integer("robots", robots, 1, _args.U32, none=True)
    challenge = _args.text("challenge", challenge, none=True)
    rep = _args.integer("rep", rep, 0, _args.U64)
    folder = _folder(source)
    if folder is not None:
        grid = _grid(folder)
        strategy = _pick(grid["strategies"], strategy, ("m-agu",))
        _held("strategy", strategy, grid["strategies"])
        _held("topology", topology, grid["topologies"], _same_topology)
        robots = _pick(sorted(grid["robots"]), robots)
        _held("robots", robots, sorted(grid["robots"]))
        challenge = _pick(grid["challenges"], challenge, grid["challenges"][:1])
        _held("challenge", challenge, grid["challenges"])
        if rep >= grid["reps"]:
            rule = f"an integer in [0, {grid['reps'] - 1}]"
            raise ForageError(f"rep: {rep} is not a replicate of the sweep (allowed: {rule})",
                              "rep", [rule])
        cells = [c for c in _cells(folder, None, strategy=strategy, robots=robots,
                                   challenge=challenge, rep=rep)
                 if _same_topology(c["key"]["topology"], topology)]
        if not cells:
            raise ForageError(f"source: no cell {strategy}, {topology}, {robots} robots, "
                              f"{challenge} in {folder}", "source", [])
        options = dict(cells[0]["options"], robot_trace=[robot])
        try:
            result = _native.run(options, None)
        except ForageError as e:
            raise _args.renamed(e, "robot_trace", "robot") from None
        ep = Episode(result, options["set"])
    else:
        eps = _episode_list(source, "run it with out=DIR (the figure re-runs one of its "
                                    "cells with a trace), or pass a traced Episode")
        ep = eps[0]
    tr = ep.trace()
    tr = tr[tr["robot"] == robot].reset_index(drop=True)
    if tr.empty:
        raise ForageError(f"robot: robot {robot} has no learning events in this trace", "robot",
                          [str(r) for r in sorted(set(ep.trace()["robot"]))])
    x = np.arange(len(tr))
    fig = _figure(7, 5.4)
    ax1, ax2, ax3 = fig.subplots(3, 1, sharex=True)
    ax1.plot(x, tr["pnp"], lw=1.0, color="tab:blue")
    ax1.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax1.set_ylabel("PnP")
    gamma = tr["gamma"].astype(float)
    ax2.plot(x, gamma, lw=1.0, color="tab:purple", label="gamma")
    beta = ep["parameters"].get("gama.beta")
    if beta is not None:
        for b in (beta, -beta):
            ax2.axhline(b, color="0.6", lw=0.8, ls=":")
    for kind, marker, color in (("up", "^", "tab:red"), ("down", "v", "tab:green")):
        sel = tr["detection"] == kind
        if sel.any():
            ax2.scatter(x[sel.to_numpy()], gamma[sel], marker=marker, color=color, zorder=3,
                        label=f"detection {kind}")
    ax2.set_ylabel("gamma")
    ax2.legend(loc="best", fontsize="x-small")
    aimed = tr["aimed_degree"].astype(float)
    ax3.step(x, aimed, where="post", label="aimed", color="tab:orange")
    ax3.step(x, tr["degree"], where="post", label="realised", color="tab:gray")
    ax3.set_ylabel("degree")
    ax3.set_xlabel(f"learning event of robot {robot}")
    ax3.legend(loc="best", fontsize="x-small")
    ax1.set_title(f"robot {robot}: {ep['strategy']}, {ep['topology']}, {ep['challenge']}, "
                  f"{ep['robots']} robots")
    return fig


def _borda_table(source: Source):
    import pandas as pd

    from ._sweep import Sweep, borda_columns

    if isinstance(source, Sweep):
        return source.borda()
    folder = _folder(source)
    if folder is not None:
        path = os.path.join(folder, "borda.csv")
        if not os.path.exists(path):
            raise ForageError(f"source: {folder} holds no borda.csv (a finished, ranked sweep)",
                              "source", ["a finished sweep folder"])
        # The columns of `Sweep.borda()`: a rank column per structure.
        return borda_columns(pd.read_csv(_args.regular_file("source", path),
                                         float_precision="round_trip"))
    if isinstance(source, pd.DataFrame):
        return source
    # Episodes: rank their structures, cells by challenge and team size, per strategy.
    from ._sweep import borda as rank

    df = _episodes(source)
    parts = []
    for s, g in df.groupby("strategy", sort=False):
        t = rank(g)
        t.insert(0, "strategy", s)
        parts.append(t)
    return pd.concat(parts, ignore_index=True)


def borda(source: Source) -> Figure:
    """The Borda tables as heat maps: per strategy (and "all") the structures' rank counts.

    Parameters
    ----------
    source : Sweep or sweep folder path
        A finished topology sweep.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per table, the points beside each structure.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.borda(sw)  # doctest: +SKIP
    """
    table = _borda_table(source)
    ranks = [c for c in table.columns if c not in ("strategy", "topology", "points",
                                                   "links_held")]
    strategies = list(dict.fromkeys(table["strategy"]))
    n = len(strategies)
    fig = _figure(3.2 * n, 2.9)
    axes = fig.subplots(1, n, squeeze=False)[0]
    for ax, s in zip(axes, strategies):
        t = table[table["strategy"] == s]
        counts = t[ranks].to_numpy(dtype=float)
        ax.imshow(counts, cmap="Blues", aspect="auto", vmin=0)
        top = counts.max() if counts.size else 0
        for i in range(counts.shape[0]):
            for j in range(counts.shape[1]):
                dark = top > 0 and counts[i, j] > 0.6 * top
                ax.text(j, i, f"{int(counts[i, j])}", ha="center", va="center", fontsize=8,
                        color="white" if dark else "black")
            ax.text(counts.shape[1] - 0.3, i, f" {t['points'].iloc[i]:g} pts", ha="left",
                    va="center", fontsize=8)
        ax.set_xticks(range(len(ranks)), [f"{i + 1}" for i in range(len(ranks))])
        ax.set_yticks(range(len(t)), list(t["topology"]))
        ax.set_xlabel("rank (cells)")
        ax.set_ylabel("structure")
        ax.set_title(s if s != "all" else "all strategies")
    return fig


_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def _half_width(values: np.ndarray) -> float:
    """Half the width of the 95% t interval of the mean."""
    n = len(values)
    if n < 2:
        return 0.0
    t = _T975[n - 2] if n - 2 < len(_T975) else 1.96
    return float(t * np.std(values, ddof=1) / math.sqrt(n))


def delivered(source: Source, challenge: Optional[str] = None, measure: str = "delivered",
              grid: Optional[Dict[str, Any]] = None) -> Figure:
    """Delivered objects (or `measure`) per structure and team size, one panel per strategy.

    Parameters
    ----------
    source : Sweep or sweep folder path
        A finished topology sweep.
    challenge : str, optional
        The challenge (default the first).
    measure : str, default "delivered"
        The column drawn.
    grid : dict, optional
        A sweep's grid setting drawn, key to value (default each key's first): one setting,
        named in the titles.

    Returns
    -------
    matplotlib.figure.Figure
        The mean with its 95% t interval over the replicates.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.delivered(sw).savefig("delivered.png")  # doctest: +SKIP
    """
    challenge = _args.text("challenge", challenge, none=True)
    measure = _args.text("measure", measure)
    df = _episodes(source)
    if measure not in df.columns:
        raise ForageError(f"measure: {measure!r} is not a column of the episodes", "measure",
                          [str(c) for c in df.columns])
    challenges = list(dict.fromkeys(df["challenge"]))
    challenge = _pick([c for c in challenges if c != "constant-short"] or challenges, challenge,
                      ([c for c in challenges if c != "constant-short"] or challenges)[:1])
    if challenge not in challenges:
        raise ForageError(f"challenge: {challenge!r} is not a challenge of these episodes",
                          "challenge", [str(c) for c in challenges])
    df = df[df["challenge"] == challenge]
    setting = _grid_choice(_frame_grid(df), grid)
    df = _of_setting(df, setting)
    strategies = [s for s in dict.fromkeys(df["strategy"])]
    n = len(strategies)
    fig = _figure(3.3 * n, 3.2)
    axes = fig.subplots(1, n, squeeze=False, sharey=True)[0]
    for ax, s in zip(axes, strategies):
        g = df[df["strategy"] == s]
        tops = list(dict.fromkeys(g["topology"]))
        sizes = sorted(set(g["robots"]))
        step = min(np.diff(sizes)) if len(sizes) > 1 else 1.0
        for i, (t, h) in enumerate(g.groupby("topology", sort=False)):
            # Dodged a little, so that the intervals do not hide one another.
            dx = (i - (len(tops) - 1) / 2) * 0.06 * step
            xs, ms, hs = [], [], []
            for r, k in sorted(h.groupby("robots"), key=lambda x: x[0]):
                v = k[measure].to_numpy(dtype=float)
                xs.append(r + dx)
                ms.append(v.mean())
                hs.append(_half_width(v))
            ax.errorbar(xs, ms, yerr=hs, marker="o", ms=3, capsize=3, lw=1.2, label=t)
        ax.set_xticks(sizes)
        ax.set_xlabel("team size (robots)")
        ax.set_title(f"{s}, {challenge}{_setting_words(setting)}")
        ax.legend(fontsize="x-small")
    axes[0].set_ylabel(f"{measure} (mean, 95% CI)")
    return fig


def _decision_params(source: Source) -> Dict[str, Any]:
    """The decision parameters in force for a source (its scenario's), as `decision.params`
    takes them."""
    from . import scenario as scenario_keys

    from ._sweep import Sweep

    p: Dict[str, Any] = {}
    if source is None:
        return p
    folder = _folder(source)
    # A Sweep carries its grid (its folder may be a temporary one, gone).
    g = source.grid if isinstance(source, Sweep) else None if folder is None else _grid(folder)
    if g is not None:
        values = {k: v["value"] for k, v in scenario_keys(g["scenario"], g["set"]).items()}
    else:
        values = _episode_list(source)[0]["parameters"]
    for key, name in (("decision.s", "s"), ("decision.give_up.k", "k"),
                      ("decision.give_up.o", "o"), ("decision.m_2011", "m_2011"),
                      ("decision.m_sgu", "m_sgu"),
                      ("decision.threshold_factor", "threshold_factor")):
        if key in values:
            p[name] = values[key]
    return p


def decision(source: Source = None, strategies: Sequence[str] = ("m-2011", "m-sgu", "m-agu",
                                                                 "m-2013"),
             t_phi1: float = 400.0, t_phi2: float = 600.0, t_Phi: float = 2000.0) -> Figure:
    """P? (Eq. 17) against the cost ratio, and the give-up curves of `strategies`: Fig. 19.

    Parameters
    ----------
    source : Sweep, sweep folder path, Episode or None
        Whose scenario's decision parameters to use (None: `DecisionParams`' defaults).
    strategies : list of str
        The strategies whose give-up to draw, under both readings (per-look P_g, threshold G).
    t_phi1, t_phi2, t_Phi : float
        The estimates: t_PS = t_DC = t_phi1 / 2, t_PC = t_DN = t_phi2 / 2, t_S = t_H = t_Phi / 2.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: P?, per-look P_g, threshold G.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.decision()  # doctest: +SKIP
    """
    from . import decision as d

    strategies = _args.texts("strategies", strategies)
    t_phi1 = _args.number("t_phi1", t_phi1)
    t_phi2 = _args.number("t_phi2", t_phi2)
    t_Phi = _args.number("t_Phi", t_Phi)
    p = _decision_params(source)
    fig = _figure(10, 3.2)
    ax1, ax2, ax3 = fig.subplots(1, 3)
    ratio = np.linspace(0.2, 4.0, 300)
    ax1.plot(ratio, d.partition_probability(1000.0, 1000.0 * ratio, s=p.get("s")), color="k")
    ax1.axvline(1.0, color="0.6", lw=0.8, ls=":")
    ax1.axhline(0.5, color="0.6", lw=0.8, ls=":")
    ax1.set_xlabel("t_Phi / (t_phi1 + t_phi2)")
    ax1.set_ylabel("P? (probability of partitioning)")
    ax1.set_title("Eq. 17")
    est: Dict[str, Any] = dict(t_PS=t_phi1 / 2, t_DC=t_phi1 / 2, t_PC=t_phi2 / 2, t_DN=t_phi2 / 2,
               t_S=t_Phi / 2, t_H=t_Phi / 2)
    t = np.linspace(0.0, 4000.0, 401)
    for ax, reading in ((ax2, "per-look"), (ax3, "threshold")):
        for s in strategies:
            ax.plot(t, d.give_up(s, t, **est, reading=reading, **p), label=s, lw=1.3)
        ax.axvline(t_phi1 / 2, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("t_M, time at the cache (steps)")
        ax.set_ylabel("P_g per look" if reading == "per-look" else "G, given up by t_M")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(f"give-up, {reading} reading")
        ax.legend(fontsize="x-small")
    return fig


def allocation(sweep) -> Figure:
    """The task-allocation comparison: delivered objects and the final distance to the optimum.

    Parameters
    ----------
    sweep : AllocationSweep
        A finished comparison.

    Returns
    -------
    matplotlib.figure.Figure
        Per configuration, mean and standard error over replicates, one bar per structure within
        each strategy.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.allocation(forage.sweep(scenario="allocation-small", reps=2))  # doctest: +SKIP
    """
    from ._allocation import AllocationSweep

    if not isinstance(sweep, AllocationSweep):
        raise ForageError(f"sweep: {type(sweep).__name__} is not an AllocationSweep", "sweep",
                          ["a forage.AllocationSweep"])
    table = sweep.table()
    fig = _figure(10.0, 6.0)
    axes = fig.subplots(2, 1, sharex=True)
    strategies = list(dict.fromkeys(table["strategy"]))
    topologies = list(dict.fromkeys(table["topology"]))
    width = 0.8 / max(len(topologies), 1)
    x = np.arange(len(strategies))
    for k, top in enumerate(topologies):
        rows = [table[(table["strategy"] == s) & (table["topology"] == top)] for s in strategies]
        for ax, col, sd in ((axes[0], "delivered", "delivered_sd"),
                            (axes[1], "distance", "distance_sd")):
            means = [float(r[col].iloc[0]) if len(r) else np.nan for r in rows]
            # The standard error of the mean (0 for one replicate, whose sd is undefined).
            errs = [float(np.nan_to_num(r[sd].iloc[0])) / math.sqrt(float(r["n"].iloc[0]))
                    if len(r) else 0.0 for r in rows]
            ax.bar(x + (k - (len(topologies) - 1) / 2) * width, means, width, yerr=errs,
                   label=top, capsize=2)
    axes[0].set_ylabel("delivered objects")
    axes[1].set_ylabel("final distance to the optimum")
    axes[1].set_xticks(x)
    axes[1].set_xticklabels(strategies)
    axes[0].legend(title="structure", fontsize=8)
    axes[0].set_title(f"{sweep.scenario}: optimum {'-'.join(map(str, sweep.optimum))}")
    return fig


def curves(source=None, rates: Optional[Sequence[int]] = None) -> Figure:
    """The diminishing returns of MODEL.md §3.5 (Fig. 22): f(r) and s(r) against the team size.

    Parameters
    ----------
    source : pandas.DataFrame, str or None
        A curves DataFrame (`forage.curves`), a curves CSV path, or None for the built-in
        reference curves.
    rates : list of int, optional
        The rates to draw (default all).

    Returns
    -------
    matplotlib.figure.Figure
        One line per rate with +-1 SE bands, each curve's concave envelope dashed.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.curves(rates=[20, 80])  # doctest: +SKIP
    """
    import pandas as pd

    from ._allocation import curves as read_curves

    if rates is not None:
        rates = _args.integers("rates", rates, 0, _args.U32)
    if isinstance(source, pd.DataFrame):
        missing = [c for c in ("kind", "curve", "robots", "f_mean", "f_se", "s_mean", "s_se",
                               "f_envelope") if c not in source.columns]
        if missing:
            raise ForageError(f"source: the curves DataFrame has no column {missing[0]!r} (as "
                              "forage.curves returns it)", "source", ["a forage.curves DataFrame"])
        df = source
    else:
        try:
            df = read_curves(source)
        except ForageError as e:
            raise _args.renamed(e, "path", "source") from None
    df = df[df["kind"] == "rate"]
    wanted = None if rates is None else {str(r) for r in rates}
    fig = _figure(10.0, 4.2)
    ax_f, ax_s = fig.subplots(1, 2)
    for name in dict.fromkeys(df["curve"]):
        if wanted is not None and str(name) not in wanted:
            continue
        c = df[df["curve"] == name].sort_values("robots")
        r = c["robots"].to_numpy()
        line, = ax_f.plot(r, c["f_mean"], label=f"{name} %")
        colour = line.get_color()
        ax_f.fill_between(r, c["f_mean"] - c["f_se"], c["f_mean"] + c["f_se"], color=colour,
                          alpha=0.2)
        ax_f.plot(r, c["f_envelope"], linestyle="--", linewidth=0.8, color=colour)
        ax_s.plot(r, c["s_mean"], color=colour, label=f"{name} %")
        ax_s.fill_between(r, c["s_mean"] - c["s_se"], c["s_mean"] + c["s_se"], color=colour,
                          alpha=0.2)
        env = c["f_envelope"].to_numpy()
        ax_s.plot(r, np.diff(env, prepend=0.0), linestyle="--", linewidth=0.8, color=colour)
    ax_f.set_xlabel("robots in the room")
    ax_f.set_ylabel("f(r), objects per period")
    ax_s.set_xlabel("robots in the room")
    ax_s.set_ylabel("s(r) = f(r) - f(r - 1)")
    ax_s.axhline(0.0, color="grey", linewidth=0.5)
    ax_f.legend(title="rate", fontsize=8)
    ax_f.set_title("diminishing returns (dashed: concave envelope)")
    return fig


def rooms(episodes, optimum: Optional[Sequence[int]] = None, titles: Optional[Sequence[str]] = None) -> Figure:
    """The robots per room over the periods of task-allocation episodes, one panel each.

    Parameters
    ----------
    episodes : Episode or list of Episode
        Task-allocation episodes (e.g. `AllocationSweep.episode(...)`).
    optimum : list of int, optional
        A distribution drawn dashed (e.g. `AllocationSweep.optimum`).
    titles : list of str, optional
        The panels' titles (default strategy / structure).

    Returns
    -------
    matplotlib.figure.Figure
        The rooms' TAM counts at each period end, each room in the colour it is named after.

    Raises
    ------
    ForageError
        A source that is not one of those, or a bad argument (naming it).

    Examples
    --------
    >>> forage.plot.rooms(forage.run(scenario="allocation-small", strategy="move"))  # doctest: +SKIP
    """
    eps = list(episodes) if isinstance(episodes, (list, tuple)) else [episodes]
    if not eps:
        raise ForageError("episodes: no episode to draw", "episodes", ["an allocation Episode"])
    for e in eps:
        if not isinstance(e, Episode) or e.allocation is None:
            raise ForageError(f"episodes: {_short(e)} is not a task-allocation Episode",
                              "episodes", ["an allocation Episode", "a list of them"])
    if optimum is not None:
        optimum = _args.integers("optimum", optimum, 0, _args.U32)
    if titles is not None:
        titles = _args.texts("titles", titles)
    import matplotlib.colors

    fig = _figure(4.0 * min(len(eps), 3), 3.4 * math.ceil(len(eps) / 3))
    axes = np.atleast_1d(fig.subplots(math.ceil(len(eps) / 3), min(len(eps), 3))).ravel()
    for k, (ax, ep) in enumerate(zip(axes, eps)):
        periods = ep.periods()
        names = ep.allocation["rooms"]
        rates = ep.allocation["rates"]
        for i, name in enumerate(names):
            # A room named after a colour (the built-in red, green, blue) is drawn in it.
            colour = name if matplotlib.colors.is_color_like(name) else None
            line, = ax.plot(periods["period"], periods[f"tam_robots_{name}"], marker="o",
                            markersize=3, label=f"{name} ({rates[i]} %)", color=colour)
            if optimum is not None and i < len(optimum):
                ax.axhline(optimum[i], color=line.get_color(), linestyle="--", linewidth=0.8)
        ax.set_xlabel("period")
        ax.set_ylabel("robots")
        ax.xaxis.get_major_locator().set_params(integer=True)
        ax.set_title(titles[k] if titles is not None and k < len(titles)
                     else f"{ep['strategy']} / {ep['topology']}", fontsize=9)
        if k == 0:
            ax.legend(fontsize=7)
    for ax in axes[len(eps):]:
        ax.set_visible(False)
    return fig
