"""status.json's lifecycle and results trusted only when whole (rows 1-3, 8
of issue 12), snapshot times, progress lines in a redirected log."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _solver_helpers import SMALL_LAMB_OSEEN_ARGS, output_bytes

from sphref import checkpoint, cli, reproduce, solver
from sphref.output import RunNotFinished, RunRecord, RunWriter, load_snapshots
from sphref.scenes import lamb_oseen, run_scene
from sphref.study.cell import Cell, Context
from sphref.study.result import CellResult, Text
from sphref.study.runs import run_case

#: the 841-particle square of the shared small run, to t = 0.2
SMALL = lamb_oseen.Params(domain="square", domain_size=4.8, dx=0.2, end_time=0.2, output_interval=0.1)


def _stale_run_dir(path: Path) -> None:
    """Files a finished earlier run left, plus a file of the user's."""
    path.mkdir(parents=True)
    (path / "status.json").write_text(json.dumps({"status": "ok", "steps": 160, "t": 10.0}))
    (path / "snapshots.npz").write_bytes(b"old")
    (path / "max_speed.png").write_bytes(b"old")
    (path / "checkpoint.npz").write_bytes(b"old")
    (path / "paraview").mkdir()
    (path / "paraview" / "snapshot_0000.vtu").write_text("old")
    (path / "notes.txt").write_text("mine")


def test_a_new_run_removes_the_files_of_an_earlier_one_and_says_running(tmp_path):
    out = tmp_path / "run"
    _stale_run_dir(out)
    RunWriter(out, {"scene": "x"}, frame=None)  # type: ignore[arg-type]  # the frame is read only on output
    assert json.loads((out / "status.json").read_text()) == {"status": "running"}
    assert sorted(p.name for p in out.iterdir()) == [
        "config.json",
        "notes.txt",
        "status.json",
        "timeseries.csv",
    ]
    with pytest.raises(RunNotFinished):
        RunRecord.load(out)  # a running run is not a result


def test_force_over_a_finished_run_that_fails_leaves_error_and_no_stale_file(tmp_path, monkeypatch, capsys):
    """Row 2: ``--force`` over a finished run, failing mid-run (a disk error at step 5)."""
    out = tmp_path / "run"
    _stale_run_dir(out)
    real_step = solver.Simulation.step

    def failing_step(self: solver.Simulation, dt: float) -> None:
        if self.step_count == 5:
            raise OSError(28, "No space left on device")
        real_step(self, dt)

    monkeypatch.setattr(solver.Simulation, "step", failing_step)
    assert cli.main(["run", "lamb-oseen", *SMALL_LAMB_OSEEN_ARGS, "--force", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0]
    status = json.loads((out / "status.json").read_text())
    assert status["status"] == "error" and "No space left" in status["reason"] and status["steps"] == 5
    assert not (out / "checkpoint.npz").exists() and not (out / "paraview").exists()
    assert (out / "notes.txt").read_text() == "mine"
    snaps = load_snapshots(out)  # the new run's snapshot at t = 0, not the old bytes
    assert snaps is not None and list(snaps.t) == [0.0] and not (out / "snapshots.npz").exists()


def test_snapshots_land_on_their_own_times(tmp_path):
    """Row 8: snapshot interval 0.15 with output interval 0.1 gives 0, 0.15, 0.3, 0.45, 0.5."""
    params = lamb_oseen.Params(
        domain="square", domain_size=4.8, dx=0.2, end_time=0.5, output_interval=0.1, snapshot_interval=0.15
    )
    run_scene(lamb_oseen.LambOseen(), params, tmp_path)
    record = RunRecord.load(tmp_path)
    snaps = record.snapshots()
    assert snaps is not None
    np.testing.assert_allclose(snaps.t, [0.0, 0.15, 0.3, 0.45, 0.5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(record.series["t"], [0.0, 0.1, 0.2, 0.3, 0.4, 0.5], rtol=0, atol=1e-12)


def test_run_case_reruns_errors_and_other_configs_and_reuses_whole_results(tmp_path, monkeypatch):
    """Rows 1 and 3: only an ok (or blew-up) result of the same parameters is reused."""
    run_dir = tmp_path / "case"
    real_step = solver.Simulation.step
    fail = {"now": True}

    def step(self: solver.Simulation, dt: float) -> None:
        if fail["now"] and self.step_count == 3:
            raise PermissionError(13, "Permission denied", "timeseries.csv")
        real_step(self, dt)

    monkeypatch.setattr(solver.Simulation, "step", step)
    logged: list[str] = []
    first = run_case(lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=logged.append)
    assert first.status == "error" and "Permission denied" in str(first.reason)
    fail["now"] = False  # the cause removed: the failure is not reused
    second = run_case(lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=logged.append)
    assert second.ok and len(logged) == 2
    again = run_case(lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=logged.append)
    assert again.ok and len(logged) == 2  # reused
    # a killed run of other parameters: new config.json, old status.json (row 1)
    (run_dir / "status.json").write_text(json.dumps({"status": "running"}))
    third = run_case(lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=logged.append)
    assert third.ok and len(logged) == 3
    finer = run_case(
        lamb_oseen.LambOseen(),
        lamb_oseen.Params(**{**SMALL.__dict__, "end_time": 0.1}),
        run_dir,
        backend="numpy",
        log=logged.append,
    )
    assert finer.ok and finer.t == 0.1 and len(logged) == 4


def test_run_case_with_periodic_checkpoints_resumes_a_killed_run(tmp_path, monkeypatch):
    """A run_case run that checkpoints every step and dies at step 30 (as if
    killed: status.json left at "running") continues from its last
    checkpoint, and ends with the bytes of a run never stopped."""
    whole = run_case(lamb_oseen.LambOseen(), SMALL, tmp_path / "whole", backend="numpy", log=lambda _: None)
    assert whole.ok
    run_dir = tmp_path / "case"
    real_step = solver.Simulation.step

    def dies(self: solver.Simulation, dt: float) -> None:
        if self.step_count == 30:
            raise SystemExit("killed")
        real_step(self, dt)

    monkeypatch.setattr(solver.Simulation, "step", dies)
    with pytest.raises(SystemExit):
        run_case(
            lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=lambda _: None, checkpoint_every=1e-9
        )
    (run_dir / "status.json").write_text(json.dumps({"status": "running"}))  # what a kill leaves
    assert (run_dir / "checkpoint.npz").is_file()
    monkeypatch.setattr(solver.Simulation, "step", real_step)
    started: list[int] = []
    real_restore = checkpoint.restore

    def restore(sim: solver.Simulation, saved: dict) -> None:
        real_restore(sim, saved)
        started.append(sim.step_count)

    monkeypatch.setattr(checkpoint, "restore", restore)
    resumed = run_case(
        lamb_oseen.LambOseen(), SMALL, run_dir, backend="numpy", log=lambda _: None, checkpoint_every=1e-9
    )
    assert resumed.ok and started == [30]
    for name in ("timeseries.csv", "snapshots"):
        assert output_bytes(run_dir, name) == output_bytes(tmp_path / "whole", name), name


def test_reproduce_does_not_cache_a_failed_cell(tmp_path, monkeypatch):
    """Row 3: a cell whose run failed is not '[skip] already done' after the cause is gone."""
    real_step = solver.Simulation.step
    fail = {"now": True}

    def step(self: solver.Simulation, dt: float) -> None:
        if fail["now"] and self.step_count == 3:
            raise PermissionError(13, "Permission denied", "timeseries.csv")
        real_step(self, dt)

    monkeypatch.setattr(solver.Simulation, "step", step)

    def cell(ctx: Context) -> CellResult:
        record = run_case(
            lamb_oseen.LambOseen(), SMALL, ctx.dir / "case", backend=ctx.backend, log=lambda _: None
        )
        return CellResult((Text(f"case: {record.outcome}"),))

    cells = [Cell("case", "Test", cell)]
    logged: list[str] = []
    with pytest.raises(reproduce.CellsFailed):
        reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert not (tmp_path / "cells" / "case" / "result.json").exists()
    assert "case: error" in (tmp_path / "REPORT.md").read_text()  # shown, not hidden
    fail["now"] = False
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert not any(line.startswith("[skip]") for line in logged)
    result = json.loads((tmp_path / "cells" / "case" / "result.json").read_text())
    assert result["blocks"] == [{"kind": "text", "markdown": "case: ok"}]
    reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert logged[-1] == "[skip] case: already done"


def test_reproduce_plan_counts_the_whole_runs_it_reuses(tmp_path):
    """A cell rerun after one of its two runs was killed says in its plan that
    the whole run is reused (the cell's estimate is for all of its runs)."""

    def cell(ctx: Context) -> CellResult:
        for name, status in (("a", "ok"), ("b", "running")):
            (ctx.dir / name).mkdir(exist_ok=True)
            if not (ctx.dir / name / "status.json").exists():
                (ctx.dir / name / "status.json").write_text(json.dumps({"status": status}))
        return CellResult((Text("two runs"),))

    cells = [Cell("case", "Test", cell, estimate=lambda mode, backend: 600.0)]
    logged: list[str] = []
    with pytest.raises(reproduce.CellsFailed):
        reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert "reused" not in logged[0]
    assert reproduce.runs_whole(tmp_path / "cells" / "case") == ["a"]
    assert reproduce.runs_not_whole(tmp_path / "cells" / "case") == ["b: running"]
    logged.clear()
    with pytest.raises(reproduce.CellsFailed):
        reproduce.reproduce(tmp_path, "quick", cells=cells, log=logged.append)
    assert logged[0].startswith("[plan] 1 cell(s) to run with numpy, estimated 10 min to 20 min")
    assert logged[0].endswith("; 1 whole run(s) from before are reused, so it takes less")


def test_redirected_progress_is_lines_not_carriage_returns(tmp_path):
    args = [a for a in SMALL_LAMB_OSEEN_ARGS if a != "--no-progress"]
    done = subprocess.run(
        [sys.executable, "-m", "sphref.cli", "run", "lamb-oseen", *args, "--out", str(tmp_path / "run")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "\r" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert lines[-1].startswith("t = 0.2 / 0.2 (100 %)")
    # one line per 5 % passed (a step may pass several marks at once): at most 20 of them
    assert 2 <= len(lines) <= 20 and all(line.startswith("t = ") for line in lines)
