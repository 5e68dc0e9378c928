"""Smoke test of ``smartloc bench verify``: the JSON shape with tiny repeat counts (no timing)."""

from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.bench.verify import CTL_FORMULAS, run_benchmark
from smartloc.cli import main
from tests.conftest import shared_file


def test_bench_verify_json_shape() -> None:
    shared_file("pnml/ERK-PT-000001/model.pnml")
    result = run_benchmark(repeat=1, model="ERK-PT-000001")
    assert result["name"] == "verify"
    r = result["results"]
    assert r["shipped"]["properties"] == 26 and r["shipped"]["median_us"] > 0
    assert r["behaviour_graph"]["repeat"] == 20
    ctl = r["ctl"]
    assert (ctl["model"], ctl["states"], ctl["edges"]) == ("ERK-PT-000001", 13, 30)
    assert len(ctl["formulas"]) == len(CTL_FORMULAS)
    assert all(row["states_per_s"] > 0 for row in ctl["formulas"].values())


def test_bench_verify_cli_without_models(tmp_path) -> None:  # type: ignore[no-untyped-def]
    out = CliRunner().invoke(
        main, ["bench", "verify", "--repeat", "1", "--pnml-dir", str(tmp_path), "--format", "json"]
    )
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert "ctl" not in data["results"]
    assert any("ctl skipped" in n for n in data["notes"])


def test_bench_verify_named_missing_model_is_bad_input(tmp_path) -> None:  # type: ignore[no-untyped-def]
    args = ["bench", "verify", "--repeat", "1", "--pnml-dir", str(tmp_path), "--model", "Nope"]
    out = CliRunner().invoke(main, [*args, "--format", "json"])
    assert out.exit_code == 2, out.output
    assert "Nope" in out.output and "Traceback" not in out.output
