"""sphref: a literate pure-NumPy reference WCSPH for 2D viscous laminar flows.

Modules, one per concern: :mod:`sphref.kernel` (truncated Gaussian),
:mod:`sphref.eos` (Tait and linear), :mod:`sphref.viscosity` (the five viscous
terms and the oracle :func:`sphref.viscosity.acceleration`),
:mod:`sphref.neighbours` (pair lists).
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphref")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
