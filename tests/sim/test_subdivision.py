from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.sim.geometry import is_convex, point_in_polygon, polygon_area
from smartloc.sim.subdivision import convex_subdivision, reflex_corners
from smartloc.sim.world import load_world

L_SHAPE = [(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)]


def check_partition(polygon: list, cells: list, rng: np.random.Generator) -> None:
    """Cells are convex, cover the polygon exactly and do not overlap."""
    assert all(is_convex(c.polygon) for c in cells)
    total = sum(c.area for c in cells)
    assert total == pytest.approx(abs(polygon_area(polygon)), rel=1e-9)
    poly = np.asarray(polygon, dtype=float)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    pts = rng.uniform(lo, hi, size=(400, 2))
    inside = point_in_polygon(pts, poly)
    counts = sum(point_in_polygon(pts, c.polygon).astype(int) for c in cells)
    assert np.array_equal(counts[inside], np.ones(int(inside.sum()), dtype=int))
    assert not counts[~inside].any()


def test_l_shape_gives_two_cells_named_in_reading_order() -> None:
    cells = convex_subdivision(L_SHAPE)
    assert [c.id for c in cells] == ["E1", "E2"]
    assert cells[0].centroid[1] > cells[1].centroid[1]
    assert sorted(c.area for c in cells) == [2.0, 4.0]
    check_partition(L_SHAPE, cells, np.random.default_rng(0))


def test_reflex_corners_found_in_either_orientation() -> None:
    assert reflex_corners(L_SHAPE).tolist() == [3]
    assert reflex_corners(L_SHAPE[::-1]).tolist() == [2]
    assert reflex_corners([(0, 0), (1, 0), (1, 1), (0, 1)]).size == 0


def test_convex_polygon_is_one_cell() -> None:
    assert len(convex_subdivision([(0, 0), (3, 0), (3, 2), (0, 2)])) == 1
    # a corridor with a door niche: the shortest cut closes the niche's mouth
    niche = [(0, 0), (4, 0), (4, -0.3), (5, -0.3), (5, 0), (9, 0), (9, 2), (0, 2)]
    cells = convex_subdivision(niche)
    assert sorted(round(c.area, 9) for c in cells) == [0.3, 18.0]
    check_partition(niche, cells, np.random.default_rng(1))


def test_merge_rejoins_pieces_of_the_office_corridor() -> None:
    free = load_world("office_floor").model.subdivisions.free_space  # type: ignore[union-attr]
    unmerged = convex_subdivision(free, rule="incoming", merge=False)
    merged = convex_subdivision(free, rule="incoming", merge=True)
    assert len(merged) < len(unmerged)
    check_partition(free, merged, np.random.default_rng(4))
    # the shipped floor (shortest cuts) has at least the 17 subdivisions seed 000 names
    shipped = load_world("office_floor").cells
    assert len(shipped) >= 17
    assert [c.id for c in shipped] == [f"E{k}" for k in range(1, len(shipped) + 1)]
    check_partition(free, list(shipped), np.random.default_rng(5))


def test_incoming_rule_is_also_a_partition() -> None:
    cells = convex_subdivision(L_SHAPE, rule="incoming")
    check_partition(L_SHAPE, cells, np.random.default_rng(2))


def test_degenerate_polygon_is_refused() -> None:
    with pytest.raises(ValueError, match="three corners"):
        convex_subdivision([(0, 0), (1, 0), (2, 0)])


@st.composite
def skylines(draw: st.DrawFn) -> list[tuple[float, float]]:
    """Rectilinear x-monotone polygons: a row of columns of random heights."""
    heights = draw(st.lists(st.integers(1, 6), min_size=1, max_size=9))
    pts: list[tuple[float, float]] = [(0.0, 0.0), (float(len(heights)), 0.0)]
    for i in range(len(heights) - 1, -1, -1):
        pts.append((float(i + 1), float(heights[i])))
        pts.append((float(i), float(heights[i])))
    # drop the duplicates of equal neighbouring heights (collinear points are fine)
    out: list[tuple[float, float]] = []
    for p in pts:
        if not out or out[-1] != p:
            out.append(p)
    return out


@settings(max_examples=60, deadline=None)
@given(skylines(), st.sampled_from(["shortest", "incoming"]), st.booleans())
def test_subdivision_is_always_a_convex_partition(poly: list, rule: str, merge: bool) -> None:
    cells = convex_subdivision(poly, rule=rule, merge=merge)  # type: ignore[arg-type]
    check_partition(poly, cells, np.random.default_rng(3))
    # every cut removes at least one reflex corner
    assert len(cells) <= len(reflex_corners(poly)) + 1
