"""A laser facing backwards keeps its mounting through write_carmen and read_carmen.

The ROBOTLASER mounting check compared headings without wrapping them: a laser turned by pi
has laser-minus-robot headings of +pi and -pi (rounding in the written log), a spread of
2 pi, so the mounting was dropped and the scans read back at the robot centre facing ahead.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.io.carmen import read_carmen, write_carmen
from smartloc.io.records import LaserScan
from smartloc.io.robot_log import summarize_log
from smartloc.se2 import Pose2D, compose, wrap_angle


def _scans(offset: Pose2D, headings: np.ndarray) -> list[LaserScan]:
    out = []
    for i, heading in enumerate(headings):
        odometry = Pose2D(0.1 * i, 0.5, float(heading))
        laser = Pose2D(*(float(v) for v in compose(np.array(odometry), np.array(offset))))
        out.append(
            LaserScan(
                float(i),
                np.full(120, 2.0),
                -math.pi / 3,
                math.radians(1.0),
                30.0,
                odometry=odometry,
                laser_pose=laser,
                laser_offset=offset,
            )
        )
    return out


def _round_trip(scans: list[LaserScan], path: Path) -> list[LaserScan]:
    write_carmen(path, scans)
    log = read_carmen(path)
    assert log.message_counts["ROBOTLASER1"] == len(scans)
    return log.scans


def test_a_laser_turned_by_pi_keeps_its_mounting(tmp_path: Path) -> None:
    headings = np.random.default_rng(0).uniform(-3.0, 3.0, 20)
    back = _round_trip(_scans(Pose2D(-0.1, 0.0, math.pi), headings), tmp_path / "rear.log")
    for scan in back:
        assert scan.laser_offset.x == pytest.approx(-0.1, abs=1e-6)
        assert scan.laser_offset.y == pytest.approx(0.0, abs=1e-6)
        assert abs(float(wrap_angle(scan.laser_offset.theta - math.pi))) < 1e-5


@settings(max_examples=25, deadline=None)
@given(
    theta=st.floats(-math.pi, math.pi),
    x=st.floats(-0.5, 0.5),
    seed=st.integers(0, 2**16),
)
def test_any_steady_mounting_survives_the_round_trip(
    tmp_path_factory: pytest.TempPathFactory, theta: float, x: float, seed: int
) -> None:
    offset = Pose2D(x, 0.05, theta)
    if max(abs(x), 0.05, abs(theta)) <= 1e-3:  # the centre mounting: nothing to read back
        return
    headings = np.random.default_rng(seed).uniform(-math.pi, math.pi, 8)
    path = tmp_path_factory.mktemp("mount") / "log.log"
    back = _round_trip(_scans(offset, headings), path)
    got = back[0].laser_offset
    assert got.x == pytest.approx(x, abs=1e-5)
    assert got.y == pytest.approx(0.05, abs=1e-5)
    assert abs(float(wrap_angle(got.theta - theta))) < 1e-5


@pytest.mark.parametrize("seed", range(6))
def test_log_info_does_not_flag_a_rear_laser_it_read_right(tmp_path: Path, seed: int) -> None:
    """The implied heading is a median of +pi and -pi headings: taken unwrapped it was 0."""
    headings = np.random.default_rng(seed).uniform(-3.0, 3.0, 20)
    path = tmp_path / "rear.log"
    write_carmen(path, _scans(Pose2D(-0.1, 0.0, math.pi), headings))
    mount = summarize_log(read_carmen(path))["laser"]["mounting"]
    assert mount["source"] == "ROBOTLASER laser and robot poses"
    assert abs(abs(mount["theta_deg"]) - 180.0) < 1e-3
    assert "laser_poses_imply" not in mount
