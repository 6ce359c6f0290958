"""The executor path of `forage.sweep`: each cell of the grid, a picklable dict, goes through
`executor.submit(forage._run_cell, cell)`; the rows come back as they finish and Rust writes
them to the sweep folder's journal, so the bytes are those of an in-process sweep."""

from __future__ import annotations

import concurrent.futures
from typing import Any, Dict, Iterable, Iterator


def _check_cell(cell: Any) -> None:
    """The shape of a cell as `folder_cells` makes it: {index, key {challenge, robots, grid,
    strategy, topology, rep}, options {forage.run's keywords}}; else a `ForageError` (`cell`)."""
    from ._errors import ForageError

    def bad(what: str) -> ForageError:
        return ForageError(f"cell: {what} (a cell of a sweep, as forage.sweep hands it to an "
                           "executor)", "cell", ["a cell dict"], "option")

    def integer(v: Any) -> bool:
        return isinstance(v, int) and not isinstance(v, bool) and 0 <= v < 2**64

    if not isinstance(cell, dict):
        raise bad(f"{type(cell).__name__} is not a dict")
    for k in ("index", "key", "options"):
        if k not in cell:
            raise bad(f"no `{k}`")
    if not integer(cell["index"]):
        raise bad("`index` is not an integer >= 0")
    key, options = cell["key"], cell["options"]
    if not isinstance(key, dict) or not isinstance(options, dict):
        raise bad("`key` and `options` are not dicts")
    for k, ok in (("challenge", lambda v: isinstance(v, str)), ("robots", integer),
                  ("grid", lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v)),
                  ("strategy", lambda v: isinstance(v, str)),
                  ("topology", lambda v: isinstance(v, str)), ("rep", integer)):
        if k not in key or not ok(key[k]):
            raise bad(f"its key has no valid `{k}`")


def run_cell(cell: Dict[str, Any]) -> Dict[str, Any]:
    """Runs one cell of a sweep (what `forage._run_cell` is): returns its index, its
    `episodes.csv` and `timings.csv` lines and its `timeseries.csv.gz` lines (`series`; none
    unless the sweep keeps a time series)."""
    from . import _args, _native

    _check_cell(cell)
    # The options are checked as forage.run's keywords (and the hash of the scenario its
    # folder recorded, which the cell's episode checks the file against), then handed on as
    # they are.
    options = {k: v for k, v in cell["options"].items() if k != "scenario_hash"}
    _args.unknown("a cell's options", list(options), _args.RUN_KEYWORDS)
    _args.run_options(**options)
    digest = cell["options"].get("scenario_hash")
    if digest is not None and not isinstance(digest, str):
        raise _args.refusal(f"cell: its scenario_hash {digest!r} is not text", "cell",
                            ["a cell of forage.folder_cells"])
    return _native.run_cell(cell)


def map_cells(executor: Any, cells: Iterable[Dict[str, Any]]) -> Iterator[Dict[str, Any]]:
    """Submits every cell to `executor` (any `concurrent.futures.Executor`, e.g. a Dask
    `Client.get_executor()`) and yields the results as they complete."""
    futures = [executor.submit(run_cell, c) for c in cells]
    try:
        for f in concurrent.futures.as_completed(futures):
            yield f.result()
    finally:
        for f in futures:
            f.cancel()
