from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def test_bench_lem_json_is_complete_and_reports_the_bars(tmp_path: Path) -> None:
    plot = tmp_path / "fig10.png"
    res = CliRunner().invoke(
        main,
        ["bench", "lem", "--world", "corridor", "--trials", "2", "--bar-trials", "3",
         "--readings", "1,4", "--filter-trials", "2", "--filter-updates", "2",
         "--spacing", "2", "--plot", str(plot), "--format", "json"],
    )  # fmt: skip
    assert res.exit_code in (0, 1), res.output
    data = json.loads(res.stdout)
    r = data["results"]
    bar = r["bar"]
    assert bar["trials"] == 3 and bar["world"] == "office_floor"
    assert bar["tlem_source"] == "viewpoints" and bar["templates"] >= bar["subdivisions"]
    assert data["params"]["viewpoint_spacing_m"] == 2.0
    assert 0.0 <= bar["largest_subdivision_top1"] <= 1.0
    assert res.exit_code == (0 if bar["bar_top1"]["ok"] and bar["bar_step_ms"]["ok"] else 1)
    (sweep,) = r["sweeps"]
    assert sweep["world"] == "corridor" and sweep["trials"] == 2
    assert [row["measurements"] for row in sweep["sweep"]] == [16, 64]
    for row in sweep["sweep"]:
        assert 0.0 <= row["lem_success"] <= 1.0 and 0.0 <= row["icp_success"] <= 1.0
    assert plot.stat().st_size > 1000
    filt = r["filter"]
    assert filt["trials"] == 2 and len(filt["top1_by_update"]) == 2
    assert all(0.0 <= x <= 1.0 for x in filt["top1_by_update"])


def test_bench_lem_rejects_bad_readings() -> None:
    res = CliRunner().invoke(main, ["bench", "lem", "--readings", "a,b"])
    assert res.exit_code == 2
    assert "--readings" in res.output
