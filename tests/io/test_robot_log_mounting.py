"""`log info` shows the laser mounting it uses, and a CARMEN log whose laser poses disagree."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io.robot_log import read_log, summarize_log
from tests.conftest import shared_file


def _write_log(path: Path, *, offset: float, param: bool) -> Path:
    """Ten FLASER lines of 4 beams; the laser pose ``offset`` m ahead of the odometry pose."""
    lines = [f"PARAM robot_frontlaser_offset {offset:.2f}"] if param else []
    for i in range(10):
        ox, oy, th = 0.1 * i, 0.05 * i, 0.1 * i
        lx, ly = ox + offset * math.cos(th), oy + offset * math.sin(th)
        lines.append(
            f"FLASER 4 1.0 1.1 1.2 1.3 {lx:.6f} {ly:.6f} {th:.6f} {ox:.6f} {oy:.6f} {th:.6f}"
            f" {i:.3f} host {i:.3f}"
        )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_the_param_offset_is_the_mounting_and_agrees_with_the_laser_poses(
    tmp_path: Path,
) -> None:
    mount = summarize_log(read_log(_write_log(tmp_path / "a.log", offset=0.2, param=True)))[
        "laser"
    ]["mounting"]
    assert mount["x_m"] == pytest.approx(0.2) and mount["y_m"] == 0.0
    assert mount["source"] == "PARAM robot_frontlaser_offset"
    assert "laser_poses_imply" not in mount


def test_laser_poses_ahead_of_the_odometry_without_the_param_are_pointed_out(
    tmp_path: Path,
) -> None:
    path = _write_log(tmp_path / "b.log", offset=0.2, param=False)
    mount = summarize_log(read_log(path))["laser"]["mounting"]
    assert (mount["x_m"], mount["source"]) == (0.0, "none given: robot centre")
    assert mount["laser_poses_imply"] == {"x_m": 0.2, "y_m": 0.0, "theta_deg": 0.0}
    result = CliRunner().invoke(main, ["log", "info", str(path)])
    assert result.exit_code == 0, result.output
    text = re.sub(r"[│\s]+", " ", result.output)  # the table wraps long cells
    assert "laser mounting" in text and "none given: robot centre" in text
    assert "check the mounting" in text and "PARAM robot_frontlaser_offset 0.200" in text


def test_the_intel_log_has_its_laser_at_the_centre_and_nothing_to_check() -> None:
    log = read_log(shared_file("laser/intel-910-raw.clf.gz"))
    mount = summarize_log(log)["laser"]["mounting"]
    assert (mount["x_m"], mount["y_m"], mount["theta_deg"]) == (0.0, 0.0, 0.0)
    assert "laser_poses_imply" not in mount


def test_the_cmu_log_says_where_its_mounting_comes_from() -> None:
    log = read_log(shared_file("laser/cmu-wean/robotdata1.log.gz"))
    mount = summarize_log(log)["laser"]["mounting"]
    assert mount["x_m"] == pytest.approx(0.25)
    assert "CMU" in mount["source"]


def test_a_robotlaser_log_keeps_its_mounting_through_a_write_and_a_read(tmp_path: Path) -> None:
    """write_carmen writes other geometries as ROBOTLASER1 with laser = robot ⊕ mounting."""
    from dataclasses import replace

    from smartloc.io.carmen import write_carmen

    path = _write_log(tmp_path / "c.log", offset=0.2, param=True)
    scans = [
        replace(s, angle_min=-1.0, angle_increment=0.5)  # not FLASER geometry
        for s in read_log(path).scans
    ]
    assert scans[0].laser_offset.x == pytest.approx(0.2)
    write_carmen(tmp_path / "robotlaser.log", scans)
    back = read_log(tmp_path / "robotlaser.log")
    assert back.message_counts["ROBOTLASER1"] == 10
    assert back.scans[0].laser_offset.x == pytest.approx(0.2)
    assert back.scans[0].laser_offset.y == 0.0
    mount = summarize_log(back)["laser"]["mounting"]
    assert mount["source"] == "ROBOTLASER laser and robot poses"
    assert "laser_poses_imply" not in mount


def test_robotlaser_poses_that_do_not_agree_leave_the_mounting_at_the_centre(
    tmp_path: Path,
) -> None:
    from dataclasses import replace

    from smartloc.io.carmen import write_carmen
    from smartloc.se2 import Pose2D

    path = _write_log(tmp_path / "d.log", offset=0.0, param=False)
    scans = [
        replace(s, angle_min=-1.0, angle_increment=0.5, laser_pose=Pose2D(0.1 * i, 0.0, 0.0))
        for i, s in enumerate(read_log(path).scans)  # a corrected pose, not odometry + mount
    ]
    write_carmen(tmp_path / "corrected.log", scans)
    assert read_log(tmp_path / "corrected.log").scans[3].laser_offset == Pose2D(0.0, 0.0, 0.0)
