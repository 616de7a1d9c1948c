"""Neighbour pairs (``sphref.neighbours.pairs_within``) against brute force.

The brute force uses the same arithmetic as the documented cut
(``(x_i - x_j)^2 + (y_i - y_j)^2 <= radius^2``), so the two must agree
exactly, including pairs at distance exactly ``radius`` and coincident points.
Coordinates are drawn from a coarse grid (multiples of 1/4) part of the time
so that exact ties at the radius and coincident points actually occur.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphref import neighbours


def brute_force(x: np.ndarray, y: np.ndarray, radius: float, half: bool) -> set[tuple[int, int]]:
    found = set()
    for i in range(x.size):
        for j in range(x.size):
            if i == j or (half and j < i):
                continue
            dx = x[i] - x[j]
            dy = y[i] - y[j]
            if dx * dx + dy * dy <= radius * radius:
                found.add((i, j))
    return found


def is_sorted(i: np.ndarray, j: np.ndarray) -> bool:
    key = list(zip(i.tolist(), j.tolist(), strict=True))
    return key == sorted(key)


grid_coordinate = st.integers(-8, 8).map(lambda k: k / 4.0)
real_coordinate = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
clouds = st.integers(0, 40).flatmap(
    lambda n: st.tuples(
        st.lists(st.one_of(grid_coordinate, real_coordinate), min_size=n, max_size=n),
        st.lists(st.one_of(grid_coordinate, real_coordinate), min_size=n, max_size=n),
    )
)
radii = st.sampled_from([0.25, 0.5, 0.75, 1.0]) | st.floats(0.01, 5.0)


@settings(max_examples=150, deadline=None)
@given(cloud=clouds, radius=radii, half=st.booleans())
def test_pairs_match_brute_force_and_are_sorted(cloud, radius, half):
    x = np.array(cloud[0], dtype=np.float64)
    y = np.array(cloud[1], dtype=np.float64)
    i, j = neighbours.pairs_within(x, y, radius, half=half)
    assert i.dtype.kind == "i" and j.dtype.kind == "i" and i.shape == j.shape
    got = list(zip(i.tolist(), j.tolist(), strict=True))
    assert len(got) == len(set(got)), "no duplicate pairs"
    assert set(got) == brute_force(x, y, radius, half)
    assert is_sorted(i, j)
    if half:
        assert np.all(i < j)


@settings(max_examples=50, deadline=None)
@given(cloud=clouds, radius=radii)
def test_full_list_is_half_list_with_both_orders(cloud, radius):
    x = np.array(cloud[0], dtype=np.float64)
    y = np.array(cloud[1], dtype=np.float64)
    hi, hj = neighbours.pairs_within(x, y, radius, half=True)
    fi, fj = neighbours.pairs_within(x, y, radius, half=False)
    half_set = set(zip(hi.tolist(), hj.tolist(), strict=True))
    assert set(zip(fi.tolist(), fj.tolist(), strict=True)) == half_set | {(b, a) for a, b in half_set}
    assert fi.size == 2 * hi.size


def test_coincident_points_are_pairs():
    x = np.array([0.0, 0.0, 0.0, 5.0])
    y = np.array([1.0, 1.0, 1.0, 1.0])
    i, j = neighbours.pairs_within(x, y, 0.1)
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == [(0, 1), (0, 2), (1, 2)]


def test_pair_exactly_at_radius_is_included():
    i, j = neighbours.pairs_within(np.array([0.0, 3.0]), np.array([0.0, 4.0]), 5.0)
    assert (i.tolist(), j.tolist()) == ([0], [1])
    i, j = neighbours.pairs_within(np.array([0.0, 3.0]), np.array([0.0, 4.0]), np.nextafter(5.0, 0))
    assert i.size == 0


@pytest.mark.parametrize("n", [0, 1])
@pytest.mark.parametrize("half", [True, False])
def test_none_or_one_particle_gives_no_pairs(n, half):
    i, j = neighbours.pairs_within(np.zeros(n), np.zeros(n), 1.0, half=half)
    assert i.size == 0 and j.size == 0
    assert i.dtype.kind == "i" and j.dtype.kind == "i"


def test_sort_pairs_orders_by_i_then_j():
    i = np.array([2, 0, 1, 0, 2])
    j = np.array([0, 2, 0, 1, 1])
    si, sj = neighbours.sort_pairs(i, j, 3)
    assert si.tolist() == [0, 0, 1, 2, 2] and sj.tolist() == [1, 2, 0, 0, 1]


@pytest.mark.parametrize("radius", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_radius(radius):
    with pytest.raises(ValueError, match="radius"):
        neighbours.pairs_within(np.zeros(3), np.zeros(3), radius)


def test_mismatched_coordinates():
    with pytest.raises(ValueError, match="x and y"):
        neighbours.pairs_within(np.zeros(3), np.zeros(4), 1.0)


def test_set_pairs_refuses_halves_of_different_shapes():
    lists = [neighbours.NeighbourList(1.0, 0.1)]
    try:
        from sphref.backends import numba_backend
    except ImportError:
        pass
    else:
        lists.append(numba_backend.CellListNeighbours(1.0, 0.1))
    for nl in lists:
        for i, j in ((np.arange(3), np.arange(4)), (np.zeros((2, 2), int), np.zeros((2, 2), int))):
            with pytest.raises(ValueError, match="i and j must be 1-D arrays of equal length"):
                nl.set_pairs(i, j, 5)
