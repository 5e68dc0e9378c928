"""The replay plugin: scripted figures as a localizer, recorded frames as a source."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import ConfigError, PluginError
from smartloc.se2 import Pose2D
from smartloc_replay import ReplayFigures, ReplayFiguresOptions, load_figures


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "f.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_rows_are_replayed_in_order_and_the_pose_chains_odometry(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "format: 1\ncycles:\n  - figures: {v_s_mm2: 2.0e6, reliability: 0.5}\n"
        "  - figures: {v_s_mm2: 1.0e6}\n    pose: [1, 2, 0.5]\n",
    )
    rows = load_figures(path).cycles
    loc = ReplayFigures(ReplayFiguresOptions(path=str(path)), rows)
    loc.predict(Pose2D(0.5, 0.0, 0.0), frame=None)  # type: ignore[arg-type]
    est = loc.estimate()
    assert est.pose == Pose2D(0.5, 0.0, 0.0)
    assert est.figures["v_s_mm2"] == 2.0e6
    np.testing.assert_allclose(np.diag(est.covariance)[:2], [1.0, 1.0])  # v/2 in m²
    loc.predict(Pose2D(0.5, 0.0, 0.0), frame=None)  # type: ignore[arg-type]
    assert loc.estimate().pose == Pose2D(1.0, 2.0, 0.5)
    with pytest.raises(PluginError, match="has 2 rows"):
        loc.predict(Pose2D(0, 0, 0), frame=None)  # type: ignore[arg-type]
    again = ReplayFigures(ReplayFiguresOptions(path="x", on_end="repeat_last"), rows)
    for _ in range(4):
        again.predict(Pose2D(0, 0, 0), frame=None)  # type: ignore[arg-type]
    assert again.estimate().figures["v_s_mm2"] == 1.0e6


def test_figures_file_errors_are_located(tmp_path: Path) -> None:
    path = _write(tmp_path, "format: 1\ncycles:\n  - figures: {reliability: high}\n")
    with pytest.raises(ConfigError) as err:
        load_figures(path)
    assert f"{path}:3:28: cycles[0].figures.reliability:" in str(err.value)
