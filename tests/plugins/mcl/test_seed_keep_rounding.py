"""A region seeding with ``seed_keep`` close to 1 still seeds (it rounded to no sample at all).

``seed_keep`` is below 1 by its bounds, but ``round(seed_keep * n)`` reached ``n`` (0.999 of
300 samples, or 0.96 of 10), so no sample was left for the region and the seeding raised
"region seeding needs at least one sample, got 0": the seed behaviour's fault, every time.
"""

from __future__ import annotations

import numpy as np
import pytest

from smartloc.hookspecs import Region, SetupContext
from smartloc.maps.grid import OccupancyGrid
from smartloc.sim.geometry import point_in_polygon
from smartloc_mcl import MclOptions, MonteCarloLocalizer

ROOM = np.array([[6.5, 0.5], [9.5, 0.5], [9.5, 5.5], [6.5, 5.5]])


def _floor() -> OccupancyGrid:
    occ = np.zeros((120, 200), dtype=bool)  # 10 m x 6 m at 5 cm
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    return OccupancyGrid.from_masks(occ, 0.05)


@pytest.mark.parametrize(("seed_keep", "samples"), [(0.999, 300), (0.96, 10), (0.5, 10)])
def test_at_least_one_sample_is_seeded_in_the_region(seed_keep: float, samples: int) -> None:
    options = MclOptions(
        global_samples=samples,
        tracking_samples=samples,
        seed_keep=seed_keep,
        initial_pose=(1.0, 3.0, 0.0),
        initial_std=(0.05, 0.05, 0.01),
    )
    grid = _floor()
    mcl = MonteCarloLocalizer(options, SetupContext(rng=np.random.default_rng(0), world_map=grid))
    assert mcl.seed_in_region(Region("east", ROOM)) == samples
    inside = point_in_polygon(mcl.particles[:, :2], ROOM)
    assert int(inside.sum()) >= 1
    assert len(mcl.particles) == samples
    assert np.isclose(mcl.weights.sum(), 1.0)
