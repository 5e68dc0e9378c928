import math

import numpy as np
import pytest

from smartloc.mapping.overlay import OverlayOptions, overlay_maps
from smartloc.maps.grid import OccupancyGrid


def _floor() -> OccupancyGrid:
    occ = np.zeros((200, 300), dtype=bool)
    occ[10, 10:290] = occ[190, 10:290] = True
    occ[10:191, 10] = occ[10:191, 289] = True
    occ[10:120, 100] = True  # inner walls make the layout unambiguous
    occ[80, 100:220] = True
    occ[140:191, 200] = True
    return OccupancyGrid.from_masks(occ, 0.1)


def _moved(grid: OccupancyGrid, pose: np.ndarray, res: float) -> OccupancyGrid:
    """The grid's walls seen from ``pose``: rasterised in a frame where they sit at pose⁻¹."""
    pts = grid.cell_to_world(np.argwhere(grid.occupied))
    c, s = math.cos(-pose[2]), math.sin(-pose[2])
    d = pts - pose[:2]
    local = np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], -1)
    lo = local.min(axis=0) - 1.0
    ij = np.floor((local - lo) / res).astype(int)
    occ = np.zeros((ij[:, 1].max() + 10, ij[:, 0].max() + 10), dtype=bool)
    occ[ij[:, 1], ij[:, 0]] = True
    return OccupancyGrid.from_masks(occ, res, (float(lo[0]), float(lo[1]), 0.0))


@pytest.mark.parametrize("pose", [(12.0, 7.0, 37.0), (-5.0, 20.0, 203.5)])
def test_a_moved_copy_of_the_map_is_laid_back_onto_it(pose):
    given = _floor()
    pose = np.array([pose[0], pose[1], math.radians(pose[2])])
    built = _moved(given, pose, 0.05)
    result = overlay_maps(built, given)
    assert result.fraction_within > 0.95
    assert result.median_distance < 0.06
    t = result.transform
    assert math.degrees(abs(math.remainder(t.theta - pose[2], math.tau))) < 1.0
    # the transform maps the built frame's origin to where the pose says
    assert np.hypot(t.x - pose[0], t.y - pose[1]) < 0.15


def test_a_map_with_other_walls_scores_low():
    given = _floor()
    other = np.zeros((120, 120), dtype=bool)
    other[20:100, 60] = True
    other[60, 20:100] = True
    other[[30, 45, 75, 90], 30:50] = True
    result = overlay_maps(OccupancyGrid.from_masks(other, 0.05), given, OverlayOptions())
    assert result.fraction_within < 0.7


def test_empty_maps_are_refused():
    given = _floor()
    empty = OccupancyGrid.from_masks(np.zeros((10, 10), dtype=bool), 0.1)
    with pytest.raises(ValueError, match="occupied"):
        overlay_maps(empty, given)
