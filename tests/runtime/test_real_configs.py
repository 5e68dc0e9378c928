"""The shipped configs that replay real logs stay valid and run (skipped without the data)."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.registry import build_registry
from smartloc.runtime import load_config, prepare_run
from tests.conftest import shared_file

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.mark.parametrize(
    ("name", "needs"),
    [
        ("intel_hough.yaml", "laser/intel-910-raw.clf.gz"),
        ("wean_mcl.yaml", "laser/cmu-wean/robotdata1.log.gz"),
    ],
)
def test_real_log_config_runs_a_few_cycles(name: str, needs: str) -> None:
    shared_file(needs)
    registry = build_registry()
    loaded = load_config(CONFIGS / name, registry)
    runtime, source = prepare_run(loaded, registry)
    result = runtime.run(source, steps=3, keep_records=True)
    assert result.cycles == 3
    assert all(not r.faults for r in result.records)
    assert all(r.inputs["n_beams"] == 180 for r in result.records)
