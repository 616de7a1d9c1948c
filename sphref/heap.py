"""Handing the memory a set-up freed back to the operating system.

Building a scene makes many whole-array temporaries (a lattice, masks, the
initial fields) and frees them. The C allocator keeps most of what it freed
resident, for the process to reuse: glibc's ``malloc`` serves an array of a
size it has just freed from its heap, not from a fresh mapping, and a heap
only shrinks from its top. At 251001 particles that is ~22 MiB, about as
much as the particles themselves, held for the whole run and never used by
it. :func:`release_freed_memory` asks glibc to return those pages
(``malloc_trim(0)``). It changes no value and no result; elsewhere than
glibc (macOS, musl) it does nothing.

Cost: about a millisecond per 100 MiB of heap; a simulation calls it twice
when it is made (before its arrays and after its first neighbour build).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
from typing import Callable


@functools.cache
def _malloc_trim() -> Callable[[int], int] | None:
    """glibc's ``malloc_trim``, or ``None`` where the C library has none."""
    name = ctypes.util.find_library("c")
    if name is None:
        return None
    try:
        trim: Callable[[int], int] = ctypes.CDLL(name).malloc_trim
    except (OSError, AttributeError):
        return None
    return trim


def release_freed_memory() -> bool:
    """Return the C heap's free pages to the operating system (glibc's
    ``malloc_trim(0)``). ``True`` if the C library has it (whether or not
    there was anything to return), ``False`` where it does not."""
    trim = _malloc_trim()
    if trim is None:
        return False
    trim(0)
    return True
