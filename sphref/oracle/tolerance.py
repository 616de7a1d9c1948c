"""The tolerance model of the oracle check (docs/oracle.md#tolerance-model).

For each case, quantity and checked particle ``a`` the error is measured
against the particle's scale ``S_a = sum_b m_b |g_ab|``, the sum of the sizes
of the terms added up for it (:mod:`sphref.oracle.reference`)::

    e_a = max_component |got_a - reference_a| / S_a

and the case passes when ``max_a e_a <= bound`` of the chosen class. A
particle with ``S_a = 0`` (no neighbour) must get exactly the reference's
value (0); a non-finite answer fails.

Why relative to ``S_a``: two honest implementations differ by the order of
the sums and by a few roundings per term. A sum of ``n_a`` terms in two
orders differs by at most about ``2 n_a eps S_a`` (the bound
tests/test_backends.py holds the project's own backends to: ``(2 n_a + 4)
eps S_a``), however small the sum is after cancellation, whereas an error
relative to ``|reference_a|`` would be unbounded where the sum nearly
cancels (a lattice at rest, a uniform pressure).

Classes:

- ``float64``: bound ``1e-12`` (about 4500 ``eps``). With at most 72 pairs
  per particle the reordering costs at most ``~150 eps``; a different
  ``exp`` or another association of a term's products stays below
  ``1e-12``. Measured (tests/test_oracle_peer.py): an independent
  implementation reaches ``3.6e-15``. A wrong term is far above it: a 1 %
  coefficient gives ``1e-2 |Pi_a| / S_a``, which on the cases' random
  velocities is ``4.7e-3`` or more.
- ``float32``: bound :data:`FLOAT32_BOUND`, for codes that compute in single
  precision (``eps = 1.2e-7``). Every per-particle input is a float32
  number (:func:`sphref.oracle.cases.single`), so such a code's error is
  its own arithmetic: ``r`` and ``exp(-r^2/h^2)`` to a few ``eps`` (times
  ``2 (r/h)^2 <= 18`` for the exponent), the sums by up to ``2 n_a eps``
  (``1.7e-5`` with 72 pairs, rarely approached) and the Tait EOS's
  ``(rho/rho_ref)^gamma - 1`` by ``eps / 0.02`` (cancellation, densities
  within a few per cent of ``rho_ref``). Measured: the independent
  implementation in float32 reaches ``2.6e-6`` (an EOS cancellation on
  ``rhs-cloud-tait-gamma1-inviscid``), 19 times below the bound; every
  deliberate error of the tests stays above it (the smallest, a 1 %
  coefficient: ``4.7e-3``).
"""

from __future__ import annotations

import numpy as np

from .._types import ArrayLike, FloatArray

#: Bound of the float32 class (see the module docstring).
FLOAT32_BOUND = 5e-5

#: class name -> bound on ``max_a |got_a - reference_a| / S_a``
CLASSES = {"float64": 1e-12, "float32": FLOAT32_BOUND}


def scaled_errors(got: ArrayLike, reference: FloatArray, scale: FloatArray) -> FloatArray:
    """``e_a`` of every particle (``inf`` where ``got`` is not finite, or
    differs where ``S_a = 0``)."""
    got_array = np.asarray(got, dtype=np.float64)
    if got_array.shape != reference.shape:
        raise ValueError(f"answer has shape {got_array.shape}, the case needs {reference.shape}")
    with np.errstate(invalid="ignore"):
        difference = np.abs(got_array - reference)
    if difference.ndim == 2:
        difference = difference.max(axis=1)
    finite = np.isfinite(difference)
    difference = np.where(finite, difference, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        errors = np.where(scale > 0.0, difference / np.where(scale > 0.0, scale, 1.0), difference * np.inf)
    errors = np.where(difference == 0.0, 0.0, errors)
    result: FloatArray = errors
    return result


def max_error(got: ArrayLike, reference: FloatArray, scale: FloatArray, checked: FloatArray) -> float:
    """``max_a e_a`` over the checked particles."""
    errors = scaled_errors(got, reference, scale)[np.asarray(checked, dtype=bool)]
    return float(errors.max()) if errors.size else 0.0
