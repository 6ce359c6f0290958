"""`python -m forage.report SWEEP_DIR [--out DIR] [--dpi N] [--reps N]`: every `forage.plot`
figure of a finished sweep folder as PNGs, with an index.html (and the Borda Markdown).

The allocation model's figures (diminishing returns, Fig. 22; robots per room over the
periods) are not made: that model (MODEL.md §3) is not built yet.
"""

from __future__ import annotations

import argparse
import html
import os
import sys
import time
from typing import List, Optional, Sequence, Tuple

from . import plot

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


def write(sweep_dir: str, out: Optional[str] = None, dpi: int = 90, reps: int = 3,
          log=None) -> List[str]:
    """Writes the figures of the sweep in `sweep_dir` into `out` (default `sweep_dir/report`)
    and its index.html; returns the paths written."""
    out = out or os.path.join(sweep_dir, "report")
    os.makedirs(out, exist_ok=True)
    written = []
    items = []
    for name, caption, fn in FIGURES:
        t0 = time.time()
        f = getattr(plot, fn)
        fig = f(sweep_dir, reps=reps) if fn == "partitioning" else f(sweep_dir)
        path = os.path.join(out, f"{name}.png")
        fig.savefig(path, dpi=dpi)
        written.append(path)
        items.append((name, caption))
        if log:
            log(f"{path} ({time.time() - t0:.1f} s)")
    md = ""
    borda_md = os.path.join(sweep_dir, "borda.md")
    if os.path.exists(borda_md):
        with open(borda_md, encoding="utf-8") as fh:
            md = fh.read()
    command = ""
    command_txt = os.path.join(sweep_dir, "command.txt")
    if os.path.exists(command_txt):
        with open(command_txt, encoding="utf-8") as fh:
            command = fh.read().strip()
        # The command as typed, without the machine's paths to the binary.
        first, _, rest = command.partition(" ")
        command = f"{os.path.basename(first)} {rest}".strip()
    body = "\n".join(
        f'<figure><img src="{n}.png" alt="{html.escape(c)}"><figcaption>{html.escape(c)}'
        f"</figcaption></figure>" for n, c in items)
    page = f"""<!doctype html>
<html><head><meta charset="utf-8"><title>forage sweep report</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}img{{max-width:100%}}
figure{{margin:1.5em 0}}pre{{background:#f6f6f6;padding:1em;overflow:auto}}</style></head>
<body><h1>forage sweep report</h1><p>The sweep: <code>{html.escape(command)}</code></p>
{body}
<p>Not shown: the allocation model's figures (diminishing returns, Fig. 22; robots per room over
the periods): that model is not built yet.</p>
<h2>Borda ranking (borda.md)</h2><pre>{html.escape(md)}</pre></body></html>
"""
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
