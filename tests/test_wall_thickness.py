"""Wall thickness: a scene refuses a wall thinner than the kernel support
(fewer than ceil(3 h / dx) boundary rows) unless ``--allow-thin-wall``; the
study's paper settings and the sweeps' built-in cases pass the check."""

import dataclasses
import json
import subprocess
import sys

import pytest

from sphref import kernel
from sphref.scenes import SCENES, get, prepare, rigid_rotation, spin_down
from sphref.scenes._base import WalledParams, min_wall_rows
from sphref.study import rigid_rotation as study_rotation
from sphref.study import spin_down as study_spin_down
from sphref.sweep import cases as sweep_cases
from sphref.sweep import plans


def _sphref(*args):
    return subprocess.run([sys.executable, "-m", "sphref.cli", *args], capture_output=True, text=True)


@pytest.mark.parametrize(
    ("h_over_dx", "even", "rows"),
    [
        (1.33, False, 4),  # 3.99 -> 4
        (4.0 / 3.0, False, 4),  # 3 h/dx = 4.0 exactly
        (2.0, False, 6),  # exactly 6, not 7
        (sum([0.1] * 20), False, 6),  # 2.0000000000000004: round-off does not add a row
        (1.6, False, 5),
        (1.6, True, 6),
        (0.8, False, 3),
        (0.8, True, 4),
        (1.33, True, 4),
    ],
)
def test_the_minimum_wall_is_the_kernel_support_in_rows(h_over_dx, even, rows):
    assert kernel.SUPPORT_RADIUS_IN_H == 3.0
    assert min_wall_rows(h_over_dx, even=even) == rows


def test_a_thin_wall_is_one_line_exit_2_naming_the_minimum_and_nothing_written(tmp_path):
    out = tmp_path / "never"
    result = _sphref("run", "rigid-rotation", "--boundary-rows", "3", "--h-over-dx", "2", "--out", str(out))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr
    assert "--boundary-rows 3" in lines[0] and "at least 6 rows" in lines[0]
    assert "--allow-thin-wall" in lines[0] and "--h-over-dx 2" in lines[0]
    assert not out.exists()


def test_allow_thin_wall_runs_the_thin_wall_and_records_it(tmp_path):
    out = tmp_path / "thin"
    args = ("--boundary-rows", "3", "--h-over-dx", "2", "--n-rings", "8", "--end-time", "0.02")
    result = _sphref("run", "rigid-rotation", *args, "--allow-thin-wall", "--out", str(out))
    assert result.returncode == 0, result.stderr
    config = json.loads((out / "config.json").read_text())
    assert config["allow_thin_wall"] is True and config["boundary_rows"] == 3


def test_the_lattice_scenes_name_an_even_minimum():
    scene = get("lamb-oseen")
    with pytest.raises(ValueError, match=r"--boundary-rows 4 is thinner .* at least 6 rows"):
        scene.validate(scene.Params(h_over_dx=1.6))
    scene.validate(scene.Params(h_over_dx=1.6, boundary_rows=6))
    scene.validate(scene.Params(h_over_dx=1.6, allow_thin_wall=True))


def test_the_no_wall_setting_stays_allowed():
    scene = rigid_rotation.RigidRotation()
    scene.validate(rigid_rotation.Params(boundary_rows=0, h_over_dx=2.0))  # a free disc


@pytest.mark.parametrize("name", sorted(SCENES))
def test_every_scene_default_has_an_adequate_wall(name):
    scene = get(name)
    params = scene.Params()
    if isinstance(params, WalledParams):
        assert params.allow_thin_wall is False
        assert params.boundary_rows >= min_wall_rows(params.h_over_dx)
    scene.validate(params)


@pytest.mark.parametrize("module", [rigid_rotation, spin_down])
def test_the_ring_discs_default_to_four_rows_and_the_paper_setting_is_three_allowed(module):
    assert module.Params().boundary_rows == 4
    paper = module.PaperParams()
    assert (
        (paper.boundary_rows, paper.allow_thin_wall)
        == (3, True)
        == (
            rigid_rotation.PAPER_WALL["boundary_rows"],
            rigid_rotation.PAPER_WALL["allow_thin_wall"],
        )
    )
    scene = get(module.__name__.rsplit(".", 1)[1].replace("_", "-"))
    scene.validate(paper)
    with pytest.raises(ValueError, match="at least 4 rows"):
        scene.validate(dataclasses.replace(paper, allow_thin_wall=False))


def test_the_study_runs_the_paper_wall():
    for params in [
        study_rotation._DEFAULT_PARAMS,
        *study_rotation.figs_runs("quick"),
        *study_rotation._sensitivity_runs("quick"),
    ]:
        assert (params.boundary_rows, params.allow_thin_wall) == (3, True)
    assert "three boundary rows (--boundary-rows 3 --allow-thin-wall)" in study_rotation.WALL_ROWS_NOTE
    spin = study_spin_down._DEFAULT_PARAMS
    assert (spin.boundary_rows, spin.allow_thin_wall) == (3, True)


def test_the_paper_wall_builds_three_rows():
    setup = prepare(rigid_rotation.RigidRotation(), rigid_rotation.PaperParams(n_rings=4))
    p = setup.particles
    radius = (p.x[p.is_boundary] ** 2 + p.y[p.is_boundary] ** 2) ** 0.5
    assert sorted({round(r / 0.25) for r in radius}) == [5, 6, 7]


@pytest.mark.parametrize("mode", plans.MODES)
def test_the_sweeps_have_adequate_walls_except_their_labelled_thin_wall_part(mode):
    for sweep in (plans.stability(mode), plans.work_precision(mode)):
        cases = sweep_cases.expand(sweep)
        sweep_cases.check(cases)
        for case in cases:
            params = case.params()
            thin = params.boundary_rows < min_wall_rows(params.h_over_dx)
            labelled = case.part == plans.THIN_WALL_PART
            assert params.allow_thin_wall == thin == labelled, case.name


def test_the_stability_sweep_reruns_its_thin_wall_cases_with_adequate_walls():
    quick = sweep_cases.expand(plans.stability("quick"))
    thin = [c for c in quick if c.part == plans.THIN_WALL_PART]
    assert plans.THIN_WALL_PART == "time-step, thin wall (4 rows)"
    assert {c.params().h_over_dx for c in thin} == {2.0} and {c.params().boundary_rows for c in thin} == {4}
    adequate = {c.swept: c.params().boundary_rows for c in quick if c.part == "time-step"}
    assert len(thin) == 24 and all(adequate[c.swept] == 6 for c in thin)


@pytest.mark.parametrize("mode", ["quick", "full"])
def test_every_planned_ring_disc_run_of_the_study_passes_the_scenes_checks(mode):
    rotation, spin = get("rigid-rotation"), get("spin-down")
    for term, rings, wall in study_rotation._plan(mode):
        rotation.validate(study_rotation.PaperParams(viscous_term=term, n_rings=rings, boundary_kind=wall))
    for params in [*study_rotation.figs_runs(mode), *study_rotation._sensitivity_runs(mode)]:
        rotation.validate(params)
    for rings in study_spin_down.RINGS[mode]:
        for term in study_spin_down.TERMS:
            spin.validate(study_spin_down.PaperParams(viscous_term=term, n_rings=rings))
    for _label, options in study_spin_down.UNKNOWNS:
        base = study_spin_down.PaperParams(n_rings=study_spin_down.UNKNOWNS_RINGS)
        spin.validate(dataclasses.replace(base, **options))
