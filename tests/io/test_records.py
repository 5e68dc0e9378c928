"""Sonar reading records: the ring geometry and where each return lies on the robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smartloc.io.records import SonarReading, even_sonar_ring
from smartloc.se2 import Pose2D

#: The Pioneer 3-DX ring (ARIA's p3dx parameter file, SonarUnit x mm, y mm, heading deg):
#: front array at ±10, ±30, ±50, ±90°, back array at ±90, ±130, ±150, ±170°, on the body outline.
PIONEER_MM_DEG = (
    (69, 136, 90), (114, 119, 50), (148, 78, 30), (166, 27, 10),
    (166, -27, -10), (148, -78, -30), (114, -119, -50), (69, -136, -90),
    (-157, -136, -90), (-203, -119, -130), (-237, -78, -150), (-255, -27, -170),
    (-255, 27, 170), (-237, 78, 150), (-203, 119, 130), (-157, 136, 90),
)  # fmt: skip


def pioneer_mounts() -> np.ndarray:
    return np.array([(x / 1000, y / 1000, math.radians(d)) for x, y, d in PIONEER_MM_DEG])


def test_even_ring_faces_out_counter_clockwise_from_forward() -> None:
    ring = even_sonar_ring(16)
    assert ring.shape == (16, 3)
    np.testing.assert_array_equal(ring[:, :2], 0.0)
    assert ring[0, 2] == 0.0 and ring[4, 2] == pytest.approx(math.pi / 2)
    assert not ring.flags.writeable
    wide = even_sonar_ring(4, radius=0.25)
    np.testing.assert_allclose(
        wide[:, :2], [[0.25, 0], [0, 0.25], [-0.25, 0], [0, -0.25]], atol=1e-15
    )
    with pytest.raises(ValueError, match="at least one sonar"):
        even_sonar_ring(0)
    with pytest.raises(ValueError, match="radius"):
        even_sonar_ring(8, radius=-0.1)


def test_pioneer_returns_lie_along_each_mount_heading_from_its_mount_point() -> None:
    """Hand-computed: sonar 0 (69, 136) mm facing 90° and sonar 9 (-203, -119) mm at -130°."""
    ranges = np.full(16, 5.0)  # no return
    ranges[0], ranges[9] = 1.0, 2.0
    reading = SonarReading(1.5, ranges, pioneer_mounts(), 5.0)
    pts, r = reading.points()
    np.testing.assert_allclose(r, [1.0, 2.0])
    # sonar 0: (0.069, 0.136) + 1.0·(cos 90°, sin 90°)
    # sonar 9: (-0.203, -0.119) + 2.0·(cos -130°, sin -130°)
    #        = (-0.203 - 1.2855752, -0.119 - 1.5320889)
    np.testing.assert_allclose(pts, [[0.069, 1.136], [-1.4885752, -1.6510889]], atol=1e-7)


def test_valid_drops_no_returns_and_applies_a_tighter_range() -> None:
    reading = SonarReading.even_ring(0.0, [1.0, np.nan, 0.0, 5.0, 4.5, -1.0], 5.0)
    assert reading.n_sonars == 6
    np.testing.assert_array_equal(reading.valid(), [True, False, False, False, True, False])
    np.testing.assert_array_equal(reading.valid(4.0), [True, False, False, False, False, False])
    pts, r = reading.points(4.0)
    np.testing.assert_allclose(pts, [[1.0, 0.0]])
    np.testing.assert_allclose(r, [1.0])


def test_even_ring_reading_places_sonar_k_at_2_pi_k_over_n() -> None:
    reading = SonarReading.even_ring(0.0, [1.0, 2.0, 3.0, 4.0], 5.0, odometry=Pose2D(1, 2, 3))
    pts, _ = reading.points()
    np.testing.assert_allclose(pts, [[1, 0], [0, 2], [-3, 0], [0, -4]], atol=1e-12)
    assert reading.odometry == Pose2D(1, 2, 3)


@pytest.mark.parametrize(
    ("ranges", "mounts", "max_range", "needle"),
    [
        (np.ones(3), np.zeros((2, 3)), 5.0, r"must be \(3, 3\)"),
        (np.ones(2), np.zeros((2, 2)), 5.0, r"must be \(2, 3\)"),
        (np.ones((2, 2)), np.zeros((2, 3)), 5.0, "non-empty"),
        (np.ones(0), np.zeros((0, 3)), 5.0, "non-empty"),
        (np.ones(1), np.array([[0.0, np.inf, 0.0]]), 5.0, "finite"),
        (np.ones(1), np.zeros((1, 3)), 0.0, "positive"),
    ],
)
def test_a_reading_whose_geometry_does_not_fit_is_refused(
    ranges: np.ndarray, mounts: np.ndarray, max_range: float, needle: str
) -> None:
    with pytest.raises(ValueError, match=needle):
        SonarReading(0.0, ranges, mounts, max_range)
