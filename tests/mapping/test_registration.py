import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.io.records import LaserScan
from smartloc.mapping.registration import (
    CANDIDATE_OFFSETS,
    RegistrationOptions,
    register_scan,
)
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import make_raycaster

#: The synthetic scans end on the border of a wall cell while the distance field measures from
#: cell centres, so the endpoint similarity pulls the pose towards the walls: measured up to
#: 4.2 cm here; the bound is one 5 cm cell (RISF, comparing ranges, gets 2 cm).
_ENDPOINT_XY = 0.05


def _room() -> OccupancyGrid:
    occ = np.zeros((160, 240), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[100:, 160:] = True
    occ[40:50, 60:70] = True
    return OccupancyGrid.from_masks(occ, 0.05)


def _scan_at(grid, pose) -> LaserScan:
    angles = -math.pi / 2 + math.pi / 180 * np.arange(181)
    r = make_raycaster(grid, "exact").ranges(np.asarray(pose)[None, :], angles, 30.0)[0]
    return LaserScan(0.0, r.astype(np.float64), -math.pi / 2, math.pi / 180, 30.0)


def test_the_27_candidates_are_the_3x3x3_grid_with_the_centre_first():
    assert CANDIDATE_OFFSETS.shape == (27, 3)
    assert CANDIDATE_OFFSETS[0].tolist() == [0, 0, 0]
    assert {tuple(o) for o in CANDIDATE_OFFSETS} == {
        (i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
    }


@pytest.mark.parametrize("error", [(0.12, -0.08, 0.03), (-0.2, 0.15, -0.05), (0.0, 0.0, 0.0)])
def test_recovers_the_true_pose_from_an_odometry_error(error):
    grid = _room()
    truth = np.array([4.0, 3.0, 0.4])
    scan = _scan_at(grid, truth)
    result = register_scan(scan, truth + np.array(error), grid)
    assert result.accepted
    assert math.hypot(result.pose[0] - truth[0], result.pose[1] - truth[1]) < 0.02
    assert abs(result.pose[2] - truth[2]) < math.radians(0.5)
    assert result.certainty > 0.9
    assert 1 <= result.iterations <= 30


def test_a_scan_from_elsewhere_is_discarded():
    grid = _room()
    scan = _scan_at(grid, np.array([10.0, 1.5, 2.5]))
    result = register_scan(scan, np.array([4.0, 3.0, 0.4]), grid, RegistrationOptions())
    assert not result.accepted
    assert result.certainty < 0.5


def test_features_steer_the_search_only_through_the_heading():
    grid = _room()
    truth = np.array([4.0, 3.0, 0.4])
    scan = _scan_at(grid, truth)

    class Line:
        def __init__(self, theta, votes):
            self.theta, self.votes = theta, votes

    # the scan sees one wall whose normal is at 90° in the laser frame; the reference (at the
    # prediction, whose heading is 0.05 rad too high) shows it 0.05 rad lower
    def extractor(ranges, angles, max_range):
        return [Line(math.pi / 2 - 0.05, 100)]

    result = register_scan(
        scan,
        truth + np.array([0.0, 0.0, 0.05]),
        grid,
        scan_lines=[Line(math.pi / 2, 100)],
        line_extractor=extractor,
    )
    assert result.feature_matching
    assert abs(result.pose[2] - truth[2]) < math.radians(0.5)


@pytest.mark.parametrize("error", [(0.12, -0.08, 0.03), (-0.1, 0.1, -0.04)])
def test_endpoint_similarity_recovers_the_true_pose(error):
    grid = _room()
    truth = np.array([4.0, 3.0, 0.4])
    scan = _scan_at(grid, truth)
    options = RegistrationOptions(similarity="endpoint", beams=181)
    result = register_scan(scan, truth + np.array(error), grid, options)
    assert result.accepted
    assert math.hypot(result.pose[0] - truth[0], result.pose[1] - truth[1]) < _ENDPOINT_XY
    assert abs(result.pose[2] - truth[2]) < math.radians(1.0)


def test_endpoint_similarity_discards_a_scan_from_elsewhere():
    grid = _room()
    scan = _scan_at(grid, np.array([10.0, 1.5, 2.5]))
    options = RegistrationOptions(similarity="endpoint")
    assert not register_scan(scan, np.array([4.0, 3.0, 0.4]), grid, options).accepted


def test_turned_restarts_recover_a_heading_error_the_single_search_misses():
    grid = _room()
    truth = np.array([4.0, 3.0, 0.4])
    scan = _scan_at(grid, truth)
    start = truth + np.array([0.0, 0.0, math.radians(40.0)])
    single = register_scan(scan, start, grid, RegistrationOptions(retry_turns_deg=()))
    retried = register_scan(scan, start, grid, RegistrationOptions(retry_turns_deg=(-16, -32)))
    assert not single.accepted
    assert retried.accepted
    assert abs(retried.pose[2] - truth[2]) < math.radians(0.5)
    assert retried.certainty > single.certainty
    assert retried.iterations > single.iterations


@settings(max_examples=15, deadline=None)
@given(
    dx=st.floats(-0.15, 0.15),
    dy=st.floats(-0.15, 0.15),
    dtheta_deg=st.floats(-3.0, 3.0),
    similarity=st.sampled_from(["risf", "endpoint"]),
)
def test_any_small_odometry_error_is_removed(dx, dy, dtheta_deg, similarity):
    grid = _room()
    truth = np.array([4.0, 3.0, 0.4])
    scan = _scan_at(grid, truth)
    start = truth + np.array([dx, dy, math.radians(dtheta_deg)])
    options = RegistrationOptions(similarity=similarity, beams=181)
    result = register_scan(scan, start, grid, options)
    assert result.accepted
    tolerance = _ENDPOINT_XY if similarity == "endpoint" else 0.02
    assert math.hypot(result.pose[0] - truth[0], result.pose[1] - truth[1]) < tolerance
    assert abs(result.pose[2] - truth[2]) < math.radians(1.0)


def test_near_duplicate_lines_are_merged_into_the_strongest():
    from smartloc.mapping.registration import _merged

    class Line:
        def __init__(self, theta, votes):
            self.theta, self.votes = theta, votes

    lines = [Line(0.50, 40), Line(0.52, 90), Line(0.50 + math.pi - 0.01, 30), Line(1.6, 20)]
    kept = _merged(lines, 5.0)
    assert [(ln.theta, ln.votes) for ln in kept] == [(0.52, 90), (1.6, 20)]
    assert _merged(lines, 0.0) == lines
