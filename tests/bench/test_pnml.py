"""``smartloc bench pnml``: JSON shape, bars and round-trip check with tiny repeat counts.

No timing is asserted here: speed is measured by running the benchmark itself.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.bench.pnml import PnmlBenchOptions, run_pnml_bench
from smartloc.cli import main
from smartloc.errors import UserError
from tests.conftest import shared_file


def test_bench_pnml_json_on_one_small_model() -> None:
    pnml_dir = shared_file("pnml/ERK-PT-000001/model.pnml").parent.parent
    result = CliRunner().invoke(
        main,
        [
            "bench",
            "pnml",
            "--pnml-dir",
            str(pnml_dir),
            "--model",
            "ERK-PT-000001",
            "--repeat",
            "1",
            "--format",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["name"] == "pnml"
    erk = data["results"]["models"]["ERK-PT-000001"]
    assert (erk["places"], erk["transitions"], erk["arcs"]) == (11, 11, 34)
    assert erk["round_trip_ok"] is True
    assert set(erk["read"]) >= {"median_us", "p95_us"} and erk["read"]["repeat"] == 1
    bars = data["results"]["bars"]
    assert bars["round_trips_ok"] is True and "largest_read_ok" in bars
    assert data["results"]["largest_model"] == "ERK-PT-000001"


def test_bench_pnml_missing_inputs_are_user_errors(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="no such folder"):
        run_pnml_bench(PnmlBenchOptions(pnml_dir=tmp_path / "none", repeat=1))
    with pytest.raises(UserError, match="no such model file"):
        run_pnml_bench(PnmlBenchOptions(pnml_dir=tmp_path, models=("Nope",), repeat=1))
    with pytest.raises(UserError, match="nothing to time"):  # a bar met on no model is no bar
        run_pnml_bench(PnmlBenchOptions(pnml_dir=tmp_path, repeat=1))
    result = CliRunner().invoke(main, ["bench", "pnml", "--repeat", "0"])
    assert result.exit_code == 2
