import math

import numpy as np
import pytest

from smartloc.io import Trajectory, read_log
from smartloc.io.records import LaserScan
from smartloc.mapping import MapBuilder, MapBuilderOptions
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.himm import HimmOptions
from smartloc.maps.raycast import make_raycaster
from smartloc.se2 import Pose2D
from tests.conftest import shared_file


def _corridor() -> OccupancyGrid:
    occ = np.zeros((80, 400), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[0:30, 100:104] = True  # a door frame and a niche break the symmetry
    occ[50:80, 250:260] = True
    for x in range(40, 400, 45):  # pillars along one side: structure along the corridor
        occ[60:64, x : x + 4] = True
    return OccupancyGrid.from_masks(occ, 0.05)


def _scans(grid, poses, odometry):
    angles = -math.pi / 2 + math.pi / 180 * np.arange(181)
    caster = make_raycaster(grid, "exact")
    out = []
    for i, (p, o) in enumerate(zip(poses, odometry, strict=True)):
        r = caster.ranges(np.asarray(p)[None, :], angles, 30.0)[0].astype(np.float64)
        out.append(LaserScan(float(i), r, -math.pi / 2, math.pi / 180, 30.0, odometry=Pose2D(*o)))
    return out


def test_registration_removes_odometry_drift_on_a_synthetic_corridor():
    grid = _corridor()
    n = 40
    truth = np.column_stack([np.linspace(1.0, 15.0, n), np.full(n, 2.0), np.zeros(n)])
    odo = truth.copy()
    odo[:, 2] += np.linspace(0, math.radians(4), n)  # heading drift
    odo[:, 1] += np.linspace(0, 0.4, n)
    scans = _scans(grid, truth, odo)
    raw = MapBuilder(MapBuilderOptions(register_scans=False))
    reg = MapBuilder(MapBuilderOptions())
    raw.add_all(scans)
    reg.add_all(scans)
    _, raw_poses = raw.trajectory()
    _, reg_poses = reg.trajectory()
    raw_err = np.hypot(*(raw_poses[:, :2] - truth[:, :2]).T).max()
    reg_err = np.hypot(*(reg_poses[:, :2] - truth[:, :2]).T).max()
    assert raw_err > 0.3
    assert reg_err < 0.1
    assert reg.summary()["discarded"] == 0
    # the registered map has the corridor walls where the world has them
    occupied = reg.grid.to_occupancy_grid()
    wall = occupied.world_to_cell(np.array([[8.0, 0.025]]))[0]
    assert occupied.occupied[tuple(wall)]


def test_the_net_decides_discard_and_a_discarded_scan_stays_out_of_the_map():
    grid = _corridor()
    truth = np.array([[2.0, 2.0, 0.0], [2.2, 2.0, 0.0], [2.4, 2.0, 0.0]])
    scans = _scans(grid, truth, truth)
    # the third scan is really from elsewhere (a kidnap): its odometry says 2.4 m
    alien = _scans(grid, np.array([[17.0, 1.0, 3.0]]), truth[2:3])[0]
    b = MapBuilder(MapBuilderOptions())
    b.add(scans[0])
    b.add(scans[1])
    before = b.grid.values.copy()
    out = b.add(alien)
    assert out.events[1] == "RegistrationFailed"
    assert not out.accepted
    assert out.marking.get("A2") == 1
    assert np.array_equal(before, b.grid.values)
    assert out.pose == pytest.approx(out.predicted)


def test_polygonal_events_switch_feature_matching_through_the_net():
    grid = _corridor()
    scans = _scans(
        grid,
        np.array([[2.0, 2.0, 0.0], [2.1, 2.0, 0.0]]),
        np.array([[2.0, 2.0, 0.0], [2.1, 2.0, 0.0]]),
    )

    class Line:
        theta, votes = math.pi / 2, 90

    seen = []

    def detector(scan):
        seen.append(scan.timestamp)
        return [Line()] if scan.timestamp == 1.0 else []

    b = MapBuilder(
        MapBuilderOptions(), line_detector=detector, simulated_lines=lambda r, a, m: [Line()]
    )
    first, second = b.add(scans[0]), b.add(scans[1])
    assert first.events[0] == "NotPolygonal" and not first.feature_matching
    assert second.events[0] == "Polygonal" and second.feature_matching
    assert second.marking.get("M2") == 1
    assert seen == [0.0, 1.0]


def test_intel_first_scans_registered_beat_raw_odometry():
    log = read_log(shared_file("laser/intel-910-raw.clf.gz"))
    from smartloc.io import read_tum

    ref = read_tum(shared_file("laser/intel-910-gmapping.tum.gz"))
    scans = log.scans[:120]
    b = MapBuilder(MapBuilderOptions())
    b.add_all(scans)
    t, poses = b.trajectory()
    odo = np.array([s.odometry for s in scans])
    from smartloc.eval import align_se2
    from smartloc.se2 import compose

    def ate(p):
        aligned = compose(align_se2(p, ref.poses[:120]), p)
        return float(np.sqrt(np.mean(np.sum((aligned[:, :2] - ref.poses[:120, :2]) ** 2, 1))))

    # raw odometry drifts by metres within 120 scans; registration keeps it within about a metre
    assert ate(poses) < 0.1 * ate(odo)
    assert ate(poses) < 1.0
    assert len(Trajectory(t, poses)) == 120


def test_a_correction_beyond_the_limit_is_discarded_and_the_limit_grows_with_discards():
    grid = _corridor()
    truth = np.array([[2.0, 2.0, 0.0], [2.2, 2.0, 0.0], [2.4, 2.0, 0.0], [2.6, 2.0, 0.0]])
    odo = truth.copy()
    odo[2:, 1] += 0.3  # odometry jumps 0.3 m sideways before scan 2 and stays off
    scans = _scans(grid, truth, odo)
    b = MapBuilder(MapBuilderOptions(max_correction_xy=0.2))
    outcomes = b.add_all(scans)
    assert [o.accepted for o in outcomes] == [True, True, False, True]
    assert outcomes[2].events[1] == "RegistrationFailed"
    # scan 3 may correct up to 2 x 0.2 m (one scan discarded before it): it is back on truth
    assert outcomes[3].pose[1] == pytest.approx(2.0, abs=0.03)
    free = MapBuilder(MapBuilderOptions(max_correction_xy=None)).add_all(scans)
    assert all(o.accepted for o in free)


def test_a_scan_with_nothing_to_register_against_is_placed_at_its_prediction():
    grid = _corridor()
    n = 6
    truth = np.column_stack([np.linspace(1.0, 2.0, n), np.full(n, 2.0), np.zeros(n)])
    scans = _scans(grid, truth, truth)
    # a cell needs over 50 in CV to be occupied: after one scan (+3 per beam hitting it) the
    # reference map is empty, as with an original-HIMM map early on
    himm = HimmOptions(occupied_above=50)
    strict = MapBuilder(MapBuilderOptions(himm=himm, accept_unmapped=False)).add_all(scans)
    assert not any(o.accepted for o in strict[1:])
    placed = MapBuilder(MapBuilderOptions(himm=himm)).add_all(scans)
    assert all(o.accepted for o in placed)
    assert placed[1].pose == pytest.approx(placed[1].predicted)
