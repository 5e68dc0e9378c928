from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import InputFileError
from smartloc.io.records import LaserScan, OdometryReading, TruePose
from smartloc.se2 import Pose2D
from smartloc.sources import (
    ClosedLoopSource,
    Frame,
    InputSource,
    MotionCommand,
    RecordedSource,
    frame_from_json,
    frame_to_json,
    frames_from_records,
    frames_in_memory,
    read_frames_jsonl,
    write_frames_jsonl,
)


def _scan(t: float, n: int = 5, odo: Pose2D | None = None) -> LaserScan:
    return LaserScan(
        timestamp=t,
        ranges=np.linspace(1.0, 2.0, n),
        angle_min=-math.pi / 2,
        angle_increment=math.pi / (n - 1),
        max_range=8.0,
        odometry=odo,
    )


def test_frame_json_round_trip_keeps_values_and_nan_as_null() -> None:
    scan = _scan(1.0)
    ranges = scan.ranges.copy()
    ranges[2] = np.nan
    scan = LaserScan(1.0, ranges, scan.angle_min, scan.angle_increment, 8.0)
    frame = Frame(1.0, Pose2D(1, 2, 0.5), scan, np.array([1.0, 2.0]), Pose2D(3, 4, 0.1))
    data = frame_to_json(frame)
    assert data["scan"]["ranges"][2] is None
    back = frame_from_json(json.loads(json.dumps(data)))
    assert back.odometry == frame.odometry
    assert back.truth == frame.truth
    assert back.scan is not None
    np.testing.assert_array_equal(np.isnan(back.scan.ranges), np.isnan(ranges))
    np.testing.assert_allclose(back.scan.ranges[[0, 1, 3, 4]], ranges[[0, 1, 3, 4]])
    assert back.sonar is not None
    np.testing.assert_allclose(back.sonar, [1.0, 2.0])


def test_jsonl_file_round_trip(tmp_path: Path) -> None:
    frames = [Frame(float(i), Pose2D(0.1 * i, 0, 0), _scan(float(i))) for i in range(4)]
    path = tmp_path / "frames.jsonl"
    assert write_frames_jsonl(path, frames) == 4
    src = RecordedSource(path, start=1, limit=2)
    assert isinstance(src, InputSource)
    assert not isinstance(src, ClosedLoopSource)
    got = list(src.frames())
    assert [f.time for f in got] == [1.0, 2.0]


@pytest.mark.parametrize(
    ("line", "needle"),
    [
        ("{not json", "not valid JSON"),
        ('{"time": 1}', "missing required key 'odometry'"),
        ('{"time": 1, "odometry": [0, 0]}', "expected [x, y, theta]"),
        ('{"time": 1, "odometry": [0, 0, 0], "colour": 1}', "unknown key"),
        ('{"time": 1, "odometry": [0, 0, 0], "scan": {"ranges": [1]}}', "angle_min"),
        (
            '{"time": 1, "odometry": [0, 0, 0], "scan": {"ranges": ["a"], "angle_min": 0,'
            ' "angle_increment": 0.1, "max_range": 5}}',
            "scan.ranges[0]",
        ),
    ],
)
def test_bad_frame_lines_are_located(tmp_path: Path, line: str, needle: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text('{"time": 0, "odometry": [0, 0, 0]}\n' + line + "\n")
    with pytest.raises(InputFileError) as err:
        list(read_frames_jsonl(path))
    text = str(err.value)
    assert needle in text
    assert f"{path}:2" in text


def test_time_going_backwards_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "back.jsonl"
    path.write_text('{"time": 2, "odometry": [0, 0, 0]}\n{"time": 1, "odometry": [0, 0, 0]}\n')
    with pytest.raises(InputFileError, match="time goes backwards"):
        list(read_frames_jsonl(path))


def test_missing_file_is_a_user_error(tmp_path: Path) -> None:
    with pytest.raises(InputFileError, match="cannot read"):
        list(RecordedSource(tmp_path / "nope.jsonl").frames())


def test_frames_from_records_uses_scan_odometry_then_latest_reading() -> None:
    records = [
        _scan(0.0),  # no odometry known yet: skipped
        OdometryReading(0.5, Pose2D(1, 0, 0)),
        TruePose(0.6, Pose2D(9, 9, 0)),
        _scan(1.0),
        _scan(2.0, odo=Pose2D(2, 0, 0)),
        "a comment record of another type",
    ]
    frames = list(frames_from_records(records))
    assert [f.time for f in frames] == [1.0, 2.0]
    assert frames[0].odometry == Pose2D(1, 0, 0)
    assert frames[0].truth == Pose2D(9, 9, 0)
    assert frames[1].odometry == Pose2D(2, 0, 0)


def test_memory_source_and_motion_command_json() -> None:
    src = frames_in_memory([Frame(0.0, Pose2D(0, 0, 0))])
    assert [f.time for f in src.frames()] == [0.0]
    src.close()
    cmd = MotionCommand("planned", goals=(Pose2D(1, 2, 0),))
    assert cmd.to_json() == {"mode": "planned", "goals": [[1, 2, 0]], "speed": None}


def test_recorded_carmen_intel_log_yields_scans_with_raw_odometry() -> None:
    from tests.conftest import shared_file

    path = shared_file("laser/intel-910-raw.clf.gz")
    src = RecordedSource(path, limit=3)
    assert src.kind == "carmen"
    frames = list(src.frames())
    assert len(frames) == 3
    assert frames[0].scan is not None
    assert frames[0].scan.n_beams == 180
    assert frames[0].time < frames[1].time < frames[2].time


def test_recorded_cmu_wean_log_is_recognised_by_content() -> None:
    from tests.conftest import shared_file

    path = shared_file("laser/cmu-wean/robotdata1.log.gz")
    src = RecordedSource(path, limit=5)
    assert src.kind == "cmu"
    frames = list(src.frames())
    assert len(frames) == 5
    assert all(f.scan is not None and f.scan.n_beams == 180 for f in frames)
    assert frames[0].scan is not None and frames[0].scan.laser_offset == Pose2D(0.25, 0.0, 0.0)
    assert [f.time for f in frames] == sorted(f.time for f in frames)
