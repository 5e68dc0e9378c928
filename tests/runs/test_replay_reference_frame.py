"""replay with a map and a reference in different frames says so (the own-data journey)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io.robot_log import read_log
from smartloc.io.tum import read_tum
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.ros_map import write_ros_map
from smartloc.runs.replay import log_frames, reference_free_share, reference_map
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from tests.conftest import shared_file


def test_the_share_counts_reference_positions_in_free_cells() -> None:
    occupied = np.zeros((10, 10), dtype=bool)
    occupied[:, 5:] = True  # the right half is a wall
    grid = OccupancyGrid.from_masks(occupied, resolution=1.0)
    frames = [
        Frame(0.0, Pose2D(0, 0, 0), None, truth=Pose2D(1.5, 1.5, 0.0)),  # free
        Frame(1.0, Pose2D(0, 0, 0), None, truth=Pose2D(7.5, 1.5, 0.0)),  # in the wall
        Frame(2.0, Pose2D(0, 0, 0), None, truth=Pose2D(-3.0, 1.5, 0.0)),  # off the map
        Frame(3.0, Pose2D(0, 0, 0), None, truth=Pose2D(2.5, 8.5, 0.0)),  # free
        Frame(4.0, Pose2D(0, 0, 0), None),  # no reference: not counted
    ]
    assert reference_free_share(frames, grid) == pytest.approx(0.5)
    assert reference_free_share(frames[4:], grid) is None
    assert reference_free_share(frames, "not a grid") is None


@pytest.fixture(scope="module")
def intel_maps(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The first 40 Intel scans' map in the reference's frame, and the same map moved 3 m."""
    log_path = shared_file("laser/intel-910-raw.clf.gz")
    reference = read_tum(shared_file("laser/intel-910-gmapping.tum.gz"))
    frames = log_frames(read_log(log_path), reference)[:40]
    grid = reference_map(frames)
    folder = tmp_path_factory.mktemp("maps")
    same, _ = write_ros_map(grid, folder / "same.yaml")
    x, y, th = grid.origin
    moved = dataclasses.replace(grid, origin=Pose2D(x + 3.0, y - 2.0, th))
    other, _ = write_ros_map(moved, folder / "other.yaml")
    return same, other


def _replay(map_path: Path) -> str:
    result = CliRunner().invoke(
        main,
        [
            "replay",
            str(shared_file("laser/intel-910-raw.clf.gz")),
            "--reference",
            str(shared_file("laser/intel-910-gmapping.tum.gz")),
            "--map",
            str(map_path),
            "--max-scans",
            "20",
        ],
    )
    assert result.exit_code in (0, 1), result.output
    return result.output


def test_a_map_in_another_frame_gets_the_note(intel_maps: tuple[Path, Path]) -> None:
    output = _replay(intel_maps[1])
    assert "of the reference poses lie in the map's free space" in output
    assert "same frame?" in output


def test_a_map_in_the_references_frame_gets_none(intel_maps: tuple[Path, Path]) -> None:
    output = _replay(intel_maps[0])
    assert "free space" not in output
