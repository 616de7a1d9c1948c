"""The last line of ``sphref run``: the viscous term and the error against the
exact or reference solution at the end time, computed from the run written."""

from __future__ import annotations

from pathlib import Path

import pytest

from sphref import cli
from sphref.output import RunRecord
from sphref.study.end_error import end_error, end_error_line


def test_lamb_oseen_run_ends_with_its_term_and_its_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    argv = ["run", "lamb-oseen", "--domain-size", "12", "--dx", "0.4", "--end-time", "0.2"]
    argv += ["--viscous-term", "takeda", "--out", str(out), "--no-progress"]
    assert cli.main(argv) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    term, value, what = end_error(out)
    expected = float(RunRecord.load(out).series["max_speed_relative_error"][-1])
    assert term == "takeda" and value == pytest.approx(expected, rel=0, abs=0)
    assert last.startswith("viscous term takeda; max speed / the exact solution's - 1 at t = 0.2: ")
    # printed to 4 significant digits
    assert float(last.rsplit(": ", 1)[1]) == pytest.approx(expected, rel=1e-3)


def test_a_folder_without_a_finished_run_says_so(tmp_path: Path) -> None:
    assert end_error_line(tmp_path).startswith("end-time error: not available")
