from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.se2 import Pose2D, between
from smartloc.sim.robot import DiffDrive, Odometry, OdometryNoise, arc_motion

QUIET = OdometryNoise(alpha1=0, alpha2=0, alpha3=0, alpha4=0, scale_error=0,
                      heading_drift_rad_per_m=0)  # fmt: skip


def test_arc_motion_straight_and_full_circle() -> None:
    p = arc_motion(Pose2D(1.0, 2.0, math.pi / 2), 0.5, 0.0, 2.0)
    assert p.x == pytest.approx(1.0) and p.y == pytest.approx(3.0)
    # a full circle of radius v/omega brings the robot back where it started
    q = Pose2D(0.0, 0.0, 0.0)
    for _ in range(100):
        q = arc_motion(q, 1.0, 2 * math.pi / 10.0, 0.1)
    assert (q.x, q.y) == pytest.approx((0.0, 0.0), abs=1e-9)
    # a quarter turn of radius 2 ends at (2, 2) facing +y
    r = arc_motion(Pose2D(0.0, 0.0, 0.0), 2.0 * math.pi / 2 / 4, math.pi / 2 / 4, 4.0)
    assert (r.x, r.y, r.theta) == pytest.approx((2.0, 2.0, math.pi / 2))


def test_noise_free_odometry_is_the_true_motion_chained() -> None:
    odo = Odometry(QUIET, np.random.default_rng(0))
    truth = Pose2D(3.0, -1.0, 0.4)
    start = truth
    for k in range(50):
        nxt = arc_motion(truth, 0.4, 0.3 * math.sin(k / 5), 0.1)
        odo.update(truth, nxt)
        truth = nxt
    rel = between(start.as_array(), truth.as_array())
    np.testing.assert_allclose(odo.pose.as_array(), rel, atol=1e-9)


def test_translation_noise_has_the_alpha3_variance() -> None:
    noise = OdometryNoise(alpha1=0, alpha2=0, alpha3=0.04, alpha4=0, scale_error=0,
                          heading_drift_rad_per_m=0)  # fmt: skip
    rng = np.random.default_rng(1)
    xs = []
    for _ in range(4000):
        odo = Odometry(noise, rng)
        odo.update(Pose2D(0, 0, 0), Pose2D(0.5, 0, 0))
        xs.append(odo.pose.x)
    assert np.mean(xs) == pytest.approx(0.5, abs=0.005)
    assert np.var(xs) == pytest.approx(0.04 * 0.5**2, rel=0.08)


def test_scale_error_and_heading_drift_are_systematic() -> None:
    noise = OdometryNoise(alpha1=0, alpha2=0, alpha3=0, alpha4=0, scale_error=0.02,
                          heading_drift_rad_per_m=0.01)  # fmt: skip
    odo = Odometry(noise, np.random.default_rng(2))
    for k in range(100):
        odo.update(Pose2D(0.1 * k, 0, 0), Pose2D(0.1 * (k + 1), 0, 0))
    assert odo.pose.theta == pytest.approx(0.01 * 10.0)
    # the odometry's straight-line distance is the 1.02 x 10 m it believes it drove, bent a little
    assert math.hypot(odo.pose.x, odo.pose.y) == pytest.approx(10.2, rel=0.01)


def test_backwards_motion_keeps_small_rotations() -> None:
    odo = Odometry(QUIET, np.random.default_rng(3))
    odo.update(Pose2D(1.0, 0.0, 0.0), Pose2D(0.8, 0.0, 0.0))
    assert (odo.pose.x, odo.pose.y, odo.pose.theta) == pytest.approx((-0.2, 0.0, 0.0))


def test_diff_drive_clips_commands() -> None:
    robot = DiffDrive(Pose2D(0, 0, 0), radius=0.3, max_speed=0.5, max_turn_rate=1.0)
    robot.command(3.0, -5.0)
    assert (robot.v, robot.omega) == (0.5, -1.0)
    assert robot.turn_only(1.0).x == 0.0


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-1.0, 1.0), st.floats(-2.0, 2.0), st.floats(0.01, 0.3)),
        min_size=1,
        max_size=30,
    ),
    st.tuples(st.floats(-20, 20), st.floats(-20, 20), st.floats(-math.pi, math.pi)),
)
def test_noise_free_odometry_tracks_any_command_sequence(commands: list, start: tuple) -> None:
    """Invariant: without noise, start ⊕ odometry is the true pose, whatever the commands."""
    truth = Pose2D(*start)
    first = truth
    odo = Odometry(QUIET, np.random.default_rng(0))
    for v, w, dt in commands:
        nxt = arc_motion(truth, v, w, dt)
        odo.update(truth, nxt)
        truth = nxt
    rel = between(first.as_array(), truth.as_array())
    got = odo.pose.as_array()
    np.testing.assert_allclose(got[:2], rel[:2], atol=1e-7)
    assert abs(math.remainder(got[2] - rel[2], 2 * math.pi)) < 1e-7


def test_noise_is_applied_per_odometry_period_not_per_step() -> None:
    """Many small steps or one step per period: the same noisy odometry at period ends."""
    noise = OdometryNoise(rate_hz=10.0)
    fine = Odometry(noise, np.random.default_rng(7))
    coarse = Odometry(noise, np.random.default_rng(7))
    truth = Pose2D(1.0, 2.0, 0.3)
    fine.rebase(truth, 0.0)
    coarse.rebase(truth, 0.0)
    for k in range(1, 301):  # 30 s at 100 steps per second, an arc
        truth = arc_motion(truth, 0.5, 0.2, 0.01)
        fine.advance(k * 0.01, truth)
        if k % 10 == 0:
            coarse.advance(k * 0.01, truth)
            np.testing.assert_allclose(fine.pose.as_array(), coarse.pose.as_array(), atol=1e-9)
    assert fine.pose != Pose2D.from_array(between(np.array([1.0, 2.0, 0.3]), truth.as_array()))


def test_inside_a_period_the_odometry_follows_the_wheels() -> None:
    odo = Odometry(OdometryNoise(rate_hz=1.0), np.random.default_rng(0))
    odo.rebase(Pose2D(0.0, 0.0, 0.0), 0.0)
    assert odo.advance(0.5, Pose2D(0.25, 0.0, 0.0)) == Pose2D(0.25, 0.0, 0.0)
    noisy = odo.advance(1.0, Pose2D(0.5, 0.0, 0.0))
    assert noisy != Pose2D(0.5, 0.0, 0.0)
