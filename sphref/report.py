"""The blocks of a report, as data: what a study cell or a sweep's chart
command says, before anything is formatted.

- :class:`Heading` — a title;
- :class:`Text` — prose that was computed (settings, a sentence on a trend);
- :class:`Table` — rows of numbers (and labels) under
  :class:`~sphref.markdown.Column` s that carry their header, units and
  significant digits;
- :class:`Figure` — a PNG with its caption and the file of reduced data it
  was drawn from (JSON beside it, :func:`save_figure_data`).

The study adds its verdicts (:mod:`sphref.study.result`); its renderer
(:mod:`sphref.study.render`) turns blocks into Markdown. Nothing here
formats a report.

Cost: negligible (records of a few hundred numbers).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Union

from . import files
from .markdown import Column

#: what a table cell may hold
Value = Union[None, bool, int, float, str]


@dataclass(frozen=True)
class Heading:
    """A title (level 3: below the report's section titles)."""

    text: str
    level: int = 3


@dataclass(frozen=True)
class Text:
    """Computed prose, in Markdown (one or more paragraphs)."""

    markdown: str


@dataclass(frozen=True)
class Table:
    """Rows under columns; a row lacking a column's key shows as missing."""

    columns: tuple[Column, ...]
    rows: tuple[Mapping[str, Value], ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "columns", tuple(self.columns))
        object.__setattr__(self, "rows", tuple(dict(row) for row in self.rows))
        if not self.columns:
            raise ValueError("a table needs at least one column, got 0")
        for row in self.rows:
            for column in self.columns:
                value = row.get(column.key)
                if not _is_value(value):
                    raise ValueError(
                        f"table column {column.header!r}: a cell must be a number, string, bool or "
                        f"None, got {type(value).__name__}"
                    )


@dataclass(frozen=True)
class Figure:
    """A figure: ``image`` and ``data`` are paths relative to the folder of
    the blocks (a cell's folder) (the PNG, and the JSON of the reduced data it was drawn from)."""

    image: str
    caption: str
    data: str

    def __post_init__(self) -> None:
        if not self.caption:
            raise ValueError(f"figure {self.image!r} needs a caption, got ''")
        for name in ("image", "data"):
            value = getattr(self, name)
            if not value or Path(value).is_absolute() or ".." in Path(value).parts:
                raise ValueError(f"figure {name} must be a path inside the cell's folder, got {value!r}")


#: a block of :mod:`sphref.report` (the study adds its verdicts)
ReportBlock = Union[Heading, Text, Table, Figure]


def _is_value(value: object) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


# ---------------------------------------------------------------------------
# the reduced data behind a figure
# ---------------------------------------------------------------------------


def json_ready(value: Any) -> Any:
    """``value`` with NumPy arrays and scalars as lists and floats (JSON-able)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value


def write_json_atomically(path: Path, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` atomically (:func:`sphref.files.write_json`:
    a temporary file, ``fsync``, a rename), so that a reader sees the old file
    or the new one, never a part."""
    path.parent.mkdir(parents=True, exist_ok=True)
    files.write_json(path, json_ready(data), indent=1, sort_keys=True)


def save_figure_data(image: Path, data: Mapping[str, Any], *, description: str) -> Path:
    """Save the reduced data a figure was drawn from as ``<image stem>.json``
    beside the PNG (``description`` says what the arrays are, with units);
    returns its path."""
    if not description:
        raise ValueError("description must say what the figure's data are, got ''")
    path = image.with_suffix(".json")
    write_json_atomically(path, {"figure": image.name, "description": description, "data": data})
    return path


def figure(image: Path, caption: str, data: Path, *, cell_dir: Path) -> Figure:
    """The :class:`Figure` block of a PNG and its data file, both in ``cell_dir``
    (the folder the report's paths are relative to)."""
    return Figure(
        image=image.relative_to(cell_dir).as_posix(),
        caption=caption,
        data=data.relative_to(cell_dir).as_posix(),
    )


__all__ = [
    "Column",
    "Figure",
    "Heading",
    "ReportBlock",
    "Table",
    "Text",
    "Value",
    "figure",
    "save_figure_data",
    "write_json_atomically",
]
