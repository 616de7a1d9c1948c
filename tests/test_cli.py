"""`sphref run lamb-oseen`: outputs, --help, one-line errors with status 2
and nothing written, blow-up status 1 with outputs kept, the Python API."""

import csv
import dataclasses
import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest
from _solver_helpers import SMALL_LAMB_OSEEN_ARGS as SMALL
from _solver_helpers import snapshot_arrays as _snapshots

from sphref import backends, cli
from sphref.scenes import lamb_oseen


def _sphref(*args):
    return subprocess.run([sys.executable, "-m", "sphref.cli", *args], capture_output=True, text=True)


def test_run_writes_every_output(tmp_path):
    out = tmp_path / "run"
    assert cli.main(["run", "lamb-oseen", *SMALL, "--out", str(out)]) == 0
    config = json.loads((out / "config.json").read_text())
    # lattice (4.8/0.2 + 5)^2 = 29^2 points, the outer 4 lines per side boundary: 21^2 fluid
    assert config["n_particles"] == 841 and config["n_fluid"] == 441
    assert config["package_version"] and config["dx"] == 0.2 and config["viscous_term"] == "morris"
    for f in dataclasses.fields(lamb_oseen.Params):
        assert f.name in config
    rows = list(csv.DictReader((out / "timeseries.csv").open()))
    need = "t,max_speed,kinetic_energy,momentum_x,momentum_y,angular_momentum,rho_min,rho_max,dt".split(",")
    assert all(c in rows[0] for c in need + ["dt_criterion"])
    assert [float(r["t"]) for r in rows] == [0.0, 0.1, 0.2]
    snaps = _snapshots(out)
    assert snaps["x"].shape == (3, 841) and np.array_equal(snaps["t"], [0.0, 0.1, 0.2])
    assert snaps["profile_v_theta"].shape[0] == 3
    assert (out / "max_speed.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads((out / "status.json").read_text())["status"] == "ok"


def test_help_lists_every_option_with_default_and_units():
    result = _sphref("run", "lamb-oseen", "--help")
    assert result.returncode == 0
    text = " ".join(result.stdout.split())
    for f in dataclasses.fields(lamb_oseen.Params):
        assert "--" + f.name.replace("_", "-") in text
    assert text.count("(default:") >= len(dataclasses.fields(lamb_oseen.Params)) + 1
    assert "[m^2/s]" in text and "[m]" in text and "(default: 24.8)" in text and "(default: circle)" in text


@pytest.mark.parametrize(
    "scene, walled",
    [
        ("rigid-rotation", True),
        ("spin-down", True),
        ("lamb-oseen", True),
        ("vortex-pair", True),
        ("constant-velocity", False),
    ],
)
def test_every_scene_with_boundary_particles_has_the_wall_viscosity_option(scene, walled):
    """``--wall-viscosity {on,off}`` (default on) on the scenes with a wall;
    constant velocity has no boundary particles and no such option."""
    result = _sphref("run", scene, "--help")
    assert result.returncode == 0
    text = " ".join(result.stdout.split())
    assert ("--wall-viscosity {on,off}" in text) == walled
    if walled:
        assert "pressure alone" in text and "(default: on)" in text


@pytest.mark.parametrize(
    "bad",
    [
        ["--dx", "-0.1"],
        ["--dx", "abc"],
        ["--viscous-term", "nope"],
        ["--domain-size", "24.7"],
        ["--end-time", "0"],
        ["--boundary-rows", "3"],
    ],
)
def test_bad_value_one_line_status_2_nothing_written(tmp_path, bad):
    out = tmp_path / "never"
    result = _sphref("run", "lamb-oseen", *bad, "--out", str(out))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "error" in lines[0] and "Traceback" not in result.stderr
    assert not out.exists()


def test_blow_up_exits_non_zero_and_keeps_outputs(tmp_path):
    out = tmp_path / "blown"
    result = _sphref(
        "run",
        "lamb-oseen",
        *SMALL,
        "--end-time",
        "1",
        "--density-band",
        "0.0005",
        "--initial-density",
        "uniform",
        "--out",
        str(out),
    )
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "blow-up at t=" in lines[0] and "density" in lines[0]
    assert (out / "timeseries.csv").read_text().count("\n") >= 2
    assert (out / "config.json").exists() and (out / "max_speed.png").exists()


def test_refuses_non_empty_out_dir_without_force(tmp_path):
    (tmp_path / "keep.txt").write_text("x")
    result = _sphref("run", "lamb-oseen", *SMALL, "--out", str(tmp_path))
    assert result.returncode == 2 and "not empty" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]


def test_python_api_matches_cli(tmp_path):
    """The same inputs and backend give the same bits through the API and the
    CLI. Their defaults differ on purpose: the library's is ``numpy``
    whatever is installed, the CLI's is ``numba`` when Numba is installed."""
    params = lamb_oseen.Params(domain="square", domain_size=4.8, dx=0.2, end_time=0.1, output_interval=0.1)
    result = lamb_oseen.run(params, tmp_path / "api")  # the library's default backend, numpy
    assert result.ok and result.t == 0.1
    argv = [
        "run",
        "lamb-oseen",
        *SMALL,
        "--end-time",
        "0.1",
        "--backend",
        "numpy",
        "--out",
        str(tmp_path / "cli"),
    ]
    assert cli.main(argv) == 0
    api = (tmp_path / "api" / "timeseries.csv").read_text().splitlines()
    via_cli = (tmp_path / "cli" / "timeseries.csv").read_text().splitlines()
    assert api == via_cli  # same inputs, same bits


def test_the_cli_default_backend_is_numba_where_installed_recorded_and_printed_once(tmp_path, capsys):
    out = tmp_path / "default"
    assert cli.main(["run", "lamb-oseen", *SMALL, "--end-time", "0.1", "--out", str(out)]) == 0
    expected = "numba" if importlib.util.find_spec("numba") is not None else "numpy"
    assert json.loads((out / "config.json").read_text())["backend"] == expected
    printed = capsys.readouterr().out.splitlines()
    assert [line for line in printed if line.startswith("sphref run lamb-oseen: backend")] == [
        f"sphref run lamb-oseen: {backends.chosen(None)[1]}"
    ]


def test_unknown_scene_is_a_usage_error():
    result = _sphref("run", "no-such-scene")
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1


def test_backend_option_runs_the_reference_path_and_records_it(tmp_path):
    """--backend reference runs the plain right-hand side; its time series
    agrees with the default tuned one to round-off (the two sum the same
    pair values in different orders: a few ulps per step, ~1e-15 relative
    after the 2 steps' worth of outputs here; 1e-12 leaves room for growth)."""
    runs = {}
    for backend in ("numpy", "reference"):
        out = tmp_path / backend
        assert cli.main(["run", "lamb-oseen", *SMALL, "--backend", backend, "--out", str(out)]) == 0
        assert json.loads((out / "config.json").read_text())["backend"] == backend
        runs[backend] = [float(r["max_speed"]) for r in csv.DictReader((out / "timeseries.csv").open())]
    np.testing.assert_allclose(runs["reference"], runs["numpy"], rtol=1e-12, atol=0)
    bad = _sphref("run", "lamb-oseen", *SMALL, "--backend", "fortran", "--out", str(tmp_path / "bad"))
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--backend" in bad.stderr
    assert not (tmp_path / "bad").exists()
