"""PySPH's viscous equations as targets of the sphref oracle kit
(docs/oracle.md#worked-example-pysph).

PySPH is not a dependency of sphref: install it into the environment that
has sphref (PySPH 1.0b2 builds from the package index with a C compiler in
about three minutes), then, from the repository's top directory::

    sphref oracle check examples.pysph_adapter:laminar_viscosity --case 'viscous-*-morris'
    python examples/pysph_adapter.py            # the worked example of the docs, printed

Two targets with the signature of :func:`sphref.viscosity.acceleration`:

- :func:`laminar_viscosity`: ``pysph.sph.wc.viscosity.LaminarViscosity``
  (Morris' form, ``4 nu m_b / (rho_a + rho_b) (r_ab . grad W) / (r^2 + eta
  h^2) v_ab``), with PySPH's default ``eta = 0.01``; :func:`laminar_viscosity_no_eta`
  the same with ``eta = 1e-30`` (so small that it changes no pair by a
  rounding error, but keeps PySPH's own ``r = 0`` self-pair finite);
- :func:`cleary_artificial_viscosity`: ``ClearyArtificialViscosity`` with
  ``mu_a = alpha h c rho_a / 8`` made equal to the case's ``mu`` (``c = 1``,
  ``alpha = 8 mu / (h rho_ref)``), for cases whose densities all equal
  ``rho_ref``.

Each call builds one PySPH particle array and an ``SPHEvaluator`` with
PySPH's ``Gaussian`` kernel in 2D (``h`` the case's, ``nu = mu / rho_ref``)
and evaluates it once. Only the Morris cases are the right ones for the
laminar term (another ``model`` raises ``NotImplementedError``, a failing
row). Cost: PySPH compiles the equations once per set of constants (a
minute; it caches the build under ``~/.pysph``), then each call takes
milliseconds to a second.

The adapter calls PySPH's public API only; PySPH's formulas are restated in
docs/oracle.md from its installed source, not copied here.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: the regulariser that changes no pair: ``1e-30 h^2`` beside ``r^2 >= (1e-4 h)^2``
TINY_ETA = 1e-30


def _evaluate(
    equation: Any, positions: Any, velocities: Any, masses: Any, densities: Any, h: float, **extra: Any
):
    from pysph.base.kernels import Gaussian
    from pysph.base.utils import get_particle_array
    from pysph.tools.sph_evaluator import SPHEvaluator

    pos = np.asarray(positions, dtype=np.float64)
    vel = np.asarray(velocities, dtype=np.float64)
    n = pos.shape[0]
    fluid = get_particle_array(
        name="fluid",
        x=pos[:, 0].copy(),
        y=pos[:, 1].copy(),
        u=vel[:, 0].copy(),
        v=vel[:, 1].copy(),
        m=np.asarray(masses, dtype=np.float64).copy(),
        rho=np.asarray(densities, dtype=np.float64).copy(),
        h=np.full(n, float(h)),
        **extra,
    )
    evaluator = SPHEvaluator([fluid], [equation], dim=2, kernel=Gaussian(dim=2))
    fluid.au[:] = 0.0
    fluid.av[:] = 0.0
    fluid.aw[:] = 0.0
    evaluator.evaluate()
    return np.column_stack((fluid.au.copy(), fluid.av.copy()))


def _laminar(model, positions, velocities, masses, densities, mu, h, *, xi, rho_ref, eta):
    if model != "morris":
        raise NotImplementedError(f"PySPH's LaminarViscosity is Morris' term; this case is {model!r}")
    from pysph.sph.wc.viscosity import LaminarViscosity

    equation = LaminarViscosity(dest="fluid", sources=["fluid"], nu=mu / rho_ref, eta=eta)
    return _evaluate(equation, positions, velocities, masses, densities, h)


def laminar_viscosity(model, positions, velocities, masses, densities, mu, h, *, xi, rho_ref):
    """PySPH's ``LaminarViscosity`` with its default ``eta = 0.01``."""
    return _laminar(model, positions, velocities, masses, densities, mu, h, xi=xi, rho_ref=rho_ref, eta=0.01)


def laminar_viscosity_no_eta(model, positions, velocities, masses, densities, mu, h, *, xi, rho_ref):
    """PySPH's ``LaminarViscosity`` with ``eta`` = :data:`TINY_ETA`."""
    return _laminar(
        model, positions, velocities, masses, densities, mu, h, xi=xi, rho_ref=rho_ref, eta=TINY_ETA
    )


def cleary_artificial_viscosity(model, positions, velocities, masses, densities, mu, h, *, xi, rho_ref):
    """PySPH's ``ClearyArtificialViscosity`` (2D factor 16) with ``mu_a = mu``
    when ``rho_a = rho_ref`` (``c = 1``, ``alpha = 8 mu / (h rho_ref)``)."""
    if model != "cleary":
        raise NotImplementedError(
            f"PySPH's ClearyArtificialViscosity is Cleary's term; this case is {model!r}"
        )
    if not math.isclose(xi, 4.0):
        raise NotImplementedError(f"PySPH's 2D Cleary factor 16 is xi = 4; this case has xi = {xi}")
    from pysph.sph.wc.viscosity import ClearyArtificialViscosity

    alpha = 8.0 * mu / (h * rho_ref)
    equation = ClearyArtificialViscosity(dest="fluid", sources=["fluid"], dim=2, alpha=alpha)
    n = np.asarray(masses).shape[0]
    return _evaluate(
        equation, positions, velocities, masses, densities, h, additional_props=["cs"], cs=np.ones(n)
    )


def two_particle_approach(mu: float = 1.25, h: float = 1.0):
    """The input of the Cleary sign check: two particles of mass 1 and
    density ``rho_ref = 1`` at ``(0, 0)`` and ``(h, 0)`` moving towards each
    other at ``(+1, 0)`` and ``(-1, 0)``; Cleary's term with ``xi = 4`` and
    ``mu`` (``alpha = 10, h = 1, c = 1`` in PySPH's terms for ``mu = 1.25``)."""
    from sphref.oracle import cases

    return cases.Case(
        name="two-particle-approach-cleary",
        kind="viscous",
        layout="custom",
        description="two particles 1 h apart moving towards each other at unit speed",
        positions=np.array([[0.0, 0.0], [h, 0.0]]),
        velocities=np.array([[1.0, 0.0], [-1.0, 0.0]]),
        masses=np.ones(2),
        densities=np.ones(2),
        checked=np.ones(2, dtype=bool),
        h=h,
        mu=mu,
        model="cleary",
        xi=4.0,
        rho_ref=1.0,
    )


def _main() -> None:
    from sphref.oracle import check, export, tolerance

    bound = tolerance.CLASSES["float64"]
    case = two_particle_approach()
    loaded = [(case.name, export.case_arrays(case))]
    print("ClearyArtificialViscosity, two particles approaching:")
    print(check.table(check.check_viscous(cleary_artificial_viscosity, loaded, bound)))
    answer = cleary_artificial_viscosity(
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
    want = loaded[0][1]["acceleration"]
    print(f"acceleration of particle 0: PySPH {answer[0, 0]:+.6g}, sphref {want[0, 0]:+.6g}")


if __name__ == "__main__":
    _main()
