"""The checks of every keyword before it reaches Rust: the CLI's types (u32, u64, names,
lists) in Python's words. A bad value raises `ForageError` naming the keyword; nothing is
silently dropped or wrapped (no `OverflowError`, no empty list taken as "nothing")."""

from __future__ import annotations

import contextlib
import numbers
import os
import tempfile
from typing import Any, Iterator, List, Mapping, Optional, Sequence, Union

from ._errors import ForageError as _ForageError


def ForageError(message: str, key: str, allowed: Sequence[str] = ()) -> _ForageError:
    """A refused keyword value (`origin` "option")."""
    return _ForageError(message, key, allowed, "option")

U32 = 2**32 - 1
U64 = 2**64 - 1


def integer(key: str, v: Any, lo: int = 0, hi: int = U64, none: bool = False) -> Optional[int]:
    """An integer in [lo, hi] (bools and floats refused)."""
    if v is None and none:
        return None
    rule = f"an integer in [{lo}, {hi}]" if hi < U64 else f"an integer >= {lo}"
    if isinstance(v, bool) or not isinstance(v, numbers.Integral):
        raise ForageError(f"{key}: {v!r} is not an integer (allowed: {rule})", key, [rule])
    v = int(v)
    if not lo <= v <= hi:
        raise ForageError(f"{key}: {v} is out of range (allowed: {rule})", key, [rule])
    return v


def text(key: str, v: Any, none: bool = False) -> Optional[str]:
    """A string."""
    if v is None and none:
        return None
    if not isinstance(v, str):
        raise ForageError(f"{key}: {v!r} is not a string", key, ["a string"])
    return v


def texts(key: str, v: Any) -> List[str]:
    """A non-empty list of strings (one string is a list of one)."""
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, (list, tuple)) or not all(isinstance(x, str) for x in v):
        raise ForageError(f"{key}: {v!r} is not a list of names", key, ["a list of names"])
    if not v:
        raise ForageError(f"{key}: is empty (allowed: a list of at least one name)", key,
                          ["a list of at least one name"])
    return list(v)


def integers(key: str, v: Any, lo: int, hi: int) -> List[int]:
    """A non-empty list of integers in [lo, hi] (one integer is a list of one)."""
    if isinstance(v, numbers.Integral) and not isinstance(v, bool):
        v = [v]
    if not isinstance(v, (list, tuple)):
        raise ForageError(f"{key}: {v!r} is not a list of integers", key,
                          [f"a list of integers in [{lo}, {hi}]"])
    if not v:
        raise ForageError(f"{key}: is empty (allowed: a list of at least one integer)", key,
                          [f"a list of integers in [{lo}, {hi}]"])
    return [integer(key, x, lo, hi) for x in v]


def _toml(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(x) if not isinstance(x, str) else repr(x).replace("'", '"')
                               for x in v) + "]"
    return repr(v) if isinstance(v, float) else str(v)


def overrides(v: Any) -> List[str]:
    """`set`: a list of "key=value" strings, or a dict {key: value}."""
    if v is None:
        return []
    if isinstance(v, Mapping):
        out = []
        for k, x in v.items():
            if not isinstance(k, str) or not k:
                raise ForageError(f"set: {k!r} is not a scenario key", "set", ["key=value"])
            out.append(f"{k}={_toml(x)}")
        return out
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, (list, tuple)) or not all(isinstance(x, str) for x in v):
        raise ForageError(f"set: {v!r} is not a list of key=value strings or a dict", "set",
                          ["a list of key=value strings", "a dict {key: value}"])
    for x in v:
        if "=" not in x:
            raise ForageError(f"set: {x!r}: expected key=value (e.g. robot.speed=0.02)", "set",
                              ["key=value"])
    return list(v)


def path(key: str, v: Any, none: bool = True) -> Optional[str]:
    """A path (str or os.PathLike)."""
    if v is None and none:
        return None
    if not isinstance(v, (str, os.PathLike)):
        raise ForageError(f"{key}: {v!r} is not a path", key, ["a path"])
    return os.fspath(v)


def traced(v: Any) -> Optional[List[int]]:
    """True (every robot: []), False/None (none) or a list of robot indices."""
    if v is None or v is False:
        return None
    if v is True:
        return []
    if isinstance(v, (list, tuple)) and v:
        return [integer("robot_trace", x, 0, U32) for x in v]
    raise ForageError(f"robot_trace: {v!r}: True, False or a non-empty list of robot indices",
                      "robot_trace", ["True", "False", "a list of robot indices"])


RUN_KEYWORDS = ("scenario", "strategy", "challenge", "robots", "seed", "steps", "topology",
                "set", "timeseries_every", "robot_trace", "record_every")


def run_options(scenario: Any = "partition-sweep", strategy: Any = None, challenge: Any = None,
                robots: Any = None, seed: Any = 1, steps: Any = None, topology: Any = None,
                set: Any = None, timeseries_every: Any = 100, robot_trace: Any = None,
                record_every: Any = 10) -> dict:
    """The checked options dict of one episode (`forage.run`'s keywords)."""
    return {
        "scenario": text("scenario", scenario),
        "strategy": text("strategy", strategy, none=True),
        "challenge": text("challenge", challenge, none=True),
        "robots": integer("robots", robots, 1, U32, none=True),
        "seed": integer("seed", seed, 0, U64),
        "steps": integer("steps", steps, 1, U64, none=True),
        "topology": text("topology", topology, none=True),
        "set": overrides(set),
        "timeseries_every": integer("timeseries_every", timeseries_every, 1, U64, none=True),
        "robot_trace": traced(robot_trace),
        "record_every": integer("record_every", record_every, 1, U64),
    }


def unknown(kind: str, given: Sequence[str], allowed: Sequence[str]) -> None:
    """Refuses keywords that are not `allowed`."""
    bad = [k for k in given if k not in allowed]
    if bad:
        raise ForageError(f"{bad[0]}: not a keyword of {kind} (allowed: {', '.join(allowed)})",
                          bad[0], list(allowed))


Number = Union[int, float]


def command(name: str, given: Mapping[str, Any]) -> str:
    """The call as the sweep folder's `command.txt` records it: `name(k=v, ...)`."""
    return f"{name}(" + ", ".join(f"{k}={v!r}" for k, v in given.items()) + ")"


@contextlib.contextmanager
def sweep_folder(out: Optional[str], prefix: str) -> Iterator[str]:
    """The folder a sweep runs in: `out`, or (None) a temporary one, removed afterwards."""
    if out is not None:
        yield out
        return
    with tempfile.TemporaryDirectory(prefix=prefix) as tmp:
        yield os.path.join(tmp, "sweep")
