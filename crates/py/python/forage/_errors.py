"""`forage.ForageError`: every bad argument, named by its keyword."""

from __future__ import annotations

import unicodedata
from typing import Iterable, List, Optional

_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def one_line(text: str) -> str:
    """`text` on one line: every control, line-separator, format or surrogate character
    escaped (`\\n`, `\\x1b`, `\\u2028`, `\\udcff`), so that a refused value cannot break or
    colour the line it is shown on."""
    out = []
    for ch in str(text):
        if ch in _NAMED:
            out.append(_NAMED[ch])
        elif unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Zl", "Zp"):
            n = ord(ch)
            out.append(f"\\x{n:02x}" if n < 0x100 else f"\\u{n:04x}" if n < 0x10000
                       else f"\\U{n:08x}")
        else:
            out.append(ch)
    return "".join(out)


class ForageError(ValueError):
    """A bad argument or input. `key` is the keyword it is about (`robots`, `set`, `out`, ...);
    `allowed` the allowed values, or the one rule (`an integer >= 1`) when they are not a list;
    `origin` where the refused value came from: "option" (a keyword's value), "scenario" (a
    key of the scenario file), "override" (a `set=` or `grid=` entry), "csv" (a row of a CSV
    file), or None when the error is not about one value (a folder, a parse error).
    The message is forage's, in Python's words (keywords, not flags), on one line: control
    characters of a refused value are escaped (`one_line`)."""

    key: Optional[str]
    allowed: List[str]
    origin: Optional[str]

    def __init__(self, message: str, key: Optional[str] = None, allowed: Iterable[str] = (),
                 origin: Optional[str] = None):
        super().__init__(one_line(message))
        self.key = key
        self.allowed = list(allowed)
        self.origin = origin

    def __reduce__(self):
        return (type(self), (str(self), self.key, self.allowed, self.origin))
