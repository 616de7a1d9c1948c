"""Numbers and markdown tables, written deterministically: the same numbers
always give the same bytes (fixed significant digits, no locale, no
timestamps). The study's report (:mod:`sphref.study.tables`) and the sweep's
charts (:mod:`sphref.sweep.charts`) write their tables with these.

Example::

    cols = [Column("nr", "n_rings"), Column("max RE", "max_re")]
    text = markdown_table(cols, [{"n_rings": 22, "max_re": 3.1e-3}])

Cost: negligible (string formatting).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from . import _checks

#: What an empty cell shows (value not available, e.g. not recoverable from the scan).
MISSING = "—"


def format_number(value: object, digits: int = 3) -> str:
    """A cell: ``None`` -> ``—``; bools and strings as they are; integers
    exactly; floats to ``digits`` significant digits (``%g``-style, so
    ``0.0570`` -> ``0.057`` and ``3.28e-03`` -> ``0.00328``; below 1e-4 or from
    1e6 in exponent form)."""
    if not _checks.is_whole(digits, 1):
        raise ValueError(f"digits must be a whole number >= 1, got {digits!r}")
    if value is None:
        return MISSING
    if isinstance(value, (bool, str)):
        return str(value)
    if isinstance(value, int):
        return str(value)
    try:
        number = float(value)  # type: ignore[arg-type]  # numpy scalars too; a non-number raises, caught below
    except (TypeError, ValueError):
        raise ValueError(f"value must be a number, string or None, got {type(value).__name__}") from None
    if math.isnan(number):
        return "nan"
    if math.isinf(number):
        return "inf" if number > 0 else "-inf"
    if number == 0.0:
        return "0"
    if float(number).is_integer() and abs(number) < 1e6 and not isinstance(value, float):
        return str(int(number))
    return f"{number:.{int(digits)}g}"


@dataclass(frozen=True)
class Column:
    """A table column: its header, the row key it reads, its significant
    digits and its units (shown after the header in parentheses; ``""``: a
    pure number or a label)."""

    header: str
    key: str
    digits: int = 3
    units: str = ""

    def __post_init__(self) -> None:
        if not self.header or not self.key:
            raise ValueError(f"a column needs a header and a key, got {self.header!r}, {self.key!r}")
        if not _checks.is_whole(self.digits, 1):
            raise ValueError(f"digits must be a whole number >= 1, got {self.digits!r}")

    def title(self) -> str:
        """The header as a table shows it: ``header (units)``."""
        return f"{self.header} ({self.units})" if self.units else self.header


def markdown_table(columns: Sequence[Column], rows: Sequence[Mapping[str, object]]) -> str:
    """A GitHub markdown table; a row without a column's key shows ``—``.
    Numbers are right-aligned, everything else left-aligned by the first row."""
    if not columns:
        raise ValueError("columns must not be empty, got 0 columns")
    header = "| " + " | ".join(_cell(c.title()) for c in columns) + " |"
    aligns = []
    for column in columns:
        first = next((row.get(column.key) for row in rows if row.get(column.key) is not None), None)
        numeric = isinstance(first, (int, float)) and not isinstance(first, bool)
        aligns.append("---:" if numeric else ":---")
    rule = "| " + " | ".join(aligns) + " |"
    body = [
        "| " + " | ".join(_cell(format_number(row.get(c.key), c.digits)) for c in columns) + " |"
        for row in rows
    ]
    return "\n".join([header, rule, *body]) + "\n"


def _cell(text: str) -> str:
    """Escape the markdown table separator inside a cell."""
    return text.replace("|", "\\|")


__all__ = ["MISSING", "Column", "format_number", "markdown_table"]
