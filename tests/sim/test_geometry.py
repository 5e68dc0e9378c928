from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.sim.geometry import (
    Shapes,
    cast_rays,
    cast_rays_reference,
    clearance,
    distance_to_shapes,
    inside_polygon,
    is_convex,
    point_in_polygon,
    polygon_area,
    polygon_centroid,
    segments_from_polyline,
)

SQUARE = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]


def room() -> Shapes:
    return Shapes(
        segments=segments_from_polyline(SQUARE, closed=True),
        arcs=np.zeros((0, 5)),
        discs=np.zeros((0, 3)),
    )


def test_ray_hits_square_walls_at_analytic_distance() -> None:
    angles = np.linspace(-math.pi / 6, math.pi / 6, 41)
    r, cos = cast_rays((1.0, 2.0), angles, room(), 50.0)
    # the east wall x = 4 is 3 m ahead: r = 3 / cos(angle), incidence cos = cos(angle)
    np.testing.assert_allclose(r, 3.0 / np.cos(angles), rtol=1e-12)
    np.testing.assert_allclose(cos, np.cos(angles), rtol=1e-9)


def test_disc_and_people_occlude_and_inside_a_disc_reads_zero() -> None:
    shapes = room()
    person = np.array([[2.5, 2.0, 0.25]])
    r, cos = cast_rays((1.0, 2.0), np.array([0.0, math.pi]), shapes, 50.0, person)
    assert r[0] == np.float64(1.25) and cos[0] == 1.0  # front of the person, head on
    assert r[1] == 1.0  # west wall behind, unaffected
    inside, _ = cast_rays((2.5, 2.0), np.array([0.3]), shapes, 50.0, person)
    assert inside[0] == 0.0


def test_arc_is_hit_only_inside_its_sweep() -> None:
    arc = Shapes(np.zeros((0, 4)), np.array([[0.0, 0.0, 2.0, 0.0, math.pi / 2]]), np.zeros((0, 3)))
    # from the centre: rays inside the quarter (0..90 deg) hit at r = 2, others miss
    r, cos = cast_rays((0.0, 0.0), np.radians([10.0, 80.0, 100.0, -10.0]), arc, 9.0)
    np.testing.assert_allclose(r, [2.0, 2.0, 9.0, 9.0])
    np.testing.assert_allclose(cos[:2], [1.0, 1.0])
    # from outside, a ray crossing the full circle meets the arc on its far side only
    r2, _ = cast_rays((-3.0, 1.0), np.array([0.0]), arc, 9.0)
    np.testing.assert_allclose(r2, [3.0 + math.sqrt(3.0)])


@st.composite
def scenes(draw: st.DrawFn) -> tuple[Shapes, tuple[float, float], np.ndarray]:
    coord = st.floats(-10, 10, allow_nan=False)
    n_seg = draw(st.integers(0, 8))
    segs = np.array([[draw(coord) for _ in range(4)] for _ in range(n_seg)]).reshape(-1, 4)
    n_arc = draw(st.integers(0, 4))
    arcs = np.array(
        [
            [
                draw(coord),
                draw(coord),
                draw(st.floats(0.2, 5)),
                draw(st.floats(-7, 7)),
                draw(st.floats(0.1, 2 * math.pi)),
            ]
            for _ in range(n_arc)
        ]
    ).reshape(-1, 5)
    n_disc = draw(st.integers(0, 4))
    discs = np.array(
        [[draw(coord), draw(coord), draw(st.floats(0.1, 2))] for _ in range(n_disc)]
    ).reshape(-1, 3)
    origin = (draw(coord), draw(coord))
    angles = np.array(draw(st.lists(st.floats(-math.pi, math.pi), min_size=1, max_size=20)))
    return Shapes(segs, arcs, discs), origin, angles


@settings(max_examples=150, deadline=None)
@given(scenes())
def test_compiled_ray_cast_matches_numpy_reference(scene: tuple) -> None:
    shapes, origin, angles = scene
    fast, _ = cast_rays(origin, angles, shapes, 30.0)
    ref = cast_rays_reference(origin, angles, shapes, 30.0)
    np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(scenes())
def test_compiled_clearance_matches_numpy_distance(scene: tuple) -> None:
    shapes, origin, _ = scene
    pts = np.array([origin, (origin[0] + 1.0, origin[1] - 2.0)])
    np.testing.assert_allclose(clearance(pts, shapes), distance_to_shapes(pts, shapes), atol=1e-9)


def test_polygon_helpers() -> None:
    assert polygon_area(SQUARE) == 16.0
    assert polygon_area(SQUARE[::-1]) == -16.0
    assert polygon_centroid(SQUARE) == (2.0, 2.0)
    assert is_convex(SQUARE)
    assert not is_convex([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)])
    inside = point_in_polygon([(1, 1), (5, 1), (2, 3.9)], SQUARE)
    assert inside.tolist() == [True, False, True]
    assert inside_polygon(1.0, 1.0, np.array(SQUARE)) and not inside_polygon(5, 1, np.array(SQUARE))


def test_bounds_of_arcs_follow_the_sweep() -> None:
    arc = Shapes(np.zeros((0, 4)), np.array([[0.0, 0.0, 2.0, 0.0, math.pi / 2]]), np.zeros((0, 3)))
    np.testing.assert_allclose(arc.bounds(), (0.0, 0.0, 2.0, 2.0), atol=1e-12)
