"""Same-run speed comparison of two commits (issue 22, item 4).

Runs the throughput case of ``benchmarks/throughput.py`` (the Lamb–Oseen
square of side 24.8 at ``--dx``, default 0.1: 64009 particles, Morris
term, the scene's skin) for a newer commit (``--new``, default ``HEAD``)
and an older one (``--old``, default ``912d6f9``, the commit before the
issue-22 refactor), back to back on the same machine, with each backend of
``--backend`` (default ``numpy numba``).

Each commit is checked out as a ``git worktree`` under ``--worktrees``
(default ``/tmp/sphref-bench-worktrees/<sha>``, outside the repository;
reused by later runs, so that Numba's on-disk cache in each tree's
``__pycache__`` survives; each new ``HEAD`` gets a tree of its own, whose
first warm-up compiles; remove old ones with ``git worktree remove PATH``).
Note that ``HEAD`` is the committed tree: uncommitted edits in the working
tree are not measured. Every measurement
is a child process of the current venv's Python with ``PYTHONPATH`` set to
that worktree (``NUMBA_CACHE_DIR`` removed, so each tree uses its own
cache); the child fails loudly unless ``sphref.__file__`` lies in the
worktree. The child builds the case, runs ``--warmup`` steps untimed, then
``--steps`` steps timed by wall clock (and CPU time, all threads):
particle-steps/s = N * steps / wall.

First, one untimed warm-up run per tree and backend (1 timed step): it
compiles or loads the Numba code and reads the files; its set-up and
first-step times are reported apart (compile time ~ the warm-up run's
``init + warmup`` seconds minus the timed runs' median of the same). Then
``--repeat`` rounds (default 5), each running every commit (the order
alternating every round: old, new, then new, old, ...) and within it every
backend.

``--order scrambled`` puts the case's particles in a random order first
(a fixed seed, the same for both commits: ``bench_util.lamb_oseen_square``),
which is what a vortex does to the layout's order after a few turns; the
default ``lattice`` keeps the order the scene lays them out in.

Printed per backend: each commit's median M particle-steps/s with its
min-max over the rounds; the new/old ratio as the median of the pairwise
ratios of the same round's runs, with its min-max; whether the new median
lies within the old runs' min-max ("within the spread" / "outside the
spread"). Per commit: the Numba/NumPy ratio (median of the same round's
pairwise ratios, min-max), and whether the new commit's median ratio lies
within the old commit's ratio spread. Also the 1-minute load average before
and after, and the CPU model. ``--json PATH`` writes every run's numbers
(atomically).

Cost at the defaults (64009 particles, 60 + 5 steps): per round about 4
child processes of 5-15 s each (set-up ~3 s, NumPy ~5-10 s of steps, Numba
~1-3 s), so 5 rounds take 2-5 minutes, plus the warm-up runs (up to ~30 s
each when Numba compiles from a cold cache). Command::

    python benchmarks/compare_commits.py --json benchmarks/compare_commits.json

Smoke test (seconds)::

    python benchmarks/compare_commits.py --dx 0.4 --steps 3 --warmup 1 --repeat 1
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import bench_util

HERE = Path(__file__).resolve().parent
DEFAULT_WORKTREES = Path("/tmp/sphref-bench-worktrees")


# -- the child: one measurement ------------------------------------------------------------


def child(
    tree: str, dx: float, backend: str, steps: int, warmup: int, threads: int | None, order: str
) -> dict[str, Any]:
    """One measurement in this process, which must import ``sphref`` from ``tree``."""
    t_start = time.perf_counter()
    import sphref

    where = Path(sphref.__file__).resolve()
    root = Path(tree).resolve()
    if root not in where.parents:
        raise SystemExit(
            f"compare_commits child: sphref was imported from {where}, not from the worktree {root} "
            f"(sys.path = {sys.path})"
        )
    import sphref.solver  # noqa: F401  (the import's cost counted with sphref's)

    t_import = time.perf_counter()
    sim_start = time.perf_counter()
    sim, _ = bench_util.lamb_oseen_square(dx, backend, threads, order)
    t_init = time.perf_counter()  # scene build + Simulation (its first evaluation compiles/loads)
    sim.run(1e9, max_steps=warmup)
    t_warm = time.perf_counter()
    builds0 = getattr(sim.neighbours, "n_builds", 0)
    start, start_cpu = time.perf_counter(), time.process_time()
    result = sim.run(1e9, max_steps=warmup + steps)
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_cpu
    if not result.ok or sim.step_count != warmup + steps:
        raise SystemExit(f"compare_commits child: the run stopped early: {result}")
    n = sim.particles.n
    return {
        "sphref_file": str(where),
        "dx": dx,
        "order": order,
        "backend": backend,
        "threads": getattr(sim.rhs, "threads", None),
        "n_particles": n,
        "n_pairs": getattr(sim.neighbours, "n_pairs", None),
        "steps": steps,
        "warmup_steps": warmup,
        "import_seconds": t_import - t_start,
        "init_seconds": t_init - sim_start,
        "warmup_seconds": t_warm - t_init,
        "wall_seconds": wall,
        "cpu_seconds": cpu,
        "particle_steps_per_s": n * steps / wall,
        "particle_steps_per_cpu_s": n * steps / cpu if cpu > 0 else float("nan"),
        "neighbour_builds": getattr(sim.neighbours, "n_builds", 0) - builds0,
        "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
        "load_average_1min": os.getloadavg()[0],
    }


# -- the parent: worktrees, interleaving, summary --------------------------------------------


def git(*args: str, cwd: Path) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


def worktree(repo: Path, rev: str, base: Path) -> tuple[str, Path]:
    """``(sha, path)``: a worktree of ``rev`` at ``base/<sha>``, made or reused."""
    sha = git("rev-parse", "--verify", f"{rev}^{{commit}}", cwd=repo)
    path = base / sha
    if path.exists():
        try:
            head = git("rev-parse", "HEAD", cwd=path)
            dirty = git("status", "--porcelain", "--untracked-files=no", cwd=path)
        except subprocess.CalledProcessError as e:
            raise SystemExit(f"{path} exists but is not a git worktree; remove it and rerun") from e
        if head != sha or dirty:
            raise SystemExit(f"{path} is not a clean checkout of {sha} (HEAD {head}); remove it and rerun")
        return sha, path
    base.mkdir(parents=True, exist_ok=True)
    add = ["worktree", "add", "--detach", str(path), sha]
    try:
        git(*add, cwd=repo)
    except subprocess.CalledProcessError:
        git("worktree", "prune", cwd=repo)  # a record of a worktree whose directory is gone
        git(*add, cwd=repo)
    return sha, path


def measure(
    tree: Path, dx: float, backend: str, steps: int, warmup: int, threads: int | None, order: str
) -> dict[str, Any]:
    """One child process; its result with the whole process's wall time."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree)
    env.pop("NUMBA_CACHE_DIR", None)  # each tree's own cache, in its __pycache__
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", str(tree), "--dx", repr(dx)]
    cmd += ["--backend", backend, "--steps", str(steps), "--warmup", str(warmup), "--order", order]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    process_wall = time.perf_counter() - t0
    if done.returncode != 0:
        sys.stderr.write(done.stdout + done.stderr)
        raise SystemExit(f"child failed ({done.returncode}): {' '.join(cmd)}")
    r: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    r["process_wall_seconds"] = process_wall
    return r


def pairwise(runs: list[dict[str, Any]], top: dict[str, str], bottom: dict[str, str]) -> list[float]:
    """Ratios of ``top``'s rate over ``bottom``'s, round by round (runs matched by ``repeat``)."""

    def rates(sel: dict[str, str]) -> dict[int, float]:
        return {
            r["repeat"]: r["particle_steps_per_s"]
            for r in runs
            if all(r[key] == value for key, value in sel.items())
        }

    a, b = rates(top), rates(bottom)
    return [a[k] / b[k] for k in sorted(a) if k in b]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--old", default="912d6f9", help="the older commit (default: 912d6f9)")
    parser.add_argument("--new", default="HEAD", help="the newer commit (default: HEAD)")
    parser.add_argument("--backend", nargs="+", default=["numpy", "numba"], help="default: numpy numba")
    parser.add_argument("--dx", type=float, default=0.1, help="spacing (default 0.1: 64009 particles)")
    parser.add_argument(
        "--order",
        choices=bench_util.ORDERS,
        default="lattice",
        help="the particles' order: as laid out (default) or scrambled (a vortex after a few turns)",
    )
    parser.add_argument("--steps", type=int, default=60, help="timed steps per run (default: 60)")
    parser.add_argument("--warmup", type=int, default=5, help="untimed steps before them (default: 5)")
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds (default: 5)")
    parser.add_argument("--threads", type=int, help="backend threads (default: the backend's, min(2, CPUs))")
    parser.add_argument(
        "--worktrees", type=Path, default=DEFAULT_WORKTREES, help=f"default: {DEFAULT_WORKTREES}"
    )
    parser.add_argument("--json", metavar="PATH", help="write every run's numbers here (atomically)")
    parser.add_argument("--child", metavar="TREE", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        print(
            json.dumps(
                child(args.child, args.dx, args.backend[0], args.steps, args.warmup, args.threads, args.order)
            )
        )
        return 0

    repo = Path(git("rev-parse", "--show-toplevel", cwd=HERE))
    before = bench_util.machine()
    print(
        f"CPU {before['cpu_model']} ({before['cpu_count']} CPUs); "
        f"load average (1 min) before: {before['load_average_1min']:.2f}",
        flush=True,
    )
    trees: dict[str, dict[str, Any]] = {}
    for label, rev in (("old", args.old), ("new", args.new)):
        sha, path = worktree(repo, rev, args.worktrees)
        trees[label] = {"rev": rev, "sha": sha, "path": str(path)}
        print(f"{label}: {rev} = {sha[:12]} in {path}", flush=True)
    if trees["old"]["sha"] == trees["new"]["sha"]:
        print("note: --old and --new are the same commit", flush=True)

    warmups: list[dict[str, Any]] = []
    for label in ("old", "new"):
        for backend in args.backend:
            tree = Path(trees[label]["path"])
            r = measure(tree, args.dx, backend, 1, args.warmup, args.threads, args.order)
            r |= {"commit": label}
            warmups.append(r)
            print(
                f"warm-up {label:3} {backend:>9}: process {r['process_wall_seconds']:.1f} s "
                f"(import {r['import_seconds']:.1f}, set-up + first rates {r['init_seconds']:.1f}, "
                f"{args.warmup} steps {r['warmup_seconds']:.2f})",
                flush=True,
            )

    runs: list[dict[str, Any]] = []
    for repeat in range(args.repeat):
        order = ("old", "new") if repeat % 2 == 0 else ("new", "old")
        for label in order:
            for backend in args.backend:
                tree = Path(trees[label]["path"])
                r = measure(tree, args.dx, backend, args.steps, args.warmup, args.threads, args.order)
                r |= {"commit": label, "repeat": repeat, "position": len(runs)}
                runs.append(r)
                print(
                    f"round {repeat} {label:3} {backend:>9} N={r['n_particles']} threads={r['threads']}: "
                    f"{r['particle_steps_per_s'] / 1e6:.3f} M p-steps/s "
                    f"({r['particle_steps_per_cpu_s'] / 1e6:.3f} per CPU-s), "
                    f"load {r['load_average_1min']:.2f}",
                    flush=True,
                )
    after = bench_util.machine()

    summary: dict[str, Any] = {"backends": {}, "numba_over_numpy": {}}
    n = runs[0]["n_particles"] if runs else None
    print(
        f"\nN = {n}, {args.order} order, {args.steps} timed steps, {args.repeat} rounds;"
        " M particle-steps/s, median (min-max)"
    )
    for backend in args.backend:
        entry: dict[str, Any] = {}
        for label in ("old", "new"):
            mine = [r for r in runs if r["commit"] == label and r["backend"] == backend]
            entry[label] = {
                "particle_steps_per_s": bench_util.spread([r["particle_steps_per_s"] for r in mine]),
                "particle_steps_per_cpu_s": bench_util.spread([r["particle_steps_per_cpu_s"] for r in mine]),
            }
        ratios = pairwise(runs, {"commit": "new", "backend": backend}, {"commit": "old", "backend": backend})
        entry["new_over_old_pairwise"] = ratios
        entry["new_over_old"] = bench_util.spread(ratios)
        new_median = entry["new"]["particle_steps_per_s"]["median"]
        entry["new_median_vs_old_spread"] = bench_util.within(
            new_median, entry["old"]["particle_steps_per_s"]
        )
        summary["backends"][backend] = entry
        print(f"{backend}:")
        for label in ("old", "new"):
            s, c = entry[label]["particle_steps_per_s"], entry[label]["particle_steps_per_cpu_s"]
            print(
                f"  {label:3} {trees[label]['sha'][:10]}  {s['median'] / 1e6:7.3f} "
                f"({s['min'] / 1e6:.3f}-{s['max'] / 1e6:.3f})   per CPU-s {c['median'] / 1e6:.3f} "
                f"({c['min'] / 1e6:.3f}-{c['max'] / 1e6:.3f})"
            )
        q = entry["new_over_old"]
        print(
            f"  new/old (pairwise, same round): {q['median']:.3f} ({q['min']:.3f}-{q['max']:.3f}); "
            f"new median {entry['new_median_vs_old_spread']} of old's min-max"
        )
    if "numba" in args.backend and "numpy" in args.backend:
        print("Numba/NumPy (pairwise, same commit and round), median (min-max):")
        for label in ("old", "new"):
            ratios = pairwise(
                runs, {"commit": label, "backend": "numba"}, {"commit": label, "backend": "numpy"}
            )
            summary["numba_over_numpy"][label] = {"pairwise": ratios} | bench_util.spread(ratios)
            s = summary["numba_over_numpy"][label]
            print(f"  {label:3} {s['median']:.2f}x ({s['min']:.2f}-{s['max']:.2f})")
        verdict = bench_util.within(
            summary["numba_over_numpy"]["new"]["median"], summary["numba_over_numpy"]["old"]
        )
        summary["numba_over_numpy"]["new_median_vs_old_spread"] = verdict
        print(f"  new median ratio: {verdict} of old's min-max")
    compile_notes = []
    for w in warmups:
        timed = [r for r in runs if r["commit"] == w["commit"] and r["backend"] == w["backend"]]
        steady = bench_util.spread([r["init_seconds"] + r["warmup_seconds"] for r in timed])["median"]
        extra = w["init_seconds"] + w["warmup_seconds"] - steady
        compile_notes.append({"commit": w["commit"], "backend": w["backend"], "warmup_extra_seconds": extra})
        print(
            f"warm-up run {w['commit']:3} {w['backend']:>9}: set-up + {args.warmup} steps "
            f"{w['init_seconds'] + w['warmup_seconds']:.2f} s against {steady:.2f} s in the timed runs "
            f"(compile/load: {extra:+.2f} s)"
        )
    print(
        f"load average (1 min) before {before['load_average_1min']:.2f}, "
        f"after {after['load_average_1min']:.2f}; CPU {after['cpu_model']}"
    )
    if args.json:
        bench_util.write_json_atomic(
            args.json,
            {
                "case": {
                    "scene": "lamb-oseen square 24.8, morris",
                    "dx": args.dx,
                    "order": args.order,
                    "n_particles": n,
                    "steps": args.steps,
                    "warmup_steps": args.warmup,
                    "repeat": args.repeat,
                    "threads": args.threads,
                    "backends": args.backend,
                },
                "commits": trees,
                "machine_before": before,
                "machine_after": after,
                "warmup_runs": warmups,
                "compile": compile_notes,
                "runs": runs,
                "summary": summary,
            },
        )
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
