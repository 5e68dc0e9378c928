"""The ``lem`` localizer reads every sonar ring of a frame with its own geometry and odometry."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from smartloc.hookspecs import SetupContext
from smartloc.io.records import LaserScan, SonarReading
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import segments_from_polyline
from smartloc.sources import Frame
from smartloc_lem.lemset import LemOptions, LemSet, MapGeometry, build_lemset
from smartloc_lem.localizer import LemLocalizer, LemLocalizerOptions
from tests.io.test_records import pioneer_mounts

NO_SCAN = LaserScan(0.0, np.zeros(0), 0.0, 0.0, 1.0)


@pytest.fixture(scope="module")
def box_lemset() -> LemSet:
    """A 4 m x 4 m room in two subdivisions (cheap: wall TLEMs, 8 rotations)."""
    walls = segments_from_polyline([(0, 0), (4, 0), (4, 4), (0, 4)], True)
    cells = (
        ("A", np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0], [0.0, 4.0]])),
        ("B", np.array([[2.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 4.0]])),
    )
    options = LemOptions(tlem_source="walls", rotations=8, samples=5)
    return build_lemset(MapGeometry("box", walls, cells), options, np.random.default_rng(0))


def _matched(
    loc: LemLocalizer, frames: list[Frame], monkeypatch: pytest.MonkeyPatch
) -> tuple[np.ndarray, np.ndarray]:
    """Feed the frames, run one update; the CLEM points and ranges the matching step got."""
    import smartloc_lem.localizer as module
    from smartloc_lem.match import match as real

    seen: list[tuple[np.ndarray, np.ndarray]] = []

    def spy(lemset: Any, current: np.ndarray, ranges: np.ndarray, **kwargs: Any) -> Any:
        seen.append((current, ranges))
        return real(lemset, current, ranges, **kwargs)

    monkeypatch.setattr(module, "match", spy)
    for frame in frames:
        loc.predict(Pose2D(0.0, 0.0, 0.0), frame)
    loc.update(NO_SCAN, None)
    assert len(seen) == 1
    return seen[0]


def test_an_uneven_ring_is_placed_by_its_mounts_and_each_reading_by_its_odometry(
    box_lemset: LemSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Hand-computed: a Pioneer ring read twice within one frame while the robot drove on.

    Reading 1 (t = 0.05, odometry (0.5, 0, 0)): sonar 0 at (69, 136) mm facing 90° reads 1 m,
    so its return is (0.069, 1.136) on the robot, (0.569, 1.136) in odom. Reading 2 (t = 0.1,
    odometry (1, 0, 90°), the frame's): sonar 9 at (-203, -119) mm facing -130° reads 2 m,
    (-0.203 + 2 cos(-130°), -0.119 + 2 sin(-130°)) = (-1.4885752, -1.6510889) on the robot. In
    the frame's robot frame the first return is R(-90°)·((0.569, 1.136) - (1, 0)) =
    (1.136, 0.431).
    """
    mounts = pioneer_mounts()
    first = np.full(16, 5.0)
    first[0] = 1.0
    second = np.full(16, 5.0)
    second[9] = 2.0
    now = Pose2D(1.0, 0.0, math.pi / 2)
    frame = Frame(
        time=0.1,
        odometry=now,
        sonar=(
            SonarReading(0.05, first, mounts, 5.0, odometry=Pose2D(0.5, 0.0, 0.0)),
            SonarReading(0.1, second, mounts, 5.0, odometry=now),
        ),
    )
    loc = LemLocalizer(LemLocalizerOptions(lemset="box.npz"), box_lemset)
    points, ranges = _matched(loc, [frame], monkeypatch)
    np.testing.assert_allclose(points, [[1.136, 0.431], [-1.4885752, -1.6510889]], atol=1e-7)
    np.testing.assert_allclose(ranges, [1.0, 2.0])


def test_a_reading_without_odometry_takes_the_frame_s_and_both_max_ranges_apply(
    box_lemset: LemSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    # an even ring of 4 at 0.1 m from the centre; the reading's own no-return range is 3 m
    ring = SonarReading.even_ring(0.0, [1.0, 2.9, 3.5, 4.5], 3.0, radius=0.1)
    frame = Frame(time=0.0, odometry=Pose2D(2.0, 2.0, math.pi), sonar=(ring,))
    loc = LemLocalizer(LemLocalizerOptions(lemset="box.npz", sonar_max_range_m=2.5), box_lemset)
    points, ranges = _matched(loc, [frame], monkeypatch)
    np.testing.assert_allclose(points, [[1.1, 0.0]], atol=1e-12)  # 2.9 m is over 2.5, the rest 3
    np.testing.assert_allclose(ranges, [1.0])


def test_the_window_holds_every_ring_of_the_last_two_seconds_from_scan_frames(
    box_lemset: LemSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Through the ``simulator`` source at 10 Hz scans the 2 s window sees all 24 Hz rings
    (48 or 49, as the window's ends fall), not one per scan frame (20)."""
    from smartloc.sim.source import SimulatorSourceOptions, smartloc_sources

    opts = SimulatorSourceOptions(world="corridor", seed=2, max_frames=40)
    source = smartloc_sources()[0].create(opts, SetupContext(rng=np.random.default_rng(0)))
    frames = list(source.frames())
    loc = LemLocalizer(LemLocalizerOptions(lemset="box.npz"), box_lemset)
    points, _ = _matched(loc, frames, monkeypatch)
    rings = [r for f in frames for r in f.sonar]
    kept = [r for r in rings if r.timestamp >= rings[-1].timestamp - 2.0]
    assert len(kept) in (48, 49)
    assert len(points) == sum(int(np.count_nonzero(r.valid())) for r in kept)
