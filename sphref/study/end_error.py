"""The one-line summary of a finished run: its viscous term and its error
against the exact or reference solution at the end time.

``sphref run`` prints :func:`end_error_line` last. Which error, per scene:

- ``rigid-rotation``: max RE of eq. 23 over the fluid (the centre particle
  left out) at the last snapshot, against ``v = Omega x r``;
- ``spin-down``: RMS of ``v_theta - v_exact`` over the fluid particles, over
  ``Omega R``, against Batchelor's series;
- ``lamb-oseen``: max fluid speed / exact max speed - 1;
- ``vortex-pair``: max fluid speed / the spectral reference's - 1 (the
  reference goes to t = 14 and exists for the default viscosity only);
- ``constant-velocity``: max ``|Pi|`` over ``mu |U| / (rho h^2)`` (exactly 0).

Cost: reading the run's last snapshot (O(N)).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from ..output import RunNotFinished, RunRecord
from .tables import format_number


def end_error(out_dir: str | os.PathLike[str]) -> tuple[str, float | None, str]:
    """``(viscous term, error or None, what the error is)`` of the run in ``out_dir``."""
    record = RunRecord.load(Path(out_dir))
    config = record.config
    term = str(config.get("viscous_term", "?"))
    scene = config.get("scene")
    t = format_number(record.t)
    if scene == "rigid-rotation":
        from .rotation_runs import rotation_result

        value = rotation_result(record).last_max_relative_error
        return term, value, f"max RE of eq. 23 against Omega r at t = {t}"
    if scene == "spin-down":
        from . import spin_down

        result = spin_down.load(Path(out_dir))
        return term, result.rms_error, f"RMS |v_theta - v_exact| / (Omega R) against Batchelor at t = {t}"
    if scene == "constant-velocity":
        rows = config.get("viscous_force_table") or []
        worst = max((float(row["max_relative"]) for row in rows), default=None)
        return term, worst, "max |Pi| / (mu |U| / (rho h^2)) for the uniform velocity"
    errors = record.series.get("max_speed_relative_error")
    value = float(errors[-1]) if errors is not None and errors.size else math.nan
    name = "the spectral reference" if scene == "vortex-pair" else "the exact solution"
    return term, (value if math.isfinite(value) else None), f"max speed / {name}'s - 1 at t = {t}"


def end_error_line(out_dir: str | os.PathLike[str]) -> str:
    """``viscous term morris: error against the exact solution ... = 0.0056`` (one line;
    says so when the run has no exact or reference value at its end time)."""
    try:
        term, value, what = end_error(out_dir)
    except (RunNotFinished, OSError, KeyError, ValueError) as error:
        return f"end-time error: not available ({type(error).__name__}: {error})"
    if value is None:
        return f"viscous term {term}; {what}: not available (no exact or reference value at this time)"
    return f"viscous term {term}; {what}: {format_number(value, 4)}"


__all__ = ["end_error", "end_error_line"]
