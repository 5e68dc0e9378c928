"""``smartloc bench sim`` produces its JSON envelope (speed itself is not asserted here)."""

from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.cli import main


def test_bench_sim_json_has_the_three_measurements_and_the_bar() -> None:
    r = CliRunner().invoke(
        main, ["bench", "sim", "--world", "corridor", "--people", "2", "--scans", "10",
               "--format", "json"]
    )  # fmt: skip
    assert r.exit_code in (0, 1), r.output
    out = json.loads(r.output)
    assert out["name"] == "sim"
    res = out["results"]
    for key in ("full", "laser_only", "raycast"):
        assert res[key]["scans_per_s"] > 0
    assert res["full"]["scans"] >= 10 and res["beams"] == 181
    assert res["bar"]["bar"] == 200.0
    assert (r.exit_code == 0) == res["bar"]["ok"]
