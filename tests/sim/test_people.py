from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.sim.motion import GridPlanner
from smartloc.sim.people import Crowd, PersonState
from smartloc.sim.rasterize import rasterize_world
from smartloc.sim.world import load_world


@pytest.fixture(scope="module")
def hall_and_planner() -> tuple:
    hall = load_world("exhibition_hall")
    return hall, GridPlanner.from_grid(rasterize_world(hall), 0.3)


def crowd(hall_and_planner: tuple, n: int, seed: int = 0) -> Crowd:
    hall, planner = hall_and_planner
    return Crowd(hall, n, np.random.default_rng(seed).bit_generator.seed_seq, planner, 0.3)


def test_thirty_visitors_walk_without_entering_walls(hall_and_planner: tuple) -> None:
    hall, _ = hall_and_planner
    people = crowd(hall_and_planner, 30)
    robot = (3.9, 14.5)
    for k in range(600):
        people.step(k * 0.05, 0.05, robot)
        d = people.discs()
        assert np.all(hall.clearance(d[:, :2]) >= d[:, 2] - 1e-6)
        gap = np.hypot(d[:, 0] - robot[0], d[:, 1] - robot[1]) - d[:, 2]
        assert gap.min() >= 0.3  # nobody walks into the robot
    radii = people.discs()[:, 2]
    assert radii.min() >= 0.2 and radii.max() <= 0.28


def test_people_move_at_their_speed_on_loops(hall_and_planner: tuple) -> None:
    people = crowd(hall_and_planner, 7)  # one per exhibit loop
    before = people.discs()[:, :2].copy()
    people.step(0.0, 0.1, (100.0, 100.0))
    moved = np.hypot(*(people.discs()[:, :2] - before).T)
    speeds = np.array([p.speed for p in people.people])
    # a chord of the loop is never longer than the arc walked
    assert np.all(moved <= speeds * 0.1 + 1e-9)
    assert np.all(moved >= 0.9 * speeds * 0.1)


def test_adding_people_does_not_change_the_others(hall_and_planner: tuple) -> None:
    """Each person draws from its own generator: more people, same first four."""
    few, many = crowd(hall_and_planner, 4, seed=5), crowd(hall_and_planner, 12, seed=5)
    np.testing.assert_array_equal(few.discs(), many.discs()[:4])
    for a, b in zip(few.people, many.people, strict=False):
        assert (a.speed, a.s, a.heading, a.direction) == (b.speed, b.s, b.heading, b.direction)


def test_walkers_give_way_to_each_other(hall_and_planner: tuple) -> None:
    """People on routes go round each other: overlaps are rare and brief."""
    people = crowd(hall_and_planner, 30, seed=2)
    overlapping = 0
    for k in range(400):
        people.step(k * 0.05, 0.05, (100.0, 100.0))
        d = people.discs()
        gap = np.hypot(d[:, None, 0] - d[None, :, 0], d[:, None, 1] - d[None, :, 1])
        gap -= d[:, None, 2] + d[None, :, 2]
        np.fill_diagonal(gap, np.inf)
        overlapping += int(np.count_nonzero(gap < -0.05) // 2)
    # 400 steps x 435 pairs; without giving way this hall has hundreds of overlapping pair-steps
    assert overlapping < 200


def test_crowd_event_gathers_people_round_the_robot_then_they_leave(
    hall_and_planner: tuple,
) -> None:
    # the shipped hall: 8 people converge at t = 60 s for 40 s
    people = crowd(hall_and_planner, 20, seed=1)
    robot = (3.9, 14.5)
    dt = 0.1

    def near() -> int:
        d = people.discs()
        return int(np.count_nonzero(np.hypot(d[:, 0] - robot[0], d[:, 1] - robot[1]) < 1.3))

    t = 0.0
    while t < 59.9:
        people.step(t, dt, robot)
        t += dt
    before = near()
    while t < 95.0:
        people.step(t, dt, robot)
        t += dt
    during = near()
    gathered = [p for p in people.people if p.state == PersonState.AT_CROWD]
    assert len(gathered) == 8
    for p in gathered:
        assert math.hypot(p.x - robot[0], p.y - robot[1]) == pytest.approx(0.9, abs=0.06)
    while t < 160.0:
        people.step(t, dt, robot)
        t += dt
    after = near()
    assert during >= before + 5
    assert after <= before + 1
    assert all(p.state == PersonState.ROUTE for p in people.people)


@settings(max_examples=6, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 30))
def test_any_seed_and_head_count_keeps_people_out_of_walls_and_off_the_robot(
    seed: int, count: int
) -> None:
    hall = load_world("exhibition_hall")
    planner = GridPlanner.from_grid(rasterize_world(hall, 0.1), 0.3)
    people = Crowd(hall, count, np.random.SeedSequence(seed), planner, 0.3)
    robot = (3.9, 14.5)
    for k in range(150):
        people.step(k * 0.1, 0.1, robot)
    d = people.discs()
    assert np.all(hall.clearance(d[:, :2]) >= d[:, 2] - 1e-6)
    assert np.all(np.hypot(d[:, 0] - robot[0], d[:, 1] - robot[1]) - d[:, 2] >= 0.3)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_dense_crowd_disperses_after_its_time(seed: int) -> None:
    """The demo's crowd: twelve people on a 0.75 m ring, closer to each other than two radii.

    When they were released they gave way to each other, were pushed onto the robot and stayed
    there for good (the demo's seed 1 kept its crowd until the kidnapping carried the robot off).
    """
    from smartloc.demo.run import bundled_scenario_path
    from smartloc.demo.scenario import apply_scenario, load_scenario

    hall = apply_scenario(load_world("exhibition_hall"), load_scenario(bundled_scenario_path()))
    planner = GridPlanner.from_grid(rasterize_world(hall, 0.1), 0.3)
    people = crowd((hall, planner), 30, seed=seed)
    robot = (3.25, 16.34)  # where the demo's robot stood when the crowd gathered
    dt = 0.1
    t = 0.0
    while t < 39.9:  # gathered at 12 s, released at 40 s
        people.step(t, dt, robot)
        t += dt
    ring = [p for p in people.people if p.state == PersonState.AT_CROWD]
    assert len(ring) >= 6  # a real crowd stood round the robot
    while t < 55.0:
        people.step(t, dt, robot)
        t += dt
    d = people.discs()
    gap = np.hypot(d[:, 0] - robot[0], d[:, 1] - robot[1]) - d[:, 2]
    assert gap.min() >= 0.3  # nobody walked into the robot while leaving
    assert all(p.state in (PersonState.ROUTE, PersonState.RETURNING) for p in people.people)
    # 15 s after the release at most two people (passers-by) are within 1.3 m
    assert int(np.count_nonzero(np.hypot(d[:, 0] - robot[0], d[:, 1] - robot[1]) < 1.3)) <= 2
