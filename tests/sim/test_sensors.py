from __future__ import annotations

import math

import numpy as np
import pytest

from smartloc.se2 import Pose2D
from smartloc.sim.geometry import Shapes, segments_from_polyline
from smartloc.sim.sensors import (
    LaserOptions,
    SonarOptions,
    laser_angles,
    simulate_laser,
    simulate_sonar,
)

NONE = np.zeros((0, 3))


def box(w: float = 10.0, h: float = 6.0) -> Shapes:
    pts = [(0, 0), (w, 0), (w, h), (0, h)]
    return Shapes(segments_from_polyline(pts, True), np.zeros((0, 5)), np.zeros((0, 3)))


def test_laser_angles_cover_the_field_of_view() -> None:
    a = laser_angles(LaserOptions())
    assert a.shape == (181,)
    assert a[0] == pytest.approx(-math.pi / 2) and a[-1] == pytest.approx(math.pi / 2)
    full = laser_angles(LaserOptions(beams=360, fov_deg=360))
    assert full[1] - full[0] == pytest.approx(math.radians(1.0))


def test_noise_free_laser_matches_geometry() -> None:
    opts = LaserOptions(range_noise_m=0.0, dropout=0.0)
    ranges, true = simulate_laser(
        opts, Pose2D(2.0, 3.0, 0.0), box(), NONE, np.random.default_rng(0)
    )
    np.testing.assert_array_equal(ranges, true)
    mid = len(ranges) // 2
    assert ranges[mid] == pytest.approx(8.0)  # east wall straight ahead
    assert ranges[0] == pytest.approx(3.0) and ranges[-1] == pytest.approx(3.0)


def test_people_occlude_exactly_the_beams_that_meet_them() -> None:
    opts = LaserOptions(range_noise_m=0.0, dropout=0.0, beams=721)
    person = np.array([[5.0, 3.0, 0.25]])
    pose = Pose2D(2.0, 3.0, 0.0)
    rng = np.random.default_rng(0)
    free, _ = simulate_laser(opts, pose, box(), NONE, rng)
    seen, _ = simulate_laser(opts, pose, box(), person, rng)
    occluded = np.flatnonzero(seen < free - 1e-9)
    # analytic: beams within asin(r / d) of the bearing to the person's centre
    half = math.asin(0.25 / 3.0)
    expected = np.flatnonzero(np.abs(laser_angles(opts)) < half)
    np.testing.assert_array_equal(occluded, expected)
    assert seen[360] == pytest.approx(2.75)


def test_no_return_and_dropouts_read_max_range() -> None:
    opts = LaserOptions(max_range_m=5.0, range_noise_m=0.0, dropout=0.0)
    ranges, _ = simulate_laser(opts, Pose2D(2.0, 3.0, 0.0), box(), NONE, np.random.default_rng(0))
    assert ranges[90] == 5.0  # the east wall is 8 m away: beyond the range
    lossy = LaserOptions(dropout=0.3, beams=2000, fov_deg=90)
    got, true = simulate_laser(lossy, Pose2D(2.0, 3.0, 0.0), box(), NONE, np.random.default_rng(1))
    dropped = np.mean((got == lossy.max_range_m) & (true < lossy.max_range_m))
    assert dropped == pytest.approx(0.3, abs=0.04)


def test_range_noise_has_the_configured_spread() -> None:
    opts = LaserOptions(range_noise_m=0.05, dropout=0.0, beams=4001, fov_deg=60)
    got, true = simulate_laser(opts, Pose2D(2.0, 3.0, 0.0), box(), NONE, np.random.default_rng(2))
    assert np.std(got - true) == pytest.approx(0.05, rel=0.06)


def test_sonar_head_on_reads_the_wall_and_grazing_is_a_specular_miss() -> None:
    opts = SonarOptions(range_noise_m=0.0, cone_deg=10.0, specular_deg=60.0)
    rng = np.random.default_rng(0)
    r = simulate_sonar(opts, Pose2D(2.0, 3.0, 0.0), box(), NONE, rng)
    assert r.shape == (16,)
    assert r[0] == pytest.approx(5.0)  # east wall 8 m away: beyond the 5 m range
    assert r[8] == pytest.approx(2.0 * min(1.0, 1 / math.cos(math.radians(5))), rel=1e-2)
    assert r[4] == pytest.approx(3.0, rel=1e-2)  # north wall, head on
    # in a corridor 0.4 m wide a sonar pointing along it sees the walls only at grazing angles
    corridor = Shapes(
        np.array([[0.0, -0.2, 40.0, -0.2], [0.0, 0.2, 40.0, 0.2]]), np.zeros((0, 5)), NONE
    )
    r2 = simulate_sonar(opts, Pose2D(1.0, 0.0, 0.0), corridor, NONE, rng)
    assert r2[0] == opts.max_range_m


def test_sonar_sees_people() -> None:
    opts = SonarOptions(range_noise_m=0.0)
    person = np.array([[3.0, 3.0, 0.25]])
    r = simulate_sonar(opts, Pose2D(2.0, 3.0, 0.0), box(), person, np.random.default_rng(0))
    assert r[0] == pytest.approx(0.75, abs=0.01)
