import gzip
import io
import math
from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import InputFileError
from smartloc.io import LaserScan, OdometryReading, TruePose, read_carmen, write_carmen
from smartloc.se2 import Pose2D
from tests.conftest import shared_file


def _write(tmp_path: Path, text: str, name: str = "log.clf") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_intel_raw_log_reads_all_910_scans_with_odometry():
    log = read_carmen(shared_file("laser/intel-910-raw.clf.gz"))
    assert len(log.scans) == 910
    assert log.issues.total_skipped == 0
    first = log.scans[0]
    assert first.n_beams == 180
    assert first.angle_min == pytest.approx(-math.pi / 2)
    assert first.angle_increment == pytest.approx(math.radians(1.0))
    assert first.ranges[0] == pytest.approx(1.09)
    # the first line's poses and timestamp, as written in the file
    assert first.odometry == pytest.approx((0.698, -0.015, -0.463373))
    assert first.timestamp == pytest.approx(976052890.244111)
    stamps = np.array([s.timestamp for s in log.scans])
    assert np.all(np.diff(stamps) > 0)


def test_intel_corrected_log_counts_params_odom_and_unknown_neff():
    log = read_carmen(shared_file("laser/intel-corrected.log.gz"))
    assert log.message_counts["FLASER"] == 910
    assert log.message_counts["ODOM"] == 14541
    assert log.params["robot_frontlaser_offset"] == "0.0"
    assert log.issues.skipped["unknown message NEFF"] == 910
    assert log.odometry[2].timestamp == pytest.approx(0.204947)


def test_truncated_nan_and_wrong_count_lines_are_counted_not_fatal(tmp_path):
    good = "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 5.0 host 5.0\n"
    text = (
        "# comment\n"
        + good
        + "FLASER 3 1.0 2.0\n"  # truncated
        + "FLASER 3 1.0 nan -2.0 0 0 0 0 0 0 6.0 host 6.0\n"  # NaN and negative kept, marked
        + "FLASER 2 1.0 2.0 3.0 0 0 0 0 0 0 7.0 host 7.0\n"  # count says 2, 3 readings
        + "ODOM 1 2 x 0 0 0 8.0 host 8.0\n"  # not a number
        + "SYNC whatever\n"
    )
    log = read_carmen(_write(tmp_path, text))
    assert len(log.scans) == 2
    assert log.issues.skipped == {
        "truncated line": 1,
        "wrong reading count": 1,
        "not a number": 1,
        "unknown message SYNC": 1,
    }
    assert log.issues.first_line["truncated line"] == 3
    assert log.issues.repaired["NaN or negative range"] == 2
    assert np.isnan(log.scans[1].ranges[1:]).all()
    assert list(log.scans[1].valid) == [True, False, False]


def test_strict_mode_names_file_and_line(tmp_path):
    p = _write(tmp_path, "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 5.0 host 5.0\nFLASER 3 1.0\n")
    with pytest.raises(InputFileError) as info:
        read_carmen(p, strict=True)
    d = info.value.diagnostics[0]
    assert (d.file, d.line) == (str(p), 2)
    assert "line ends early" in d.message


def test_missing_file_and_empty_file_are_user_errors(tmp_path):
    with pytest.raises(InputFileError, match="file not found"):
        read_carmen(tmp_path / "absent.log")
    with pytest.raises(InputFileError, match="no CARMEN message"):
        read_carmen(_write(tmp_path, "# only a comment\n"))


def test_gzip_detected_by_content_not_name(tmp_path):
    p = tmp_path / "log.txt"
    with gzip.open(p, "wt") as fh:
        fh.write("ODOM 1 2 0.5 0 0 0 3.0 host 3.0\n")
    log = read_carmen(p)
    assert log.odometry[0].pose == (1.0, 2.0, 0.5)


def test_robotlaser1_and_truepos_are_read(tmp_path):
    n = 4
    ranges = " ".join(["2.5"] * n)
    line = (
        f"ROBOTLASER1 0 -1.0 2.0 0.5 30.0 0.01 0 {n} {ranges} 0 1 2 0.1 1.1 2.1 0.2"
        " 0 0 0 0 0 12.5 host 12.5\n"
    )
    log = read_carmen(_write(tmp_path, line + "TRUEPOS 3 4 0.3 1 1 0 13.0 host 13.0\n"))
    s = log.scans[0]
    assert (s.angle_min, s.angle_increment, s.max_range) == (-1.0, 0.5, 30.0)
    assert s.laser_pose == (1.0, 2.0, 0.1)
    assert s.odometry == (1.1, 2.1, 0.2)
    assert log.truth[0].pose == (3.0, 4.0, 0.3)


def _records():
    flaser = LaserScan(
        timestamp=1.0,
        ranges=np.linspace(0.5, 5.0, 180),
        angle_min=-math.pi / 2,
        angle_increment=math.pi / 180,
        max_range=81.83,
        odometry=Pose2D(0.1, 0.2, 0.3),
    )
    custom = LaserScan(
        timestamp=2.0,
        ranges=np.array([1.0, 2.0, 30.0]),
        angle_min=-0.5,
        angle_increment=0.5,
        max_range=30.0,
        odometry=Pose2D(0.4, 0.5, 0.6),
    )
    return [
        OdometryReading(0.5, Pose2D(0.0, 0.0, 0.0), 0.1, 0.0),
        flaser,
        TruePose(1.5, Pose2D(1.0, 1.0, 1.0)),
        custom,
    ]


def test_write_then_read_round_trips_and_is_byte_for_byte_deterministic(tmp_path):
    a, b = io.StringIO(), io.StringIO()
    write_carmen(a, _records(), params={"robot_frontlaser_offset": "0.0"}, comment="sim")
    write_carmen(b, _records(), params={"robot_frontlaser_offset": "0.0"}, comment="sim")
    assert a.getvalue() == b.getvalue()
    path = _write(tmp_path, a.getvalue())
    log = read_carmen(path, strict=True)
    assert log.message_counts == {
        "PARAM": 1,
        "ODOM": 1,
        "FLASER": 1,
        "ROBOTLASER1": 1,
        "TRUEPOS": 1,
    }
    f, c = log.scans
    assert np.allclose(f.ranges, np.linspace(0.5, 5.0, 180), atol=5e-4)
    assert f.angle_increment == pytest.approx(math.pi / 180)
    assert (c.angle_min, c.angle_increment, c.max_range) == pytest.approx((-0.5, 0.5, 30.0))
    assert c.odometry == pytest.approx((0.4, 0.5, 0.6))
    assert log.truth[0].pose == pytest.approx((1.0, 1.0, 1.0))
