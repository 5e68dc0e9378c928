from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import ndimage

from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.likelihood import (
    LikelihoodFieldOptions,
    distance_transform_cells,
    likelihood_field,
)
from smartloc.maps.wean import read_wean_map
from tests.conftest import shared_file


def test_distance_transform_against_brute_force() -> None:
    rng = np.random.default_rng(0)
    blocked = rng.random((17, 23)) < 0.05
    d = distance_transform_cells(blocked)
    occ = np.argwhere(blocked)
    for r, c in [(0, 0), (5, 7), (16, 22), (8, 11)]:
        expect = np.min(np.hypot(occ[:, 0] - r, occ[:, 1] - c))
        assert d[r, c] == pytest.approx(expect, rel=1e-6)
    assert np.isinf(distance_transform_cells(np.zeros((3, 3), dtype=bool))).all()


def test_field_values_and_likelihood() -> None:
    occ = np.zeros((20, 20), dtype=bool)
    occ[:, 10] = True
    grid = OccupancyGrid.from_masks(occ, 0.1, origin=(-1.0, -1.0, 0.0))
    opts = LikelihoodFieldOptions(
        sigma_hit=0.2, z_hit=0.8, z_rand=0.2, max_range=10.0, max_distance=0.5
    )
    field = likelihood_field(grid, opts)
    # Cell centres 0.05 m left of the wall column are 0.1 m (one cell) from its centre.
    assert field.distance_at([-0.05 - 0.0, 0.0]) == pytest.approx(0.1, abs=1e-6)
    assert field.distance_at([0.05, 0.0]) == pytest.approx(0.0)
    assert field.distance_at([-0.95, 0.0]) == pytest.approx(0.5)  # clipped
    assert field.distance_at([50.0, 0.0]) == pytest.approx(0.5)  # outside
    on_wall = field.likelihood_at([0.05, 0.0])
    gauss0 = 1.0 / (0.2 * math.sqrt(2 * math.pi))
    assert on_wall == pytest.approx(0.8 * gauss0 + 0.2 / 10.0)
    assert field.likelihood_at([50.0, 0.0]) == pytest.approx(0.02)
    # A scan that ends on the wall scores higher at the right pose than shifted.
    angles = np.array([0.0])
    ll = field.log_likelihood([[-0.55, 0.0, 0.0], [-0.25, 0.0, 0.0]], [0.6], angles)
    assert ll[0] > ll[1]
    with pytest.raises(ValueError):
        LikelihoodFieldOptions(sigma=1.0)  # type: ignore[call-arg]


def test_wean_field_matches_scipy_on_occupied_cells() -> None:
    grid = read_wean_map(shared_file("laser/cmu-wean/wean.dat.gz"))
    field = likelihood_field(grid, LikelihoodFieldOptions(max_distance=100.0))
    ref = ndimage.distance_transform_edt(~grid.occupied) * grid.resolution
    np.testing.assert_allclose(field.distance_m, ref, atol=1e-4)
    # Wean Hall's free corridors are narrow: most free cells are within 1.5 m of a wall.
    assert np.median(field.distance_m[grid.free]) < 1.5
