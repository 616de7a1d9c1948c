"""Fuzzed files read back (issue 26, row 8): whatever bytes sit in a finished
run's ``status.json``, ``config.json``, ``timeseries.csv``, a sweep case's
``row.json`` or a checkpoint, the readers either accept them or refuse them
with :class:`sphref.files.CorruptFile` (a one-line message naming the file);
no other exception escapes. Derandomized: the same examples every run.
"""

from __future__ import annotations

import errno
import json
import shutil
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphref import checkpoint, files, solver
from sphref.output import RunNotFinished, RunRecord, load_snapshots
from sphref.scenes import lamb_oseen, run_scene
from sphref.sweep import cases as sweep_cases
from sphref.sweep.cases import Case

SMALL = lamb_oseen.Params(domain="square", domain_size=4.8, dx=0.4, end_time=0.1, output_interval=0.1)
CASE = Case(0, "p", "lamb-oseen", (("dx", 0.4),), (("domain", "square"), ("domain_size", 4.8)))

#: JSON values, nested a little: objects with the keys the readers look at, among others
_SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**20), 10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.sampled_from(["ok", "blew-up", "blow-up", "error", "running", "interrupted"]),
)
_KEYS = st.sampled_from(
    ["status", "reason", "t", "steps", "wall_seconds", "blow_up", "kind", "case", "files", "row_sha256", "x"]
)
_JSON = st.recursive(
    _SCALARS, lambda inner: st.dictionaries(_KEYS, inner, max_size=5) | st.lists(inner, max_size=3)
)
_CONTENT = st.one_of(
    st.binary(max_size=120),
    _JSON.map(lambda value: json.dumps(value).encode()),
    st.dictionaries(_KEYS, _JSON, max_size=6).map(lambda value: json.dumps(value).encode()),
)
FUZZ = settings(max_examples=120, deadline=None, derandomize=True)


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("fuzz") / "run"
    run_scene(lamb_oseen.LambOseen(), SMALL, out)
    return out


@pytest.fixture(scope="module")
def case_dir(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("fuzz") / "cases" / CASE.name
    assert sweep_cases.run_case(CASE, str(path), "numpy")["status"] == "ok"
    return path


@pytest.mark.parametrize("name", ["status.json", "config.json", "timeseries.csv"])
@FUZZ
@given(content=_CONTENT)
def test_fuzzed_run_files_load_or_are_refused_naming_the_file(finished, name, content):
    target = finished / name
    kept = target.read_bytes()
    try:
        target.write_bytes(content)
        try:
            RunRecord.load(finished)
        except RunNotFinished:
            assert name == "status.json"
        except files.CorruptFile as error:
            assert name in str(error) and "\n" not in str(error)
    finally:
        target.write_bytes(kept)


@FUZZ
@given(content=_CONTENT)
def test_a_fuzzed_row_json_is_never_trusted_and_never_raises(case_dir, content):
    target = case_dir / "row.json"
    kept = target.read_bytes()
    try:
        target.write_bytes(content)
        assert sweep_cases.trusted_row(CASE, case_dir, "numpy") is None
        with pytest.raises(files.CorruptFile, match="row.json"):
            sweep_cases.read_row(case_dir)
    finally:
        target.write_bytes(kept)
    assert sweep_cases.trusted_row(CASE, case_dir, "numpy") is not None


@pytest.fixture(scope="module")
def checkpointed(tmp_path_factory) -> Path:
    """A run that checkpointed and then failed (a checkpoint is left)."""
    out = tmp_path_factory.mktemp("fuzz") / "failed"
    real_step = solver.Simulation.step

    def step(self: solver.Simulation, dt: float) -> None:
        if self.step_count == 4:
            raise OSError(errno.ENOSPC, "No space left on device")
        real_step(self, dt)

    solver.Simulation.step = step  # type: ignore[method-assign]
    try:
        with pytest.raises(OSError):
            run_scene(lamb_oseen.LambOseen(), SMALL, out, checkpoint_every=1e-9)
    finally:
        solver.Simulation.step = real_step  # type: ignore[method-assign]
    checkpoint.load(out)
    return out


@FUZZ
@given(
    flips=st.lists(st.tuples(st.floats(0, 1, exclude_max=True), st.integers(1, 255)), min_size=1, max_size=4)
)
def test_a_checkpoint_with_flipped_bytes_loads_or_is_refused(checkpointed, flips):
    target = checkpointed / checkpoint.FILE
    kept = target.read_bytes()
    data = bytearray(kept)
    for where, mask in flips:
        data[int(where * len(data))] ^= mask
    try:
        target.write_bytes(bytes(data))
        try:
            checkpoint.check_resumable(checkpointed, checkpoint.load(checkpointed))
        except files.CorruptFile as error:
            assert checkpoint.FILE in str(error) and "\n" not in str(error)
    finally:
        target.write_bytes(kept)


@FUZZ
@given(content=_CONTENT, which=st.sampled_from(["000000.npz", "particles.npz", "index.json"]))
def test_fuzzed_snapshot_files_load_or_are_refused_naming_the_file(finished, content, which):
    target = finished / "snapshots" / which
    backup = finished.parent / "backup"
    shutil.copy(target, backup)
    try:
        target.write_bytes(content)
        try:
            load_snapshots(finished)
        except files.CorruptFile as error:
            assert "\n" not in str(error) and "snapshots" in str(error)
    finally:
        shutil.copy(backup, target)
