"""Verdicts: whether our numbers bear out a claim of the paper, decided by a stated threshold.

Every table and figure of the report ends with one or more verdict lines.
A verdict is computed from the numbers it sits beside, never written by
hand, so a rerun at another resolution cannot leave a stale claim. The
vocabulary (stated once at the top of REPORT.md, :func:`preamble`):

- ``agrees``: the paper's number, or its claim, holds in our data within
  the threshold named in the line;
- ``differs``: the same quantity, measured, lies beyond the threshold
  (a number of another size, an effect of another strength);
- ``not reproduced``: an effect, trend or ordering the paper reports does
  not appear in our data (absent, or the other way round).

Thresholds (module constants, one meaning each):

- :data:`FACTOR` = 1.5: two positive numbers are *of the same size* when
  their ratio lies in ``[1/1.5, 1.5]`` (a printed value and ours; one term's
  error against another's). The rigid-rotation tables move by about 1 % under
  round-off for the stable settings and by up to a factor 2 for TVT under
  the tensile instability (benchmarks/STUDY_RESULTS.md), and the paper's
  unstated parameters (nu, the wall, the particle masses) are ours to choose,
  so a tighter factor would judge our choices rather than the scheme.
- :data:`ACCURATE_PERCENT` = 2 %: a curve (or a level) is *accurate* when it
  stays within 2 % of the exact or reference value at every output time —
  the accuracy the scheme's own start-up transients leave at the quick
  resolutions (Lamb–Oseen Morris at dx = 0.2: 0.7 %).
- :data:`SAME_CURVE_PP` = 0.5 percentage points: two error curves are *the
  same curve* when they differ by at most 0.5 points at every common output
  time (a quarter of the accuracy threshold).
- :data:`TREND` = 10 %: a quantity *falls* (or *grows*) with the resolution
  when the last value is more than 10 % below (above) the first; in between
  it is *flat*.
- :data:`ROUNDOFF` = 1e-12: a force relative to its natural scale is *zero*
  below it (double precision round-off over a few hundred terms is 1e-14).

Cost: negligible (comparisons of a few numbers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from .._types import FloatArray
from .tables import format_number

AGREES = "agrees"
DIFFERS = "differs"
NOT_REPRODUCED = "not reproduced"
VOCABULARY = (AGREES, DIFFERS, NOT_REPRODUCED)

FACTOR = 1.5
ACCURATE_PERCENT = 2.0
SAME_CURVE_PP = 0.5
TREND = 0.10
ROUNDOFF = 1e-12


@dataclass(frozen=True)
class Verdict:
    """One claim of the paper, our verdict on it and the numbers that decided it."""

    claim: str
    verdict: str
    evidence: str

    def __post_init__(self) -> None:
        if self.verdict not in VOCABULARY:
            raise ValueError(f"verdict must be one of {', '.join(VOCABULARY)}, got {self.verdict!r}")
        if " — " in self.claim:
            raise ValueError(
                f"claim must not contain ' — ' (it separates claim and evidence), got {self.claim!r}"
            )

    def line(self) -> str:
        """The markdown line of the report: ``**Verdict: agrees** — claim — evidence.``"""
        return f"**Verdict: {self.verdict}** — {self.claim.rstrip('.')} — {self.evidence.rstrip('.')}."

    def as_dict(self) -> dict[str, str]:
        return asdict(self)


def preamble() -> str:
    """The block at the top of REPORT.md: the vocabulary and every threshold, stated once."""
    return "\n".join(
        [
            "## How to read the verdicts",
            "",
            "Each table and figure ends with verdict lines computed from the numbers beside it:",
            "",
            f"- **{AGREES}**: the paper's number or claim holds in our data within the threshold named;",
            f"- **{DIFFERS}**: the same quantity, measured, lies beyond the threshold;",
            f"- **{NOT_REPRODUCED}**: an effect, trend or ordering the paper reports does not appear "
            "in our data (absent, or the other way round).",
            "",
            "Thresholds:",
            "",
            f"- same size: two positive numbers whose ratio lies in [1/{FACTOR:g}, {FACTOR:g}] (a printed "
            "value and ours; one term's error against another's);",
            f"- accurate: within {ACCURATE_PERCENT:g} % of the exact or reference value at every output "
            "time;",
            f"- the same curve: two error curves at most {SAME_CURVE_PP:g} percentage points apart at "
            "every common output time;",
            f"- a trend: the last value more than {100 * TREND:g} % below (falls) or above (grows) the "
            "first; otherwise flat;",
            f"- zero: below {ROUNDOFF:g} relative to the quantity's natural scale.",
            "",
            "A verdict at the quick resolutions judges the claim at those resolutions only.",
            "",
        ]
    )


# ---------------------------------------------------------------------------
# the elementary judgements
# ---------------------------------------------------------------------------


def same_size(a: float, b: float) -> bool:
    """``a`` and ``b`` positive and within :data:`FACTOR` of each other."""
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        return False
    return 1.0 / FACTOR <= a / b <= FACTOR


def trend(first: float, last: float) -> str:
    """``"falls"``, ``"grows"`` or ``"flat"`` from ``first`` to ``last`` (:data:`TREND`)."""
    if not (math.isfinite(first) and math.isfinite(last)) or first <= 0:
        raise ValueError(f"a trend needs a positive finite first value, got {first!r} -> {last!r}")
    change = last / first - 1.0
    if change < -TREND:
        return "falls"
    if change > TREND:
        return "grows"
    return "flat"


def curve_distance_pp(a: tuple[FloatArray, FloatArray], b: tuple[FloatArray, FloatArray]) -> float:
    """Largest ``|err_a(t) - err_b(t)|`` in percentage points over the output
    times both curves have (``(t, err %)`` pairs; times matched to 1e-9)."""
    ta, ea = (np.asarray(v, dtype=float) for v in a)
    tb, eb = (np.asarray(v, dtype=float) for v in b)
    ka = np.round(ta, 9)
    kb = np.round(tb, 9)
    _, ia, ib = np.intersect1d(ka, kb, return_indices=True)
    if ia.size == 0:
        return math.nan
    diff = np.abs(ea[ia] - eb[ib])
    diff = diff[np.isfinite(diff)]
    return float(diff.max()) if diff.size else math.nan


def _fmt(value: float | None, digits: int = 3) -> str:
    return format_number(value, digits)


# ---------------------------------------------------------------------------
# verdicts of the common kinds
# ---------------------------------------------------------------------------


def printed_values(
    claim: str, cells: Sequence[tuple[str, float | None, float | None]], *, against: str = "paper"
) -> Verdict:
    """Our values against the paper's printed ones, ``(label, ours, paper)``
    per cell: ``agrees`` when every cell with both values is of the same size
    (:data:`FACTOR`), ``differs`` otherwise (the cells outside listed)."""
    both = [(label, o, p) for label, o, p in cells if o is not None and p is not None and p != 0]
    if not both:
        raise ValueError("printed_values needs at least one cell with both our value and the paper's")
    outside = [(label, o, p) for label, o, p in both if not same_size(float(o), float(p))]
    ratios = [float(o) / float(p) for _, o, p in both]
    span = f"ours/{against} from {_fmt(min(ratios))} to {_fmt(max(ratios))} over {len(both)} cell(s)"
    if not outside:
        return Verdict(claim, AGREES, f"{span}, every one within a factor {FACTOR:g}")
    listed = "; ".join(f"{label} {_fmt(o)} vs {_fmt(p)}" for label, o, p in outside)
    return Verdict(
        claim,
        DIFFERS,
        f"{span}; {len(outside)} of {len(both)} outside a factor {FACTOR:g}: {listed}",
    )


def accuracy(
    claim: str, errors_percent: Mapping[str, float | None], *, what: str = "largest |error|"
) -> Verdict:
    """``agrees`` when every labelled curve's largest ``|error|`` (in %) is within
    :data:`ACCURATE_PERCENT`, ``differs`` otherwise."""
    known = {k: float(v) for k, v in errors_percent.items() if v is not None and math.isfinite(float(v))}
    if not known:
        raise ValueError("accuracy needs at least one finished curve")
    listed = ", ".join(f"{k} {v:.2f} %" for k, v in known.items())
    outside = [k for k, v in known.items() if abs(v) > ACCURATE_PERCENT]
    if not outside:
        return Verdict(claim, AGREES, f"{what}: {listed}, every one within {ACCURATE_PERCENT:g} %")
    return Verdict(claim, DIFFERS, f"{what}: {listed}; beyond {ACCURATE_PERCENT:g} %: {', '.join(outside)}")


def effect(claim: str, *, present: bool, expected: bool, evidence: str) -> Verdict:
    """A qualitative effect: ``agrees`` when it is present (or absent) as the
    paper says, ``not reproduced`` otherwise; ``evidence`` gives the numbers and
    the threshold that decided ``present``."""
    return Verdict(claim, AGREES if present == expected else NOT_REPRODUCED, evidence)


def trend_claim(claim: str, expected: str, series: Sequence[tuple[int, float]], what: str) -> Verdict:
    """The paper's trend (``falls``/``grows``) of a quantity in nr against ours
    (``series`` of ``(nr, value)``, first and last compared, :data:`TREND`)."""
    if expected not in ("falls", "grows", "flat"):
        raise ValueError(f"expected must be falls, grows or flat, got {expected!r}")
    ordered = sorted(series)
    if len(ordered) < 2 or ordered[0][0] == ordered[-1][0]:
        raise ValueError("a trend needs values at two different nr")
    (n0, v0), (n1, v1) = ordered[0], ordered[-1]
    seen = trend(v0, v1)
    evidence = (
        f"{what} {seen} from {_fmt(v0)} (nr = {n0}) to {_fmt(v1)} (nr = {n1}), "
        f"{100 * (v1 / v0 - 1):+.0f} % (a trend beyond ±{100 * TREND:g} %)"
    )
    return Verdict(claim, AGREES if seen == expected else NOT_REPRODUCED, evidence)


__all__ = [
    "ACCURATE_PERCENT",
    "AGREES",
    "DIFFERS",
    "FACTOR",
    "NOT_REPRODUCED",
    "ROUNDOFF",
    "SAME_CURVE_PP",
    "TREND",
    "VOCABULARY",
    "Verdict",
    "accuracy",
    "curve_distance_pp",
    "effect",
    "preamble",
    "printed_values",
    "same_size",
    "trend",
    "trend_claim",
]
