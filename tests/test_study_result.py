"""A cell's result is data: blocks (headings, text, tables, figures with their
data, verdicts) that one renderer turns into REPORT.md. The verdict summary is
counted from the Verdict objects; a stored result is validated when read."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

from sphref.study import Cell, render, result, tables
from sphref.study.result import CellResult, Figure, Heading, Stored, Table, Text, Verdicts
from sphref.study.verdicts import AGREES, DIFFERS, NOT_REPRODUCED, Verdict

ROOT = Path(__file__).resolve().parents[1]


def _hand_made() -> dict[str, Stored]:
    """Two cells: three verdicts, two words, a table with units and a figure."""
    first = CellResult(
        (
            Heading("Table A analogue"),
            Table(
                (tables.Column("nr", "nr"), tables.Column("max RE", "re", units="%")),
                ({"nr": 22, "re": 0.0312}, {"nr": 44, "re": None}),
            ),
            Verdicts(
                (
                    Verdict("Table A: printed values", AGREES, "ours/paper 0.9"),
                    Verdict("Table A: the trend", DIFFERS, "ours grows by 30 %"),
                ),
                investigated="docs/investigations.md#tables-iii-iv",
            ),
            Figure("a.png", "v_theta at the end", "a.json"),
        ),
        reduced="nr = 22 only",
    )
    second = CellResult((Text("No runs."), Verdicts((Verdict("B: L | K constant", AGREES, "drift 1e-13"),))))
    return {"a": Stored("a", "quick", 12.0, first), "b": Stored("b", "quick", 3.5, second)}


def _cells() -> list[Cell]:
    def never(ctx):  # pragma: no cover - the report is rendered from results only
        raise AssertionError

    return [Cell("a", "Section A", never), Cell("b", "Section B", never), Cell("c", "Section B", never)]


def test_a_report_rendered_from_hand_made_results_counts_their_verdicts(tmp_path: Path) -> None:
    text = render.report_markdown(tmp_path, _cells(), "quick", _hand_made())
    assert "3 verdicts: 2 agrees, 1 differs, 0 not reproduced." in text
    assert "| `a` | differs | Table A: the trend |" in text
    assert "| `b` | agrees | B: L \\| K constant |" in text  # a table separator inside a claim is escaped
    assert "| nr | max RE (%) |" in text and "| 22 | 0.0312 |" in text and "| 44 | — |" in text
    assert "![v_theta at the end](cells/a/a.png)" in text and "[a.json](cells/a/a.json)" in text
    assert "*The disagreement is investigated in docs/investigations.md#tables-iii-iv.*" in text
    assert "- `a`: nr = 22 only" in text
    assert "*Cell `c` has not run (not selected, or interrupted).*" in text
    assert text.index("## Section A") < text.index("### Table A analogue") < text.index("## Section B")
    assert "| `a` | 12.0 |" in text and "| `b` | 3.5 |" in text
    assert render.report_markdown(tmp_path, _cells(), "quick", _hand_made()) == text  # same bytes


def test_the_summary_is_counted_from_the_objects_not_from_the_text() -> None:
    """A Text block that looks like a verdict line is prose, not a verdict."""
    fake = Text("**Verdict: not reproduced** — a claim — its evidence.")
    results = {"b": Stored("b", "quick", 1.0, CellResult((fake,)))}
    assert render.summary(_cells(), results) == []
    results["a"] = _hand_made()["a"]
    lines = render.summary(_cells(), results)
    assert lines[2] == f"2 verdicts: 1 {AGREES}, 1 {DIFFERS}, 0 {NOT_REPRODUCED}."


def test_a_stored_result_reads_back_equal(tmp_path: Path) -> None:
    for name, stored in _hand_made().items():
        path = tmp_path / name / "result.json"
        result.dump(path, stored.result, name=name, mode="quick", seconds=stored.seconds)
        assert result.load(path) == stored
        assert not list(path.parent.glob("*.partial"))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda raw: raw.update(format="other"), "format: must be 'sphref-cell-result' version 1"),
        (lambda raw: raw.pop("seconds"), "top level: missing 'seconds'"),
        (lambda raw: raw.update(seconds=-1.0), "seconds: must be a finite number >= 0, got -1.0"),
        (
            lambda raw: raw["blocks"][2]["items"][0].update(verdict="fine"),
            "blocks[2].items[0].verdict: must be one of",
        ),
        (
            lambda raw: raw["blocks"][3].update(image="/etc/a.png"),
            "blocks[3]: figure image must be a path inside",
        ),
        (
            lambda raw: raw["blocks"][1]["rows"][0].update(re=[1, 2]),
            "blocks[1]: table column 'max RE': a cell must be",
        ),
        (
            lambda raw: raw["blocks"][1]["columns"][0].update(digits="3"),
            "blocks[1].columns[0].digits: must be int",
        ),
    ],
)
def test_a_damaged_stored_result_names_the_file_and_the_field(tmp_path: Path, change, message) -> None:
    path = tmp_path / "result.json"
    stored = _hand_made()["a"]
    raw = result.to_json(stored.result, name="a", mode="quick", seconds=stored.seconds)
    change(raw)
    path.write_text(json.dumps(raw))
    with pytest.raises(ValueError) as error:
        result.load(path)
    assert str(error.value).startswith(f"{path}: ") and message in str(error.value)


def test_figure_data_is_saved_beside_the_image(tmp_path: Path) -> None:
    import numpy as np

    image = tmp_path / "fig.png"
    saved = result.save_figure_data(image, {"t": np.arange(3.0)}, description="t [s]")
    assert saved == tmp_path / "fig.json"
    assert json.loads(saved.read_text()) == {
        "figure": "fig.png",
        "description": "t [s]",
        "data": {"t": [0.0, 1.0, 2.0]},
    }
    block = result.figure(image, "caption", saved, cell_dir=tmp_path)
    assert block == Figure("fig.png", "caption", "fig.json")


def test_no_regular_expression_reads_the_projects_own_report_or_cell_output() -> None:
    """The study, the report and the sweep build their summaries from data:
    none of their modules imports ``re``."""
    paths = [*sorted((ROOT / "sphref/study").glob("*.py")), *sorted((ROOT / "sphref/sweep").glob("*.py"))]
    offenders = []
    for path in [*paths, ROOT / "sphref/reproduce.py"]:
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and node.module == "re":
                names = ["re"]
            if "re" in names:
                offenders.append(str(path.relative_to(ROOT)))
    assert offenders == []
