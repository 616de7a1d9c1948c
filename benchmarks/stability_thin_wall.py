"""The stability map's thin-wall comparison: the h/dx = 2 cases of
``sphref sweep stability --quick``, with adequate walls (the ``time-step``
part, 6 rows) and with the old 4-row wall (the ``time-step, thin wall (4
rows)`` part, ``allow_thin_wall``): 6 CFL values x 4 terms x 2 walls, the
smallest subset of the quick sweep that shows what the wall does.

Cost: 48 Lamb–Oseen runs (4761 / 5041 particles, to t = 3 or a blow-up),
about 4 minutes wall with two workers and the numba backend on two busy
cores. Command (then ``sphref chart stability DIR``)::

    python benchmarks/stability_thin_wall.py DIR --workers 2
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sphref.sweep import engine, plans
from sphref.sweep.cases import Sweep


def thin_wall_sweep() -> Sweep:
    """The quick stability sweep's parts that hold its h/dx = 2 cases."""
    parts = tuple(p for p in plans.stability("quick").parts if 2.0 in dict(p.axes).get("h_over_dx", []))
    return Sweep("stability", parts, "h/dx = 2 time-step cases: 6-row wall and thin 4-row wall")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="sweep directory (resumed)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--backend", default="numba")
    args = parser.parse_args(argv)
    with engine.executor(args.workers) as (pool, description):
        engine.run(thin_wall_sweep(), args.out, pool=pool, pool_description=description, backend=args.backend)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
