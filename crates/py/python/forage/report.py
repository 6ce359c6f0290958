"""`python -m forage.report SWEEP_DIR [--out DIR] [--dpi N] [--reps N]`: every `forage.plot`
figure of a finished sweep folder as PNGs, with an index.html (and the Borda Markdown, or for
a task-allocation sweep its `allocation.md`).

A partition sweep gets `FIGURES`; a task-allocation sweep (`forage-cli sweep --scenario
allocation-small`) gets `ALLOCATION_FIGURES`: the comparison, the diminishing-returns curves
(Fig. 22) and the robots per room over the periods of replicate 0 of each strategy on the
sweep's first structure (re-run with its paired seed).
"""

from __future__ import annotations

import argparse
import html
import os
import sys
import time
from typing import List, Optional, Sequence, Tuple

from . import _args, plot

FIGURES: List[Tuple[str, str, str]] = [
    ("partitioning", "Share of robots partitioning over time per strategy, the long cache "
                     "delay shaded (Fig. 30)", "partitioning"),
    ("robot_trace", "One robot's PnP, gamma with detections, and aimed / realised degree over "
                    "its learning events (Fig. 33)", "robot_trace"),
    ("borda", "Borda tables: structures x rank counts, with points", "borda"),
    ("delivered", "Delivered objects per structure and team size, mean and 95% interval",
     "delivered"),
    ("decision", "P? and the give-up curves of the strategies, both readings (Fig. 19)",
     "decision"),
]


ALLOCATION_FIGURES: List[Tuple[str, str]] = [
    ("allocation", "Delivered objects and final distance to the optimum per strategy and "
                   "structure, mean and SE"),
    ("curves", "Diminishing returns f(r) and s(r) per rate, +-1 SE, concave envelopes dashed "
               "(Fig. 22)"),
    ("rooms", "Robots per room over the periods, replicate 0 of each strategy, the optimum "
              "dashed"),
]


def _page(title: str, command: str, items: Sequence[Tuple[str, str]], md_name: str,
          md: str) -> str:
    body = "\n".join(
        f'<figure><img src="{n}.png" alt="{html.escape(c)}"><figcaption>{html.escape(c)}'
        f"</figcaption></figure>" for n, c in items)
    return f"""<!doctype html>
<html><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}img{{max-width:100%}}
figure{{margin:1.5em 0}}pre{{background:#f6f6f6;padding:1em;overflow:auto}}</style></head>
<body><h1>{html.escape(title)}</h1><p>The sweep: <code>{html.escape(command)}</code></p>
{body}
<h2>{html.escape(md_name)}</h2><pre>{html.escape(md)}</pre></body></html>
"""


def _read(path: str) -> str:
    if not os.path.exists(path):
        return ""
    _args.regular_file("sweep_dir", path)
    with open(path, encoding="utf-8") as fh:
        return fh.read()


def _command(sweep_dir: str) -> str:
    command = _read(os.path.join(sweep_dir, "command.txt")).strip()
    if command.startswith("forage."):
        # A Python call (`forage.sweep(scenario='/path/x.toml', ...)`): as it was made.
        return command
    # A command line as typed, without the machine's path to the binary.
    first, _, rest = command.partition(" ")
    return f"{os.path.basename(first)} {rest}".strip()


def _write_allocation(sweep_dir: str, out: str, dpi: int, log) -> List[str]:
    from ._sweep import sweep

    from ._allocation import AllocationSweep
    from ._errors import ForageError

    s = sweep(out=sweep_dir, resume=True, jobs=1)
    if not isinstance(s, AllocationSweep):
        raise ForageError(f"sweep_dir: {sweep_dir} is not a task-allocation sweep folder",
                          "sweep_dir", ["an allocation sweep folder"])
    first = s.episodes["topology"].iloc[0]
    strategies = list(dict.fromkeys(s.episodes["strategy"]))
    makers = {
        "allocation": lambda: plot.allocation(s),
        "curves": lambda: plot.curves(),
        "rooms": lambda: plot.rooms([s.episode(st, first, 0) for st in strategies],
                                    optimum=s.optimum),
    }
    written = []
    for name, _ in ALLOCATION_FIGURES:
        t0 = time.time()
        path = os.path.join(out, f"{name}.png")
        makers[name]().savefig(path, dpi=dpi)
        written.append(path)
        if log:
            log(f"{path} ({time.time() - t0:.1f} s)")
    index = os.path.join(out, "index.html")
    with open(index, "w", encoding="utf-8") as fh:
        fh.write(_page("forage task-allocation report", _command(sweep_dir), ALLOCATION_FIGURES,
                       "allocation.md", _read(os.path.join(sweep_dir, "allocation.md"))))
    written.append(index)
    return written


def write(sweep_dir: str, out: Optional[str] = None, dpi: int = 90, reps: int = 3,
          log=None) -> List[str]:
    """Writes the figures of the sweep in `sweep_dir` into `out` (default `sweep_dir/report`)
    and its index.html; returns the paths written."""
    from . import _args, _native
    from ._errors import ForageError

    # Every argument is checked before the report folder is made.
    sweep_dir = _args.path("sweep_dir", sweep_dir, none=False)
    out = _args.path("out", out)
    dpi = _args.integer("dpi", dpi, 1, 2400)
    reps = _args.integer("reps", reps, 1, 1000)
    if log is not None and not callable(log):
        raise ForageError(f"log: {log!r} is not callable", "log", ["None", "a function"])
    allocation = _native.is_allocation_folder(sweep_dir)
    if not os.path.isfile(os.path.join(sweep_dir, "episodes.csv")):
        if os.path.isfile(os.path.join(sweep_dir, "grid.json")):
            # An unfinished sweep: the report reads a folder, it does not run one.
            raise ForageError(f"sweep_dir: {sweep_dir} holds an unfinished sweep (no "
                              f"episodes.csv); finish it first with forage.sweep(out="
                              f"{sweep_dir!r}, resume=True)", "sweep_dir",
                              ["a finished sweep folder"])
        raise ForageError(f"sweep_dir: {sweep_dir} holds no episodes.csv (a finished sweep "
                          "folder)", "sweep_dir", ["a finished sweep folder"])
    if not allocation:
        # The ranking files the figures and the page read: a folder finished without them is
        # refused before anything is drawn (a half-written report is no report).
        for name in ("borda.csv", "borda.md"):
            if not os.path.isfile(os.path.join(sweep_dir, name)):
                raise ForageError(f"sweep_dir: {sweep_dir} holds no {name} (a finished sweep "
                                  "is ranked; rank it again with forage.sweep(out="
                                  f"{sweep_dir!r}, resume=True))", "sweep_dir",
                                  ["a finished, ranked sweep folder"])
        structures = [str(t).split(":")[0] for t in plot._grid(sweep_dir)["topologies"]]
    out = out or os.path.join(sweep_dir, "report")
    os.makedirs(out, exist_ok=True)
    if allocation:
        return _write_allocation(sweep_dir, out, dpi, log)
    written = []
    items = []
    for name, caption, fn in FIGURES:
        if fn == "robot_trace" and "gama" not in structures:
            # Fig. 33 traces a Gama robot: a sweep without Gama has none to trace.
            if log:
                log(f"{name}: skipped (the sweep has no gama cell)")
            continue
        if fn == "borda" and len(set(structures)) < 2:
            # One structure: nothing to rank (borda.csv has no rows).
            if log:
                log(f"{name}: skipped (the sweep has one structure)")
            continue
        t0 = time.time()
        f = getattr(plot, fn)
        fig = f(sweep_dir, reps=reps) if fn == "partitioning" else f(sweep_dir)
        path = os.path.join(out, f"{name}.png")
        fig.savefig(path, dpi=dpi)
        written.append(path)
        items.append((name, caption))
        if log:
            log(f"{path} ({time.time() - t0:.1f} s)")
    page = _page("forage sweep report", _command(sweep_dir), items, "Borda ranking (borda.md)",
                 _read(os.path.join(sweep_dir, "borda.md")))
    index = os.path.join(out, "index.html")
    with open(index, "w", encoding="utf-8") as fh:
        fh.write(page)
    written.append(index)
    return written


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m forage.report", description=__doc__.split("\n")[0])
    p.add_argument("sweep_dir", help="a finished sweep folder (forage-cli sweep or forage.sweep)")
    p.add_argument("--out", help="where to write the PNGs and index.html (default SWEEP_DIR/report)")
    p.add_argument("--dpi", type=int, default=90)
    p.add_argument("--reps", type=int, default=3,
                   help="replicates re-run per strategy for the partitioning figure")
    a = p.parse_args(argv)
    try:
        write(a.sweep_dir, a.out, a.dpi, a.reps, log=lambda m: print(m, file=sys.stderr))
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
