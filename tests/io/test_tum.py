import io

import numpy as np
import pytest

from smartloc.errors import InputFileError
from smartloc.io import read_tum, write_tum
from tests.conftest import shared_file


def test_reads_the_intel_reference_with_yaw_from_quaternion():
    tr = read_tum(shared_file("laser/intel-910-gmapping.tum.gz"))
    assert len(tr) == 910
    # qz=-0.176404537, qw=0.984317753 -> yaw = 2*atan2(qz, qw)
    assert tr.poses[0, 2] == pytest.approx(2 * np.arctan2(-0.176404537, 0.984317753))
    assert tr.poses[0, :2] == pytest.approx([0.600266, -0.032033])


def test_write_read_round_trip(tmp_path):
    t = np.array([0.0, 1.0, 2.0])
    p = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [-1.0, 0.5, -3.1]])
    path = tmp_path / "t.tum"
    write_tum(path, t, p, comment="test")
    back = read_tum(path)
    assert np.allclose(back.timestamps, t)
    assert np.allclose(back.poses, p, atol=1e-6)


def test_interpolation_takes_the_short_way_round_and_index_lookup():
    from smartloc.io import Trajectory

    tr = Trajectory(np.array([0.0, 1.0]), np.array([[0.0, 0.0, 3.0], [2.0, 0.0, -3.0]]))
    mid = tr.interpolate([0.5])[0]
    assert mid[0] == pytest.approx(1.0)
    assert abs(abs(mid[2]) - np.pi) < 0.2  # through pi, not through 0
    assert list(tr.index_of([0.0004, 0.5, 1.0])) == [0, -1, 1]


def test_bad_line_is_located(tmp_path):
    p = tmp_path / "bad.tum"
    p.write_text("# header\n0 0 0 0 0 0 0 1\n1 2 3\n")
    with pytest.raises(InputFileError) as info:
        read_tum(p)
    assert info.value.diagnostics[0].line == 3
    buf = io.StringIO()
    with pytest.raises(ValueError):
        write_tum(buf, [0.0], np.zeros((2, 3)))
