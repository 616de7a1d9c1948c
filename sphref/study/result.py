"""A cell's result as data: what it measured, what it concludes, what it drew.

A cell returns a :class:`CellResult`: its *blocks* in report order and a
few facts about the run of the cell. A block is one of

- :class:`~sphref.report.Heading`, :class:`~sphref.report.Text`,
  :class:`~sphref.report.Table` (columns with units) and
  :class:`~sphref.report.Figure` (a PNG in the cell's folder with the file of
  reduced data it was drawn from), the report blocks of :mod:`sphref.report`
  (re-exported here), which the sweep's charts use too;
- :class:`Verdicts` — the cell's :class:`~sphref.study.verdicts.Verdict` s
  (claim, word, evidence with its threshold).

Nothing here formats a report: :mod:`sphref.study.render` turns results
into ``REPORT.md``, and the verdict summary is counted from the
:class:`Verdict` objects, never read back from text.

A result is stored as ``cells/<name>/result.json`` (:func:`dump` /
:func:`load`); :func:`load` validates every field and names the file and
the field it rejects, so a damaged or foreign file is never rendered.

Cost: negligible (records of a few hundred numbers).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

from ..report import (
    Column,
    Figure,
    Heading,
    Table,
    Text,
    figure,
    json_ready,
    save_figure_data,
    write_json_atomically,
)
from .verdicts import VOCABULARY, Verdict

#: the ``format`` field of a stored result; :data:`VERSION` its layout
FORMAT = "sphref-cell-result"
VERSION = 1


@dataclass(frozen=True)
class Verdicts:
    """The verdicts of the blocks before them; ``investigated`` (a docs page
    and anchor) is cited when one of them is not ``agrees``."""

    items: tuple[Verdict, ...]
    investigated: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "items", tuple(self.items))
        if not self.items:
            raise ValueError("a verdicts block needs at least one verdict, got 0")


Block = Union[Heading, Text, Table, Figure, Verdicts]
BLOCK_KINDS: dict[str, type] = {
    "heading": Heading,
    "text": Text,
    "table": Table,
    "figure": Figure,
    "verdicts": Verdicts,
}


@dataclass(frozen=True)
class CellResult:
    """What a cell returns: its blocks in order, what ``--quick`` reduced (a
    sentence, or ``None``) and any further JSON-able data it keeps (the runs'
    records, rows no table shows)."""

    blocks: tuple[Block, ...]
    reduced: str | None = None
    data: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "blocks", tuple(self.blocks))
        for block in self.blocks:
            if not isinstance(block, tuple(BLOCK_KINDS.values())):
                raise ValueError(
                    f"a block must be one of {', '.join(BLOCK_KINDS)}, got {type(block).__name__}"
                )

    def verdicts(self) -> list[Verdict]:
        """Every verdict of the cell, in order."""
        return [v for block in self.blocks if isinstance(block, Verdicts) for v in block.items]

    def figures(self) -> list[Figure]:
        return [block for block in self.blocks if isinstance(block, Figure)]


# ---------------------------------------------------------------------------
# stored form
# ---------------------------------------------------------------------------


def _block_json(block: Block) -> dict[str, Any]:
    if isinstance(block, Heading):
        return {"kind": "heading", "text": block.text, "level": block.level}
    if isinstance(block, Text):
        return {"kind": "text", "markdown": block.markdown}
    if isinstance(block, Table):
        return {
            "kind": "table",
            "columns": [
                {"header": c.header, "key": c.key, "digits": c.digits, "units": c.units}
                for c in block.columns
            ],
            "rows": [dict(row) for row in block.rows],
        }
    if isinstance(block, Figure):
        return {"kind": "figure", "image": block.image, "caption": block.caption, "data": block.data}
    return {
        "kind": "verdicts",
        "items": [v.as_dict() for v in block.items],
        "investigated": block.investigated,
    }


def to_json(result: CellResult, *, name: str, mode: str, seconds: float) -> dict[str, Any]:
    """The stored form of ``result`` of cell ``name`` run in ``mode`` in ``seconds``."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "cell": name,
        "mode": mode,
        "seconds": seconds,
        "reduced": result.reduced,
        "blocks": [_block_json(b) for b in result.blocks],
        "data": json_ready(dict(result.data)),
    }


@dataclass(frozen=True)
class Stored:
    """A result read back: the cell's name, mode and run time with its result."""

    cell: str
    mode: str
    seconds: float
    result: CellResult


class _Reader:
    """Reads one stored result, naming the file and the field it rejects."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, message: str) -> ValueError:
        return ValueError(f"{self.source}: {where}: {message}")

    def get(self, obj: Any, key: str, kinds: tuple[type, ...], where: str) -> Any:
        if not isinstance(obj, dict) or key not in obj:
            raise self.fail(where, f"missing {key!r}")
        value = obj[key]
        if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
            names = " or ".join(k.__name__ for k in kinds)
            raise self.fail(f"{where}.{key}", f"must be {names}, got {type(value).__name__}")
        return value

    def block(self, raw: Any, where: str) -> Block:
        kind = self.get(raw, "kind", (str,), where)
        if kind not in BLOCK_KINDS:
            raise self.fail(f"{where}.kind", f"must be one of {', '.join(BLOCK_KINDS)}, got {kind!r}")
        try:
            if kind == "heading":
                return Heading(self.get(raw, "text", (str,), where), self.get(raw, "level", (int,), where))
            if kind == "text":
                return Text(self.get(raw, "markdown", (str,), where))
            if kind == "table":
                columns = []
                for k, col in enumerate(self.get(raw, "columns", (list,), where)):
                    at = f"{where}.columns[{k}]"
                    columns.append(
                        Column(
                            self.get(col, "header", (str,), at),
                            self.get(col, "key", (str,), at),
                            self.get(col, "digits", (int,), at),
                            self.get(col, "units", (str,), at),
                        )
                    )
                rows = self.get(raw, "rows", (list,), where)
                for k, row in enumerate(rows):
                    if not isinstance(row, dict):
                        raise self.fail(f"{where}.rows[{k}]", f"must be an object, got {type(row).__name__}")
                return Table(tuple(columns), tuple(rows))
            if kind == "figure":
                return Figure(
                    self.get(raw, "image", (str,), where),
                    self.get(raw, "caption", (str,), where),
                    self.get(raw, "data", (str,), where),
                )
            items = []
            for k, item in enumerate(self.get(raw, "items", (list,), where)):
                at = f"{where}.items[{k}]"
                word = self.get(item, "verdict", (str,), at)
                if word not in VOCABULARY:
                    raise self.fail(f"{at}.verdict", f"must be one of {', '.join(VOCABULARY)}, got {word!r}")
                items.append(
                    Verdict(self.get(item, "claim", (str,), at), word, self.get(item, "evidence", (str,), at))
                )
            investigated = raw.get("investigated")
            if investigated is not None and not isinstance(investigated, str):
                raise self.fail(f"{where}.investigated", f"must be a string or null, got {investigated!r}")
            return Verdicts(tuple(items), investigated)
        except ValueError as error:
            if str(error).startswith(self.source):
                raise
            raise self.fail(where, str(error)) from None


def from_json(raw: Any, *, source: str) -> Stored:
    """The :class:`Stored` result of ``raw`` (as :func:`to_json` wrote it);
    ``ValueError`` naming ``source`` and the first field that is wrong."""
    reader = _Reader(source)
    if not isinstance(raw, dict):
        raise reader.fail("top level", f"must be an object, got {type(raw).__name__}")
    if raw.get("format") != FORMAT or raw.get("version") != VERSION:
        raise reader.fail(
            "format",
            f"must be {FORMAT!r} version {VERSION}, got {raw.get('format')!r} version {raw.get('version')!r}",
        )
    seconds = reader.get(raw, "seconds", (int, float), "top level")
    if not (math.isfinite(seconds) and seconds >= 0):
        raise reader.fail("seconds", f"must be a finite number >= 0, got {seconds!r}")
    reduced = raw.get("reduced")
    if reduced is not None and not isinstance(reduced, str):
        raise reader.fail("reduced", f"must be a string or null, got {type(reduced).__name__}")
    data = reader.get(raw, "data", (dict,), "top level")
    blocks = tuple(
        reader.block(b, f"blocks[{k}]") for k, b in enumerate(reader.get(raw, "blocks", (list,), "top level"))
    )
    return Stored(
        cell=reader.get(raw, "cell", (str,), "top level"),
        mode=reader.get(raw, "mode", (str,), "top level"),
        seconds=float(seconds),
        result=CellResult(blocks, reduced, data),
    )


def dump(path: Path, result: CellResult, *, name: str, mode: str, seconds: float) -> None:
    """Write ``result`` to ``path`` atomically."""
    write_json_atomically(path, to_json(result, name=name, mode=mode, seconds=seconds))


def load(path: Path) -> Stored:
    """Read and validate the result at ``path`` (``ValueError`` naming it if it
    is not one; ``OSError`` if it cannot be read)."""
    text = path.read_text()
    try:
        raw = json.loads(text)
    except ValueError as error:
        raise ValueError(f"{path}: not JSON ({error})") from None
    return from_json(raw, source=str(path))


__all__ = [
    "BLOCK_KINDS",
    "Block",
    "CellResult",
    "Column",
    "FORMAT",
    "Figure",
    "Heading",
    "Stored",
    "Table",
    "Text",
    "VERSION",
    "Verdicts",
    "dump",
    "figure",
    "from_json",
    "load",
    "save_figure_data",
    "to_json",
    "write_json_atomically",
]
