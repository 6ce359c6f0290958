"""The task-allocation comparison (MODEL.md §3.5, §4): `forage.sweep(scenario=
"allocation-small")` runs strategies x structures x replicates with paired seeds and returns
an `AllocationSweep`."""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence

from . import _args, _native, _schema
from ._errors import ForageError

if TYPE_CHECKING:
    import pandas as pd

    from ._episode import Episode


class AllocationSweep:
    """A finished task-allocation comparison: `.episodes` (one row per episode: `strategy`,
    `topology`, `rep`, `seed`, `delivered`, `travels`, `set_offs` (travels begun),
    `door_give_ups` (Eq. 13), `distance` to the nearest distribution
    within one SE of the optimum, mean over the last three periods; `settling` period or NaN;
    `messages`), `.table()` (per configuration: means and sds), `.optimum` (the best
    distribution), `.near` (every one within one SE), `.envelope_optimum` (the best of the
    curves' concave envelopes: where D's gain rule rests with `estimator = "curve"`),
    `.curves` (where the curves came from), `.markdown` (the report `forage-cli sweep` writes
    as `allocation.md`), `.folder` (the sweep folder, None for a temporary one), `.ran` (the
    episodes run, fewer on a resume); `.episode(strategy, topology, rep)` runs one of its
    episodes again, with its periods."""

    def __init__(self, r: Dict[str, Any]):
        import pandas as pd

        episodes = _schema.ordered(pd.DataFrame(r["rows"]),
                                   ["strategy", "topology", "rep", "seed", "delivered", "travels",
                                    "set_offs", "door_give_ups", "distance", "settling",
                                    "messages"])
        self.episodes = _schema.integers(
            episodes, ["delivered", "travels", "set_offs", "door_give_ups", "settling",
                       "messages"])
        self.scenario = r["scenario"]
        self.robots = r["robots"]
        self.rates = list(r["rates"])
        self.optimum = list(r["optimum"])
        self.near = [list(d) for d in r["near"]]
        self.envelope_optimum = list(r["envelope_optimum"])
        self._scenario_name = r["scenario_name"]
        self._set = list(r["set"])
        self._steps = r["steps"]
        self.curves = r["curves"]
        self.markdown = r["markdown"]
        self.ran = r["ran"]
        self.folder: Optional[str] = None

    @property
    def dir(self) -> Optional[str]:
        """The former name of `.folder` (it shadowed the built-in `dir`), kept for old scripts."""
        warnings.warn("AllocationSweep.dir is now AllocationSweep.folder", DeprecationWarning,
                      stacklevel=2)
        return self.folder


    def verify(self, sample: Any = 20, jobs: Any = None) -> Dict[str, Any]:
        """Checks the finished folder as `forage-cli sweep --verify` does (see `Sweep.verify`).

        Parameters
        ----------
        sample : int or "all", default 20
            How many rows to run again, or every row.
        jobs : int, optional
            Worker threads (None: all cores).

        Returns
        -------
        dict
            As `Sweep.verify`.

        Raises
        ------
        ForageError
            A comparison in a temporary folder, or a bad argument.

        Examples
        --------
        >>> al.verify(sample=3)["ok"]  # doctest: +SKIP
        True
        """
        from ._sweep import verify

        return verify(self.folder, sample=sample, jobs=jobs)
    def table(self) -> pd.DataFrame:
        """The comparison per configuration (strategy, structure), in the order run.

        Returns
        -------
        pandas.DataFrame
            `n`, the mean and sd of delivered and travels, the mean set-offs and door give-ups, the
            mean, sd and median distance, the mean messages, the share of replicates at distance 0
            (`at_optimum`), and the share whose marginal utilities settled (`settled`).

        Raises
        ------
        ForageError
            Never for a finished comparison; listed for the API's uniformity.

        Examples
        --------
        >>> al.table()[["strategy", "topology", "delivered"]].head(1)  # doctest: +SKIP
        """
        df = self.episodes
        g = df.groupby(["strategy", "topology"], sort=False)
        out = g.agg(n=("delivered", "size"), delivered=("delivered", "mean"),
                    delivered_sd=("delivered", "std"), travels=("travels", "mean"),
                    travels_sd=("travels", "std"), set_offs=("set_offs", "mean"),
                    door_give_ups=("door_give_ups", "mean"), distance=("distance", "mean"),
                    distance_sd=("distance", "std"), distance_median=("distance", "median"),
                    at_optimum=("distance", lambda d: float((d == 0).mean())),
                    messages=("messages", "mean"),
                    settled=("settling", lambda s: float(s.notna().mean())))
        return out.reset_index()

    def episode(self, strategy: str, topology: str, rep: int = 0) -> Episode:
        """Runs one episode of the comparison again, with its periods.

        Parameters
        ----------
        strategy, topology : str
            A configuration of the sweep.
        rep : int, default 0
            The replicate (its paired seed).

        Returns
        -------
        Episode
            The same scenario, overrides, length and seed; `.periods()` gives the robots per room
            period by period (`forage.plot.rooms`). With `estimator = "curve"` or phi / phi_l at
            "range-max" it reads the built-in reference curves, as `forage.run` does.

        Raises
        ------
        ForageError
            A strategy, structure or replicate the sweep did not run (`.allowed` lists them).

        Examples
        --------
        >>> al.episode("d", "ring").periods()["period"].max() > 0  # doctest: +SKIP
        True
        """
        from ._episode import run

        strategy = _args.text("strategy", strategy)
        topology = _args.text("topology", topology)
        rep = _args.integer("rep", rep, 0, _args.U64)
        df = self.episodes
        pairs = [f"{s} / {t}" for s, t in dict.fromkeys(zip(df["strategy"], df["topology"]))]
        same = (df["strategy"] == strategy) & (df["topology"] == topology)
        # The keyword refused is the first that matches nothing in this sweep.
        for key, mask, allowed in [
                ("strategy", df["strategy"] == strategy, pairs),
                ("topology", same, pairs),
                ("rep", same & (df["rep"] == rep),
                 [str(r) for r in dict.fromkeys(df.loc[same, "rep"])])]:
            if not mask.any():
                raise ForageError(f"{key}: no replicate {rep} of {strategy!r} / {topology!r} in "
                                  f"this sweep (allowed: {', '.join(allowed)})", key, allowed)
        rows = df[mask]
        return run(scenario=self._scenario_name, strategy=strategy, topology=topology,
                   seed=int(rows["seed"].iloc[0]), steps=self._steps, set=self._set,
                   timeseries_every=None)

    def __repr__(self) -> str:
        return (f"<AllocationSweep {self.scenario}: {len(self.episodes)} episodes, optimum "
                f"{'-'.join(map(str, self.optimum))}>")


def curves(path: Optional[str] = None) -> pd.DataFrame:
    """The diminishing-returns curves of MODEL.md §3.5 from a curves CSV.

    Parameters
    ----------
    path : str or os.PathLike, optional
        A curves CSV as `forage-cli curves` writes it; None: the built-in reference curves
        (docs/data/allocation-curves.csv).

    Returns
    -------
    pandas.DataFrame
        `kind` (rate or label), `curve`, `robots`, `f_mean`, `f_se`, `s_mean`, `s_se`, `n`, and
        `f_envelope` (the curve's concave envelope); `.attrs` holds `source` and `first_period`.

    Raises
    ------
    ForageError
        The file is missing, not a curves CSV, or fails `forage-cli optimum --curves`'s checks.

    Examples
    --------
    >>> len(forage.curves())
    160
    """
    import pandas as pd

    r = _native.curves_table(_args.path("path", path))
    order = ["kind", "curve", "robots", "f_mean", "f_se", "s_mean", "s_se", "n", "f_envelope"]
    df = pd.DataFrame(r["columns"])[order]
    df.attrs["source"] = r["source"]
    df.attrs["first_period"] = r["first_period"]
    return df
