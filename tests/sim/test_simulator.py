from __future__ import annotations

import math

import numpy as np
import pytest

from smartloc.se2 import Pose2D
from smartloc.sim.geometry import cast_rays
from smartloc.sim.sensors import LaserOptions, SonarOptions
from smartloc.sim.simulator import SimOptions, Simulator
from smartloc.sim.world import build_world, load_world
from smartloc.sources import ClosedLoopSource, MotionCommand, RecordedSource


def test_simulator_is_a_closed_loop_source() -> None:
    sim = Simulator(load_world("corridor"), seed=0, max_frames=5)
    assert isinstance(sim, ClosedLoopSource)
    frames = list(sim.frames())
    assert len(frames) == 5
    sim.close()
    assert list(sim.frames()) == []


def test_frame_schedule_merges_laser_and_sonar_rates() -> None:
    sim = Simulator(load_world("corridor"), seed=0)
    frames = [sim.step() for _ in range(33)]
    one_second = [f for f in frames if f.time < 1.0 - 1e-9]
    assert sum(f.scan is not None for f in one_second) == 10
    assert sum(len(f.sonar) for f in one_second) == 24
    assert all(len(f.sonar) <= 1 for f in frames)  # one reading per sonar event
    assert len(one_second) == 32  # 10 + 24, minus the two instants where both are due
    times = [f.time for f in frames]
    assert times == sorted(times) and times[0] == 0.0
    assert all(f.truth is not None for f in frames)
    scan = next(f.scan for f in frames if f.scan is not None)
    assert scan.n_beams == 181 and scan.odometry is not None


def test_same_seed_same_frames() -> None:
    def run(seed: int) -> list[np.ndarray]:
        sim = Simulator(load_world("exhibition_hall"), seed=seed, people=10)
        out = []
        for _ in range(150):
            f = sim.step()
            out.append(np.array([f.time, *f.odometry, *f.truth]))  # type: ignore[misc]
            if f.scan is not None:
                out.append(f.scan.ranges)
        return out

    a, b, c = run(3), run(3), run(4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(x.shape == y.shape and np.array_equal(x, y) for x, y in zip(a, c, strict=False))


def test_people_do_not_change_the_odometry_noise_stream() -> None:
    hall = load_world("exhibition_hall")
    a = Simulator(hall, seed=9, people=0)._rng["odometry"].random(8)
    b = Simulator(hall, seed=9, people=25)._rng["odometry"].random(8)
    np.testing.assert_array_equal(a, b)


def test_people_really_occlude_laser_beams() -> None:
    """Count beams whose reading is shorter than the static world's because of a person."""
    hall = load_world("exhibition_hall")
    opts = SimOptions(laser=LaserOptions(range_noise_m=0.0, dropout=0.0))
    sim = Simulator(hall, opts, seed=2, people=30)
    occluded = scans = 0
    for _ in range(300):
        f = sim.step()
        if f.scan is None:
            continue
        assert f.truth is not None
        static, _ = cast_rays(
            (f.truth.x, f.truth.y), f.scan.angles + f.truth.theta, hall.shapes, 81.83
        )
        occluded += int(np.count_nonzero(f.scan.ranges < static - 1e-6))
        scans += 1
    assert scans >= 90
    assert occluded > 0.01 * scans * 181
    # and without people nothing is occluded
    empty = Simulator(hall, opts, seed=2, people=0)
    for _ in range(40):
        f = empty.step()
        if f.scan is not None and f.truth is not None:
            static, _ = cast_rays(
                (f.truth.x, f.truth.y), f.scan.angles + f.truth.theta, hall.shapes, 81.83
            )
            np.testing.assert_allclose(f.scan.ranges, static)


def test_random_exploration_moves_without_passing_through_walls() -> None:
    hall = load_world("exhibition_hall")
    sim = Simulator(hall, seed=1, people=15)
    for _ in range(1500):
        f = sim.step()
        assert f.truth is not None
        assert hall.clearance_at(f.truth.x, f.truth.y) >= hall.model.robot.radius_m
    assert sim.distance > 5.0
    summary = sim.summary()
    assert summary.final_odometry_error_m > 0.0  # odometry drifts


def test_stop_command_stops_and_planned_reaches_a_goal() -> None:
    office = load_world("office_floor")
    sim = Simulator(office, SimOptions(sonar=SonarOptions(enabled=False)), seed=0, people=0)
    sim.command(MotionCommand("stop"))
    start = sim.step().truth
    for _ in range(20):
        f = sim.step()
    assert f.truth == start
    sim.command(MotionCommand("planned", goals=(Pose2D(10.5, 3.0, 0.0),), speed=0.5))
    assert sim.mode == "planned"
    for _ in range(800):
        f = sim.step()
        assert f.truth is not None
        if math.hypot(f.truth.x - 10.5, f.truth.y - 3.0) < 0.3:
            break
    assert math.hypot(f.truth.x - 10.5, f.truth.y - 3.0) < 0.3


def test_kidnapping_moves_the_truth_but_not_the_odometry() -> None:
    corridor = load_world("corridor")
    data = corridor.model.model_dump()
    data["events"] = [{"kind": "kidnap", "time_s": 1.0, "to": [30.0, 1.0, 180.0]}]
    world = build_world(type(corridor.model).model_validate(data))
    sim = Simulator(world, SimOptions(initial_mode="stop"), seed=0)
    frames = [sim.step() for _ in range(40)]
    before = [f for f in frames if f.time < 1.0 - 1e-9][-1]
    after = next(f for f in frames if f.time >= 1.0 - 1e-9)
    assert before.truth is not None and after.truth is not None
    assert after.truth.x == pytest.approx(30.0) and abs(after.truth.theta) == pytest.approx(math.pi)
    assert after.odometry == before.odometry
    assert sim.summary().kidnaps == 1


def test_written_frames_replay_as_a_recorded_source(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from smartloc.sim.simulator import write_simulation

    sim = Simulator(load_world("corridor"), seed=5)
    write_simulation(sim, 30, tmp_path)
    frames = list(RecordedSource(tmp_path / "frames.jsonl").frames())
    assert len(frames) == 30
    assert sum(len(f.sonar) for f in frames) == sim.sonar_readings
    written = [r for f in frames for r in f.sonar]
    assert all(r.mounts.shape == (16, 3) and r.max_range == 5.0 for r in written)
    carmen = list(RecordedSource(tmp_path / "sim.log").frames())
    assert len(carmen) == sim.scans


def test_bad_people_count_is_refused() -> None:
    with pytest.raises(ValueError, match="room for"):
        Simulator(load_world("corridor"), people=11)


def test_crowd_event_corrupts_the_scan_like_fig9_then_clears() -> None:
    """The robot stands still; 8 visitors gather at t = 60 s for 40 s, then leave (Fig. 9)."""
    hall = load_world("exhibition_hall")
    opts = SimOptions(
        initial_mode="stop",
        sonar=SonarOptions(enabled=False),
        laser=LaserOptions(range_noise_m=0.0, dropout=0.0),
    )
    sim = Simulator(hall, opts, seed=4, people=20)

    def corruption_at(t_end: float) -> float:
        f = sim.step()
        while f.time < t_end or f.scan is None:
            f = sim.step()
        assert f.truth is not None and f.scan is not None
        static, _ = cast_rays(
            (f.truth.x, f.truth.y), f.scan.angles + f.truth.theta, hall.shapes, 81.83
        )
        # the paper's corruption: readings off by 10 % or more from the expected range
        return float(np.mean(np.abs(f.scan.ranges - static) >= 0.1 * static))

    before = corruption_at(55.0)
    during = corruption_at(95.0)
    after = corruption_at(150.0)
    assert before < 0.2
    assert during > 0.5  # Fig. 9 (c): 55 % of the readings polluted
    assert after < 0.2


@pytest.mark.parametrize(
    ("name", "low", "high"),
    [("exhibition_hall", 0.0, 0.4), ("office_floor", 0.7, 1.0), ("corridor", 0.6, 1.0)],
)
def test_hough_gate_of_seed_001_sees_the_hall_as_non_polygonal(
    name: str, low: float, high: float
) -> None:
    """The Hough decision of ALGORITHMS II.1 (T_H scaled to 181 beams) on simulated scans."""
    from smartloc_hough_gate.hough import detect_lines

    sim = Simulator(load_world(name), seed=0, people=0)
    decisions = []
    while sim.scans < 300:
        f = sim.step()
        if f.scan is not None and sim.scans % 4 == 0:
            decisions.append(detect_lines(f.scan).polygonal)
    share = float(np.mean(decisions))
    assert low <= share <= high


def test_robot_and_people_never_deadlock_in_a_busy_corridor() -> None:
    """10 people on two loops through the office corridor: nobody waits for ever."""
    sim = Simulator(load_world("office_floor"), seed=3, people=10)
    for _ in range(4000):
        sim.step()
    assert sim.bumps == 0
    assert sim.distance > 15.0
    moved = [p for p in sim.crowd.people if p.state == 0]
    assert len(moved) == 10


def test_a_sonar_reading_carries_its_time_odometry_and_the_configured_mounting() -> None:
    mounts = [{"x_m": 0.2, "y_m": 0.1 * k, "theta_deg": 30.0 * k} for k in range(3)]
    opts = SimOptions(sonar=SonarOptions.model_validate({"mounts": mounts, "max_range_m": 4.0}))
    sim = Simulator(load_world("corridor"), opts, seed=1)
    frames = [sim.step() for _ in range(20)]
    readings = [(f, f.sonar[0]) for f in frames if f.sonar]
    assert len(readings) == sum(f.time < frames[-1].time + 1e-9 for f, _ in readings) > 10
    for frame, reading in readings:
        assert reading.timestamp == frame.time and reading.odometry == frame.odometry
        assert reading.max_range == 4.0 and reading.n_sonars == 3
        np.testing.assert_allclose(
            reading.mounts, [[0.2, 0.1 * k, math.radians(30.0 * k)] for k in range(3)]
        )
