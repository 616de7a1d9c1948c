"""The README's main job end to end, compile time apart (issue 22, item 4).

Runs ``sphref run lamb-oseen --backend numba --no-progress --out DIR`` (the
Lamb–Oseen vortex in a circle, D = 24.8, dx = 0.1, to t = 10: 50209
particles, ~3100 steps) in a subprocess of this venv's Python
(``python -m sphref.cli``), into a fresh temporary directory, twice per
repeat: first with a cold Numba cache (``NUMBA_CACHE_DIR`` a fresh empty
temporary directory), then warm (the same directory again). ``--args``
passes further options to ``sphref run lamb-oseen`` (e.g. ``--end-time 0.2
--dx 0.4`` for a smoke test).

Measured: each process's whole wall time (``time.perf_counter`` around
``subprocess.run``), and from the files the run writes, ``config.json``
(``n_particles``, ``backend``) and ``status.json`` (``status``, ``steps``,
``wall_seconds``: the run loop's in-process wall time, ``timers_seconds``).
Reported: cold total, warm total, compile time = cold - warm (and the same
difference of the run loop's own wall time), the end-to-end particle-steps/s
of the warm run (N x steps / the run loop's wall time, and / the whole
process's), to compare with the 200-step throughput benchmark
(``benchmarks/throughput.py`` / ``compare_commits.py``). ``--repeat R``
(default 1) repeats the cold/warm pair; the summary gives medians with
min-max. ``--json PATH`` writes everything (atomically).

Cost: the main job twice per repeat, 2-7 minutes each on 2 cores (README),
so 5-15 minutes per repeat. Command::

    python benchmarks/main_job.py --json benchmarks/main_job.json

Smoke test (seconds, plus the cold compile)::

    python benchmarks/main_job.py --args="--end-time 0.1 --dx 0.4"
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import bench_util


def run_once(cache_dir: str, extra: list[str]) -> dict[str, Any]:
    """One ``sphref run lamb-oseen`` process with ``NUMBA_CACHE_DIR=cache_dir``:
    its wall time and what its output directory says."""
    with tempfile.TemporaryDirectory(prefix="sphref-main-job-") as tmp:
        out = Path(tmp) / "run"
        cmd = [sys.executable, "-m", "sphref.cli", "run", "lamb-oseen", "--backend", "numba"]
        cmd += ["--no-progress", "--out", str(out), *extra]
        env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
        t0 = time.perf_counter()
        done = subprocess.run(cmd, cwd=tmp, env=env, capture_output=True, text=True)
        process_wall = time.perf_counter() - t0
        if done.returncode != 0:
            sys.stderr.write(done.stdout + done.stderr)
            raise SystemExit(f"main_job: the run failed ({done.returncode}): {shlex.join(cmd)}")
        status = json.loads((out / "status.json").read_text())
        config = json.loads((out / "config.json").read_text())
    if status.get("status") != "ok":
        raise SystemExit(f"main_job: the run ended with status {status.get('status')!r}: {status}")
    if config.get("backend") not in (None, "numba"):
        raise SystemExit(f"main_job: the run used backend {config.get('backend')!r}, not numba")
    n = int(config["n_particles"])
    steps = int(status["steps"])
    run_wall = status.get("wall_seconds")
    return {
        "command": cmd,
        "process_wall_seconds": process_wall,
        "run_wall_seconds": run_wall,
        "n_particles": n,
        "steps": steps,
        "t": status.get("t"),
        "neighbour_builds": status.get("neighbour_builds"),
        "timers_seconds": status.get("timers_seconds"),
        "backend": config.get("backend"),
        "particle_steps_per_s": n * steps / run_wall if run_wall else None,
        "particle_steps_per_s_whole_process": n * steps / process_wall,
        "load_average_1min": os.getloadavg()[0],
        "stdout_tail": done.stdout.strip().splitlines()[-3:],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=1, help="cold/warm pairs (default: 1)")
    parser.add_argument(
        "--args",
        default="",
        help='further options of "sphref run lamb-oseen" as one string (--args="--end-time 0.2 --dx 0.4")',
    )
    parser.add_argument("--json", metavar="PATH", help="write the results here (atomically)")
    args = parser.parse_args(argv)
    extra = shlex.split(args.args)
    before = bench_util.machine()
    print(
        f"CPU {before['cpu_model']} ({before['cpu_count']} CPUs); "
        f"load average (1 min) before: {before['load_average_1min']:.2f}",
        flush=True,
    )
    pairs: list[dict[str, Any]] = []
    for repeat in range(args.repeat):
        with tempfile.TemporaryDirectory(prefix="sphref-numba-cache-") as cache:
            cold = run_once(cache, extra)
            warm = run_once(cache, extra)
        pair = {
            "repeat": repeat,
            "cold": cold,
            "warm": warm,
            "compile_seconds": cold["process_wall_seconds"] - warm["process_wall_seconds"],
            "compile_seconds_in_run_loop": (cold["run_wall_seconds"] or 0.0)
            - (warm["run_wall_seconds"] or 0.0),
        }
        pairs.append(pair)
        rate = warm["particle_steps_per_s"]
        print(
            f"repeat {repeat}: N = {warm['n_particles']}, {warm['steps']} steps; "
            f"cold {cold['process_wall_seconds']:.1f} s (run loop {cold['run_wall_seconds']:.1f} s), "
            f"warm {warm['process_wall_seconds']:.1f} s (run loop {warm['run_wall_seconds']:.1f} s); "
            f"compile = cold - warm {pair['compile_seconds']:.1f} s "
            f"({pair['compile_seconds_in_run_loop']:.1f} s of it in the run loop); warm end to end "
            f"{rate / 1e6:.3f} M particle-steps/s over the run loop, "
            f"{warm['particle_steps_per_s_whole_process'] / 1e6:.3f} M over the whole process; "
            f"load {warm['load_average_1min']:.2f}",
            flush=True,
        )
    after = bench_util.machine()
    summary = {
        "cold_process_seconds": bench_util.spread([p["cold"]["process_wall_seconds"] for p in pairs]),
        "warm_process_seconds": bench_util.spread([p["warm"]["process_wall_seconds"] for p in pairs]),
        "compile_seconds": bench_util.spread([p["compile_seconds"] for p in pairs]),
        "warm_run_loop_seconds": bench_util.spread([p["warm"]["run_wall_seconds"] for p in pairs]),
        "warm_particle_steps_per_s": bench_util.spread([p["warm"]["particle_steps_per_s"] for p in pairs]),
    }
    if args.repeat > 1:
        print("medians (min-max) over the repeats:")
        for key, s in summary.items():
            scale = 1e-6 if "per_s" in key else 1.0
            print(f"  {key}: {s['median'] * scale:.3f} ({s['min'] * scale:.3f}-{s['max'] * scale:.3f})")
    print(
        f"load average (1 min) before {before['load_average_1min']:.2f}, "
        f"after {after['load_average_1min']:.2f}; CPU {after['cpu_model']}"
    )
    if args.json:
        bench_util.write_json_atomic(
            args.json,
            {
                "job": "sphref run lamb-oseen --backend numba --no-progress",
                "extra_args": extra,
                "sphref": str(getattr(importlib.util.find_spec("sphref"), "origin", None)),
                "machine_before": before,
                "machine_after": after,
                "runs": pairs,
                "summary": summary,
            },
        )
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
