"""The cycle end to end through the plugins: the paper's Fig. 8 / Fig. 9 runs, gating, pose."""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.record import CycleRecord
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, MotionCommand

REPO = Path(__file__).resolve().parents[2]
START = {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}
ABSOLUTE = {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
CROWDED = {"P2": 1, "P3": 1, "P6": 1, "P9": 1, "P12": 1}


def run_config(path: Path, **kwargs: Any) -> list[CycleRecord]:
    registry = build_registry()
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry, **kwargs)
    return list(runtime.run(open_source(loaded, runtime), keep_records=True).records)


def test_paper_fig8_and_fig9_through_the_shipped_config() -> None:
    records = run_config(REPO / "configs" / "scripted_paper.yaml")
    assert len(records) == 8
    # Fig. 8 (a): v(s) 91,494,439 / reliability 12 % -> NotLocSucc; robot keeps exploring.
    assert records[0].events == ("NotLocSucc",)
    assert records[0].marking == START
    assert records[0].pose_source == "none" and records[0].pose is None
    assert records[0].motion is not None and records[0].motion["mode"] == "random"
    # Fig. 8 (b): 40,701,845 / 89 % -> still NotLocSucc (samples spread globally).
    assert records[1].events == ("NotLocSucc",)
    assert records[1].marking == START
    # Fig. 8 (c): 29,988,312 / 74 % -> LocSucc, absolute localization, planned motion.
    assert records[2].events == ("LocSucc",)
    assert records[2].fired == (("LocSucc", ("t1", "t5", "t7", "t9")),)
    assert records[2].marking == ABSOLUTE
    assert records[2].pose_source == "localizer"
    assert records[2].pose == pytest.approx((6.37, 22.49, 0.083427))
    assert records[2].motion is not None and records[2].motion["mode"] == "planned"
    assert records[2].figures["tracking"] == 0.0  # switched by this cycle's behaviours
    assert records[3].figures["tracking"] == 1.0  # samples: tracking from the next cycle
    # Fig. 9 (a) and (b): success both times, no crowd (50 % is not above the threshold).
    for r in records[4:6]:
        assert r.events == ("LocSucc", "NotObstacles")
        assert r.marking == ABSOLUTE
        assert r.pose_source == "localizer"
    # Fig. 9 (c): 55 % / 21.1 % -> NotLocSucc + Obstacles: odometry pose, move back, no update.
    crowd = records[6]
    assert crowd.events == ("NotLocSucc", "Obstacles")
    assert crowd.fired == (("NotLocSucc", ("t2", "t6", "t10")), ("Obstacles", ("t3", "t11")))
    assert crowd.marking == CROWDED
    assert crowd.pose_source == "odometry"
    assert crowd.said == ("Please move back.",)
    assert crowd.update_next is False
    # The odometry pose is the last absolute fix chained with the (zero) odometry motion, not
    # the localizer's wrong estimate [4.35, 27.10, 1.2].
    assert crowd.pose == pytest.approx((4.19, 27.86, 1.385791))
    # Fig. 9 (d): 1.3 % / 97.8 % -> normal again.
    back = records[7]
    assert back.events == ("LocSucc", "NotObstacles")
    assert back.fired == (("LocSucc", ("t1", "t5", "t8", "t9")), ("NotObstacles", ("t4", "t12")))
    assert back.marking == ABSOLUTE
    assert back.pose_source == "localizer"
    assert back.said == ()
    # The frames carry a (synthetic) scan: the update runs every cycle except the one after
    # the crowd, while P12 (update: skip) was marked.
    assert [r.updated for r in records] == [True] * 7 + [False]


def test_update_is_skipped_while_p12_is_marked(config_factory: Any) -> None:
    rows = [
        {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}},
        {"figures": {"v_s_mm2": 1e6, "reliability": 0.2, "corruption": 0.6}},  # crowd
        {"figures": {"v_s_mm2": 1e6, "reliability": 0.2, "corruption": 0.6}},  # still
        {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}},  # gone
        {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}},
    ]
    records = run_config(config_factory(rows, with_scans=True))
    assert [r.updated for r in records] == [True, True, False, False, True]
    assert [r.update_next for r in records] == [True, False, False, True, True]
    # Said once when P12 became marked, not again while it stays marked.
    assert [r.said for r in records] == [(), ("Please move back.",), (), (), ()]


def test_covariance_grows_while_on_odometry(config_factory: Any) -> None:
    good = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9}}
    bad = {"figures": {"v_s_mm2": 1e6, "reliability": 0.1}}
    rows = [good, bad, bad, bad, bad]
    frames = [Frame(float(i), Pose2D(0.5 * i, 0.0, 0.1 * i)) for i in range(5)]
    records = run_config(config_factory(rows, frames=frames))
    assert records[0].pose_source == "localizer"
    assert [r.pose_source for r in records[1:]] == ["odometry"] * 4
    traces = [np.trace(np.asarray(r.covariance)[:2, :2]) for r in records]
    assert all(b > a for a, b in itertools.pairwise(traces[1:]))
    # The odometry pose is the absolute fix of cycle 0 chained with the odometry increments.
    x, y, th = records[-1].pose
    # Chain by hand: each step moves 0.5 m forward in the frame of the previous odometry pose.
    px, py, pth = records[0].pose
    for i in range(1, 5):
        prev, cur = (0.5 * (i - 1), 0.1 * (i - 1)), (0.5 * i, 0.1 * i)
        dx, dth = cur[0] - prev[0], cur[1] - prev[1]
        c, s = math.cos(prev[1]), math.sin(prev[1])
        lx, ly = c * dx, -s * dx
        cc, ss = math.cos(pth), math.sin(pth)
        px, py, pth = px + cc * lx - ss * ly, py + ss * lx + cc * ly, pth + dth
    assert (x, y, th) == pytest.approx((px, py, pth), abs=1e-9)


def test_same_seed_same_record(config_factory: Any) -> None:
    rows = [{"figures": {"v_s_mm2": 1e6, "reliability": r}} for r in (0.1, 0.9, 0.3, 0.8)]
    path = config_factory(rows)
    a = [r.to_json() for r in run_config(path, seed=7)]
    b = [r.to_json() for r in run_config(path, seed=7)]
    assert a == b


class _Robot:
    """A closed-loop source: replays frames and remembers the motion commands it received."""

    def __init__(self, frames: list[Frame]) -> None:
        self._frames = frames
        self.commands: list[MotionCommand] = []
        self.closed = False

    def frames(self) -> Any:
        return iter(self._frames)

    def close(self) -> None:
        self.closed = True

    def command(self, command: MotionCommand) -> None:
        self.commands.append(command)


def test_closed_loop_source_receives_the_markings_motion(config_factory: Any) -> None:
    rows = [{"figures": {"v_s_mm2": 1e6, "reliability": r}} for r in (0.1, 0.9, 0.9, 0.1)]
    path = config_factory(rows)
    registry = build_registry()
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    robot = _Robot([Frame(float(i), Pose2D(0.1 * i, 0, 0)) for i in range(4)])
    result = runtime.run(robot)
    assert result.cycles == 4
    assert [c.mode for c in robot.commands] == ["random", "planned", "planned", "random"]
    assert robot.closed


def test_steps_limits_the_run(config_factory: Any) -> None:
    rows = [{"figures": {"v_s_mm2": 1e6, "reliability": 0.9}}] * 6
    path = config_factory(rows)
    registry = build_registry()
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    assert runtime.run(open_source(loaded, runtime), steps=3).cycles == 3


class _MappedRobot(_Robot):
    """A closed-loop source that also knows its world's map (as a simulator does)."""

    def __init__(self, frames: list[Frame], grid: Any) -> None:
        super().__init__(frames)
        self.grid = grid

    def world_map(self) -> Any:
        return self.grid


def test_the_map_comes_from_the_source_when_the_config_names_none(
    config_factory: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    from smartloc.maps.grid import OccupancyGrid
    from smartloc.maps.raycast import make_raycaster
    from smartloc.runtime import prepare_run
    from smartloc.runtime import setup as setup_module

    occ = np.zeros((60, 60), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    grid = OccupancyGrid.from_masks(occ, 0.1)
    pose = Pose2D(3.0, 3.0, 0.0)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 61)
    ranges = np.asarray(make_raycaster(grid, "exact").ranges(np.array([pose]), angles, 10.0)[0])
    from smartloc.io.records import LaserScan

    scan = LaserScan(0.0, ranges.astype(np.float64), -math.pi / 2, math.pi / 60, 10.0)
    robot = _MappedRobot([Frame(float(i), Pose2D(0, 0, 0), scan) for i in range(3)], grid)
    path = config_factory(
        [{"figures": {}}] * 3,
        localizers=[
            {
                "plugin": "dead_reckoning",
                "options": {"initial_pose": [3.0, 3.0, 0.0], "initial_sigma": [0.01, 0.01, 0.01]},
            }
        ],
        extra={"pose_sources": {"localizer": "dead_reckoning"}},
    )
    monkeypatch.setattr(setup_module, "_build_source", lambda loaded, rng, world_map: robot)
    registry = build_registry()
    runtime, source = prepare_run(load_config(path, registry), registry)
    assert source is robot and runtime.world_map is grid
    records = runtime.run(source, keep_records=True).records
    # smart_monitors ray-casts in the source's map: every beam agrees at the true pose.
    assert records[0].figures["reliability"] == pytest.approx(1.0)
    # dead reckoning has no samples, so v(s) is unknown and success is never claimed
    assert records[0].events[0] == "NotLocSucc"
