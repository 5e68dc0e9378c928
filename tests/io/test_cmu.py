import math

import numpy as np
import pytest

from smartloc.errors import InputFileError
from smartloc.io import read_cmu, read_log
from tests.conftest import shared_file


def test_wean_log_in_metres_with_laser_offset():
    log = read_log(shared_file("laser/cmu-wean/robotdata1.log.gz"))
    assert log.format == "cmu"
    assert (len(log.scans), len(log.odometry)) == (713, 1505)
    s = log.scans[0]
    assert s.n_beams == 180
    assert s.odometry == pytest.approx((-0.94234001, -1.39953995, -1.342158))
    assert s.ranges[0] == pytest.approx(0.66)
    assert s.angle_min == pytest.approx(-math.pi / 2)
    assert s.laser_offset.x == pytest.approx(0.25)
    # the logged laser pose is the robot pose moved 25 cm along the heading
    dx = s.laser_pose.x - s.odometry.x
    dy = s.laser_pose.y - s.odometry.y
    assert math.hypot(dx, dy) == pytest.approx(0.25, abs=0.01)
    assert np.nanmax(np.concatenate([x.ranges for x in log.scans])) == pytest.approx(81.83)


def test_bad_lines_counted_or_strict(tmp_path):
    p = tmp_path / "wean.log"
    p.write_text("O 1 2 0.1 0.5\nO 1 2\nQ 1\n")
    log = read_cmu(p)
    assert len(log.odometry) == 1
    assert log.issues.skipped == {"truncated line": 1, "unknown message Q": 1}
    with pytest.raises(InputFileError) as info:
        read_cmu(p, strict=True)
    assert info.value.diagnostics[0].line == 2
