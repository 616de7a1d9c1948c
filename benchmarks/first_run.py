"""Where a first run's time goes (issue 36, item 1): a command run twice on
one new, empty Numba cache directory, cold then warm.

Each run is a child process (``PYTHONPATH`` = ``--tree``, default this
checkout; ``NUMBA_CACHE_DIR`` a new temporary directory shared by the two
runs) that records its import time, every Numba compilation (inclusive
seconds per compiled function, from Numba's ``numba:compile`` events, so a
callee's time is inside its caller's too), the command's wall time and the
CPU time of the process and of its children (a compiling helper process
counts there). Printed: a table per run and the cold/warm ratios of wall
and CPU time. On a loaded machine the wall times measure the load; the CPU
times do not (but a second process compiling in parallel shortens the wall
time only where a core is free).

Command (the lead's case, about a minute cold at load 1)::

    python benchmarks/first_run.py --json benchmarks/first_run.json -- run lamb-oseen

``--pairs N``: N cold-then-warm pairs, each on its own new cache (one
commit's runs vary by 1.5x within minutes on a shared 2-core host: the
median of the pairs' ratios, with their range, is the number to quote).

Quick (a short run of the same scene)::

    python benchmarks/first_run.py -- run lamb-oseen --end-time 0.5
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import bench_util

HERE = Path(__file__).resolve().parent

#: the child: the CLI under a compile listener; writes its numbers as JSON to argv[1]
CHILD = r"""
import collections, json, resource, sys, time
t0 = time.perf_counter()
from numba.core import event
seconds = collections.defaultdict(float)
count = collections.Counter()
class Listener(event.Listener):
    def __init__(self):
        self.start = {}
    def on_start(self, ev):
        self.start[id(ev.data["dispatcher"]), str(ev.data["args"])] = time.perf_counter()
    def on_end(self, ev):
        key = (id(ev.data["dispatcher"]), str(ev.data["args"]))
        name = ev.data["dispatcher"].py_func.__qualname__.replace("physics_loops.<locals>.", "")
        seconds[name] += time.perf_counter() - self.start.pop(key, time.perf_counter())
        count[name] += 1
event.register("numba:compile", Listener())
import sphref.cli
t1 = time.perf_counter()
status = sphref.cli.main(sys.argv[2:])
t2 = time.perf_counter()
own = resource.getrusage(resource.RUSAGE_SELF)
kids = resource.getrusage(resource.RUSAGE_CHILDREN)
out = {
    "status": status, "import_s": t1 - t0, "main_s": t2 - t1,
    "cpu_s": own.ru_utime + own.ru_stime, "children_cpu_s": kids.ru_utime + kids.ru_stime,
    "compiled": {k: [seconds[k], count[k]] for k in sorted(seconds, key=lambda k: -seconds[k])},
}
json.dump(out, open(sys.argv[1], "w"))
"""


def one_run(tree: Path, cache: Path, out: Path, argv: list[str]) -> dict[str, Any]:
    """One run of ``sphref argv --out out`` in a child process; its numbers plus its wall time."""
    import time

    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(cache))
    numbers = out.with_suffix(".json")
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(numbers), *argv, "--out", str(out), "--no-progress"],
        env=env,
        cwd=tree,  # python -c puts the working directory first on sys.path
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"the run failed:\n{done.stderr}")
    result: dict[str, Any] = json.loads(numbers.read_text())
    result["wall_s"] = wall
    result["said"] = [line for line in done.stderr.splitlines() if "compil" in line]
    return result


def table(name: str, r: dict[str, Any]) -> str:
    """The rows of one run."""
    rows = [
        f"{name}: wall {r['wall_s']:.1f} s, CPU {r['cpu_s']:.1f} s (+ {r['children_cpu_s']:.1f} s in"
        f" child processes), import {r['import_s']:.2f} s",
        *(f"  said: {line}" for line in r["said"]),
    ]
    for function, (seconds, count) in list(r["compiled"].items())[:25]:
        rows.append(f"  {seconds:7.2f} s  x{count}  {function}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tree", type=Path, default=HERE.parent, help="the checkout to run (PYTHONPATH)")
    parser.add_argument("--json", type=Path, help="write the numbers here (atomically)")
    parser.add_argument("--pairs", type=int, default=1, help="cold-then-warm pairs, each on a new cache")
    parser.add_argument("command", nargs="+", help="the sphref command, e.g. run lamb-oseen")
    args = parser.parse_args(argv)
    if args.pairs < 1:
        parser.error(f"--pairs must be at least 1, got {args.pairs}")
    load_before = os.getloadavg()[0]
    pairs = []
    for k in range(args.pairs):
        with tempfile.TemporaryDirectory(prefix="first-run-") as work:
            cache = Path(work) / "numba-cache"
            cache.mkdir()
            cold = one_run(args.tree, cache, Path(work) / "cold", args.command)
            warm = one_run(args.tree, cache, Path(work) / "warm", args.command)
        pairs.append({"cold": cold, "warm": warm, "load_after": os.getloadavg()[0]})
        print(table(f"pair {k + 1}: cold", cold))
        print(table(f"pair {k + 1}: warm", warm))
        cold_cpu = cold["cpu_s"] + cold["children_cpu_s"]
        warm_cpu = warm["cpu_s"] + warm["children_cpu_s"]
        print(
            f"pair {k + 1}: cold / warm: wall {cold['wall_s'] / warm['wall_s']:.2f}, CPU of this process"
            f" {cold['cpu_s'] / warm['cpu_s']:.2f}, CPU of all processes {cold_cpu / warm_cpu:.2f}",
            flush=True,
        )
    load_after = os.getloadavg()[0]
    ratios = [p["cold"]["wall_s"] / p["warm"]["wall_s"] for p in pairs]
    ratio = bench_util.spread(ratios)
    print(f"{bench_util.cpu_model()}; load {load_before:.1f} -> {load_after:.1f}; tree {args.tree}")
    print(
        f"cold / warm wall over {len(pairs)} pair(s): median {ratio['median']:.2f}"
        f" ({ratio['min']:.2f}-{ratio['max']:.2f}): " + ", ".join(f"{r:.2f}" for r in ratios)
    )
    if args.json is not None:
        record = {
            "command": args.command,
            "machine": bench_util.machine(),
            "load": [load_before, load_after],
            "cold_over_warm_wall": ratio,
            "pairs": pairs,
        }
        bench_util.write_json_atomic(str(args.json), record)
    return 0


if __name__ == "__main__":
    sys.exit(main())
