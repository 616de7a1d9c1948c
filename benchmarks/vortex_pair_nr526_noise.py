"""How much of the nr = 526 vortex pair's max-speed error is particle noise.

For each finished nr = 526 run of ``sphref reproduce --full`` in DIR, at
its snapshot times (t = 0, 7, 14), the error against the spectral reference
of two maxima: the max particle speed (what the cell's table and verdict
use) and the max of the Shepard-smoothed velocity
(:func:`sphref.study.vortex_pair.noise_diagnostic`), plus the rms and max
of the particles' deviation from it. Where the first is well above the
second, the maximum over particles picks up noise.

Cost: about 1 minute per run (870857 particles, three snapshots). Command::

    python benchmarks/vortex_pair_nr526_noise.py /work/runs/full
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sphref.output import RunNotFinished, RunRecord
from sphref.scenes.vortex_pair import load_reference
from sphref.study.vortex_pair import noise_diagnostic

TERMS = ("monaghan", "morris", "takeda")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path, help="the --out directory of sphref reproduce --full")
    args = parser.parse_args(argv)
    reference = load_reference()
    print("| term | t | particle max vs reference | smoothed max vs reference | noise rms | noise max |")
    print("|---|---:|---:|---:|---:|---:|")
    for term in TERMS:
        run_dir = args.out / "cells" / f"vortex-pair-nr526-{term}" / term
        try:
            record = RunRecord.load(run_dir)
        except (FileNotFoundError, RunNotFinished):
            continue  # not run, or not finished
        for row in noise_diagnostic(record, float(record.config["smoothing_length"])):
            exact = float(np.interp(row["t"], reference["t"], reference["max_speed"]))
            print(
                f"| {term} | {row['t']:g} | {100 * (row['particle_max'] / exact - 1):+.2f} % "
                f"| {100 * (row['smoothed_max'] / exact - 1):+.2f} % | {row['noise_rms']:.2e} "
                f"| {row['noise_max']:.2e} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
