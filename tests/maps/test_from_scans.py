from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

from smartloc.io.records import LaserScan
from smartloc.maps.from_scans import (
    ScanMapOptions,
    align_to_first,
    endpoint_agreement,
    grid_from_scans,
    scan_counts,
)
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import ExactRayCaster
from tests.conftest import shared_file


def _scan(ranges: np.ndarray, angles: np.ndarray, max_range: float = 10.0) -> LaserScan:
    return LaserScan(
        timestamp=0.0,
        ranges=np.asarray(ranges, dtype=np.float64),
        angle_min=float(angles[0]),
        angle_increment=float(angles[1] - angles[0]) if len(angles) > 1 else 0.0,
        max_range=max_range,
    )


def test_one_beam_counts_misses_then_a_hit() -> None:
    opts = ScanMapOptions(resolution=0.5, margin=1.0)
    counts = scan_counts([_scan(np.array([2.0]), np.array([0.0]))], [[0.0, 0.0, 0.0]], opts)
    assert counts.beams_used == 1 and counts.beams_skipped == 0
    assert counts.hits.sum() == 1 and counts.misses.sum() == 4
    grid = counts.to_grid(opts)
    # The hit cell is the one holding the endpoint (2, 0).
    r, c = np.argwhere(grid.occupied)[0]
    assert grid.world_to_cell([2.0, 0.01]).tolist() == [r, c]
    assert grid.free.sum() == 4 and grid.unknown.sum() == grid.values.size - 5


def test_no_return_beams_are_skipped_or_clear_space() -> None:
    scan = _scan(np.array([10.0, 3.0]), np.array([0.0, math.pi / 2]))
    skip = scan_counts([scan], [[0, 0, 0]], ScanMapOptions(resolution=0.5))
    assert skip.beams_used == 1 and skip.beams_skipped == 1
    clear = scan_counts(
        [scan],
        [[0, 0, 0]],
        ScanMapOptions(resolution=0.5, free_on_no_return=True, max_usable_range=4.0),
    )
    # The grid covers the poses and the returns (plus the margin): the no-return beam clears
    # the two cells it crosses inside it (the sensor's cell twice), the return six cells.
    assert clear.beams_used == 2 and clear.hits.sum() == 1 and clear.misses.sum() == 2 + 6


def test_bad_inputs() -> None:
    scan = _scan(np.array([1.0]), np.array([0.0]))
    with pytest.raises(ValueError, match="1 scans but 2 poses"):
        scan_counts([scan], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="no usable beam"):
        scan_counts([_scan(np.array([10.0]), np.array([0.0]))], np.zeros((1, 3)))
    with pytest.raises(ValueError, match="free_thresh"):
        ScanMapOptions(free_thresh=0.5, occupied_thresh=0.4)


def test_scans_simulated_in_a_known_room_rebuild_its_walls() -> None:
    # A 6 m x 4 m room: ray-cast scans from a few poses, rebuild, compare wall cells.
    occ = np.zeros((80, 120), dtype=bool)
    occ[10, 10:110] = occ[69, 10:110] = True
    occ[10:70, 10] = occ[10:70, 109] = True
    truth = OccupancyGrid.from_masks(occ, 0.05)
    caster = ExactRayCaster(truth)
    rng = np.random.default_rng(7)
    poses = np.column_stack(
        [rng.uniform(1.5, 4.5, 12), rng.uniform(1.2, 2.8, 12), rng.uniform(-3, 3, 12)]
    )
    angles = np.linspace(-math.pi, math.pi, 361)[:-1]
    ranges = caster.ranges(poses, angles, 20.0).astype(np.float64) + 1e-3
    scans = [_scan(r, angles, max_range=20.0) for r in ranges]
    built = grid_from_scans(scans, poses, ScanMapOptions(resolution=0.05, margin=0.2))
    occupied_xy = built.cell_to_world(np.argwhere(built.occupied))
    # Every occupied cell of the rebuilt map lies on a true wall (within one cell).
    rc = truth.world_to_cell(occupied_xy)
    near = np.zeros(len(rc), dtype=bool)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            q = rc + np.array([dr, dc])
            inside = truth.contains_cell(q)
            near[inside] |= truth.occupied[q[inside, 0], q[inside, 1]]
    assert near.all() and len(rc) > 300
    # The room's inside is free.
    assert built.free[built.world_to_cell([3.0, 2.0])[0], built.world_to_cell([3.0, 2.0])[1]]
    # Replayed at the true poses the scans agree with the map; shifted by 30 cm they do not.
    assert np.nanmean(endpoint_agreement(built, scans, poses)) > 0.95
    shifted = poses + np.array([0.3, 0.0, 0.0])
    assert np.nanmean(endpoint_agreement(built, scans, shifted)) < 0.7


def test_align_to_first() -> None:
    p = np.array([[1.0, 2.0, 0.5], [2.0, 2.0, 0.7]])
    ref = np.array([[0.0, 0.0, 0.0]])
    a = align_to_first(p, ref)
    np.testing.assert_allclose(a[0], [0.0, 0.0, 0.0], atol=1e-12)
    # Relative motion is kept.
    step = np.hypot(*(a[1, :2] - a[0, :2]))
    assert step == pytest.approx(1.0) and a[1, 2] == pytest.approx(0.2)


@cache
def _intel() -> tuple[list[LaserScan], np.ndarray, np.ndarray]:
    from smartloc.io.carmen import read_carmen
    from smartloc.io.tum import read_tum

    log = read_carmen(shared_file("laser/intel-910-raw.clf.gz"))
    traj = read_tum(shared_file("laser/intel-910-gmapping.tum.gz"))
    idx = traj.index_of([s.timestamp for s in log.scans])
    assert (idx >= 0).all()
    odo = np.array([s.odometry for s in log.scans], dtype=np.float64)
    return log.scans, traj.poses[idx], odo


def test_intel_reference_map_and_odometry_drift() -> None:
    scans, poses, odo = _intel()
    grid = grid_from_scans(scans, poses)
    # The Intel lab is about 30 m x 30 m; the map covers it at 5 cm.
    w_m, h_m = grid.size_m
    assert 30 < w_m < 50 and 30 < h_m < 50
    # Independent truth: at GMapping's poses almost all endpoints lie on the map's walls.
    agree = endpoint_agreement(grid, scans, poses)
    assert np.nanmean(agree) > 0.9
    # The raw odometry (aligned at the first scan) drifts: it agrees at the start, then its
    # heading bias (about -2 degrees per scan against GMapping) leaves it far off the map.
    raw = align_to_first(odo, poses)
    agree_raw = endpoint_agreement(grid, scans, raw)
    assert np.nanmean(agree_raw[:5]) > 0.4
    assert np.nanmean(agree_raw[-100:]) < 0.1
    err = np.hypot(*(raw[:, :2] - poses[:, :2]).T)
    assert err[0] < 1e-9 and err.max() > 20.0


def test_ray_casting_into_the_intel_map_reproduces_the_measured_ranges() -> None:
    scans, poses, _ = _intel()
    grid = grid_from_scans(scans, poses)
    cast = ExactRayCaster(grid).ranges(poses, scans[0].angles, 81.0)
    measured = np.array([s.ranges for s in scans])
    use = (measured > 0) & (measured < 30.0)
    diff = (cast - measured)[use]
    # Small bias (GMapping's pose error thickens walls a little) and most beams within 10 cm.
    assert abs(np.median(diff)) < 0.05
    assert np.mean(np.abs(diff) < 0.10) > 0.75
