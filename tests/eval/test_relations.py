import numpy as np
import pytest

from smartloc.errors import InputFileError
from smartloc.eval import read_relations, relation_errors
from smartloc.eval.relations import Relations
from smartloc.io import Trajectory, read_log, read_tum
from smartloc.se2 import between
from tests.conftest import shared_file


def test_gmapping_reproduces_the_published_translation_error_on_the_92_relations():
    rel = read_relations(shared_file("laser/intel-910.relations"))
    result = relation_errors(read_tum(shared_file("laser/intel-910-gmapping.tum.gz")), rel)
    assert result.relations_used == 92
    # data README: GMapping 0.036 ± 0.026 m on these 92 relations
    assert result.translation_m["mean"] == pytest.approx(0.036, abs=5e-4)
    assert result.translation_m["std"] == pytest.approx(0.026, abs=1e-3)
    # the README's 0.56 ± 0.85° comes from another tool; ours is 0.51 ± 0.79° (docs say so)
    assert 0.4 < result.rotation_deg["mean"] < 0.6


def test_raw_odometry_is_metres_off_and_short_relations_filter():
    log = read_log(shared_file("laser/intel-910-raw.clf.gz"))
    odo = Trajectory(
        np.array([s.timestamp for s in log.scans]), np.array([s.odometry for s in log.scans])
    )
    rel = read_relations(shared_file("laser/intel-910.relations"))
    result = relation_errors(odo, rel)
    assert 3.2 < result.translation_m["mean"] < 3.4  # README: 3.25 ± 7.20 m
    short = relation_errors(odo, rel, max_span=60.0)
    assert short.relations_total == 70  # "70 of the 92 relations span under 60 s"
    assert short.translation_m["mean"] < result.translation_m["mean"]


def test_exact_trajectory_has_zero_error_and_a_perturbed_one_the_known_error():
    t = np.arange(5.0)
    poses = np.array([[i, 0.5 * i, 0.1 * i] for i in range(5)], dtype=float)
    truth = Trajectory(t, poses)
    deltas = between(poses[:-1], poses[1:])
    rel = Relations(t[:-1], t[1:], deltas)
    zero = relation_errors(truth, rel)
    assert zero.translation_m["max"] == pytest.approx(0.0, abs=1e-12)
    moved = poses.copy()
    moved[4, 0] += 0.3  # last pose 30 cm off along x
    result = relation_errors(Trajectory(t, moved), rel)
    assert result.translation_m["max"] == pytest.approx(0.3)
    assert result.translation_m["mean"] == pytest.approx(0.3 / 4)


def test_bad_relations_line_is_located(tmp_path):
    p = tmp_path / "r.relations"
    p.write_text("1 2 0 0 0 0 0 0\n1 2 3\n")
    with pytest.raises(InputFileError) as info:
        read_relations(p)
    assert info.value.diagnostics[0].line == 2
