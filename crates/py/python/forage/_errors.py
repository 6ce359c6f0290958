"""`forage.ForageError`: every bad argument, named by its keyword."""

from __future__ import annotations

from typing import Iterable, List, Optional


class ForageError(ValueError):
    """A bad argument or input. `key` is the keyword it is about (`robots`, `set`, `out`, ...);
    `allowed` the allowed values, or the one rule (`an integer >= 1`) when they are not a list.
    The message is forage's, in Python's words (keywords, not flags)."""

    key: Optional[str]
    allowed: List[str]

    def __init__(self, message: str, key: Optional[str] = None, allowed: Iterable[str] = ()):
        super().__init__(message)
        self.key = key
        self.allowed = list(allowed)

    def __reduce__(self):
        return (type(self), (str(self), self.key, self.allowed))
