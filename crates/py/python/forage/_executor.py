"""The executor path of `forage.sweep`: each cell of the grid, a picklable dict, goes through
`executor.submit(forage._run_cell, cell)`; the rows come back as they finish and Rust writes
them to the sweep folder's journal, so the bytes are those of an in-process sweep."""

from __future__ import annotations

import concurrent.futures
from typing import Any, Dict, Iterable, Iterator


def run_cell(cell: Dict[str, Any]) -> Dict[str, Any]:
    """Runs one cell of a sweep (what `forage._run_cell` is): returns its index, its
    `episodes.csv` and `timings.csv` lines and, when asked, its time series."""
    from . import _native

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
