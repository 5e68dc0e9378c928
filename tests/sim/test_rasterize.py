from __future__ import annotations

import math

import numpy as np
import pytest

from smartloc.maps.raycast import make_raycaster
from smartloc.sim.geometry import cast_rays
from smartloc.sim.rasterize import rasterize_world
from smartloc.sim.world import load_world


@pytest.mark.parametrize("name", ["exhibition_hall", "office_floor", "corridor"])
def test_grid_ray_casting_agrees_with_the_geometric_world(name: str) -> None:
    """The maps package's exact grid caster on the raster matches the sensors' truth."""
    world = load_world(name)
    grid = rasterize_world(world)
    caster = make_raycaster(grid, "exact")
    rng = np.random.default_rng(0)
    xmin, ymin, xmax, ymax = world.bounds
    poses = []
    while len(poses) < 40:
        x, y = rng.uniform((xmin, ymin), (xmax, ymax))
        if world.clearance_at(x, y) > 0.4 and grid.free[tuple(grid.world_to_cell([x, y]))]:
            poses.append((x, y, rng.uniform(-math.pi, math.pi)))
    angles = np.linspace(-math.pi / 2, math.pi / 2, 61)
    grid_ranges = caster.ranges(np.array(poses), angles, 30.0)
    truth = np.array([cast_rays((x, y), angles + th, world.shapes, 30.0)[0] for x, y, th in poses])
    err = np.abs(grid_ranges - truth)
    # walls are drawn into every cell they cross, so the map reads about one cell short;
    # grazing rays meet the thickened walls earlier (a few per cent of beams)
    assert np.median(err) <= 1.5 * grid.resolution
    assert np.percentile(err, 95) <= 0.4
    assert np.mean(err > 0.5) < 0.05


def test_outside_is_unknown_and_walls_are_occupied() -> None:
    world = load_world("office_floor")
    grid = rasterize_world(world)
    assert grid.origin.x == pytest.approx(-0.5) and grid.origin.y == pytest.approx(-0.5)
    cell = tuple(grid.world_to_cell([-0.3, 7.0]))  # outside the building
    assert grid.unknown[cell]
    assert grid.occupied[tuple(grid.world_to_cell([0.0, 7.0]))]  # the corridor's end wall
    assert grid.free[tuple(grid.world_to_cell([4.0, 7.0]))]
    assert grid.occupied[tuple(grid.world_to_cell([2.0, 1.4]))]  # inside a desk


def test_resolution_override() -> None:
    world = load_world("corridor")
    fine, coarse = rasterize_world(world), rasterize_world(world, 0.1)
    assert coarse.resolution == 0.1
    assert fine.shape[1] == pytest.approx(2 * coarse.shape[1], abs=1)
