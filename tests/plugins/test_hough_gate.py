"""The Hough gate against seed 001 section 3.1 and real Intel corridor scans."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from smartloc.bench.cycle import corridor_scan
from smartloc.hookspecs import CycleView
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, RecordedSource
from smartloc_hough_gate import PRODUCT_KEY, HoughGate
from smartloc_hough_gate.hough import (
    HoughOptions,
    accumulate,
    detect_lines,
    scan_points,
    threshold_for,
)
from tests.conftest import shared_file


def round_room(seed: int, radius: float = 5.0, n: int = 361, clutter: int = 12) -> LaserScan:
    """Fig. 4 shape: a round room with round exhibits, laser slightly off-centre."""
    rng = np.random.default_rng(seed)
    ang = np.linspace(0.0, math.pi, n)
    d = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    o = np.array([0.5, 0.3])
    b = d @ o
    r = -b + np.sqrt(b * b - (o @ o - radius * radius))
    for _ in range(clutter):
        a, dist, rad = (
            rng.uniform(0, math.pi),
            rng.uniform(2.0, radius - 0.6),
            rng.uniform(0.1, 0.3),
        )
        oc = o - np.array([dist * math.cos(a), dist * math.sin(a)])
        bb = d @ oc
        disc = bb * bb - (oc @ oc - rad * rad)
        hit = disc > 0
        t = -bb - np.sqrt(np.where(hit, disc, 0.0))
        hit &= t > 0
        r = np.where(hit, np.minimum(r, t), r)
    r = r + rng.normal(0.0, 0.01, n)
    return LaserScan(0.0, r, 0.0, math.pi / (n - 1), 8.0)


def test_fig3_parallel_walls_are_polygonal_with_the_papers_peaks() -> None:
    result = detect_lines(corridor_scan(361))
    assert result.polygonal
    peaks = {(round(line.rho, 1), round(line.theta_deg)) for line in result.lines}
    assert peaks == {(-1.3, 180), (1.8, 180)}
    assert all(line.votes > 100 for line in result.lines)


@pytest.mark.parametrize("seed", range(5))
def test_fig4_cluttered_round_room_is_not_polygonal(seed: int) -> None:
    result = detect_lines(round_room(seed))
    assert not result.polygonal
    assert result.max_votes <= 70  # the paper's rejected maximum


def test_accumulator_equals_a_plain_loop() -> None:
    rng = np.random.default_rng(1)
    pts = rng.uniform(-4, 4, size=(50, 2))
    opts = HoughOptions()
    acc = accumulate(pts, opts)
    ref = np.zeros_like(acc.votes)
    half = (len(acc.rhos) - 1) // 2
    for x, y in pts:
        for t, th in enumerate(acc.thetas):
            rho = x * math.cos(th) + y * math.sin(th)
            ref[t, round(rho / opts.rho_step_m) + half] += 1  # round-half-even, as np.rint
    np.testing.assert_array_equal(acc.votes, ref)
    assert acc.votes.sum() == 50 * 180


def test_threshold_scales_with_beam_count() -> None:
    opts = HoughOptions()
    assert threshold_for(361, opts) == 100
    assert threshold_for(180, opts) == pytest.approx(49.86, abs=0.01)
    assert threshold_for(180, HoughOptions(scale_with_beams=False)) == 100


def test_a_line_across_the_theta_wrap_gives_one_peak() -> None:
    # A wall whose normal is at 0.2°: it votes near θ = 1° (first bin) and 180° (last bin,
    # ρ negated); suppression across the wrap keeps one peak there (side lobes further
    # than ±5° away are separate peaks by definition).
    normal = math.radians(0.2)
    phi = np.linspace(math.radians(-50), math.radians(50), 200)
    ranges = 2.0 / np.cos(phi - normal)
    scan = LaserScan(0.0, ranges, float(phi[0]), float(phi[1] - phi[0]), 10.0)
    result = detect_lines(scan, HoughOptions(threshold_votes=50, reference_beams=200))
    near_wrap = [ln for ln in result.lines if ln.theta_deg <= 5 or ln.theta_deg >= 176]
    assert len(near_wrap) == 1
    assert (round(near_wrap[0].rho, 1), round(near_wrap[0].theta_deg)) == (2.0, 1)


def test_no_valid_points_is_not_polygonal() -> None:
    scan = LaserScan(0.0, np.full(181, 8.0), -math.pi / 2, math.pi / 180, 8.0)
    result = detect_lines(scan)
    assert not result.polygonal and result.n_points == 0


def test_monitor_raises_events_and_shares_the_features() -> None:
    gate = HoughGate(HoughOptions())
    products: dict[str, Any] = {}
    view = CycleView(
        cycle=0,
        frame=Frame(0.0, Pose2D(0, 0, 0), corridor_scan(361)),
        updated=True,
        estimate=None,
        estimates={},
        figures={},
        predicted_pose=None,
        marking={},
        products=products,
    )
    out = gate.evaluate(view)
    assert out.events == ("Polygonal",)
    assert out.figures["hough_features"] == 2
    assert products[PRODUCT_KEY].polygonal
    view2 = CycleView(0, Frame(0.0, Pose2D(0, 0, 0), round_room(0)), True, None, {}, {}, None, {})
    assert gate.evaluate(view2).events == ("NotPolygonal",)
    view3 = CycleView(0, Frame(0.0, Pose2D(0, 0, 0)), True, None, {}, {}, None, {})
    assert gate.evaluate(view3).events == ()


# Scans of the Intel log picked by eye from plots (docs/plugins.md): long corridors with two
# parallel walls, and a cluttered room.
INTEL_CORRIDORS = [0, 76, 152, 190, 304, 684, 760, 874]
INTEL_CLUTTERED_ROOM = 266


def test_real_intel_corridor_scans_are_polygonal() -> None:
    path = shared_file("laser/intel-910-raw.clf.gz")
    frames = list(RecordedSource(path, limit=900).frames())
    for i in INTEL_CORRIDORS:
        scan = frames[i].scan
        assert scan is not None and scan.n_beams == 180
        result = detect_lines(scan)
        assert result.polygonal, i
        assert result.lines[0].votes > result.threshold
    room = frames[INTEL_CLUTTERED_ROOM].scan
    assert room is not None
    assert not detect_lines(room).polygonal


def test_scan_points_drop_max_range_and_invalid() -> None:
    r = np.array([1.0, np.nan, 8.0, 2.0, 0.0])
    scan = LaserScan(0.0, r, 0.0, 0.1, 8.0)
    assert scan_points(scan).shape == (2, 2)
    assert scan_points(scan, max_range=1.5).shape == (1, 2)
