"""``smartloc bench engine``: JSON shape and correctness checks with tiny repeat counts.

No timing is asserted here: speed is measured by running the benchmark itself.
"""

from __future__ import annotations

import json

import numpy as np
from click.testing import CliRunner

from smartloc.bench._timing import measure, result_envelope, stats_from_samples
from smartloc.bench.engine import event_sequence, run_benchmark
from smartloc.cli import main

ENVELOPE_KEYS = {
    "envelope",
    "name",
    "version",
    "date",
    "python",
    "numpy",
    "cpu",
    "machine",
    "params",
    "results",
    "notes",
}


def test_json_output_has_the_envelope_and_every_figure() -> None:
    result = CliRunner().invoke(
        main,
        [
            "bench",
            "engine",
            "--repeat",
            "1",
            "--snakes-repeat",
            "1",
            "--cycles",
            "40",
            "--format",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) >= ENVELOPE_KEYS
    assert data["name"] == "engine"
    assert data["params"] == {
        "net": "smart_localization",
        "repeat": 1,
        "snakes_repeat": 1,
        "cycles": 40,
        "seed": 0,
    }
    res = data["results"]
    for key in (
        "engine",
        "engine_busy",
        "engine_cold",
        "engine_cold_busy",
        "snakes",
        "snakes_busy",
    ):
        assert {"median_us", "p95_us", "mean_us", "min_us", "max_us", "repeat"} <= set(res[key])
    assert res["engine"]["repeat"] == 40 and res["snakes"]["repeat"] == 40
    assert res["cycles"] == 40 and 0 < res["busy_cycles"] <= 40
    assert isinstance(res["meets_cycle_target"], bool)
    assert res["speedup_median"] > 0


def test_text_output_names_the_targets() -> None:
    result = CliRunner().invoke(
        main, ["bench", "engine", "--repeat", "1", "--snakes-repeat", "1", "--cycles", "20"]
    )
    assert result.exit_code == 0, result.output
    assert "speed-up over SNAKES" in result.stdout and "targets:" in result.stdout


def test_event_sequence_replays_for_a_seed_and_has_episodes() -> None:
    a = event_sequence(np.random.default_rng(7), 300)
    assert a == event_sequence(np.random.default_rng(7), 300)
    assert a != event_sequence(np.random.default_rng(8), 300)
    assert all(len(c) == 2 and c[1] in ("Obstacles", "NotObstacles") for c in a)
    assert {c[0] for c in a} >= {"LocSucc", "NotLocSucc"}


def test_benchmark_checks_snakes_against_the_engine() -> None:
    # run_benchmark raises if SNAKES fires anything else than the engine
    out = run_benchmark(repeat=1, snakes_repeat=1, cycles=60, seed=3)
    assert out["results"]["transitions_fired"] > 0


def test_timing_helpers() -> None:
    stats = measure(lambda: None, repeat=3, number=2)
    assert stats.repeat == 3 and stats.number == 2 and stats.min_us <= stats.median_us
    s = stats_from_samples([1e-6, 2e-6, 3e-6])
    assert (s.median_us, s.min_us, s.max_us) == (2.0, 1.0, 3.0)
    env = result_envelope("x", {"a": 1}, params={"n": 2}, notes=["loaded"])
    assert set(env) >= ENVELOPE_KEYS and env["results"] == {"a": 1}
    assert env["machine"]["cores"] >= 1
