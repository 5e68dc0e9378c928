import numpy as np
import pytest

from smartloc.errors import UserError
from smartloc.eval import absolute_trajectory_error, align_se2
from smartloc.io import Trajectory
from smartloc.se2 import compose


def test_alignment_recovers_a_rigid_motion_and_zero_error():
    rng = np.random.default_rng(3)
    ref = np.column_stack([rng.uniform(-5, 5, (50, 2)), rng.uniform(-3, 3, 50)])
    motion = np.array([1.5, -2.0, 0.7])
    est = compose(motion, ref)
    t = np.arange(50.0)
    back = align_se2(est, ref)
    assert compose(back, est)[:, :2] == pytest.approx(ref[:, :2], abs=1e-9)
    aligned = absolute_trajectory_error(Trajectory(t, est), Trajectory(t, ref), align=True)
    assert aligned.rmse_m == pytest.approx(0.0, abs=1e-9)
    raw = absolute_trajectory_error(Trajectory(t, est), Trajectory(t, ref))
    assert raw.rmse_m > 1.0


def test_known_offsets_and_no_match_error():
    t = np.arange(4.0)
    ref = np.zeros((4, 3))
    est = np.array([[0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [0.4, 0, 0]])
    r = absolute_trajectory_error(Trajectory(t, est), Trajectory(t, ref))
    assert r.poses_used == 4
    assert r.rmse_m == pytest.approx(np.sqrt(np.mean(est[:, 0] ** 2)))
    assert r.median_m == pytest.approx(0.25)
    assert r.max_m == pytest.approx(0.4)
    with pytest.raises(UserError, match="no estimated pose"):
        absolute_trajectory_error(Trajectory(t + 100, est), Trajectory(t, ref))
