"""`forage.ForageError`: every bad argument, named by its keyword."""

from __future__ import annotations

from typing import Iterable, List, Optional


class ForageError(ValueError):
    """A bad argument or input. `key` is the keyword it is about (`robots`, `set`, `out`, ...);
    `allowed` the allowed values, or the one rule (`an integer >= 1`) when they are not a list;
    `origin` where the refused value came from: "option" (a keyword's value), "scenario" (a
    key of the scenario file), "override" (a `set=` or `grid=` entry), "csv" (a row of a CSV
    file), or None when the error is not about one value (a folder, a parse error).
    The message is forage's, in Python's words (keywords, not flags)."""

    key: Optional[str]
    allowed: List[str]
    origin: Optional[str]

    def __init__(self, message: str, key: Optional[str] = None, allowed: Iterable[str] = (),
                 origin: Optional[str] = None):
        super().__init__(message)
        self.key = key
        self.allowed = list(allowed)
        self.origin = origin

    def __reduce__(self):
        return (type(self), (str(self), self.key, self.allowed, self.origin))
