from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import InputFileError
from smartloc.io.records import (
    LaserScan,
    OdometryReading,
    SonarReading,
    TruePose,
    even_sonar_ring,
)
from smartloc.se2 import Pose2D
from smartloc.sources import (
    FRAME_FORMAT,
    LEGACY_SONAR_MAX_RANGE_M,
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
    rings = (
        SonarReading.even_ring(0.95, [1.0, 2.0], 5.0, odometry=Pose2D(0.9, 2, 0.5)),
        SonarReading(1.0, np.array([np.nan, 3.0]), np.array([[0.1, 0.2, 0.3], [-0.1, 0, 3.0]]),
                     4.0),
    )  # fmt: skip
    frame = Frame(1.0, Pose2D(1, 2, 0.5), scan, rings, Pose2D(3, 4, 0.1))
    data = frame_to_json(frame)
    assert data["scan"]["ranges"][2] is None
    assert data["sonar"][1]["ranges"][0] is None and data["sonar"][1]["odometry"] is None
    back = frame_from_json(json.loads(json.dumps(data)))
    assert back.odometry == frame.odometry
    assert back.truth == frame.truth
    assert back.scan is not None
    np.testing.assert_array_equal(np.isnan(back.scan.ranges), np.isnan(ranges))
    np.testing.assert_allclose(back.scan.ranges[[0, 1, 3, 4]], ranges[[0, 1, 3, 4]])
    assert len(back.sonar) == 2
    for got, want in zip(back.sonar, rings, strict=True):
        assert (got.timestamp, got.max_range, got.odometry) == (
            want.timestamp,
            want.max_range,
            want.odometry,
        )
        np.testing.assert_array_equal(got.ranges, want.ranges)  # NaN in the same places
        np.testing.assert_array_equal(got.mounts, want.mounts)


finite = st.floats(-1e6, 1e6, allow_nan=False)


@st.composite
def sonar_readings(draw: st.DrawFn) -> SonarReading:
    n = draw(st.integers(1, 20))
    ranges = draw(st.lists(st.none() | st.floats(0, 1e3), min_size=n, max_size=n))
    mounts = draw(st.lists(st.tuples(finite, finite, finite), min_size=n, max_size=n))
    odometry = draw(st.none() | st.tuples(finite, finite, finite).map(lambda p: Pose2D(*p)))
    return SonarReading(
        timestamp=draw(st.floats(0, 1.0)),
        ranges=np.array([np.nan if r is None else r for r in ranges], dtype=np.float64),
        mounts=np.array(mounts, dtype=np.float64),
        max_range=draw(st.floats(0.01, 1e3)),
        odometry=odometry,
    )


@settings(max_examples=60, deadline=None)
@given(st.lists(sonar_readings(), max_size=4))
def test_sonar_readings_round_trip_exactly_through_json_lines(readings: list) -> None:
    readings.sort(key=lambda r: r.timestamp)
    frame = Frame(1.0, Pose2D(0, 0, 0), sonar=tuple(readings))
    back = frame_from_json(json.loads(json.dumps(frame_to_json(frame), allow_nan=False)))
    assert len(back.sonar) == len(readings)
    for got, want in zip(back.sonar, readings, strict=True):
        assert got.timestamp == want.timestamp and got.max_range == want.max_range
        assert got.odometry == want.odometry
        np.testing.assert_array_equal(got.ranges, want.ranges)
        np.testing.assert_array_equal(got.mounts, want.mounts)


def test_format_1_sonar_ranges_read_as_one_even_ring_at_the_frame() -> None:
    """Frames written before format 2 stored one ring's ranges as a list of numbers."""
    old = {"time": 2.5, "odometry": [1, 2, 0.5], "sonar": [1.0, None, 2.0, 3.0], "truth": None}
    frame = frame_from_json(old)
    assert len(frame.sonar) == 1
    ring = frame.sonar[0]
    assert ring.timestamp == 2.5 and ring.odometry == Pose2D(1, 2, 0.5)
    assert ring.max_range == LEGACY_SONAR_MAX_RANGE_M == 5.0
    np.testing.assert_array_equal(ring.mounts, even_sonar_ring(4))
    np.testing.assert_array_equal(np.isnan(ring.ranges), [False, True, False, False])
    # the shipped recorded frames (format 1, "sonar": null) still read: no readings
    assert frame_from_json({"time": 0, "odometry": [0, 0, 0], "sonar": None}).sonar == ()
    assert FRAME_FORMAT == 2


def test_a_frame_refuses_bare_sonar_ranges_with_the_way_to_wrap_them() -> None:
    with pytest.raises(TypeError, match=r"SonarReading\(time, ranges, even_sonar_ring"):
        Frame(0.0, Pose2D(0, 0, 0), sonar=np.ones(16))  # type: ignore[arg-type]
    listed = Frame(0.0, Pose2D(0, 0, 0), sonar=[SonarReading.even_ring(0.0, [1.0], 5.0)])  # type: ignore[arg-type]
    assert isinstance(listed.sonar, tuple)


_RING = '{"time": 0.9, "ranges": [1, 2], "max_range": 5, "mounts": [[0, 0, 0], [0, 0, 3]]'


@pytest.mark.parametrize(
    ("sonar", "needle", "key"),
    [
        ('[{"time": 0.9, "ranges": [1, 2], "max_range": 5, "mounts": [[0, 0, 0]]}]',
         "expected 2 mounting poses", "sonar[0].mounts"),
        ('[{"time": 0.9, "ranges": [1], "max_range": 5, "mounts": [[0, 0]]}]',
         "expected [x, y, theta]", "sonar[0].mounts[0]"),
        ('[{"time": 0.9, "ranges": [1], "mounts": [[0, 0, 0]]}]',
         "missing required key 'max_range'", "sonar[0].max_range"),
        ('[{"time": 0.9, "ranges": [1], "max_range": 0, "mounts": [[0, 0, 0]]}]',
         "positive range", "sonar[0].max_range"),
        (f'[{_RING}, "colour": 1}}]', "unknown key", "sonar[0].colour"),
        (f'[{_RING}}}, 1.0]', "expected a sonar reading object", "sonar[1]"),
        (f'[{_RING}}}, {_RING.replace("0.9", "0.5")}}}]', "oldest first", "sonar[1].time"),
        (f'[{_RING.replace("0.9", "1.5")}}}]', "later than its frame", "sonar[0].time"),
        ('{"ranges": [1]}', "expected a list of sonar readings", "sonar"),
    ],
)  # fmt: skip
def test_bad_sonar_readings_are_located(tmp_path: Path, sonar: str, needle: str, key: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(f'{{"time": 1, "odometry": [0, 0, 0], "sonar": {sonar}}}\n')
    with pytest.raises(InputFileError) as err:
        list(read_frames_jsonl(path))
    text = str(err.value)
    assert needle in text
    assert f"{path}:1" in text and key in text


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
