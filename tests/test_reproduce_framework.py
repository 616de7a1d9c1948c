"""The reproduce driver: cells write results as they finish, a rerun skips
finished cells, an interrupted run keeps what it had, bad options fail cleanly."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sphref import reproduce
from sphref.study import Cell
from sphref.study.cell import Context
from sphref.study.result import CellResult, Text


def _cell(name: str, calls: list[str], fail: bool = False) -> Cell:
    def run(ctx: Context) -> CellResult:
        calls.append(name)
        if fail:
            raise KeyboardInterrupt  # stands for a user interrupting a long cell
        (ctx.dir / "table.txt").write_text(name)
        return CellResult((Text(f"table of {name} ({ctx.mode})"),), data={"value": len(name)})

    return Cell(name=name, section="Section " + name[0], run=run)


def test_cells_write_results_and_rerun_skips_them(tmp_path: Path) -> None:
    calls: list[str] = []
    cells = [_cell("alpha", calls), _cell("beta", calls)]
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=lambda _: None)
    assert calls == ["alpha", "beta"]
    result = json.loads((tmp_path / "cells" / "alpha" / "result.json").read_text())
    assert result["data"]["value"] == 5 and result["mode"] == "quick"
    report = (tmp_path / "REPORT.md").read_text()
    assert "table of alpha (quick)" in report and "table of beta (quick)" in report
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=lambda _: None)
    assert calls == ["alpha", "beta"], "finished cells must not run again"


def test_interrupted_run_keeps_finished_cells(tmp_path: Path) -> None:
    calls: list[str] = []
    cells = [_cell("alpha", calls), _cell("beta", calls, fail=True)]
    with pytest.raises(KeyboardInterrupt):
        reproduce.reproduce(tmp_path, "quick", cells=cells, log=lambda _: None)
    assert (tmp_path / "cells" / "alpha" / "result.json").exists()
    assert not (tmp_path / "cells" / "beta" / "result.json").exists()
    report = (tmp_path / "REPORT.md").read_text()
    assert "table of alpha" in report and "`beta` has not run" in report


def test_a_result_that_does_not_validate_runs_its_cell_again(tmp_path: Path) -> None:
    calls: list[str] = []
    cells = [_cell("alpha", calls)]
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=lambda _: None)
    stored = tmp_path / "cells" / "alpha" / "result.json"
    damaged = json.loads(stored.read_text())
    damaged["blocks"][0]["kind"] = "paragraph"
    stored.write_text(json.dumps(damaged))
    logged: list[str] = []
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert calls == ["alpha", "alpha"]
    assert logged[0] == (
        f"[redo] alpha: {stored}: blocks[0].kind: must be one of heading, text, table, figure, "
        "verdicts, got 'paragraph'"
    )


def test_a_cell_that_returns_no_cell_result_fails_and_is_not_cached(tmp_path: Path) -> None:
    bad = Cell(name="old", section="S", run=lambda ctx: {"markdown": "text"})  # type: ignore[arg-type, return-value]
    logged: list[str] = []
    with pytest.raises(reproduce.CellsFailed):
        reproduce.reproduce(tmp_path, "quick", cells=[bad], log=logged.append)
    assert "[fail] old: TypeError: cell old returned dict, not a CellResult" in logged
    assert not (tmp_path / "cells" / "old" / "result.json").exists()


def test_opt_in_cells_run_only_when_named(tmp_path: Path) -> None:
    calls: list[str] = []
    big = Cell(name="huge", section="S", run=_cell("huge", calls).run, opt_in=True)
    cells = [_cell("alpha", calls), big]
    reproduce.reproduce(tmp_path, "full", cells=cells, log=lambda _: None)
    assert calls == ["alpha"]
    reproduce.reproduce(tmp_path, "full", only=["huge"], cells=cells, log=lambda _: None)
    assert calls == ["alpha", "huge"]


def test_unknown_cell_and_mode_are_rejected() -> None:
    cells = [_cell("alpha", [])]
    with pytest.raises(ValueError, match="--only must name known cells"):
        reproduce.select(cells, "quick", ["nope"])
    with pytest.raises(ValueError, match="mode must be one of"):
        reproduce.select(cells, "medium", None)


def test_list_needs_no_output_directory(capsys) -> None:
    assert reproduce.main(["--list"]) == 0
    listed = capsys.readouterr().out
    assert "rigid-rotation-table-II" in listed and "(opt-in)" in listed


def test_run_without_out_is_a_usage_error(capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        reproduce.main(["--quick"])
    assert stop.value.code == 2
    assert "--out" in capsys.readouterr().err
