"""``smartloc bench mcl`` and the accuracy bench's cases, on small sizes (figures are not timed)."""

from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.bench.accuracy import MODELS, SHIPPED, run_accuracy_bench
from smartloc.cli import main
from tests.conftest import shared_file


def test_bench_mcl_json_envelope_on_a_small_size() -> None:
    shared_file("laser/intel-910-raw.clf.gz")
    result = CliRunner().invoke(
        main,
        [
            "bench",
            "mcl",
            "--size",
            "200x20",
            "--model",
            "likelihood_field",
            "--scans",
            "5",
            "--format",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    env = json.loads(result.output)
    assert env["name"] == "mcl"
    (case,) = env["results"]["cases"]
    assert (case["sensor_model"], case["particles"], case["beams"]) == ("likelihood_field", 200, 20)
    assert case["updates"] == 5
    assert 0 < case["min_ms"] <= case["median_ms"] <= case["p95_ms"]
    assert case["bar_ms"] is None and case["passed"] is None  # no bar for this size


def test_bench_mcl_rejects_a_bad_size() -> None:
    result = CliRunner().invoke(main, ["bench", "mcl", "--size", "lots"])
    assert result.exit_code == 2
    assert "PARTICLESxBEAMS" in result.output


def test_accuracy_global_case_counts_localized_starts() -> None:
    shared_file("laser/intel-910-raw.clf.gz")
    out = run_accuracy_bench([], [SHIPPED], starts=2, wean=False, seed=0)
    g = out["global"][SHIPPED]
    assert g["starts"] == 2 and len(g["runs"]) == 2
    assert [r["start_scan"] for r in g["runs"]] == [0, 425]
    assert g["localized_within_60_scans"] == sum(r["localized"] for r in g["runs"])
    assert g["wrong_absolute_poses_total"] == 0
    assert out["bars_passed"] is g["passed"]
    assert set(MODELS) == {"plain", "likelihood_field", "agreement", "risf", "risf_asf"}
