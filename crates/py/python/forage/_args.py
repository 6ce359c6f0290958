"""The checks of every keyword before it reaches Rust: the CLI's types (u32, u64, names,
lists) in Python's words. A bad value raises `ForageError` naming the keyword; nothing is
silently dropped or wrapped (no `OverflowError`, no empty list taken as "nothing")."""

from __future__ import annotations

import contextlib
from collections.abc import Iterable as _Iterable
import math
import numbers
import os
import tempfile
from typing import Any, Iterator, List, Literal, Mapping, Optional, Sequence, Union, overload

from ._errors import ForageError as _ForageError


def refusal(message: str, key: str, allowed: Sequence[str] = ()) -> _ForageError:
    """A refused keyword value: the `ForageError` to raise (`origin` "option")."""
    return _ForageError(message, key, allowed, "option")

U32 = 2**32 - 1
U64 = 2**64 - 1


def _is_bool(v: Any) -> bool:
    """Python's or numpy's bool (`numpy.bool_`, named `numpy.bool` from numpy 2)."""
    t = type(v)
    return isinstance(v, bool) or (t.__module__ == "numpy" and t.__name__ in ("bool_", "bool"))


def sequence(v: Any) -> Optional[list]:
    """`v` as a list when it is a sequence of values: a list, tuple or range, a 1-d numpy array,
    a pandas Series or Index (any iterable but a string, bytes, a mapping or a 0-d array);
    None otherwise."""
    if isinstance(v, (str, bytes, Mapping)) or not isinstance(v, _Iterable):
        return None
    if getattr(v, "ndim", 1) != 1:
        return None
    return list(v)


@overload
def integer(key: str, v: Any, lo: int = ..., hi: int = ...,
            none: Literal[False] = ...) -> int: ...
@overload
def integer(key: str, v: Any, lo: int = ..., hi: int = ..., *,
            none: bool) -> Optional[int]: ...
def integer(key: str, v: Any, lo: int = 0, hi: int = U64, none: bool = False) -> Optional[int]:
    """An integer in [lo, hi] (bools and floats refused)."""
    if v is None and none:
        return None
    rule = f"an integer in [{lo}, {hi}]" if hi < U64 else f"an integer >= {lo}"
    if _is_bool(v) or not isinstance(v, numbers.Integral):
        raise refusal(f"{key}: {v!r} is not an integer (allowed: {rule})", key, [rule])
    v = int(v)
    if not lo <= v <= hi:
        raise refusal(f"{key}: {v} is out of range (allowed: {rule})", key, [rule])
    return v


def _utf8(key: str, v: str) -> str:
    """`v` if it can cross into Rust as UTF-8 (no lone surrogates, e.g. from os.fsdecode)."""
    try:
        v.encode("utf-8")
    except UnicodeEncodeError:
        raise refusal(f"{key}: {v!r} is not valid UTF-8 text", key,
                          ["a string of valid Unicode"]) from None
    return v


def number(key: str, v: Any, lo: float = 0.0) -> float:
    """A finite number >= lo (bools refused)."""
    rule = f"a finite number >= {lo:g}"
    if _is_bool(v) or not isinstance(v, numbers.Real):
        raise refusal(f"{key}: {v!r} is not a number (allowed: {rule})", key, [rule])
    try:
        f = float(v)
    except OverflowError:
        f = math.inf
    if not (math.isfinite(f) and f >= lo):
        raise refusal(f"{key}: {v!r} is out of range (allowed: {rule})", key, [rule])
    return f


@overload
def text(key: str, v: Any, none: Literal[False] = ...) -> str: ...
@overload
def text(key: str, v: Any, none: bool) -> Optional[str]: ...
def text(key: str, v: Any, none: bool = False) -> Optional[str]:
    """A string (valid Unicode)."""
    if v is None and none:
        return None
    if not isinstance(v, str):
        raise refusal(f"{key}: {v!r} is not a string", key, ["a string"])
    return _utf8(key, v)


def flag(key: str, v: Any) -> bool:
    """True or False (numpy's bools too; no truthy strings or numbers)."""
    if _is_bool(v):
        return bool(v)
    raise refusal(f"{key}: {v!r} is not True or False", key, ["True", "False"])


def texts(key: str, v: Any) -> List[str]:
    """A non-empty list of strings (one string is a list of one)."""
    if isinstance(v, str):
        v = [v]
    seq = sequence(v)
    if seq is None or not all(isinstance(x, str) for x in seq):
        raise refusal(f"{key}: {v!r} is not a list of names", key, ["a list of names"])
    v = [str(x) for x in seq]
    if not v:
        raise refusal(f"{key}: is empty (allowed: a list of at least one name)", key,
                          ["a list of at least one name"])
    return [_utf8(key, x) for x in v]


def integers(key: str, v: Any, lo: int, hi: int) -> List[int]:
    """A non-empty list of integers in [lo, hi] (one integer is a list of one)."""
    if isinstance(v, numbers.Integral) and not _is_bool(v):
        v = [v]
    seq = sequence(v)
    if seq is None:
        raise refusal(f"{key}: {v!r} is not a list of integers", key,
                          [f"a list of integers in [{lo}, {hi}]"])
    v = seq
    if not v:
        raise refusal(f"{key}: is empty (allowed: a list of at least one integer)", key,
                          [f"a list of integers in [{lo}, {hi}]"])
    return [integer(key, x, lo, hi) for x in v]


def jobs(v: Any) -> int:
    """`jobs`: worker threads, None or 0 for all cores, at most forage-lab's threads per core
    (checked here, before any folder is made)."""
    from . import _native

    n = integer("jobs", v, 0, 4096, none=True) or 0
    _native.check_jobs(n)
    return n


def points(v: Any) -> Optional[List[float]]:
    """`points`: Borda points by rank, a non-empty list of finite numbers (None: the thesis's)."""
    if v is None:
        return None
    rule = "a list of finite numbers (Borda points by rank, e.g. [4, 3, 2, 0, 0])"
    if isinstance(v, (str, bytes, Mapping)) or not isinstance(v, _Iterable):
        raise refusal(f"points: {v!r} is not a list of numbers (allowed: {rule})", "points",
                          [rule])
    v = sequence(v)
    if v is None:
        raise refusal(f"points: is not a list of numbers (allowed: {rule})", "points",
                          [rule])
    if not v:
        raise refusal(f"points: is empty (allowed: {rule})", "points", [rule])
    out = []
    for p in v:
        if _is_bool(p) or not isinstance(p, numbers.Real):
            raise refusal(f"points: {p!r} is not a number (allowed: {rule})", "points",
                              [rule])
        try:
            f = float(p)
        except OverflowError:
            f = float("inf")
        if not math.isfinite(f):
            raise refusal(f"points: {p!r} is not finite (allowed: {rule})", "points", [rule])
        out.append(f)
    return out


def _toml(v: Any) -> str:
    """A value as the text of a `key=value` override (numpy scalars and arrays as Python's)."""
    if _is_bool(v):
        return "true" if v else "false"
    if isinstance(v, str):
        return str(v)
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    seq = sequence(v)
    if seq is not None:
        return "[" + ", ".join(_toml(x) if not isinstance(x, str) else repr(str(x)).replace("'", '"')
                               for x in seq) + "]"
    return str(v)


def overrides(v: Any) -> List[str]:
    """`set`: a list of "key=value" strings, or a dict {key: value}."""
    if v is None:
        return []
    if isinstance(v, Mapping):
        out = []
        for k, x in v.items():
            if not isinstance(k, str) or not k:
                raise refusal(f"set: {k!r} is not a scenario key", "set", ["key=value"])
            out.append(_utf8("set", f"{k}={_toml(x)}"))
        return out
    if isinstance(v, str):
        v = [v]
    seq = sequence(v)
    if seq is None or not all(isinstance(x, str) for x in seq):
        raise refusal(f"set: {v!r} is not a list of key=value strings or a dict", "set",
                          ["a list of key=value strings", "a dict {key: value}"])
    v = [str(x) for x in seq]
    for x in v:
        if "=" not in x:
            raise refusal(f"set: {x!r}: expected key=value (e.g. robot.speed=0.02)", "set",
                              ["key=value"])
    return [_utf8("set", x) for x in v]


@overload
def path(key: str, v: Any, none: Literal[False]) -> str: ...
@overload
def path(key: str, v: Any, none: bool = ...) -> Optional[str]: ...
def path(key: str, v: Any, none: bool = True) -> Optional[str]:
    """A path (str or os.PathLike of str): not empty, no NUL character."""
    if v is None and none:
        return None
    if isinstance(v, os.PathLike):
        try:
            v = os.fspath(v)
        except TypeError:
            v = None
    if not isinstance(v, str):
        raise refusal(f"{key}: {v!r} is not a path", key, ["a path"])
    if not v or "\0" in v:
        raise refusal(f"{key}: {v!r} is not a path (empty, or with a NUL character)", key,
                          ["a path"])
    return v


def traced(v: Any) -> Optional[List[int]]:
    """True (every robot: []), False/None (none) or a list of robot indices."""
    if v is None or v is False:
        return None
    if v is True:
        return []
    seq = sequence(v)
    if seq:
        return [integer("robot_trace", x, 0, U32) for x in seq]
    raise refusal(f"robot_trace: {v!r}: True, False or a non-empty list of robot indices",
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


def renamed(e: _ForageError, old: str, new: str) -> _ForageError:
    """The error `e` about keyword `old` as one about `new` (the same value under another
    function's keyword); other errors unchanged."""
    if e.key != old:
        return e
    msg = str(e)
    if msg.startswith(f"{old}:"):
        msg = f"{new}:" + msg[len(old) + 1:]
    return _ForageError(msg, new, e.allowed, e.origin)


def unknown(kind: str, given: Sequence[str], allowed: Sequence[str]) -> None:
    """Refuses keywords that are not `allowed`."""
    bad = [k if isinstance(k, str) else repr(k) for k in given if k not in allowed]
    if bad:
        raise refusal(f"{bad[0]}: not a keyword of {kind} (allowed: {', '.join(allowed)})",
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


#: The size cap of a table forage reads back (as forage_core::files::TABLE_CAP: 1 GiB).
TABLE_CAP = 1 << 30


def regular_file(key: str, path: str, cap: int = TABLE_CAP) -> str:
    """`path`, if it is a regular file (links followed) of at most `cap` bytes: a named pipe
    or a device in a sweep folder would block a read forever or feed it without end."""
    import stat

    try:
        st = os.stat(path)
    except OSError as e:
        raise refusal(f"{key}: {path}: cannot read: {e.strerror}", key,
                          ["a regular file"]) from None
    if not stat.S_ISREG(st.st_mode):
        kind = ("a folder" if stat.S_ISDIR(st.st_mode) else "a named pipe"
                if stat.S_ISFIFO(st.st_mode) else "a device"
                if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode) else "not a regular file")
        raise refusal(f"{key}: {path}: is {kind}; forage reads only regular files", key,
                          ["a regular file"])
    if st.st_size > cap:
        raise refusal(f"{key}: {path}: is {st.st_size} bytes long; at most {cap} are read",
                          key, [f"a file of at most {cap} bytes"])
    return path
