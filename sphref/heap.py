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

The other way round, :func:`keep_freed_memory` stops glibc from returning the
top of its heap as soon as a few hundred kilobytes are free: a loop that
makes and frees chunk-sized temporaries (the NumPy backend's, each of its
formulas on a chunk of pairs) otherwise maps those pages again for every
chunk, and the page faults cost more than the arithmetic (``dx * dx + dy *
dy`` on 50000 pairs: about 12 times the time of the same with the pages
kept).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
from typing import Callable

#: glibc's ``mallopt`` parameters (malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3

#: what :func:`keep_freed_memory` lets the heap keep free before it returns
#: its top to the system, and the size from which an array gets a mapping
#: of its own (returned when freed) instead of heap space
KEPT_BYTES = 64 << 20


@functools.cache
def _libc() -> ctypes.CDLL | None:
    name = ctypes.util.find_library("c")
    return None if name is None else ctypes.CDLL(name)


@functools.cache
def keep_freed_memory() -> bool:
    """Let glibc keep up to :data:`KEPT_BYTES` of freed heap for reuse, and
    serve arrays below that size from the heap (``mallopt``; once per
    process). ``True`` where the C library has it. It changes no value and no
    result, only how often freed pages are handed back and mapped again;
    :func:`release_freed_memory` still returns them when asked."""
    libc = _libc()
    mallopt = None if libc is None else getattr(libc, "mallopt", None)
    if mallopt is None:
        return False
    return bool(mallopt(_M_MMAP_THRESHOLD, KEPT_BYTES)) and bool(mallopt(_M_TRIM_THRESHOLD, KEPT_BYTES))


@functools.cache
def _malloc_trim() -> Callable[[int], int] | None:
    """glibc's ``malloc_trim``, or ``None`` where the C library has none."""
    libc = _libc()
    trim: Callable[[int], int] | None = None if libc is None else getattr(libc, "malloc_trim", None)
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
