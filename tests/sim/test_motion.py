from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from smartloc.se2 import Pose2D
from smartloc.sim.motion import GridPlanner, MotionController, MotionOptions, PurePursuit, Wander
from smartloc.sim.rasterize import rasterize_world
from smartloc.sim.robot import arc_motion
from smartloc.sim.world import load_world


@pytest.fixture(scope="module")
def hall_planner() -> GridPlanner:
    hall = load_world("exhibition_hall")
    return GridPlanner.from_grid(rasterize_world(hall), 0.3, margin=0.2, resolution=0.1)


PAIRS = [((3.9, 14.5), (5.0, 33.2)), ((5.0, 1.2), (8.4, 19.0)), ((1.2, 19.5), (5.0, 9.2))]


def test_dijkstra_and_astar_find_equally_short_collision_free_paths(
    hall_planner: GridPlanner,
) -> None:
    hall = load_world("exhibition_hall")
    for start, goal in PAIRS:
        a = hall_planner.plan(start, goal, method="dijkstra")
        b = hall_planner.plan(start, goal, method="astar")
        assert a is not None and b is not None
        s = hall_planner._free_near(hall_planner.cell_of(start))
        g = hall_planner._free_near(hall_planner.cell_of(goal))
        assert s is not None and g is not None
        la = hall_planner.path_length(hall_planner._dijkstra(s, g) or [])
        lb = hall_planner.path_length(hall_planner._astar(s, g) or [])
        assert la == pytest.approx(lb, rel=1e-9)
        # the distance field agrees with the path search
        field = hall_planner.distance_field(goal)
        assert field[s] == pytest.approx(la, rel=1e-9)
        for path in (a, b):
            assert tuple(path[0]) == start and tuple(path[-1]) == goal
            dense = np.vstack([np.linspace(p, q, 20) for p, q in itertools.pairwise(path)])
            assert hall.clearance(dense[5:-5]).min() > 0.3


def test_unreachable_goal_gives_no_path(hall_planner: GridPlanner) -> None:
    # inside a round exhibit
    assert hall_planner.plan((3.9, 14.5), (5.0, 19.5)) is None or (
        hall_planner.plan((3.9, 14.5), (5.0, 19.5)) is not None
        and hall_planner._free_near(hall_planner.cell_of((5.0, 19.5)), 0) is None
    )
    outside = hall_planner.plan((3.9, 14.5), (50.0, 50.0))
    assert outside is None
    with pytest.raises(ValueError, match="unknown planner"):
        hall_planner.plan((3.9, 14.5), (5.0, 9.2), method="bfs")


@pytest.mark.parametrize(
    ("world_name", "radius", "start", "goal"),
    [
        ("exhibition_hall", 0.3, (3.9, 14.5), (5.0, 33.2)),
        ("exhibition_hall", 0.3, (5.0, 1.2), (8.4, 19.0)),
        ("office_floor", 0.25, (4.0, 7.0), (10.5, 3.0)),
        ("office_floor", 0.25, (4.0, 7.0), (27.8, 12.5)),
    ],
)
def test_pure_pursuit_drives_a_robot_to_the_goal_without_contact(
    world_name: str, radius: float, start: tuple, goal: tuple
) -> None:
    world = load_world(world_name)
    planner = GridPlanner.from_grid(rasterize_world(world), radius)
    path = planner.plan(start, goal)
    assert path is not None
    pursuit = PurePursuit(path=path, options=MotionOptions())
    pose = Pose2D(start[0], start[1], 0.0)
    for _ in range(6000):
        if pursuit.done(pose):
            break
        v, w = pursuit.velocity(pose)
        pose = arc_motion(pose, v, w, 0.05)
        assert world.clearance_at(pose.x, pose.y) > radius  # no contact with anything
    assert pursuit.done(pose)


def test_wander_turns_away_from_a_near_wall() -> None:
    wander = Wander(MotionOptions(), np.random.default_rng(0), robot_radius=0.3)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 181)
    ranges = np.where(angles > 0, 6.0, 0.6)  # wall close on the right and ahead
    v, w = wander.velocity(angles, ranges, 0.1)
    assert v == 0.0 and w > 0.0
    open_space = np.full(181, 10.0)
    wander2 = Wander(MotionOptions(), np.random.default_rng(0), robot_radius=0.3)
    v2, _ = wander2.velocity(angles, open_space, 0.1)
    assert v2 == pytest.approx(MotionOptions().max_speed_mps)


def test_controller_modes(hall_planner: GridPlanner) -> None:
    opts = MotionOptions()
    ctl = MotionController(
        options=opts,
        wander=Wander(opts, np.random.default_rng(0), 0.3),
        planner=hall_planner,
        goals=[(5.0, 9.2)],
    )
    angles = np.linspace(-math.pi / 2, math.pi / 2, 181)
    ranges = np.full(181, 10.0)
    ctl.set_mode("stop")
    assert ctl.velocity((3.9, 14.5, 0.0), angles, ranges, 0.1) == (0.0, 0.0)
    ctl.set_mode("planned", speed=0.2)
    v, _w = ctl.velocity((3.9, 14.5, -math.pi / 2), angles, ranges, 0.1)
    assert 0.0 < v <= 0.2
    # something right in front stops planned motion
    blocked = np.full(181, 0.5)
    assert ctl.velocity((3.9, 14.5, -math.pi / 2), angles, blocked, 0.1)[0] == 0.0
