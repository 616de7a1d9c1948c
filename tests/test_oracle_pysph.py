"""The worked example of docs/oracle.md: PySPH's viscous equations through
the oracle kit (examples/pysph_adapter.py). PySPH is not a dependency of
sphref, so this runs only where it is installed (PySPH 1.0b2 was used).

What the kit must show, each difference on its own (docs/oracle.md#worked-example-pysph):

- PySPH's Gaussian is not renormalised for its cut at ``3h``: with every
  density equal to ``rho_ref`` (so that the weighting below is the same as
  sphref's) the target is ``1 - exp(-9)`` times the reference, and the kit
  names that factor;
- its ``4 nu / (rho_a + rho_b)`` weighting against sphref's ``2 mu / (rho_a
  rho_b)``: a pair factor ``2 rho_a rho_b / (rho_ref (rho_a + rho_b))``, so on
  the golden cases the fitted ratio lies within the cases' range of ``rho /
  rho_ref`` and the target is not a multiple of the reference;
- its regulariser ``eta h^2`` (default ``eta = 0.01``) beside ``r^2``: the
  worst particle of the near-zero case is one of its closest pair;
- its kernel's ``q < 3``: a pair at exactly ``r = 3h`` is outside, so a
  particle of the cut case whose only neighbour is at ``3h`` gets 0;
- ``ClearyArtificialViscosity`` has the opposite sign to Cleary's term for
  two particles approaching each other.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pysph", reason="PySPH is not installed (it is not a dependency; see docs/oracle.md)")

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))
import pysph_adapter  # noqa: E402

from sphref.oracle import cases, check, export, reference, tolerance  # noqa: E402

FLOAT64 = tolerance.CLASSES["float64"]


@pytest.fixture(scope="module")
def morris_cases():
    chosen = cases.all_cases(include_large=False)
    return [(c.name, export.case_arrays(c)) for c in chosen if c.model == "morris" and c.kind == "viscous"]


def _case(morris_cases, name):
    return [(n, a) for n, a in morris_cases if n == name]


def test_the_kernel_normalisation_alone_is_a_named_factor(morris_cases):
    ((_, arrays),) = _case(morris_cases, "viscous-lattice-morris")
    rho_ref = float(arrays["rho_ref"])
    equal = cases.Case(
        name="lattice-equal-densities-morris",
        kind="viscous",
        layout="custom",
        description="the lattice case with every density rho_ref",
        positions=arrays["positions"],
        velocities=arrays["velocities"],
        masses=arrays["masses"],
        densities=np.full(arrays["masses"].shape, rho_ref),
        checked=arrays["checked"],
        h=float(arrays["h"]),
        mu=float(arrays["mu"]),
        model="morris",
        rho_ref=rho_ref,
    )
    (row,) = check.check_viscous(
        pysph_adapter.laminar_viscosity_no_eta, [(equal.name, export.case_arrays(equal))], FLOAT64
    )
    assert not row.passed
    assert row.ratio_name is not None and row.ratio_name.startswith("factor 1 - exp(-9)"), row
    assert row.residual is not None and row.residual < 1e-12
    assert math.isclose(row.ratio, 1.0 - math.exp(-9.0), rel_tol=1e-12)


def test_the_density_weighting_is_a_ratio_near_rho_over_rho_ref_and_not_a_multiple(morris_cases):
    chosen = [
        (n, a) for n, a in morris_cases if "cut" not in n and "near-zero" not in n and "near-cut" not in n
    ]
    rows = check.check_viscous(pysph_adapter.laminar_viscosity_no_eta, chosen, FLOAT64)
    assert len(rows) == 4
    for row, (_, arrays) in zip(rows, chosen, strict=True):
        relative = arrays["densities"] / arrays["rho_ref"]
        assert not row.passed and relative.min() * 0.99 < row.ratio < relative.max(), row
        assert row.residual is not None and row.residual > 1e-3  # a pair factor, not one factor


def test_eta_shows_at_the_closest_pair(morris_cases):
    ((name, arrays),) = _case(morris_cases, "viscous-near-zero-morris")
    (with_eta,) = check.check_viscous(pysph_adapter.laminar_viscosity, [(name, arrays)], FLOAT64)
    (without,) = check.check_viscous(pysph_adapter.laminar_viscosity_no_eta, [(name, arrays)], FLOAT64)
    x, y = arrays["positions"].T
    i, j = np.array([3, 17, 31]), np.array([4, 18, 32])
    assert np.all(np.hypot(x[i] - x[j], y[i] - y[j]) < 0.011 * float(arrays["h"]))  # the close pairs
    assert with_eta.worst is not None and with_eta.worst.index in {3, 4, 17, 18, 31, 32}
    assert with_eta.error > 3 * without.error


def test_r_equal_3h_is_outside_in_pysph(morris_cases):
    ((name, arrays),) = _case(morris_cases, "viscous-cut-morris")
    (row,) = check.check_viscous(pysph_adapter.laminar_viscosity_no_eta, [(name, arrays)], FLOAT64)
    case = next(c for c in cases.all_cases(include_large=False) if c.name == name)
    i, j = reference.half_list(case)
    r = np.hypot(*(case.positions[i] - case.positions[j]).T)
    only_at_3h = [
        p
        for p in range(case.n_particles)
        if np.all(r[(i == p) | (j == p)] == 3.0 * case.h) and np.any((i == p) | (j == p))
    ]
    assert row.worst is not None and row.worst.index in only_at_3h and row.worst.target == 0.0, row


def test_cleary_artificial_viscosity_has_the_opposite_sign():
    case = pysph_adapter.two_particle_approach()
    arrays = export.case_arrays(case)
    (row,) = check.check_viscous(pysph_adapter.cleary_artificial_viscosity, [(case.name, arrays)], FLOAT64)
    assert not row.passed and row.ratio is not None and row.ratio < 0.0
    assert row.ratio_name is not None and row.ratio_name.startswith("sign")
    # PySPH's EPS = 0.01 h^2 and its kernel's missing 1/(1 - exp(-9)) make up the rest
    assert math.isclose(row.ratio, -(1.0 - math.exp(-9.0)) / 1.01, rel_tol=1e-12)
    # the exact input and answers recorded in docs/oracle.md
    got = pysph_adapter.cleary_artificial_viscosity(
        "cleary",
        case.positions,
        case.velocities,
        case.masses,
        case.densities,
        case.mu,
        case.h,
        xi=4.0,
        rho_ref=1.0,
    )
    want = arrays["acceleration"]
    assert want[0, 0] < 0.0 < got[0, 0] and got[1, 0] < 0.0 < want[1, 0]  # sphref decelerates both, PySPH not
    # Cleary with xi = 4 in closed form: a_0 = m_1 2 xi mu (v_01 . r_01 / r^2) F r_01 / rho^2 with
    # v_01 . r_01 = -2 h, r_01 = (-h, 0), F = -2 W(h) / h^2, W(h) = exp(-1) / (pi h^2 (1 - exp(-9)))
    h, mu = case.h, case.mu
    f = -2.0 * math.exp(-1.0) / (math.pi * h * h * (1.0 - math.exp(-9.0))) / (h * h)
    assert math.isclose(want[0, 0], 2.0 * 4.0 * mu * (-2.0 * h / h**2) * f * (-h), rel_tol=1e-14)
