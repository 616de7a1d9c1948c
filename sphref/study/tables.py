"""Small helpers that write the sections of ``REPORT.md`` deterministically.

A report section is a title, a markdown table (our numbers with the paper's
in the column beside them), figures, and a sentence per table saying where we
agree and where not. These helpers only format; the sentences' content comes
from the study modules. Formatting is deterministic: the same numbers always give
the same bytes (fixed significant digits, no locale, no timestamps).

Example::

    cols = [Column("nr", "n_rings"), Column("max RE (ours)", "max_re"),
            Column("max RE (paper)", "max_re_paper")]
    text = markdown_table(cols, [{"n_rings": 22, "max_re": 3.1e-3, "max_re_paper": 3.28e-3}])

Cost: negligible (string formatting). No command of its own; used by
``sphref reproduce``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from .. import _checks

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


def ratio(ours: float | None, paper: float | None) -> float | None:
    """``ours / paper``, or ``None`` when either is missing or the paper's is 0."""
    if ours is None or paper is None or paper == 0 or not math.isfinite(float(ours)):
        return None
    return float(ours) / float(paper)


def ratio_range_sentence(name: str, pairs: Sequence[tuple[float | None, float | None]]) -> str:
    """One sentence on how far ours are from the paper's: the range of
    ``ours/paper`` over the cells where both exist (deterministic wording)."""
    ratios = [r for r in (ratio(o, p) for o, p in pairs) if r is not None]
    if not ratios:
        return f"{name}: no cell has both our value and the paper's."
    low, high = min(ratios), max(ratios)
    return (
        f"{name}: over {len(ratios)} cell(s) with both values, ours/paper ranges from "
        f"{format_number(low)} to {format_number(high)}."
    )


def unfinished_runs_sentence(
    rows: Sequence[Mapping[str, object]], label: Callable[[Mapping[str, object]], str]
) -> str:
    """``"N run(s) did not finish: <label>: <status>; ...."`` for the rows whose
    ``status`` is not ``"ok"``, or ``""`` when every run finished."""
    failed = [row for row in rows if row["status"] != "ok"]
    if not failed:
        return ""
    return (
        f"{len(failed)} run(s) did not finish: "
        + "; ".join(f"{label(row)}: {row['status']}" for row in failed)
        + "."
    )


def figure(path: str | os.PathLike[str], caption: str, *, relative_to: str | os.PathLike[str]) -> str:
    """Markdown that embeds the image ``path`` (made relative to the report's
    directory ``relative_to``) with a caption line below it."""
    if not caption:
        raise ValueError("caption must be a non-empty string, got ''")
    relative = Path(os.path.relpath(Path(path), Path(relative_to))).as_posix()
    return f"![{caption}]({relative})\n\n*{caption}*\n"


__all__ = ["MISSING", "Column", "figure", "format_number", "markdown_table", "ratio", "ratio_range_sentence"]


#: (colour, line style, marker) cycled over the curves of a study figure, so
#: that overlapping curves stay apart in colour, dash and marker at once
CURVE_STYLES = (
    ("tab:blue", "-", "o"),
    ("tab:orange", "--", "s"),
    ("tab:green", ":", "^"),
    ("tab:red", "-.", "v"),
    ("tab:purple", "--", "D"),
    ("tab:brown", ":", "P"),
    ("tab:pink", "-.", "X"),
    ("tab:gray", "-", "*"),
)


def curve_style(k: int) -> tuple[str, str, str]:
    """``(colour, line style, marker)`` of the ``k``-th curve of a figure."""
    return CURVE_STYLES[k % len(CURVE_STYLES)]
