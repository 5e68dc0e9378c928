"""smart_monitors: the paper's event rules and the figures computed from samples and a map."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from smartloc.hookspecs import CycleView, Estimate, SetupContext
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from smartloc_smart_monitors import (
    SmartMonitorOptions,
    SmartMonitors,
    beam_agreement,
    decide,
    near_share,
    sample_spread_mm2,
)

OPTS = SmartMonitorOptions()


@pytest.mark.parametrize(
    ("v", "rel", "event"),
    [
        (91_494_439, 0.12, "NotLocSucc"),  # Fig. 8 (a)
        (40_701_845, 0.89, "NotLocSucc"),  # Fig. 8 (b): reliable but spread globally
        (29_988_312, 0.74, "LocSucc"),  # Fig. 8 (c)
        (1_438_415, 0.99, "LocSucc"),  # Fig. 8 (d)
    ],
)
def test_fig8_decisions(v: float, rel: float, event: str) -> None:
    assert decide({"v_s_mm2": v, "reliability": rel}, OPTS) == (event,)


@pytest.mark.parametrize(
    ("corr", "rel", "events"),
    [
        (0.134, 0.805, ("LocSucc", "NotObstacles")),  # Fig. 9 (a)
        (0.50, 0.51, ("LocSucc", "NotObstacles")),  # Fig. 9 (b)
        (0.55, 0.211, ("NotLocSucc", "Obstacles")),  # Fig. 9 (c)
        (0.013, 0.978, ("LocSucc", "NotObstacles")),  # Fig. 9 (d)
    ],
)
def test_fig9_decisions(corr: float, rel: float, events: tuple[str, ...]) -> None:
    figures = {"v_s_mm2": 1_438_415.0, "reliability": rel, "corruption": corr}
    assert decide(figures, OPTS) == events


def test_obstacles_need_failure_unless_configured_otherwise() -> None:
    figures = {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.8}
    assert decide(figures, OPTS) == ("LocSucc", "NotObstacles")
    loose = SmartMonitorOptions(obstacles_need_failure=False)
    assert decide(figures, loose) == ("LocSucc", "Obstacles")


def test_missing_figures_never_claim_success() -> None:
    assert decide({}, OPTS) == ("NotLocSucc",)
    assert decide({"reliability": 0.99}, OPTS) == ("NotLocSucc",)


def test_v_s_of_a_uniform_cloud_matches_the_papers_area_check() -> None:
    # ALGORITHMS II.5: uniform over 10 m x 35 m gives (10000² + 35000²)/12 mm² ≈ 1.10e8.
    rng = np.random.default_rng(0)
    n = 200_000
    samples = np.stack([rng.uniform(0, 10, n), rng.uniform(0, 35, n), np.zeros(n)], axis=1)
    assert sample_spread_mm2(samples) == pytest.approx((10_000**2 + 35_000**2) / 12, rel=0.01)


def test_beam_agreement_counts_usable_beams() -> None:
    z = np.array([1.0, 2.0, 3.0, 8.0, np.nan, 1.0])
    zh = np.array([1.05, 1.0, 3.0, 4.0, 2.0, 2.0])
    agree, corrupt = beam_agreement(z, zh, max_range=8.0, tolerance=0.1)
    # usable: 0, 1, 2, 5 (8.0 is max range, nan invalid); agree: 0, 2
    assert agree == pytest.approx(0.5) and corrupt == pytest.approx(0.5)
    _, front = beam_agreement(z, zh, 8.0, 0.1, mode="front")
    assert front == pytest.approx(0.25)  # only beam 5 is shorter than expected
    assert beam_agreement(np.array([np.nan]), np.array([1.0]), 8.0, 0.1) == (0.0, 0.0)


def _room() -> OccupancyGrid:
    occ = np.zeros((100, 100), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return OccupancyGrid.from_masks(occ, 0.1)


def _view(scan: LaserScan, grid: Any, est_pose: Pose2D, predicted: Pose2D) -> CycleView:
    est = Estimate(est_pose, np.eye(3) * 0.01, samples=np.zeros((10, 3)))
    return CycleView(
        cycle=0,
        frame=Frame(0.0, Pose2D(0, 0, 0), scan),
        updated=True,
        estimate=est,
        estimates={"x": est},
        figures={},
        predicted_pose=predicted,
        marking={},
        world_map=grid,
    )


def test_reliability_and_corruption_are_ray_cast_in_the_map() -> None:
    from smartloc.maps.raycast import make_raycaster

    grid = _room()
    true = Pose2D(5.0, 5.0, 0.3)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 91)
    ranges = make_raycaster(grid, "exact").ranges(np.array([true]), angles, 20.0)[0]
    ranges = np.asarray(ranges, dtype=np.float64).copy()
    ranges[:30] = 0.5  # a third of the beams blocked by people in front
    scan = LaserScan(0.0, ranges, float(angles[0]), float(angles[1] - angles[0]), 20.0)
    ctx = SetupContext(rng=np.random.default_rng(0))
    mon = SmartMonitors(SmartMonitorOptions(raycast_method="exact"), ctx)
    out = mon.evaluate(_view(scan, grid, true, true))
    assert out.figures["reliability"] == pytest.approx(61 / 91)
    assert out.figures["corruption"] == pytest.approx(30 / 91)
    assert out.figures["v_s_mm2"] == 0.0
    assert out.events == ("LocSucc", "NotObstacles")
    # A wrong odometry-predicted pose corrupts more beams.
    out2 = mon.evaluate(_view(scan, grid, true, Pose2D(3.0, 6.0, 1.0)))
    assert out2.figures["corruption"] > 0.6


def test_figures_reported_by_the_localizer_win() -> None:
    mon = SmartMonitors(OPTS, SetupContext(rng=np.random.default_rng(0)))
    view = CycleView(
        0,
        Frame(0.0, Pose2D(0, 0, 0)),
        True,
        None,
        {},
        {"v_s_mm2": 2e7, "reliability": 0.6, "corruption": 0.1},
        None,
        {},
    )
    out = mon.evaluate(view)
    assert out.events == ("LocSucc", "NotObstacles")
    assert out.figures["v_s_m2"] == pytest.approx(20.0)


def test_near_share_counts_valid_beams_only() -> None:
    ranges = np.array([0.5, 0.9, 3.0, 20.0, np.nan, 1.2])  # 20.0 = no return, NaN invalid
    scan = LaserScan(0.0, ranges, -1.0, 0.4, 20.0)
    assert near_share(scan, 1.0) == pytest.approx(2 / 4)
    assert near_share(LaserScan(0.0, np.full(3, 20.0), -1.0, 0.4, 20.0), 1.0) == 0.0


def test_crowd_near_gate_tells_a_crowd_from_a_kidnapping() -> None:
    """The same high corruption at the odometry pose: people round the robot, or a wrong pose."""
    gated = SmartMonitorOptions(crowd_near_m=1.5, crowd_near_share=0.3)
    lost = {"v_s_mm2": 1e6, "reliability": 0.2, "corruption": 0.7}
    assert decide({**lost, "near_share": 0.45}, gated) == ("NotLocSucc", "Obstacles")
    assert decide({**lost, "near_share": 0.05}, gated) == ("NotLocSucc", "NotObstacles")
    assert decide(lost, gated) == ("NotLocSucc", "NotObstacles")  # no evidence, no crowd
    assert decide({**lost, "near_share": 0.05}, OPTS) == ("NotLocSucc", "Obstacles")  # paper


def test_crowd_near_gate_in_the_monitor() -> None:
    from smartloc.maps.raycast import make_raycaster

    grid = _room()
    true = Pose2D(5.0, 5.0, 0.3)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 91)
    clean = make_raycaster(grid, "exact").ranges(np.array([true]), angles, 20.0)[0]
    crowd = np.asarray(clean, dtype=np.float64).copy()
    crowd[10:70] = 0.6  # people standing round the robot
    ctx = SetupContext(rng=np.random.default_rng(0))
    opts = SmartMonitorOptions(raycast_method="exact", crowd_near_m=1.5, crowd_near_share=0.3)
    mon = SmartMonitors(opts, ctx)
    step = float(angles[1] - angles[0])
    crowded = LaserScan(0.0, crowd, float(angles[0]), step, 20.0)
    out = mon.evaluate(_view(crowded, grid, Pose2D(3.0, 6.0, 1.0), true))
    assert out.figures["near_share"] == pytest.approx(60 / 91)
    assert out.events[1] == "Obstacles"
    # a kidnapping: the robot is elsewhere, the odometry pose is wrong, nobody is near
    kidnapped = LaserScan(0.0, np.asarray(clean, dtype=np.float64), float(angles[0]), step, 20.0)
    wrong = Pose2D(2.0, 8.0, 2.5)
    out2 = mon.evaluate(_view(kidnapped, grid, wrong, wrong))
    assert out2.figures["corruption"] > 0.5 and out2.figures["near_share"] < 0.3
    assert out2.events[1] == "NotObstacles"
