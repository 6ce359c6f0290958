"""Progress of a long call (`forage.sweep`, `forage.run_many`), through Python: `progress=True`
shows a bar with rate and ETA (tqdm where it is installed, else one line rewritten on
`sys.stderr`), `progress=callable` receives `(done, total)` as episodes finish, `False` or None
shows nothing. The native code never writes to the process's stderr itself."""

from __future__ import annotations

import sys
import time
from typing import Any, Callable, Optional

from ._errors import ForageError

Callback = Callable[[int, int], Any]


def handler(key: str, v: Any) -> Optional[Callback]:
    """The callback `v` asks for: None, a bar, or `v` itself."""
    from ._args import _is_bool

    if v is None or (_is_bool(v) and not v):
        return None
    if _is_bool(v):
        return bar()
    if callable(v):
        return v
    raise ForageError(f"{key}: {v!r} is neither a bool nor a callable(done, total)", key,
                      ["True", "False", "a callable(done, total)"])


def bar(stream: Any = None, unit: str = "episodes") -> Callback:
    """A progress bar: tqdm's where installed, else a line `done/total unit, rate/s, ETA s`
    rewritten in place on `stream` (default sys.stderr) and ended at the last episode."""
    try:
        from tqdm.auto import tqdm  # type: ignore[import-untyped]
    except ImportError:
        tqdm = None
    # The clock starts when the bar is made (the call's start), not at its first tick.
    state: dict = {"start": time.monotonic()}

    def show(done: int, total: int) -> None:
        if tqdm is not None and stream is None:
            b = state.get("bar")
            if b is None:
                b = state["bar"] = tqdm(total=total, unit=unit.rstrip("s") or unit)
            b.update(done - b.n)
            if done >= total:
                b.close()
            return
        out = stream if stream is not None else sys.stderr
        elapsed = max(time.monotonic() - state["start"], 1e-9)
        rate = done / elapsed
        eta = (total - done) / rate if rate > 0 else float("inf")
        line = f"{done}/{total} {unit}, {rate:.1f}/s, ETA {eta:.0f} s"
        out.write("\r" + line + ("\n" if done >= total else ""))
        out.flush()

    return show
