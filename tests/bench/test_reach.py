"""``smartloc bench reach``: JSON shape, oracle checks and exit status on small models.

No timing is asserted here: speed is measured by running the benchmark itself.
"""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.bench.reach import ReachBenchOptions, run_reach_bench
from smartloc.cli import main
from tests.conftest import shared_file


def _pnml_dir() -> Path:
    return shared_file("pnml/expected.csv").parent


def test_small_run_checks_counts_against_the_oracle_and_snakes() -> None:
    result = run_reach_bench(
        ReachBenchOptions(
            pnml_dir=_pnml_dir(),
            models=("ERK-PT-000001", "Eratosthenes-PT-010"),
            snakes_models=("ERK-PT-000001",),
            repeat=1,
        )
    )
    assert result["name"] == "reach"
    models = result["results"]["models"]
    assert set(models) == {"ERK-PT-000001", "Eratosthenes-PT-010"}
    erk = models["ERK-PT-000001"]
    assert (erk["states"], erk["edges"], erk["exact"]) == (13, 30, True)
    assert erk["bytes_per_state"] == 16.0 and erk["bytes_per_edge"] == 12.0
    assert models["Eratosthenes-PT-010"]["states"] == 32
    snakes = result["results"]["snakes"]["ERK-PT-000001"]
    assert snakes["states"] == 13 and snakes["same_states"] is True and snakes["ratio"] > 0
    # Both sides are timed alike: the same number of runs, median and minimum of each.
    assert snakes["repeat"] == erk["repeat"] == 1
    assert len(snakes["snakes_seconds_samples"]) == len(erk["seconds_samples"]) == 1
    assert snakes["snakes_seconds_min"] <= snakes["snakes_seconds"]
    # A sample lasts at least min_sample_seconds (0.05 s): a 13-state graph takes far less,
    # so each sample averages many runs, on both sides by the same rule.
    assert erk["number"] > 1 and snakes["smartloc_number"] == erk["number"]
    assert snakes["snakes_number"] >= 1
    assert len(snakes["snakes_cpu_seconds_samples"]) == len(erk["cpu_seconds_samples"]) == 1
    assert snakes["ratio_cpu"] > 0 and snakes["ratio_min"] > 0
    # The conversions are timed apart and reported, so an inclusive ratio can be read too.
    assert erk["compile_seconds_median"] > 0 and snakes["to_snakes_seconds"] > 0
    inclusive = (snakes["snakes_seconds"] + snakes["to_snakes_seconds"]) / (
        erk["seconds_median"] + erk["compile_seconds_median"]
    )
    # (within the rounding of the four reported times)
    assert abs(snakes["ratio_with_conversion"] - inclusive) <= 0.1 * inclusive
    assert snakes["smartloc_seconds"] == erk["seconds_median"]
    assert result["results"]["snakes_warmup_seconds"] is not None
    bars = result["results"]["bars"]
    assert bars["exact_ok"] is True
    # ERK-PT-000001 (13 states) is below the SNAKES bar's models (243 states and more): its
    # ratio is reported, not judged.
    assert bars["snakes_ratio_ERK-PT-000001"] == snakes["ratio"]
    assert "snakes_ratio_ERK-PT-000001_ok" not in bars
    # The bars are only judged on the models they are about.
    assert "philosophers10_ok" not in bars and "sharedmemory10_ok" not in bars


def test_command_json_is_pure_and_exit_status_follows_the_bars() -> None:
    result = CliRunner().invoke(
        main,
        [
            "bench",
            "reach",
            "--pnml-dir",
            str(_pnml_dir()),
            "--model",
            "ERK-PT-000001",
            "--no-snakes",
            "--repeat",
            "1",
            "--min-sample-seconds",
            "0",
            "--format",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["params"]["snakes_models"] == []
    assert data["params"]["min_sample_seconds"] == 0.0
    assert data["results"]["snakes"] == {}
    assert data["results"]["models"]["ERK-PT-000001"]["number"] == 1


def test_missing_model_is_a_user_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        main, ["bench", "reach", "--pnml-dir", str(tmp_path), "--no-snakes", "--repeat", "1"]
    )
    assert result.exit_code == 2
    assert "not found" in result.stderr


def test_the_snakes_bar_is_judged_from_philosophers_5_on() -> None:
    result = run_reach_bench(
        ReachBenchOptions(
            pnml_dir=_pnml_dir(),
            models=("Philosophers-PT-000005",),
            snakes_models=("Philosophers-PT-000005",),
            repeat=1,
            min_sample_seconds=0.0,
        )
    )
    bars = result["results"]["bars"]
    snakes = result["results"]["snakes"]["Philosophers-PT-000005"]
    assert snakes["states"] == 243 and snakes["same_states"] is True
    # Judged on the smaller of the wall-clock and CPU-time ratios (no speed is asserted here).
    ok = min(snakes["ratio"], snakes["ratio_cpu"]) >= 300
    assert bars["snakes_ratio_Philosophers-PT-000005_ok"] is ok
    assert snakes["snakes_number"] == snakes["smartloc_number"] == 1
