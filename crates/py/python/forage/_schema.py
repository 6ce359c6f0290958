"""One tidy schema for every DataFrame the package returns: the key columns first, in the order
`episodes.csv` writes them (`KEYS`; a sweep's grid keys after `robots`), then the measures;
counts as integers (nullable `Int64` where a value can be missing); `readaptation_steps` as
numeric columns `readaptation_1`, `readaptation_2`, ... (one per change of the delay, NaN where
the team did not re-adapt), never a list or a text field."""

from __future__ import annotations

import math
from typing import Any, Iterable, List, Sequence

KEYS = ("scenario", "challenge", "robots", "strategy", "topology", "rep", "seed", "steps")
"""The key columns, in `episodes.csv`'s order."""

TRACE_KEYS = ("step", "robot", "emitter", "task")
"""The key columns of a robot trace."""


def ordered(df, first: Sequence[str], grid: Sequence[str] = ()):
    """`df` with the columns of `first` that it has first (a sweep's `grid` keys after
    `robots`), then the others in their order."""
    keys: List[str] = []
    for k in first:
        keys.append(k)
        if k == "robots":
            keys.extend(grid)
    lead = [k for k in keys if k in df.columns]
    return df[lead + [c for c in df.columns if c not in lead]]


def _steps(v: Any) -> List[float]:
    """One episode's readaptation steps, from a list ([845, None]) or a field ("618;-")."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return []
    if isinstance(v, str):
        parts = [p for p in v.split(";")] if v else []
        return [float(p) if p not in ("-", "") else math.nan for p in parts]
    return [math.nan if x is None else float(x) for x in v]


def readaptation(df):
    """`df` with `readaptation_steps` replaced in place by `readaptation_1..k` (floats)."""
    if "readaptation_steps" not in df.columns:
        return df
    per = [_steps(v) for v in df["readaptation_steps"]]
    k = max((len(p) for p in per), default=0)
    at = list(df.columns).index("readaptation_steps")
    df = df.drop(columns=["readaptation_steps"])
    for i in range(k):
        df.insert(at + i, f"readaptation_{i + 1}",
                  [p[i] if i < len(p) else math.nan for p in per])
    return df


def integers(df, columns: Iterable[str]):
    """`df` with `columns` (those it has) as int64, or nullable Int64 where a value is missing."""
    for c in columns:
        if c in df.columns:
            df[c] = df[c].astype("Int64" if df[c].isna().any() else "int64")
    return df
