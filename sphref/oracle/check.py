"""``sphref oracle check``: compare an implementation's answers with the
golden cases (docs/oracle.md).

Three kinds of target:

- a viscous callable with the signature of :func:`sphref.viscosity.acceleration`,
  ``f(model, positions, velocities, masses, densities, mu, h, *, xi, rho_ref)
  -> (N, 2)``, checked on the viscous cases;
- a right-hand-side callable (:data:`RhsCallable`),
  ``f(positions, velocities, masses, densities, *, h, eos, sound_speed,
  rho_ref, model, mu, xi) -> (drho_dt (N,), acceleration (N, 2))``, checked
  on the rhs cases (``model`` ``None``: inviscid);
- a results file, an NPZ holding ``'<case>/<quantity>'`` arrays written by
  any program (C++, GPU, ...), checked on every case it holds an answer for
  (``--require-all``: a missing case fails).

Each row: case, quantity, ``max_a e_a`` (error over the tolerance scale,
:mod:`sphref.oracle.tolerance`), the bound, pass or fail. Cost: one call of
the target per case, plus (without a case directory) building the cases.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping, Protocol

import numpy as np

from .._types import FloatArray
from .cases import all_cases
from .export import FORMAT, MANIFEST, case_arrays
from .reference import QUANTITIES
from .tolerance import CLASSES, max_error

#: a loaded case: its name and arrays (inputs, answers, scales)
LoadedCase = tuple[str, Mapping[str, np.ndarray]]


class ViscousCallable(Protocol):
    def __call__(
        self,
        model: str,
        positions: FloatArray,
        velocities: FloatArray,
        masses: FloatArray,
        densities: FloatArray,
        mu: float,
        h: float,
        *,
        xi: float,
        rho_ref: float,
    ) -> Any: ...


#: ``f(positions, velocities, masses, densities, *, h, eos, sound_speed, rho_ref, model, mu, xi)``
RhsCallable = Callable[..., Any]


@dataclass(frozen=True)
class Row:
    case: str
    quantity: str
    error: float
    bound: float

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.bound)


def load_cases(directory: Path) -> Iterator[LoadedCase]:
    """The cases of an export, each file's SHA-256 checked against the
    manifest first (``ValueError`` on a mismatch or a foreign manifest)."""
    manifest_path = directory / MANIFEST
    if not manifest_path.is_file():
        raise ValueError(f"--cases {directory}: no {MANIFEST} there (write one with sphref oracle export)")
    manifest = json.loads(manifest_path.read_text())
    if manifest.get("format") != FORMAT:
        raise ValueError(f"--cases {directory}: {MANIFEST} is not a {FORMAT} manifest")
    for entry in manifest["cases"]:
        data = (directory / entry["file"]).read_bytes()
        if hashlib.sha256(data).hexdigest() != entry["sha256"]:
            raise ValueError(f"--cases {directory}: {entry['file']} does not match its SHA-256 in {MANIFEST}")
        with np.load(directory / entry["file"], allow_pickle=False) as npz:
            yield entry["name"], {key: npz[key] for key in npz.files}


def built_cases(*, include_large: bool = True) -> Iterator[LoadedCase]:
    """The cases built in memory (the same arrays as an export)."""
    for case in all_cases(include_large=include_large):
        yield case.name, case_arrays(case)


def _rows(name: str, arrays: Mapping[str, np.ndarray], got: Mapping[str, Any], bound: float) -> list[Row]:
    rows = []
    for quantity, scale in QUANTITIES[str(arrays["kind"])].items():
        try:
            error = max_error(got[quantity], arrays[quantity], arrays[scale], arrays["checked"])
        except ValueError:  # wrong shape
            error = float("inf")
        rows.append(Row(name, quantity, error, bound))
    return rows


def check_viscous(fn: ViscousCallable, cases: Iterable[LoadedCase], bound: float) -> list[Row]:
    """Rows of ``fn`` on the viscous cases."""
    rows = []
    for name, a in cases:
        if str(a["kind"]) != "viscous":
            continue
        answer = fn(
            str(a["model"]),
            a["positions"],
            a["velocities"],
            a["masses"],
            a["densities"],
            float(a["mu"]),
            float(a["h"]),
            xi=float(a["xi"]),
            rho_ref=float(a["rho_ref"]),
        )
        rows += _rows(name, a, {"acceleration": answer}, bound)
    return rows


def check_rhs(fn: RhsCallable, cases: Iterable[LoadedCase], bound: float) -> list[Row]:
    """Rows of ``fn`` on the rhs cases."""
    rows = []
    for name, a in cases:
        if str(a["kind"]) != "rhs":
            continue
        drho, accel = fn(
            a["positions"],
            a["velocities"],
            a["masses"],
            a["densities"],
            h=float(a["h"]),
            eos=str(a["eos"]),
            sound_speed=float(a["sound_speed"]),
            rho_ref=float(a["rho_ref"]),
            model=str(a["model"]) or None,
            mu=float(a["mu"]),
            xi=float(a["xi"]),
        )
        rows += _rows(name, a, {"drho_dt": drho, "acceleration": accel}, bound)
    return rows


def check_results(
    results: Mapping[str, np.ndarray], cases: Iterable[LoadedCase], bound: float, *, require_all: bool = False
) -> list[Row]:
    """Rows of a results file (``'<case>/<quantity>'`` arrays) on the cases it
    answers (every case with ``require_all``: a missing answer fails)."""
    rows = []
    for name, a in cases:
        quantities = QUANTITIES[str(a["kind"])]
        keys = [f"{name}/{q}" for q in quantities]
        if not any(k in results for k in keys) and not require_all:
            continue
        # a missing answer is NaN: it fails
        got = {q: results.get(k, np.full(a[q].shape, np.nan)) for q, k in zip(quantities, keys, strict=True)}
        rows += _rows(name, a, got, bound)
    return rows


def bound_of(tolerance_class: str) -> float:
    """The bound of a tolerance class (``ValueError`` naming the option)."""
    if tolerance_class not in CLASSES:
        raise ValueError(f"--class must be one of {', '.join(CLASSES)}, got {tolerance_class!r}")
    return CLASSES[tolerance_class]


def table(rows: list[Row]) -> str:
    """The rows as aligned text, one per case and quantity, and a summary line."""
    width = max([len(r.case) for r in rows] + [4])
    lines = [f"{'case':<{width}}  {'quantity':<12}  {'max err/S':>10}  {'bound':>8}  result"]
    for r in rows:
        verdict = "pass" if r.passed else "FAIL"
        lines.append(f"{r.case:<{width}}  {r.quantity:<12}  {r.error:>10.3g}  {r.bound:>8.0e}  {verdict}")
    failed = sum(not r.passed for r in rows)
    lines.append(f"{len(rows)} checks, {failed} failed")
    return "\n".join(lines)
