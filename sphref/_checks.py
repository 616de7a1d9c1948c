"""Input checks shared by the public API.

Every check raises ``ValueError`` whose message names the parameter, the value
it got and what is allowed, e.g. ``dx must be > 0, got -0.1``.
"""

from __future__ import annotations

import math
from typing import Any, TypeVar

import numpy as np

from ._types import FloatArray

_T = TypeVar("_T")


def positive(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    number = _finite_scalar(name, value)
    if not number > 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return number


def non_negative(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise unless it is finite and >= 0."""
    number = _finite_scalar(name, value)
    if not number >= 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return number


def finite(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise unless it is a finite number."""
    return _finite_scalar(name, value)


#: The largest whole-number parameter: 2**53, the largest integer from which
#: every smaller one is exact in a float64 (the cost estimates and the
#: layouts compute with floats; a larger count would overflow or round).
MAX_WHOLE = 2**53


def is_whole(value: Any, minimum: int, maximum: int = MAX_WHOLE) -> bool:
    """True when ``value`` is a whole number in ``[minimum, maximum]`` (a bool
    is not); never raises (``int()`` of a string, nan or inf would)."""
    try:
        return not isinstance(value, bool) and int(value) == value and minimum <= value <= maximum
    except (TypeError, ValueError, OverflowError):
        return False


def shown(value: Any) -> str:
    """``repr(value)``, an integer of more than 30 digits shortened to its
    leading digits and length (a refusal stays one readable line)."""
    text = repr(value)
    if isinstance(value, int) and len(text) > 30:
        return f"{text[:6]}...({len(text)} digits)"
    return text


def _finite_scalar(name: str, value: Any) -> float:
    # a bool, or a string float() would parse ("0.2"), is not a number
    if isinstance(value, (bool, str, bytes)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def finite_array(name: str, value: Any, shape: tuple[int | None, ...]) -> FloatArray:
    """Return ``value`` as a float64 array of the given shape (``None`` = any
    length), or raise naming the parameter."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers, got {type(value).__name__}") from None
    if array.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(array.shape, shape, strict=True)
    ):
        wanted = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name} must have shape {wanted}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = int(np.count_nonzero(~np.isfinite(array)))
        raise ValueError(f"{name} must be finite, got {bad} non-finite value(s)")
    return array


def positive_array(name: str, value: Any, shape: tuple[int | None, ...]) -> FloatArray:
    """Like :func:`finite_array`, and every entry must be > 0."""
    array = finite_array(name, value, shape)
    if array.size and not np.all(array > 0):
        smallest = float(array.min())
        raise ValueError(f"{name} must be > 0 everywhere, got minimum {smallest!r}")
    return array


def choice(name: str, value: _T, allowed: tuple[str, ...] | list[str]) -> _T:
    """Return ``value`` if it is one of ``allowed``, or raise listing them."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def options_text(params: object, names: tuple[str, ...]) -> str:
    """``--dx 0.1, --h-over-dx 1.33``: the named parameters of ``params`` (those
    it has) as CLI options with their values, for a message naming them."""
    return ", ".join(f"--{n.replace('_', '-')} {getattr(params, n)!r}" for n in names if hasattr(params, n))
