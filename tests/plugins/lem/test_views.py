"""Per-viewpoint templates: the sonar sweep, the viewpoint grid, rotated profiles, self-match."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc_lem.lemset import LemOptions, _disc_segments
from smartloc_lem.rpt import ncc
from smartloc_lem.template import Features, TemplateOptions, rasterize
from smartloc_lem.twodsm import profiles
from smartloc_lem.views import (
    SUBCELLS,
    grid_viewpoints,
    normalise,
    rotated_profiles,
    sonar_view,
)

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
SQUARE_WALLS = np.column_stack([SQUARE, np.roll(SQUARE, -1, axis=0)])


def test_sonar_view_in_a_square_room_sees_the_walls() -> None:
    pts, rr = sonar_view(
        SQUARE_WALLS, (2.0, 2.0), beams=8, cone_deg=0.0, rays_per_cone=1,
        specular_deg=89.0, max_range=5.0,
    )  # fmt: skip
    assert len(pts) == 8
    expected = np.array([2.0, 2 * math.sqrt(2)] * 4)
    assert rr == pytest.approx(expected)
    assert np.hypot(pts[:, 0], pts[:, 1]) == pytest.approx(rr)


def test_sonar_view_loses_grazing_returns_and_far_walls() -> None:
    # near the left wall: the beams along it meet the far walls at grazing incidence
    pts, rr = sonar_view(
        SQUARE_WALLS, (0.5, 2.0), beams=36, cone_deg=0.0, rays_per_cone=1,
        specular_deg=60.0, max_range=3.0,
    )  # fmt: skip
    assert np.all(rr < 3.0)
    bearings = np.degrees(np.arctan2(pts[:, 1], pts[:, 0])) % 360
    assert not np.any(np.isclose(bearings, 0.0))  # the right wall is 3.5 m away: no return
    # the 110° beam meets the left wall at 70° incidence: specular, lost; 130° (50°) returns
    assert not np.any(np.isclose(bearings, 110.0))
    assert np.any(np.isclose(bearings, 130.0))


def test_sonar_view_agrees_with_the_simulator_sonar(office_world: Any) -> None:
    """The independent reference: the simulator's sonar ring (noise off) from the same pose."""
    from smartloc.se2 import Pose2D
    from smartloc.sim.sensors import SonarOptions, simulate_sonar

    opts = SonarOptions(range_noise_m=0.0)
    segs = np.vstack([office_world.shapes.segments, _disc_segments(office_world.shapes.discs)])
    rng = np.random.default_rng(0)
    for x, y in ((10.0, 5.0), (4.0, 14.0), (25.0, 8.0)):
        if office_world.clearance_at(x, y) < 0.3:
            continue
        sim = simulate_sonar(opts, Pose2D(x, y, 0.0), office_world.shapes, np.zeros((0, 3)), rng)
        pts, rr = sonar_view(
            segs, (x, y), beams=opts.count, cone_deg=opts.cone_deg,
            rays_per_cone=opts.rays_per_cone, specular_deg=opts.specular_deg,
            max_range=opts.max_range_m,
        )  # fmt: skip
        beam = np.round(np.arctan2(pts[:, 1], pts[:, 0]) / (2 * np.pi / opts.count)).astype(int)
        beam %= opts.count
        hits = sim < opts.max_range_m
        assert set(beam) == set(np.flatnonzero(hits))
        assert rr == pytest.approx(sim[beam], abs=0.05)  # discs are 24-gons here


def test_grid_viewpoints_lie_inside_and_clear_of_the_walls() -> None:
    vps = grid_viewpoints(SQUARE, SQUARE_WALLS, 0.5, 0.3)
    assert len(vps) == 6 * 6  # 0.25, 0.75, ..., 3.75 minus the outer ring (0.25 from a wall)
    assert np.all((vps > 0.3) & (vps < 3.7))
    sliver = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0.0, 0.2]])
    only = grid_viewpoints(sliver, np.column_stack([sliver, np.roll(sliver, -1, 0)]), 0.5, 0.3)
    assert only == pytest.approx(np.array([[0.5, 0.1]]))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=40))
def test_normalise_turns_dot_products_into_ncc(values: list[float]) -> None:
    a = np.asarray(values)
    b = np.cos(3 * a) + 0.1 * np.arange(len(a))
    got = float(normalise(a) @ normalise(b))
    if np.ptp(a) == 0:
        assert got == 0.0  # a constant vector has no correlation
    elif np.ptp(a) > 1e-3:  # (float32: tinier spreads are rounding noise)
        assert got == pytest.approx(float(np.corrcoef(a, b)[0, 1]), abs=1e-5)
        assert got == pytest.approx(float(ncc(a, b)), abs=1e-5)


def test_rotated_profiles_match_a_rasterised_rotated_lem() -> None:
    """Turning the occupied cells agrees with re-rasterising the turned features."""
    t = TemplateOptions()
    caps = np.array(
        [[-2.0, -1.0, 0.1, 2.5, -1.0, 0.1], [2.5, -1.0, 0.1, 2.5, 1.5, 0.15],
         [-2.0, -1.0, 0.1, -2.0, 0.5, 0.1], [-1.0, 2.0, 0.2, -1.0, 2.0, 0.2]]
    )  # fmt: skip
    feats = Features(np.zeros((0, 3)), caps)
    raster = rasterize(feats, t)
    k = 72
    rows, cols = rotated_profiles(raster, k)
    cells = SUBCELLS**2
    assert rows.sum(axis=1).max() <= cells * raster.sum()
    assert np.array_equal(rows[-1], cells * raster.sum(axis=1))  # θ_K = 360°
    for i in (8, 17, 40, 63):
        angle = 2 * np.pi * (i + 1) / k
        ref_rows, ref_cols = profiles(rasterize(feats, t, (0.0, 0.0), angle))
        assert float(ncc(rows[i], ref_rows)) > 0.97
        assert float(ncc(cols[i], ref_cols)) > 0.97
    back_rows, _ = rotated_profiles(raster, k, -1.0)
    assert np.abs(back_rows[k - 2] - rows[0]).sum() <= 4 * cells  # -(K-1)·5° is +5°


def test_a_view_is_recognised_from_its_own_viewpoint(office_world: Any, office_lemset: Any) -> None:
    """A noise-free sweep from a stored viewpoint, seen by a turned robot, names its room.

    Matching only (RPT and 2DSM, ``use_orientation=False``): Eq. (8)'s direction rate comes
    from the walls TLEM and can reorder near ties (docs/lem.md).
    """
    from smartloc.se2 import inverse, transform_points
    from smartloc_lem.match import match

    ls = office_lemset
    opts: LemOptions = ls.options
    segs = np.vstack([office_world.shapes.segments, _disc_segments(office_world.shapes.discs)])
    rooms = [c.id for c in office_world.cells if c.area >= 1.0]
    for n, name in enumerate(rooms):
        j = ls.index(name)
        views = np.flatnonzero(ls.views.owner == j)
        v = int(views[len(views) // 2])
        x, y = ls.views.points[v]
        pts, rr = sonar_view(
            segs, (float(x), float(y)), beams=opts.view_beams, cone_deg=opts.view_cone_deg,
            rays_per_cone=opts.view_rays_per_cone, specular_deg=opts.view_specular_deg,
            max_range=opts.sensor_range_m,
        )  # fmt: skip
        heading = -3.0 + 0.37 * n
        local = transform_points(inverse(np.array([0.0, 0.0, heading])), pts)
        step = match(ls, local, rr, use_orientation=False)
        assert ls.ids[step.best] == name
        # the best view is this one or a neighbour (the heading is not a multiple of 5°)
        assert np.hypot(*(ls.views.points[step.view[j]] - ls.views.points[v])) < 1.0
        err = (step.heading[j] - heading + np.pi) % (2 * np.pi) - np.pi
        assert abs(err) < np.radians(8)


def test_views_that_see_nothing_are_empty_templates() -> None:
    """In a 14 m hall the central viewpoints see no wall within 5 m: zero rows, never NaN."""
    from smartloc_lem.lemset import MapGeometry, build_lemset

    hall = np.array([[0.0, 0.0], [14.0, 0.0], [14.0, 14.0], [0.0, 14.0]])
    walls = np.column_stack([hall, np.roll(hall, -1, axis=0)])
    opts = LemOptions(viewpoint_spacing_m=2.0)
    ls = build_lemset(MapGeometry("hall", walls, (("E1", hall),)), opts, np.random.default_rng(0))
    centre = np.all(np.abs(ls.views.points - 7.0) < 1.5, axis=1)
    assert centre.any()
    assert np.all(ls.views.ring_counts[centre] == 0)
    assert np.all(ls.views.rows[centre] == 0.0) and np.isfinite(ls.views.rows).all()
    assert np.any(ls.views.ring_counts[~centre] > 0)
