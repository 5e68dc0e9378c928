"""Seed 001's claim for the modified HIMM, on the simulated exhibition hall with visitors."""

import numpy as np
from scipy import ndimage

from smartloc.maps.himm import HimmGrid, HimmOptions
from smartloc.se2 import compose
from smartloc.sim.simulator import Simulator
from smartloc.sim.world import load_world


def _ghost_cells(grid: HimmGrid, truth) -> tuple[int, int]:
    """(occupied cells of the map, those lying in free space of the world, 2 cells apart)."""
    occ = grid.to_occupancy_grid()
    centres = occ.cell_to_world(np.argwhere(occ.occupied))
    rc = truth.world_to_cell(centres)
    inside = truth.contains_cell(rc)
    walls = ndimage.binary_dilation(truth.occupied, iterations=2)
    r = rc[:, 0].clip(0, truth.height - 1)
    c = rc[:, 1].clip(0, truth.width - 1)
    return len(centres), int((inside & ~walls[r, c]).sum())


def test_modified_himm_leaves_fewer_ghost_cells_of_walking_visitors():
    world = load_world("exhibition_hall")
    sim = Simulator(world, seed=3, people=25, max_frames=1500)
    x0, y0, x1, y1 = world.bounds
    grids = {
        m: HimmGrid(
            HimmOptions(method=m, resolution=0.1),
            origin=(x0 - 1, y0 - 1),
            size=(x1 - x0 + 2, y1 - y0 + 2),
        )
        for m in ("original", "modified")
    }
    scans = 0
    for frame in sim.frames():
        if frame.scan is None:
            continue
        laser = compose(np.asarray(frame.truth), np.asarray(frame.scan.laser_offset))
        for g in grids.values():
            g.integrate(laser, frame.scan.ranges, frame.scan.angles, frame.scan.max_range)
        scans += 1
    assert scans > 300
    occ_orig, ghosts_orig = _ghost_cells(grids["original"], sim.grid)
    occ_mod, ghosts_mod = _ghost_cells(grids["modified"], sim.grid)
    assert occ_orig > 0 and occ_mod > 0
    # measured: original 228 ghost cells, modified 15 (seed 3, 25 visitors, 469 scans)
    assert ghosts_mod < ghosts_orig / 3
