"""sphref: a literate pure-NumPy reference WCSPH for 2D viscous laminar flows.

One module per concern:

- :mod:`sphref.kernel` — truncated, renormalised Gaussian (SPEC §2);
- :mod:`sphref.eos` — Tait (eq. 8) and linear (eq. 22) equations of state;
- :mod:`sphref.viscosity` — the five viscous terms and the oracle
  :func:`sphref.viscosity.acceleration`;
- :mod:`sphref.neighbours` — sorted pair lists and the skinned neighbour list;
- :mod:`sphref.equations` — continuity (eq. 5) and pressure gradient (eq. 6);
- :mod:`sphref.integrator`, :mod:`sphref.solver` — leap-frog, time step, run loop;
- :mod:`sphref.layouts`, :mod:`sphref.boundaries`, :mod:`sphref.particles`;
- :mod:`sphref.diagnostics`, :mod:`sphref.output` — what a run measures and writes;
- :mod:`sphref.density_reinit`, :mod:`sphref.techniques` — MLS re-initialisation, relaxation;
- :mod:`sphref.scenes` — the scenes of SPEC §8 (``sphref run SCENE``);
- :mod:`sphref.study`, :mod:`sphref.reproduce` — the paper's tables (``sphref reproduce``);
- :mod:`sphref.paper`, :mod:`sphref.report` — the paper's numbers and report formatting.
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphref")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
