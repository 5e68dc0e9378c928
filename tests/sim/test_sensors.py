from __future__ import annotations

import math

import numpy as np
import pytest

from smartloc.io.records import even_sonar_ring
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import Shapes, segments_from_polyline
from smartloc.sim.sensors import (
    LaserOptions,
    SonarMount,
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


def test_default_ring_is_sixteen_sonars_at_the_centre_and_reads_as_before() -> None:
    """The mounting option's default: the even ring at the centre, cast from the centre.

    Reference: the ring as it was cast before mounting poses existed (one origin, the robot's
    centre, headings 2πk/n), with the same generator draws.
    """
    from smartloc.sim.geometry import cast_rays

    opts = SonarOptions()
    np.testing.assert_array_equal(opts.mount_poses(), even_sonar_ring(16))
    pose = Pose2D(2.0, 3.0, 0.4)
    got = simulate_sonar(opts, pose, box(), NONE, np.random.default_rng(5))
    half = math.radians(opts.cone_deg) / 2
    spread = np.linspace(-half, half, opts.rays_per_cone)
    angles = (2 * math.pi * np.arange(16) / 16)[:, None] + spread[None, :]
    true, cos_inc = cast_rays((2.0, 3.0), angles.ravel() + 0.4, box(), 5.0, NONE)
    usable = np.where((cos_inc < math.cos(math.radians(60))) | (true >= 5.0), np.inf, true).reshape(
        16, 5
    )
    nearest = usable.min(axis=1)
    noise = np.random.default_rng(5).standard_normal(16) * opts.range_noise_m
    want = np.where(np.isfinite(nearest), np.clip(nearest + noise, 0, 5.0), 5.0)
    np.testing.assert_array_equal(got, want)


def test_a_mounted_sonar_measures_from_its_mount_point_along_its_heading() -> None:
    """Hand-computed: one sonar 0.2 m ahead and 0.1 m left of the centre."""
    opts = SonarOptions(mounts=[SonarMount(x_m=0.2, y_m=0.1, theta_deg=0.0)], range_noise_m=0.0)
    assert opts.count == 1
    # facing east from (6.2, 3.1): the east wall x = 10 is 3.8 m away
    r = simulate_sonar(opts, Pose2D(6.0, 3.0, 0.0), box(), NONE, np.random.default_rng(0))
    assert r == pytest.approx([3.8])
    # the robot turned to face north: the sonar sits at (5.9, 3.2), 2.8 m below y = 6
    r = simulate_sonar(opts, Pose2D(6.0, 3.0, math.pi / 2), box(), NONE, np.random.default_rng(0))
    assert r == pytest.approx([2.8])
    # a sonar on the back facing backwards (-0.25, 0, 180°) from x = 2: the west wall 1.75 m away
    back = SonarOptions(mounts=[{"x_m": -0.25, "y_m": 0.0, "theta_deg": 180}], range_noise_m=0)
    r = simulate_sonar(back, Pose2D(2.0, 3.0, 0.0), box(), NONE, np.random.default_rng(0))
    assert r == pytest.approx([1.75])


def test_pioneer_ring_from_an_options_file() -> None:
    from smartloc.sim.simulator import SimOptions
    from smartloc.yamlfile import load_model
    from tests.io.test_records import PIONEER_MM_DEG, pioneer_mounts

    rows = ", ".join(
        f"{{x_m: {x / 1000}, y_m: {y / 1000}, theta_deg: {d}}}" for x, y, d in PIONEER_MM_DEG
    )
    opts = load_model(SimOptions, f"sonar: {{mounts: [{rows}]}}\n", filename="pioneer.yaml")
    assert opts.sonar.count == 16
    np.testing.assert_allclose(opts.sonar.mount_poses(), pioneer_mounts(), atol=1e-15)
    # in the middle of the 10 m x 6 m box, facing east, the robot at (5, 3): sonar 3 (166, 27)
    # mm at 10° sees the east wall first through its cone edge, the side sonars 0 and 7 (90°,
    # -90°) see the long walls head on from 0.136 m off the centre line
    r = simulate_sonar(
        opts.sonar.model_copy(update={"range_noise_m": 0.0}),
        Pose2D(5.0, 3.0, 0.0), box(), NONE, np.random.default_rng(0),
    )  # fmt: skip
    assert r[0] == pytest.approx(3.0 - 0.136) and r[7] == pytest.approx(3.0 - 0.136)
    assert r[8] == pytest.approx(3.0 - 0.136) and r[15] == pytest.approx(3.0 - 0.136)
    assert r[3] == pytest.approx((5.0 - 0.166) / math.cos(math.radians(2.5)), rel=1e-9)


@pytest.mark.parametrize(
    ("text", "where", "needle"),
    [
        ("sonar: {count: 3, mounts: [{x_m: 0, y_m: 0, theta_deg: 5}]}", "sonar.mounts",
         "count is 3 but mounts lists 1"),
        ("sonar: {mounts: [{x_m: 0, y_m: 0, theta_deg: .inf}]}", "sonar.mounts[0].theta_deg",
         "not a finite number"),
        ("sonar: {mounts: [{x_m: 0, theta_deg: 0}]}", "sonar.mounts[0].y_m", "missing"),
        ("sonar: {mounts: [{x_m: 0, y_m: 0, heading: 0}]}", "sonar.mounts[0].heading",
         "unknown key"),
        ("sonar: {mounts: []}", "sonar.mounts", "lists no sonars"),
        ("sonar: {mounts: [{x_m: 0, y_m: 0, theta_deg: 720}]}", "sonar.mounts[0].theta_deg",
         "<= 360"),
        ("sonar: {ring_radius_m: 0.2, mounts: [{x_m: 0, y_m: 0, theta_deg: 0}]}",
         "sonar.mounts", "ring_radius_m places the default even ring"),
        ("sonar: {ring_radius_m: -0.2}", "sonar.ring_radius_m", ">= 0"),
    ],
)  # fmt: skip
def test_bad_sonar_geometry_is_a_config_error_naming_the_field(
    text: str, where: str, needle: str
) -> None:
    from smartloc.errors import ConfigError
    from smartloc.sim.simulator import SimOptions
    from smartloc.yamlfile import load_model

    with pytest.raises(ConfigError) as err:
        load_model(SimOptions, text + "\n", filename="sim.yaml")
    message = str(err.value)
    assert "sim.yaml:1:" in message and f"{where}:" in message and needle in message
