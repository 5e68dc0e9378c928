from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D


def _grid(origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> OccupancyGrid:
    values = np.full((4, 6), FREE, dtype=np.int8)
    values[0, :] = OCCUPIED
    values[3, 5] = UNKNOWN
    values[2, 2] = 50
    return OccupancyGrid(values=values, resolution=0.5, origin=Pose2D(*origin))


def test_cell_states_follow_map_server_thresholds() -> None:
    g = _grid()
    assert g.shape == (4, 6)
    assert g.size_m == (3.0, 2.0)
    assert g.occupied[0].all() and not g.occupied[1:].any()
    assert g.unknown[3, 5] and g.unknown[2, 2]  # 50 % lies between the thresholds
    assert g.counts() == {"free": 24 - 6 - 2, "occupied": 6, "unknown": 2}
    assert g.blocked().sum() == 8
    assert g.blocked(unknown_is_occupied=False).sum() == 6
    assert np.isnan(g.probability()[3, 5]) and g.probability()[0, 0] == 1.0


def test_values_are_read_only_and_validated() -> None:
    g = _grid()
    with pytest.raises(ValueError):
        g.values[0, 0] = 3
    with pytest.raises(ValueError, match=r"0\.\.100"):
        OccupancyGrid(values=np.full((2, 2), 120), resolution=0.1)
    with pytest.raises(ValueError, match="resolution"):
        OccupancyGrid(values=np.zeros((2, 2), dtype=np.int8), resolution=0.0)
    with pytest.raises(ValueError, match="thresholds"):
        OccupancyGrid(values=np.zeros((2, 2), dtype=np.int8), resolution=1.0, free_thresh=0.8)


def test_world_to_cell_rows_grow_along_y() -> None:
    g = _grid(origin=(-1.0, 2.0, 0.0))
    # 0.75 m right and 1.25 m up from the origin: column 1, row 2.
    assert g.world_to_cell([-0.25, 3.25]).tolist() == [2, 1]
    np.testing.assert_allclose(g.cell_to_world([2, 1]), [-0.25, 3.25])
    assert g.contains_cell([[2, 1], [4, 0], [-1, 0]]).tolist() == [True, False, False]


def test_rotated_origin() -> None:
    g = _grid(origin=(1.0, 1.0, np.pi / 2))
    # The grid x axis points along world +y: cell (0, 1) centre is at grid (1.5, 0.5) cells.
    np.testing.assert_allclose(g.cell_to_world([0, 1]), [1.0 - 0.25, 1.0 + 0.75], atol=1e-12)
    pose = g.world_poses_to_grid([1.0, 2.0, np.pi / 2])
    np.testing.assert_allclose(pose, [2.0, 0.0, 0.0], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    ox=st.floats(-50, 50),
    oy=st.floats(-50, 50),
    th=st.floats(-np.pi, np.pi),
    res=st.floats(0.01, 1.0),
    x=st.floats(-100, 100),
    y=st.floats(-100, 100),
)
def test_world_grid_round_trip(
    ox: float, oy: float, th: float, res: float, x: float, y: float
) -> None:
    g = OccupancyGrid(values=np.zeros((3, 3), dtype=np.int8), resolution=res, origin=(ox, oy, th))
    back = g.grid_to_world(g.world_to_grid([x, y]))
    np.testing.assert_allclose(back, [x, y], atol=1e-8)
    rc = g.world_to_cell([x, y])
    centre = g.cell_to_world(rc)
    # The centre of the cell holding a point is within half a cell diagonal of it.
    assert np.hypot(*(centre - [x, y])) <= res * np.sqrt(0.5) + 1e-9


def test_from_masks_and_empty() -> None:
    occ = np.zeros((3, 4), dtype=bool)
    occ[1, 1] = True
    unk = np.zeros_like(occ)
    unk[:, 3] = True
    unk[1, 1] = True
    g = OccupancyGrid.from_masks(occ, 0.1, unknown=unk)
    assert g.values[1, 1] == OCCUPIED and g.values[0, 3] == UNKNOWN and g.values[0, 0] == FREE
    e = OccupancyGrid.empty(1.0, 0.5, 0.1, fill=UNKNOWN)
    assert e.shape == (5, 10) and e.unknown.all()
    assert g.with_values(np.zeros((3, 4), dtype=np.int8)).free.all()
    d = g.describe()
    assert d["cells"] == {"free": 8, "occupied": 1, "unknown": 3}
