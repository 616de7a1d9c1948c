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

The numbers and the tables themselves (:data:`MISSING`, :func:`format_number`,
:class:`Column`, :func:`markdown_table`) are :mod:`sphref.markdown`'s, shared
with the sweep's charts and re-exported here.

Cost: negligible (string formatting). No command of its own; used by
``sphref reproduce``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from ..markdown import MISSING, Column, format_number, markdown_table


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
