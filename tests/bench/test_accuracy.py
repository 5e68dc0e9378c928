"""Tests of ``smartloc bench accuracy``: the reliability-ceiling search and the Wean figures."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from smartloc.bench.accuracy import (
    CeilingSearch,
    best_reliability_near,
    later_scan_figures,
    registered_reference,
)
from smartloc.io.records import LaserScan
from smartloc.io.tum import read_tum, write_tum
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import ExactRayCaster
from smartloc.maps.ros_map import write_ros_map
from smartloc.se2 import Pose2D, compose


def _room() -> OccupancyGrid:
    """An 8 m x 6 m room (10 cm cells) with an off-centre pillar, so no pose looks alike."""
    occ = np.zeros((60, 80), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[20:26, 50:58] = True
    return OccupancyGrid.from_masks(occ, 0.1)


def _scan_at(grid: OccupancyGrid, pose: np.ndarray, offset: Pose2D) -> LaserScan:
    """A noise-free 180-beam scan from ``pose`` (the CMU geometry: -90 deg + i deg)."""
    angles = -math.pi / 2 + np.radians(np.arange(180.0))
    laser = compose(pose, np.asarray(offset))
    z = ExactRayCaster(grid).ranges(laser[None, :], angles, 20.0)[0].astype(np.float64)
    return LaserScan(
        timestamp=0.0,
        ranges=z,
        angle_min=-math.pi / 2,
        angle_increment=math.radians(1.0),
        max_range=20.0,
        laser_offset=offset,
    )


#: A tolerance tight enough that only poses within a few centimetres agree on every beam.
_TIGHT = CeilingSearch(tolerance=0.01)


def test_the_search_finds_the_true_pose_from_an_offset_start() -> None:
    grid = _room()
    truth = np.array([3.03, 2.47, 0.4])
    scan = _scan_at(grid, truth, Pose2D(0.25, 0.0, 0.0))
    start = truth + np.array([0.3, -0.2, math.radians(3.0)])
    rel, best = best_reliability_near(ExactRayCaster(grid), scan, start, _TIGHT)
    assert rel == pytest.approx(1.0)
    assert np.hypot(*(best[:2] - truth[:2])) < 0.03
    assert abs(best[2] - truth[2]) < math.radians(0.5)


def test_the_laser_offset_is_applied() -> None:
    """A scan taken 25 cm ahead but declared at the centre is best explained 25 cm ahead."""
    grid = _room()
    truth = np.array([3.03, 2.47, 0.4])
    taken = _scan_at(grid, truth, Pose2D(0.25, 0.0, 0.0))
    declared = LaserScan(
        timestamp=0.0,
        ranges=taken.ranges,
        angle_min=taken.angle_min,
        angle_increment=taken.angle_increment,
        max_range=taken.max_range,
    )
    rc = ExactRayCaster(grid)
    rel, best = best_reliability_near(rc, declared, truth, _TIGHT)
    laser = compose(truth, np.array([0.25, 0.0, 0.0]))
    assert rel == pytest.approx(1.0)
    assert np.hypot(*(best[:2] - laser[:2])) < 0.03
    rel_at_truth, _ = best_reliability_near(
        rc, declared, truth, _TIGHT.model_copy(update={"coarse_m": 0.1, "fine_m": 0.0})
    )
    assert rel_at_truth < 1.0


def test_a_scan_from_elsewhere_stays_unreliable() -> None:
    """Ranges 40 % longer than the room allows agree nowhere within 10 %."""
    grid = _room()
    truth = np.array([3.03, 2.47, 0.4])
    scan = _scan_at(grid, truth, Pose2D(0.0, 0.0, 0.0))
    stretched = LaserScan(
        timestamp=0.0,
        ranges=scan.ranges * 1.4,
        angle_min=scan.angle_min,
        angle_increment=scan.angle_increment,
        max_range=scan.max_range,
    )
    rel, _ = best_reliability_near(ExactRayCaster(grid), stretched, truth)
    assert rel < 0.5


def test_the_search_options_refuse_unknown_fields() -> None:
    with pytest.raises(ValidationError):
        CeilingSearch(coarse=1.0)  # type: ignore[call-arg]


def _cycle(
    rel: float | None, pose: tuple[float, float] | None, source: str | None
) -> dict[str, Any]:
    figures: dict[str, float] = {} if rel is None else {"reliability": rel}
    return {
        "figures": figures,
        "pose": None if pose is None else [pose[0], pose[1], 0.0],
        "pose_source": source,
    }


def test_the_later_scans_start_at_the_converging_scan() -> None:
    grid = _room()
    cycles = [
        _cycle(0.1, None, None),  # before convergence: not counted
        _cycle(0.9, (2.0, 2.0), "localizer"),  # cycle 2 converges
        _cycle(0.8, (2.0, 2.0), "localizer"),  # exactly 80 % counts
        _cycle(0.79, (2.0, 2.0), "odometry"),
        _cycle(None, None, None),  # no reliability: counts as 0
    ]
    f = later_scan_figures(cycles, 2, grid)
    assert f["later_scans"] == 4
    assert f["reliability_at_least_80_share"] == pytest.approx(0.5)
    assert f["reliability_median"] == pytest.approx((0.79 + 0.8) / 2)
    assert f["absolute_poses_outside_free_space"] == 0
    assert f["odometry_poses_outside_free_space"] == 0


def test_poses_on_walls_unknown_cells_or_off_the_grid_leave_free_space() -> None:
    occ = np.zeros((60, 80), dtype=bool)
    occ[0, :] = True
    unknown = np.zeros_like(occ)
    unknown[30:, 60:] = True
    grid = OccupancyGrid.from_masks(occ, 0.1, unknown=unknown)
    cycles = [
        _cycle(0.9, (2.0, 0.05), "localizer"),  # on the wall row
        _cycle(0.9, (7.0, 4.0), "localizer"),  # unknown corner
        _cycle(0.9, (-1.0, 2.0), "odometry"),  # off the grid
        _cycle(0.9, (2.0, 2.0), "odometry"),  # free
        _cycle(0.9, (2.0, 2.0), None),  # nothing published: ignored
    ]
    f = later_scan_figures(cycles, 1, grid)
    assert f["absolute_poses_outside_free_space"] == 2
    assert f["odometry_poses_outside_free_space"] == 1
    assert f["reliability_at_least_80_share"] == pytest.approx(1.0)


def test_no_convergence_gives_no_later_scans() -> None:
    f = later_scan_figures([_cycle(0.9, (2.0, 2.0), "odometry")], None, _room())
    assert f["later_scans"] == 0
    assert f["reliability_at_least_80_share"] is None
    assert f["reliability_median"] is None


def test_the_registered_trajectory_is_carried_by_the_maps_transform(tmp_path: Path) -> None:
    """The same room written in two frames: the poses move by the known transform."""
    occ = np.asarray(_room().occupied)
    shift = Pose2D(12.3, -4.1, math.radians(35.0))
    write_ros_map(OccupancyGrid.from_masks(occ, 0.1), tmp_path / "built.yaml")
    write_ros_map(OccupancyGrid.from_masks(occ, 0.1, shift), tmp_path / "target.yaml")
    poses = np.array([[1.0, 1.0, 0.0], [3.0, 2.5, 1.0], [6.5, 4.0, -2.0]])
    write_tum(tmp_path / "registered.tum", [0.0, 0.5, 1.0], poses)
    fit = registered_reference(
        tmp_path / "registered.tum",
        tmp_path / "built.yaml",
        tmp_path / "target.yaml",
        tmp_path / "ref.tum",
    )
    assert fit["fraction_within"] > 0.95
    carried = read_tum(tmp_path / "ref.tum")
    expected = compose(np.asarray(shift), poses)
    assert np.allclose(carried.timestamps, [0.0, 0.5, 1.0])
    assert np.abs(carried.poses[:, :2] - expected[:, :2]).max() < 0.05
    turn = np.angle(np.exp(1j * (carried.poses[:, 2] - expected[:, 2])))
    assert np.abs(turn).max() < math.radians(0.5)
