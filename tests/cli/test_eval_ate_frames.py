"""``eval ate`` notes when most of the error is one rigid motion (two frames), and says --align.

Found walking the mapping journey: ``smartloc eval ate`` of a map built from a simulated log
against the simulator's truth said "RMSE 15.0359 m" - the built map starts at the log's first
odometry pose, not in the world frame; with ``--align`` it is 0.025 m.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io.tum import write_tum

T = np.arange(50, dtype=np.float64)
TRUTH = np.column_stack([0.2 * T, np.sin(0.1 * T), 0.05 * T])


def _files(tmp_path: Path, estimate: np.ndarray) -> tuple[str, str]:
    est, ref = tmp_path / "est.tum", tmp_path / "ref.tum"
    write_tum(est, T, estimate)
    write_tum(ref, T, TRUTH)
    return str(est), str(ref)


def _moved(poses: np.ndarray, dx: float, dy: float, dth: float) -> np.ndarray:
    c, s = math.cos(dth), math.sin(dth)
    x = c * poses[:, 0] - s * poses[:, 1] + dx
    y = s * poses[:, 0] + c * poses[:, 1] + dy
    return np.column_stack([x, y, poses[:, 2] + dth])


def ate(*args: str) -> str:
    result = CliRunner().invoke(main, ["eval", "ate", *args])
    assert result.exit_code == 0, result.output
    return result.output


def test_another_frame_gets_the_note(tmp_path: Path) -> None:
    out = ate(*_files(tmp_path, _moved(TRUTH, 10.0, -5.0, 0.3)))
    assert "note: moved rigidly onto the reference the RMSE is 0.0000 m" in out
    assert "(add --align)" in out


def test_a_local_error_gets_no_note(tmp_path: Path) -> None:
    noisy = TRUTH + np.random.default_rng(3).normal(0.0, 0.3, TRUTH.shape) * [1, 1, 0]
    out = ate(*_files(tmp_path, noisy))
    assert out.startswith("ATE over 50 poses") and "note:" not in out


def test_no_note_with_align_or_in_json(tmp_path: Path) -> None:
    files = _files(tmp_path, _moved(TRUTH, 10.0, -5.0, 0.3))
    assert "note:" not in ate(*files, "--align")
    assert "note" not in ate(*files, "--format", "json")
