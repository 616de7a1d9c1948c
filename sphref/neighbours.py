"""Neighbour pairs: every pair of particles closer than a radius.

Built with ``scipy.spatial.cKDTree.query_pairs``; the tree's own distance test
is only used to find candidates, and the final cut ``r^2 <= radius^2`` is made
here with the same arithmetic the kernel uses, so that a pair on the edge of
the support is in or out consistently. Pairs are returned sorted (by ``i``,
then ``j``) so that every sum over them has a fixed, reproducible order.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from . import _checks

# the tree is asked for a slightly larger radius so that no pair the exact
# test would keep is lost to the tree's different rounding
_CANDIDATE_SLACK = 1.0 + 1e-9


def pairs_within(
    x: np.ndarray, y: np.ndarray, radius: float, *, half: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Index arrays ``(i, j)`` of all pairs with ``|r_i - r_j| <= radius``.

    ``half=True`` gives each unordered pair once, with ``i < j``; ``half=False``
    gives both orders. Either way the list is sorted by ``i`` then ``j``.
    Coincident points are included (distance 0); callers that divide by ``r^2``
    drop them. ``x`` and ``y`` are 1-D coordinate arrays of equal length.
    """
    radius = _checks.positive("radius", radius)
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValueError(f"x and y must be 1-D arrays of equal length, got {x.shape} and {y.shape}")
    empty = np.empty(0, dtype=np.intp)
    if x.size < 2:
        return empty, empty
    tree = cKDTree(np.column_stack((x, y)))
    candidates = tree.query_pairs(radius * _CANDIDATE_SLACK, output_type="ndarray")
    if candidates.size == 0:
        return empty, empty
    i = candidates[:, 0].astype(np.intp)
    j = candidates[:, 1].astype(np.intp)
    dx = x[i] - x[j]
    dy = y[i] - y[j]
    keep = dx * dx + dy * dy <= radius * radius
    i, j = i[keep], j[keep]
    if not half:
        i, j = np.concatenate((i, j)), np.concatenate((j, i))
    return sort_pairs(i, j, x.size)


def sort_pairs(i: np.ndarray, j: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Sort a pair list by ``i`` then ``j`` (one stable argsort of ``i*n + j``)."""
    order = np.argsort(i.astype(np.int64) * n + j, kind="stable")
    return i[order], j[order]
