"""sphref.heap: returning the C heap's free pages to the system.

On glibc (the Linux CI) the call is there and gives back what a freed
set-up left resident: a burst of mid-sized arrays, freed under one that
stays, is still counted in the resident set until the call (glibc serves
arrays of a size it has just freed from its heap, which only shrinks from
the top). Elsewhere the call reports that it did nothing.
"""

from __future__ import annotations

import platform

import numpy as np
import pytest

from sphref import heap

GLIBC = platform.libc_ver()[0] == "glibc"


def _resident_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS in /proc/self/status")


@pytest.mark.skipif(not GLIBC, reason="malloc_trim is glibc's")
def test_freed_set_up_memory_goes_back_to_the_system():
    # a freed mapped array raises glibc's mapping threshold: the burst below then
    # comes from the heap, and the array kept last pins the heap's top
    np.ones(2**18).sum()
    burst = [np.ones(2**18) for _ in range(64)]  # 64 x 2 MiB
    kept = np.ones(2**18)
    del burst
    before = _resident_mib()
    assert heap.release_freed_memory() is True
    after = _resident_mib()
    assert kept.sum() == 2**18
    # the burst was 128 MiB; at least half of it must come back
    assert before - after >= 64, (before, after)


def _clear_caches() -> None:
    for cached in (heap._libc, heap._malloc_trim, heap.keep_freed_memory):
        cached.cache_clear()


def test_without_malloc_trim_it_reports_that_it_did_nothing(monkeypatch):
    _clear_caches()
    monkeypatch.setattr(heap.ctypes.util, "find_library", lambda name: None)
    try:
        assert heap.release_freed_memory() is False
        assert heap.keep_freed_memory() is False
    finally:
        _clear_caches()


@pytest.mark.skipif(not GLIBC, reason="mallopt is glibc's")
def test_keeping_freed_memory_is_glibcs_mallopt_and_changes_no_value():
    """The NumPy backend asks for it; it is there on glibc, and a whole-array
    computation gives the same bits after it."""
    rng = np.random.default_rng(3)
    dx, dy = rng.normal(size=(2, 50_000))
    before = dx * dx + dy * dy
    assert heap.keep_freed_memory() is True
    assert np.array_equal(dx * dx + dy * dy, before)
