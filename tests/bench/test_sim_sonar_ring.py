"""``smartloc bench sim`` times one sonar ring reading for the even ring and a Pioneer's ring."""

from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.bench.sim import PIONEER_P3DX_MM_DEG
from smartloc.cli import main


def test_the_sonar_ring_case_reports_both_rings() -> None:
    r = CliRunner().invoke(
        main, ["bench", "sim", "--world", "corridor", "--people", "2", "--scans", "10",
               "--format", "json"]
    )  # fmt: skip
    assert r.exit_code in (0, 1), r.output
    rings = json.loads(r.output)["results"]["sonar_ring"]
    assert set(rings) == {"even", "pioneer"}
    assert rings["even"]["mount_points"] == 1 and rings["even"]["sonars"] == 16
    assert rings["pioneer"]["mount_points"] == len(PIONEER_P3DX_MM_DEG) == 16
    assert rings["pioneer"]["rays"] == rings["even"]["rays"] == 80
    assert all(ring["median_us_per_reading"] > 0 for ring in rings.values())
