"""A laser-geometry PARAM that is not a usable number is a counted bad line, never used.

``PARAM robot_frontlaser_offset nan`` mounted the laser at x = NaN; ``PARAM
laser_front_laser_fov abc`` was read as absent without a word, and ``-180`` as a field of
view turned every beam around.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import InputFileError
from smartloc.io.carmen import read_carmen

_FLASER = "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 {t} host {t}\n"


def _log(path: Path, *params: str) -> Path:
    text = "".join(f"PARAM {p}\n" for p in params)
    path.write_text(text + "".join(_FLASER.format(t=i) for i in range(3)), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "param",
    [
        "robot_frontlaser_offset nan",
        "robot_frontlaser_offset abc",
        "robot_front_laser_offset inf",
        "laser_front_laser_fov -180",
        "laser_front_laser_fov 0",
        "laser_front_laser_resolution nan",
        "robot_front_laser_max -5",
    ],
)
def test_a_bad_geometry_param_is_skipped_and_counted(tmp_path: Path, param: str) -> None:
    log = read_carmen(_log(tmp_path / "bad.log", param))
    assert log.issues.skipped["bad laser geometry PARAM"] == 1
    assert log.issues.first_line["bad laser geometry PARAM"] == 1
    assert param.split()[0] not in log.params
    scan = log.scans[0]
    assert scan.laser_offset.x == 0.0
    assert scan.angle_min == pytest.approx(-math.pi / 2)  # the default 180 degrees
    assert math.isfinite(scan.angle_increment) and scan.angle_increment > 0
    assert scan.max_range > 0


def test_good_geometry_params_are_used(tmp_path: Path) -> None:
    log = read_carmen(
        _log(
            tmp_path / "good.log",
            "laser_front_laser_fov 120",
            "robot_frontlaser_offset -0.2",
            "robot_front_laser_max 30.0",
            "robot_name pioneer",  # not a geometry PARAM: any value
        )
    )
    assert not log.issues.skipped
    scan = log.scans[0]
    assert scan.laser_offset.x == pytest.approx(-0.2)
    assert scan.angle_min == pytest.approx(-math.radians(60))
    assert scan.max_range == 30.0
    assert log.params["robot_name"] == "pioneer"


def test_strict_mode_names_the_line(tmp_path: Path) -> None:
    path = _log(tmp_path / "bad.log", "robot_name x", "robot_frontlaser_offset nan")
    with pytest.raises(InputFileError) as info:
        read_carmen(path, strict=True)
    [diag] = info.value.diagnostics
    assert diag.line == 2
    assert "robot_frontlaser_offset" in diag.message and "finite number" in diag.message


def test_log_info_shows_the_skipped_param(tmp_path: Path) -> None:
    path = _log(tmp_path / "bad.log", "robot_frontlaser_offset nan")
    result = CliRunner().invoke(main, ["log", "info", str(path)])
    assert result.exit_code == 0, result.output
    assert "1 line: bad laser geometry PARAM (first at line 1)" in result.output
    assert "nan m" not in result.output
